//! Inverse kinematics, Jacobian and the arm velocity and acceleration
//! maps of the 4-RR(SS)2 robot (paper section 2, eq. 1-6), derived afresh.
//!
//! Pose, velocity and acceleration are `Vector4 = (x, y, z, theta)` and
//! their derivatives (m, rad; the paper's `x = (r^T, theta)^T`); arm
//! angles are `Vector4 = (alpha_1, .., alpha_4)` (rad, 0 horizontal,
//! positive down).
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
//! ## Velocity (eq. 5)
//! Differentiating `q.q = l2^2`: `q . (m' - l1 u') = 0` with
//! `m' = r' + theta' z x p` and `u' = theta' z x u + alpha' v x u`:
//! `l1 q.(v x u) alpha' = q.r' + theta' q.(z x (p - l1 u))`.
//! So `J = J_q^-1 J_x` with `J_q = diag(l1 w.(v x u))` and the rows of
//! `J_x` equal to `(w^T, w.(z x (p - l1 u)))`; the paper prints the
//! rotation entry with the opposite sign, `z x (l1 u - p)`.
//!
//! ## Acceleration (eq. 6)
//! Differentiating again, `q.q'' + |q'|^2 = 0`, gives
//! `alpha'' = J x'' + f(x')` with
//! `f_i = (|q'|^2 - theta'^2 q.p - l1 theta' q.(z x u') - l1 alpha' q.(v' x u + v x u')) / (l1 q.(v x u))`,
//! `v' = theta' z x v`, `q' = m' - l1 u'`.

use crate::elementary::{atan2, sin_cos};
use crate::geometry::{Branch, Robot};
use crate::real::{c, lanes, MulAdd, Real, Separate};
use crate::Error;
use nalgebra::{Matrix4, RowVector4, Vector3, Vector4};

/// Arm angles, angular velocities and angular accelerations (rad, rad/s, rad/s^2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointState<T> {
    /// alpha_1..4 (rad).
    pub q: Vector4<T>,
    /// d alpha / dt (rad/s).
    pub qd: Vector4<T>,
    /// d^2 alpha / dt^2 (rad/s^2).
    pub qdd: Vector4<T>,
}

/// All zero (a buffer's initial value).
impl<T: Real> Default for JointState<T> {
    fn default() -> Self {
        let z = Vector4::zeros();
        JointState {
            q: z,
            qd: z,
            qdd: z,
        }
    }
}

/// How far a pose is from singularities.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Conditioning<T> {
    /// 2-norm condition number of J with its rotation column divided by
    /// r2 (so that every column maps m/s to rad/s).
    pub condition: T,
    /// Transmission index `|w_i.(v_i x u_i)|` of each chain (0 serial-singular, 1 best).
    pub transmission: Vector4<T>,
    /// Normalized `|det J_x|` (unit rows, rotation column divided by r2):
    /// 0 parallel-singular, 1 best.
    pub parallel: T,
}

/// The four chains solved at one pose, with the terms of eq. (4) that the
/// velocity level needs.
#[derive(Clone, Copy)]
struct Solved<T> {
    alpha: [T; 4],
    closures: [Closure<T>; 4],
    /// Height z of the pose (m): m_z of every chain.
    z: T,
}

/// One chain solved at one pose.
#[derive(Clone, Copy)]
pub(crate) struct Chain<T> {
    alpha: T,
    /// Fork direction (c_i, s_i) of theta + gamma_i.
    dir: (T, T),
    /// sin, cos of alpha.
    sa: T,
    ca: T,
    p: Vector3<T>,
    q: Vector3<T>,
}

impl<T: Real> Chain<T> {
    /// v x u = du/dalpha.
    fn v_cross_u(&self) -> Vector3<T> {
        Vector3::new(-self.dir.0 * self.sa, -self.dir.1 * self.sa, -self.ca)
    }
    /// The arm axis v = (-s_i, c_i, 0).
    fn v(&self) -> Vector3<T> {
        Vector3::new(-self.dir.1, self.dir.0, T::zero())
    }
    /// Components of the rod vector q along the fork's radial direction
    /// h = (c_i, s_i, 0) and its axis v.
    fn q_hv(&self) -> (T, T) {
        let (c, s) = self.dir;
        (self.q.x * c + self.q.y * s, self.q.y * c - self.q.x * s)
    }
    /// `l1 q.(v x u)` (m^2): the diagonal entry of J_q times l2.
    fn den(&self, l1: T) -> T {
        -l1 * (self.sa * self.q_hv().0 + self.ca * self.q.z)
    }
    /// `q.(z x (p - l1 u))` (m^2): the rotation entry of J_x times l2,
    /// with `z x u = cos(alpha) v`.
    fn rot(&self, l1: T) -> T {
        self.q.y * self.p.x - self.q.x * self.p.y - l1 * self.ca * self.q_hv().1
    }
    /// The row of J_x times l2, its rotation entry divided by `scale`.
    fn jx_row(&self, l1: T, scale: T) -> RowVector4<T> {
        RowVector4::new(self.q.x, self.q.y, self.q.z, self.rot(l1) / scale)
    }
}

/// z x a for a 3-vector.
#[inline]
fn zx<T: Real>(a: &Vector3<T>) -> Vector3<T> {
    Vector3::new(-a.y, a.x, T::zero())
}

/// Direction of theta + gamma_i, gamma_i = i pi/2 (i = 0..3): exact quarter turns.
#[inline]
pub(crate) fn fork_dir<T: Real>(i: usize, s: T, c: T) -> (T, T) {
    match i {
        0 => (c, s),
        1 => (-s, c),
        2 => (-c, -s),
        _ => (s, -c),
    }
}

pub(crate) fn check_pose<T: Real>(x: &Vector4<T>, name: &'static str) -> Result<(), Error> {
    if x.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(Error::NonFinite(name))
    }
}

/// The terms of eq. (4), `E cos a + F sin a = C`, of one chain at one pose.
#[derive(Clone, Copy)]
pub(crate) struct Closure<T> {
    /// Fork direction (c_i, s_i) of theta + gamma_i.
    dir: (T, T),
    /// Platform point p_i, turned by theta (m).
    px: T,
    py: T,
    /// m_i = r + p_i - a_i (m; m_z = z).
    mx: T,
    my: T,
    /// R^2 = E^2 + F^2 and D^2 = R^2 - C^2.
    r2: T,
    pub(crate) d2: T,
    /// R^2 cos(alpha) and R^2 sin(alpha) on the robot's branch (NaN when
    /// `d2 < 0`).
    pub(crate) rc: T,
    pub(crate) rs: T,
}

/// The terms of eq. (4) that the four chains of one pose share.
#[derive(Clone, Copy)]
pub(crate) struct PoseTerms<T> {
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
    /// sine `st` and cosine `ct`, the multiply-adds evaluated by `M`.
    #[inline(always)]
    pub(crate) fn pose_terms<M: MulAdd>(&self, r: Vector3<T>, st: T, ct: T) -> PoseTerms<T> {
        let g = self.geometry();
        let two_l1 = g.l1 + g.l1;
        PoseTerms {
            r,
            st,
            ct,
            two_l1,
            f: -two_l1 * r.z,
            cz: M::mul_add(r.z, r.z, g.l1 * g.l1 - g.l2 * g.l2),
            sign: match self.limits().branch {
                Branch::ElbowOut => -T::one(),
                Branch::ElbowIn => T::one(),
            },
        }
    }

    /// Eq. (4) for chain `i` (0..3) at a pose. Scalar and branch-free, so
    /// that the compiler evaluates many chains side by side: the four of
    /// one pose in [`Robot::solve`], a block of poses in
    /// [`Robot::inverse_many`]. `M` evaluates the multiply-adds
    /// ([`Separate`]: as written).
    #[inline(always)]
    pub(crate) fn chain_closure<M: MulAdd>(&self, i: usize, p: &PoseTerms<T>) -> Closure<T> {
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

    /// The serial-singularity margin on `D^2`: transmission
    /// `D / (2 l1 l2) >= min_transmission`, squared.
    #[inline(always)]
    pub(crate) fn reach_margin2(&self) -> T {
        let g = self.geometry();
        let margin = self.limits().min_transmission * (g.l1 + g.l1) * g.l2;
        margin * margin
    }

    /// The first failing check of chain `i` (0..3) before its angle, with
    /// `margin2` of [`Robot::reach_margin2`]: out of reach, or too close
    /// to a serial singularity.
    #[inline(always)]
    pub(crate) fn check_reach(&self, i: usize, d2: T, margin2: T) -> Result<(), Error> {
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
    /// for a chain, without branches (the block solver's test).
    #[inline(always)]
    pub(crate) fn chain_passes(&self, d2: T, alpha: T, margin2: T) -> bool {
        let lim = self.limits();
        (d2 >= T::zero() && d2 >= margin2) & (alpha >= lim.alpha_min && alpha <= lim.alpha_max)
    }

    /// The joint-limit check of chain `i` (0..3) at angle `alpha` (rad).
    #[inline(always)]
    pub(crate) fn check_angle(&self, i: usize, alpha: T) -> Result<(), Error> {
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
    #[inline(always)]
    fn solve(&self, x: &Vector4<T>) -> Result<Solved<T>, Error> {
        check_pose(x, "pose")?;
        let (st, ct) = sin_cos(x.w);
        let r = x.xyz();
        let terms = self.pose_terms::<Separate>(r, st, ct);
        let k: [Closure<T>; 4] = lanes(|i| self.chain_closure::<Separate>(i, &terms));
        let margin2 = self.reach_margin2();
        for (i, k) in k.iter().enumerate() {
            self.check_reach(i, k.d2, margin2)?;
        }
        let alpha: [T; 4] = lanes(|i| atan2::<T, Separate>(k[i].rs, k[i].rc));
        for (i, &a) in alpha.iter().enumerate() {
            self.check_angle(i, a)?;
        }
        Ok(Solved {
            alpha,
            closures: k,
            z: r.z,
        })
    }

    /// The four chains with their direction vectors, for the velocity level.
    fn chains(&self, x: &Vector4<T>) -> Result<[Chain<T>; 4], Error> {
        let k = self.solve(x)?;
        Ok(lanes(|i| self.chain(&k.closures[i], k.alpha[i], k.z)))
    }

    /// A chain solved at arm angle `alpha` with the terms `c` of eq. (4)
    /// at a pose of height `z` (m), with its direction vectors.
    #[inline(always)]
    pub(crate) fn chain(&self, c: &Closure<T>, alpha: T, z: T) -> Chain<T> {
        let (ca, sa) = (c.rc / c.r2, c.rs / c.r2);
        let u = Vector3::new(c.dir.0 * ca, c.dir.1 * ca, -sa);
        Chain {
            alpha,
            dir: c.dir,
            sa,
            ca,
            p: Vector3::new(c.px, c.py, T::zero()),
            q: Vector3::new(c.mx, c.my, z) - u * self.geometry().l1,
        }
    }

    /// Eq. (5) and (6) for one chain at pose velocity `xd` and
    /// acceleration `xdd`: alpha' (rad/s), alpha'' (rad/s^2) and its row
    /// of J_x (times l2, the rotation entry divided by r2).
    #[inline(always)]
    pub(crate) fn chain_rates(
        &self,
        k: &Chain<T>,
        xd: &Vector4<T>,
        xdd: &Vector4<T>,
    ) -> (T, T, RowVector4<T>) {
        let (l1, r2) = (self.geometry().l1, self.geometry().r2);
        let (rd, thd) = (xd.xyz(), xd.w);
        let (rdd, thdd) = (xdd.xyz(), xdd.w);
        let (qh, qv) = k.q_hv();
        let (den, rot) = (k.den(l1), k.rot(l1));
        let ad = (k.q.dot(&rd) + thd * rot) / den;
        // q' = r' + theta' z x p - l1 u' with
        // u' = theta' cos(alpha) v + alpha' v x u.
        let qd = rd + zx(&k.p) * thd - (k.v() * (thd * k.ca) + k.v_cross_u() * ad) * l1;
        // The velocity-product term f_i of eq. (6) (module docs), with
        // q.(z x u') = -theta' cos(a) q_h - alpha' sin(a) q_v and
        // q.(v' x u + v x u') = -theta' sin(a) q_v - alpha' q.u.
        let q_u = k.ca * qh - k.sa * k.q.z;
        let num = qd.norm_squared() - thd * thd * k.q.dot(&k.p)
            + l1 * (thd * thd * k.ca * qh + (thd + thd) * ad * k.sa * qv + ad * ad * q_u);
        let add = (k.q.dot(&rdd) + thdd * rot + num) / den;
        (ad, add, k.jx_row(l1, r2))
    }

    /// Arm angles for pose `x = (x, y, z, theta)` (m, rad), eq. (1), (4).
    ///
    /// Errors name the chain: out of reach, too close to a serial
    /// singularity (transmission below `min_transmission`), or outside
    /// the joint limits. Parallel singularities are not checked here (this
    /// is the hot path of the setpoint stream) but by
    /// [`Robot::inverse_checked`], [`Robot::joint_state`] and therefore by
    /// every k_mix selection, which samples the whole path.
    ///
    /// ```
    /// use rrss_core::geometry::Robot;
    /// use nalgebra::Vector4;
    /// let robot = Robot::<f64>::default();
    /// let q = robot.inverse(&Vector4::new(0.0, 0.0, -0.45, 0.0)).unwrap();
    /// assert!(q.iter().all(|a| a.cos() > 0.0));
    /// ```
    pub fn inverse(&self, x: &Vector4<T>) -> Result<Vector4<T>, Error> {
        Ok(Vector4::from(self.solve(x)?.alpha))
    }

    /// Arm angles for pose `x` with every check, the parallel-singularity
    /// margin included: the robot's reachability test.
    pub fn inverse_checked(&self, x: &Vector4<T>) -> Result<Vector4<T>, Error> {
        let z = Vector4::zeros();
        Ok(self.joint_state(x, &z, &z)?.q)
    }

    /// Arm angles, angular velocities and angular accelerations for a
    /// pose `x`, velocity `xd` and acceleration `xdd` (eq. 4-6).
    pub fn joint_state(
        &self,
        x: &Vector4<T>,
        xd: &Vector4<T>,
        xdd: &Vector4<T>,
    ) -> Result<JointState<T>, Error> {
        check_pose(xd, "velocity")?;
        check_pose(xdd, "acceleration")?;
        let ch = self.chains(x)?;
        let mut out = JointState::default();
        let mut jx = Matrix4::zeros();
        for (i, k) in ch.iter().enumerate() {
            let (qd, qdd, row) = self.chain_rates(k, xd, xdd);
            out.q[i] = k.alpha;
            out.qd[i] = qd;
            out.qdd[i] = qdd;
            jx.set_row(i, &row);
        }
        if parallel_measure(&jx) < self.limits().min_parallel {
            return Err(Error::ParallelSingularity);
        }
        Ok(out)
    }

    /// The 4x4 Jacobian `J` of eq. (5): `alpha' = J x'` (rows in rad per
    /// m, last column rad per rad).
    pub fn jacobian(&self, x: &Vector4<T>) -> Result<Matrix4<T>, Error> {
        let ch = self.chains(x)?;
        let l1 = self.geometry().l1;
        let mut j = Matrix4::zeros();
        for (i, k) in ch.iter().enumerate() {
            j.set_row(i, &(k.jx_row(l1, T::one()) / k.den(l1)));
        }
        Ok(j)
    }

    /// Condition number, transmission indices and the parallel-singularity
    /// measure at pose `x`.
    pub fn conditioning(&self, x: &Vector4<T>) -> Result<Conditioning<T>, Error> {
        let ch = self.chains(x)?;
        let g = self.geometry();
        let mut scaled = self.jacobian(x)?;
        for i in 0..4 {
            scaled[(i, 3)] /= g.r2;
        }
        let sv = scaled
            .try_svd(false, false, T::default_epsilon() * c(16.0), 200)
            .ok_or(Error::NoConvergence)?
            .singular_values;
        let mut jx = Matrix4::zeros();
        let mut transmission = Vector4::zeros();
        for (i, k) in ch.iter().enumerate() {
            jx.set_row(i, &k.jx_row(g.l1, g.r2));
            transmission[i] = (k.den(g.l1) / (g.l1 * g.l2)).abs();
        }
        Ok(Conditioning {
            condition: sv.max() / sv.min(),
            transmission,
            parallel: parallel_measure(&jx),
        })
    }
}

/// |det| of a matrix after scaling every row to unit length (Hadamard
/// ratio, in [0, 1]).
#[inline(always)]
pub(crate) fn parallel_measure<T: Real>(m: &Matrix4<T>) -> T {
    let mut norms = T::one();
    for i in 0..4 {
        norms *= m.row(i).norm();
    }
    if norms > T::zero() {
        (determinant(m) / norms).abs()
    } else {
        T::zero()
    }
}

/// Determinant of a 4x4 matrix by Laplace expansion in the 2x2 minors of
/// its top and bottom row pairs (a fifth of the work of an LU).
#[inline(always)]
fn determinant<T: Real>(m: &Matrix4<T>) -> T {
    let minor =
        |r: usize, a: usize, b: usize| m[(r, a)] * m[(r + 1, b)] - m[(r, b)] * m[(r + 1, a)];
    let (s01, s02, s03) = (minor(0, 0, 1), minor(0, 0, 2), minor(0, 0, 3));
    let (s12, s13, s23) = (minor(0, 1, 2), minor(0, 1, 3), minor(0, 2, 3));
    let (c01, c02, c03) = (minor(2, 0, 1), minor(2, 0, 2), minor(2, 0, 3));
    let (c12, c13, c23) = (minor(2, 1, 2), minor(2, 1, 3), minor(2, 2, 3));
    s01 * c23 - s02 * c13 + s03 * c12 + s12 * c03 - s13 * c02 + s23 * c01
}

#[cfg(test)]
mod tests {
    use super::determinant;
    use nalgebra::Matrix4;

    #[test]
    fn determinant_agrees_with_lu() {
        let mut seed = 7u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for _ in 0..1000 {
            let m = Matrix4::from_fn(|_, _| next());
            let (ours, lu) = (determinant(&m), m.determinant());
            assert!((ours - lu).abs() < 1e-14, "{ours} vs {lu}");
        }
        assert_eq!(determinant(&Matrix4::<f64>::identity()), 1.0);
    }
}
