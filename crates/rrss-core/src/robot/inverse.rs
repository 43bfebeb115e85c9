//! Inverse position kinematics of the 4-RR(SS)2 robot (paper section 2,
//! eq. 1 and 4), derived afresh.
//!
//! Poses are `Vector4 = (x, y, z, theta)` (m, rad; the paper's
//! `x = (r^T, theta)^T`); arm angles are `Vector4 = (alpha_1, .., alpha_4)`
//! (rad, 0 horizontal, positive down).
//!
//! ## Closure (eq. 1)
//! With `m_i = r + p_i - a_i` (from A'_i to P'_i) and the rod vector
//! `q_i = l2 w_i = m_i - l1 u_i`, every chain satisfies `|q_i|^2 = l2^2`.
//! The fork turns with the platform, so the arm direction is
//! `u_i = (c_i cos a, s_i cos a, -sin a)` with `(c_i, s_i)` the direction
//! of `theta + gamma_i`, and the arm axis is `v_i = (-s_i, c_i, 0)`;
//! `du/dalpha = v x u`, `du/dtheta = z x u`.
//!
//! ## Position (eq. 4, corrected)
//! Expanding the closure: `E cos a + F sin a = C` with
//! `E = 2 l1 (m_x c_i + m_y s_i)`, `F = -2 l1 m_z`,
//! `C = |m|^2 + l1^2 - l2^2`. With `R = sqrt(E^2 + F^2)`,
//! `D = sqrt(R^2 - C^2)` and the branch sign `s` (-1 elbow out):
//! `a = atan2(F C + s E D, E C - s F D)`, which is the half-angle form
//! `tan(a/2) = (F - s D) / (E + C)`; the paper prints the denominator
//! as `B^2 - C^2` (see docs/paper-errata.md). `D = 2 l1 l2 |w.(v x u)|`,
//! so `D / (2 l1 l2)` is the transmission index of the chain.
//!
//! ## Why each arm turns with theta
//! The arms' axes are not fixed to the base, as on a Delta robot. Each
//! chain hangs from a rotating fork (paper section 1, Fig. 1: 转动叉), a
//! revolute joint about the vertical through A'_i, which carries the
//! arm's axis; and the rod pair of each parallelogram keeps its two short
//! sides parallel, so the elbow axis at B_i stays parallel to the
//! platform's edge at P'_i. When the platform turns by theta, that edge
//! turns by theta, and with it the elbow axis, the arm's plane and the
//! fork. So in the model the fork direction is `theta + gamma_i`, and the
//! arm direction `u_i` and axis `v_i` turn with theta; with base-fixed
//! axes the platform could not turn at all (that is what the forks add:
//! one revolute per chain, three translations and one rotation in all).

use super::Robot;
use crate::elementary::{atan2, sin_cos};
use crate::lanes::{lanes, MulAdd, Separate};
use crate::real::{finite_vector, Real};
use crate::Error;
use nalgebra::{Vector3, Vector4};

/// The four chains solved at one pose, with the terms of eq. (4) that the
/// velocity level needs.
#[derive(Clone, Copy)]
pub(super) struct Solved<T> {
    pub(super) alpha: [T; 4],
    pub(super) closures: [Closure<T>; 4],
    /// Height z of the pose (m): m_z of every chain.
    pub(super) z: T,
}

/// Direction of theta + gamma_i, gamma_i = i pi/2 (i = 0..3): exact quarter turns.
#[inline]
pub(super) fn fork_dir<T: Real>(i: usize, s: T, c: T) -> (T, T) {
    match i {
        0 => (c, s),
        1 => (-s, c),
        2 => (-c, -s),
        _ => (s, -c),
    }
}

/// The terms of eq. (4), `E cos a + F sin a = C`, of one chain at one pose.
#[derive(Clone, Copy)]
pub(super) struct Closure<T> {
    /// Fork direction (c_i, s_i) of theta + gamma_i.
    pub(super) dir: (T, T),
    /// Platform point p_i, turned by theta (m).
    pub(super) px: T,
    pub(super) py: T,
    /// m_i = r + p_i - a_i (m; m_z = z).
    pub(super) mx: T,
    pub(super) my: T,
    /// R^2 = E^2 + F^2 and D^2 = R^2 - C^2.
    pub(super) r2: T,
    pub(super) d2: T,
    /// R^2 cos(alpha) and R^2 sin(alpha) on the robot's branch (NaN when
    /// `d2 < 0`).
    pub(super) rc: T,
    pub(super) rs: T,
}

/// The terms of eq. (4) that the four chains of one pose share.
#[derive(Clone, Copy)]
pub(super) struct PoseTerms<T> {
    /// Position r (m).
    r: Vector3<T>,
    /// sin and cos of the platform angle theta.
    st: T,
    ct: T,
    /// 2 l1, and F = -2 l1 z (the same for every chain: the a_i and p_i
    /// lie in their platforms' planes, so m_z = z).
    two_l1: T,
    f: T,
    /// z^2 + l1^2 - l2^2, the part of C common to the chains.
    cz: T,
    /// Branch sign s: -1 elbow out, +1 elbow in.
    sign: T,
}

impl<T: Real> Robot<T> {
    /// The shared terms of eq. (4) at position `r` (m) and platform angle
    /// sine `st` and cosine `ct`.
    #[inline(always)]
    pub(super) fn pose_terms(&self, r: Vector3<T>, st: T, ct: T) -> PoseTerms<T> {
        self.pose_terms_with::<Separate>(r, st, ct)
    }

    /// [`Robot::pose_terms`] with the multiply-adds evaluated by `M` (the
    /// block solver's, [`super::block`]).
    #[inline(always)]
    pub(super) fn pose_terms_with<M: MulAdd>(&self, r: Vector3<T>, st: T, ct: T) -> PoseTerms<T> {
        let k = &self.closure;
        PoseTerms {
            r,
            st,
            ct,
            two_l1: k.two_l1,
            f: -k.two_l1 * r.z,
            cz: M::mul_add(r.z, r.z, k.l1l1_l2l2),
            sign: k.sign,
        }
    }

    /// Eq. (4) for chain `i` (0..3) at a pose. Scalar and branch-free, so
    /// that the compiler evaluates many chains side by side: the four of
    /// one pose in [`Robot::solve`], a block of poses in
    /// [`Robot::inverse_many`].
    #[inline(always)]
    pub(super) fn chain_closure(&self, i: usize, p: &PoseTerms<T>) -> Closure<T> {
        self.chain_closure_with::<Separate>(i, p)
    }

    /// [`Robot::chain_closure`] with the multiply-adds evaluated by `M`
    /// (the block solver's, [`super::block`]; [`Separate`]: as written).
    #[inline(always)]
    pub(super) fn chain_closure_with<M: MulAdd>(&self, i: usize, p: &PoseTerms<T>) -> Closure<T> {
        let (st, ct, r, f) = (p.st, p.ct, &p.r, p.f);
        let (c, s) = fork_dir(i, st, ct);
        let (pxi, pyi) = (self.platform_x[i], self.platform_y[i]);
        let px = M::mul_sub(st, pyi, ct * pxi);
        let py = M::mul_add(st, pxi, ct * pyi);
        let mx = r.x + px - self.anchor_x[i];
        let my = r.y + py - self.anchor_y[i];
        let e = p.two_l1 * M::mul_add(mx, c, my * s);
        let cc = M::mul_add(mx, mx, my * my) + p.cz;
        let r2 = M::mul_add(e, e, f * f);
        let d2 = M::mul_sub(cc, cc, r2);
        // R^2 (cos a, sin a): the solution of E cos + F sin = C on the
        // circle of radius R = sqrt(E^2 + F^2), taken with branch sign s.
        let sign = p.sign;
        let d = d2.sqrt();
        Closure {
            dir: (c, s),
            px,
            py,
            mx,
            my,
            r2,
            d2,
            rc: M::mul_sub(sign * f, d, e * cc),
            rs: M::mul_add(f, cc, sign * e * d),
        }
    }

    /// The serial-singularity margin on `D^2` (m^4): transmission
    /// `D / (2 l1 l2) >= min_transmission`, squared.
    #[inline(always)]
    pub(super) fn reach_margin2(&self) -> T {
        self.closure.margin2
    }

    /// The first failing check of chain `i` (0..3) before its angle, with
    /// `margin2` of [`Robot::reach_margin2`]: out of reach, or too close
    /// to a serial singularity.
    #[inline(always)]
    pub(super) fn check_reach(&self, i: usize, d2: T, margin2: T) -> Result<(), Error> {
        let chain = (i + 1) as u8;
        if !(d2 >= T::zero()) {
            Err(Error::Unreachable { chain })
        } else if d2 < margin2 {
            Err(Error::SerialSingularity { chain })
        } else {
            Ok(())
        }
    }

    /// Whether [`Robot::check_reach`] and [`Robot::check_angle`] both pass
    /// for a chain, without branches (the block solver's test). `margin2
    /// >= 0`, so `d2 >= margin2` passes both of `check_reach`'s conditions
    /// (and fails for a NaN `d2`).
    #[inline(always)]
    pub(super) fn chain_passes(&self, d2: T, alpha: T, margin2: T) -> bool {
        let lim = self.limits();
        (d2 >= margin2) & (alpha >= lim.alpha_min && alpha <= lim.alpha_max)
    }

    /// The joint-limit check of chain `i` (0..3) at angle `alpha` (rad).
    #[inline(always)]
    pub(super) fn check_angle(&self, i: usize, alpha: T) -> Result<(), Error> {
        let lim = self.limits();
        if alpha >= lim.alpha_min && alpha <= lim.alpha_max {
            Ok(())
        } else {
            Err(Error::JointLimit {
                chain: (i + 1) as u8,
            })
        }
    }

    /// Solves the arm angles of the four chains at pose `x`; everything
    /// the velocity level needs is kept. Errors name the first chain that
    /// is out of reach or too close to a serial singularity, then the
    /// first outside its joint limits.
    ///
    /// The reach checks cost one comparison per chain where they pass
    /// (this is the setpoint stream's hot path) and are told apart only
    /// where one fails. The pose is checked to be finite there too, and first: a
    /// pose with an infinite or NaN coordinate always fails the reach
    /// check, as `D^2` is then NaN. (A NaN theta makes its sine and cosine
    /// NaN, and with them m_x; an infinite x or y makes m_x or m_y
    /// infinite, so C and E are infinite or NaN; an infinite z makes C and
    /// F infinite; either way `D^2 = R^2 - C^2` is `inf - inf` or NaN.)
    #[inline(always)]
    pub(super) fn solve(&self, x: &Vector4<T>) -> Result<Solved<T>, Error> {
        let (st, ct) = sin_cos(x.w);
        let r = x.xyz();
        let terms = self.pose_terms(r, st, ct);
        let k: [Closure<T>; 4] = lanes(|i| self.chain_closure(i, &terms));
        let margin2 = self.reach_margin2();
        // The reach test of `chain_passes`, one comparison a chain.
        if !k.iter().all(|k| k.d2 >= margin2) {
            finite_vector(x, "pose")?;
            for (i, k) in k.iter().enumerate() {
                self.check_reach(i, k.d2, margin2)?;
            }
        }
        let alpha: [T; 4] = lanes(|i| atan2(k[i].rs, k[i].rc));
        for (i, &a) in alpha.iter().enumerate() {
            self.check_angle(i, a)?;
        }
        Ok(Solved {
            alpha,
            closures: k,
            z: r.z,
        })
    }

    /// Arm angles for pose `x = (x, y, z, theta)` (m, rad), eq. (1), (4).
    ///
    /// Errors name the chain: out of reach, too close to a serial
    /// singularity (transmission below `min_transmission`), or outside
    /// the joint limits. Parallel singularities are not checked here (this
    /// is the hot path of the setpoint stream) but by
    /// [`Robot::inverse_checked`], [`Robot::joint_state`] and therefore by
    /// every k_mix selection, which samples the whole path: so this
    /// returns angles for some poses the planner refuses. Whether a pose
    /// is reachable, by the planner's checks, is [`Robot::reach`]
    /// (many at once: [`Robot::inverse_many_checked`]).
    ///
    /// ```
    /// use rrss_core::Robot;
    /// use nalgebra::Vector4;
    /// let robot = Robot::<f64>::default();
    /// let q = robot.inverse(&Vector4::new(0.0, 0.0, -0.45, 0.0)).unwrap();
    /// assert!(q.iter().all(|a| a.cos() > 0.0));
    /// ```
    pub fn inverse(&self, x: &Vector4<T>) -> Result<Vector4<T>, Error> {
        self.inverse_inlined(x)
    }

    /// [`Robot::inverse`], inlined into its caller: the positions-only
    /// setpoint's, where the call and the copies of its result were a
    /// twentieth of the setpoint on the Cortex-M4F.
    #[inline(always)]
    pub(crate) fn inverse_inlined(&self, x: &Vector4<T>) -> Result<Vector4<T>, Error> {
        Ok(Vector4::from(self.solve(x)?.alpha))
    }
}
