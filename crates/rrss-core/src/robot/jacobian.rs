//! The Jacobian and the arm velocity and acceleration maps of the
//! 4-RR(SS)2 robot (paper section 2, eq. 5 and 6), derived afresh from the
//! closure of [`super::inverse`]: `q_i = m_i - l1 u_i`, `|q_i| = l2`.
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

use super::inverse::Closure;
use super::Robot;
use crate::lanes::lanes;
use crate::real::{finite_vector, Real};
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

/// The joint state of a pose with the terms of its chains that the
/// inverse dynamics and the jerk need.
#[derive(Clone, Copy)]
pub(super) struct JointLevel<T> {
    /// The joint state and what the torques need.
    pub(super) terms: DynamicTerms<T>,
    /// The chains solved at the pose.
    pub(super) chains: [Chain<T>; 4],
}

/// A pose's joint state and what its torques need of its kinematics, per
/// chain.
#[derive(Clone, Copy)]
pub(super) struct DynamicTerms<T> {
    /// Arm angles and their rates.
    pub(super) state: JointState<T>,
    /// The rows of J_x times l2, their rotation entries divided by r2
    /// (m, m, m, m).
    pub(super) jx: Matrix4<T>,
    /// `l1 q.(v x u)` of each chain (m^2): `J = diag(1/den) J_x`.
    pub(super) den: [T; 4],
    /// sin and cos of each arm angle.
    pub(super) sin_alpha: [T; 4],
    pub(super) cos_alpha: [T; 4],
    /// x and y of each platform point p_i, turned by theta (m).
    pub(super) p: [(T, T); 4],
}

/// One chain solved at one pose.
#[derive(Clone, Copy)]
pub(super) struct Chain<T> {
    pub(super) alpha: T,
    /// Fork direction (c_i, s_i) of theta + gamma_i.
    pub(super) dir: (T, T),
    /// sin, cos of alpha.
    pub(super) sa: T,
    pub(super) ca: T,
    /// Platform point p_i, turned by theta (m).
    pub(super) p: Vector3<T>,
    /// Rod vector q_i = m_i - l1 u_i (m).
    pub(super) q: Vector3<T>,
}

impl<T: Real> DynamicTerms<T> {
    /// All zeros, to be overwritten.
    fn zero() -> Self {
        let z = [T::zero(); 4];
        DynamicTerms {
            state: JointState::default(),
            jx: Matrix4::zeros(),
            den: z,
            sin_alpha: z,
            cos_alpha: z,
            p: [(T::zero(), T::zero()); 4],
        }
    }
}

impl<T: Real> Chain<T> {
    /// All zeros, to be overwritten.
    fn zero() -> Self {
        let z = T::zero();
        Chain {
            alpha: z,
            dir: (z, z),
            sa: z,
            ca: z,
            p: Vector3::zeros(),
            q: Vector3::zeros(),
        }
    }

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
    pub(super) fn q_hv(&self) -> (T, T) {
        let (c, s) = self.dir;
        (self.q.x * c + self.q.y * s, self.q.y * c - self.q.x * s)
    }
    /// `l1 q.(v x u)` (m^2): the diagonal entry of J_q times l2.
    pub(super) fn den(&self, l1: T) -> T {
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

impl<T: Real> Robot<T> {
    /// The four chains with their direction vectors, for the velocity level.
    fn chains(&self, x: &Vector4<T>) -> Result<[Chain<T>; 4], Error> {
        let k = self.solve(x)?;
        Ok(lanes(|i| self.chain(&k.closures[i], k.alpha[i], k.z)))
    }

    /// A chain solved at arm angle `alpha` with the terms `c` of eq. (4)
    /// at a pose of height `z` (m), with its direction vectors.
    #[inline(always)]
    pub(super) fn chain(&self, c: &Closure<T>, alpha: T, z: T) -> Chain<T> {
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
    pub(super) fn chain_rates(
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

    /// Arm angles for pose `x` with every check, the parallel-singularity
    /// margin included: the robot's reachability test, failing where
    /// [`Robot::reach`] names a failed check (with that check's error).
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
        self.with_joint_level(x, xd, xdd, |level| Ok(level.terms.state))
    }

    /// `f` of the joint level at pose `x`, velocity `xd` and acceleration
    /// `xdd` ([`Robot::joint_state`] with what the dynamics needs of each
    /// chain), which it borrows where it was built: returning the level
    /// instead copies its 350 bytes (in f32) out of the `Result` and
    /// again into the caller's, which cost the Cortex-M4F a third of an
    /// arm evaluation in a k_mix search.
    #[inline(always)]
    pub(super) fn with_joint_level<R>(
        &self,
        x: &Vector4<T>,
        xd: &Vector4<T>,
        xdd: &Vector4<T>,
        f: impl FnOnce(&JointLevel<T>) -> Result<R, Error>,
    ) -> Result<R, Error> {
        let mut level = JointLevel {
            terms: DynamicTerms::zero(),
            chains: [Chain::zero(); 4],
        };
        self.joint_level_into(x, xd, xdd, &mut level)?;
        f(&level)
    }

    /// Solves the joint level of [`Robot::with_joint_level`] into `level`.
    /// Out of line: inlined, the inverse kinematics and the rates would be
    /// repeated in every caller (100 KB of the Cortex-M4F firmware).
    fn joint_level_into(
        &self,
        x: &Vector4<T>,
        xd: &Vector4<T>,
        xdd: &Vector4<T>,
        level: &mut JointLevel<T>,
    ) -> Result<(), Error> {
        finite_vector(xd, "velocity")?;
        finite_vector(xdd, "acceleration")?;
        let k = self.solve(x)?;
        level.chains = lanes(|i| self.chain(&k.closures[i], k.alpha[i], k.z));
        let (l1, chains) = (self.geometry().l1, &level.chains);
        // By hand, not through `lanes`: there the closure stayed out of line
        // on the Cortex-M4F (80 instructions an evaluation).
        let rate = |i: usize| self.chain_rates(&chains[i], xd, xdd);
        let rates = [rate(0), rate(1), rate(2), rate(3)];
        // Built here, from nothing (no zeroed copy to fill: its clearing
        // cost the Cortex-M4F 2.5 % of a k_mix search), and stored whole at
        // the end. Written straight into the caller's level, field by
        // field, the f64 joint state and the full-state setpoint took 20 %
        // longer on the x86-64 benchmark hosts, and filled field by field
        // there `joint_state_and_torques` 2.5 times as long: by the look of
        // it the wider loads that follow cannot take their values from the
        // narrower stores.
        let terms = DynamicTerms {
            state: JointState {
                q: Vector4::from(lanes(|i| chains[i].alpha)),
                qd: Vector4::from(lanes(|i| rates[i].0)),
                qdd: Vector4::from(lanes(|i| rates[i].1)),
            },
            jx: Matrix4::from_rows(&lanes(|i| rates[i].2)),
            den: lanes(|i| chains[i].den(l1)),
            sin_alpha: lanes(|i| chains[i].sa),
            cos_alpha: lanes(|i| chains[i].ca),
            p: lanes(|i| (chains[i].p.x, chains[i].p.y)),
        };
        let state = &terms.state;
        if parallel_measure(&terms.jx) < self.limits().min_parallel {
            return Err(Error::ParallelSingularity);
        }
        // With min_transmission = 0 a chain may sit exactly on its serial
        // singularity (D = 0), where its rates are not finite; elsewhere
        // only rates too large for the scalar type make them overflow.
        for i in 0..4 {
            if !(state.qd[i].is_finite() && state.qdd[i].is_finite()) {
                let inputs = [(xd, "velocity"), (xdd, "acceleration")];
                return Err(self.rate_overflow(&level.chains, i, &inputs));
            }
        }
        level.terms = terms;
        Ok(())
    }

    /// Why the rates of chain `i` (0..3) are not finite: a serial
    /// singularity where its row of `J` is not finite (`D = 0`, possible
    /// with `min_transmission = 0`), else the input that overflows them.
    pub(super) fn rate_overflow(
        &self,
        chains: &[Chain<T>; 4],
        i: usize,
        inputs: &[(&Vector4<T>, &'static str)],
    ) -> Error {
        let l1 = self.geometry().l1;
        let k = &chains[i];
        let row = k.jx_row(l1, T::one()) / k.den(l1);
        if !row.iter().all(|v| v.is_finite()) {
            return Error::SerialSingularity { chain: i as u8 + 1 };
        }
        Error::out_of_range(
            self.largest_rate(chains, inputs),
            "is too large: the arm rates it gives overflow the scalar type",
        )
    }

    /// Of the pose's derivatives `inputs` (of order 1, 2, 3: velocity,
    /// acceleration, jerk), the one with the largest rate scale
    /// `(|J| |x^(n)|)^(1/n)` (1/s) over the chains: the one whose products
    /// overflow first (the cube of the arm velocity beside the arm jerk).
    pub(super) fn largest_rate(
        &self,
        chains: &[Chain<T>; 4],
        inputs: &[(&Vector4<T>, &'static str)],
    ) -> &'static str {
        let l1 = self.geometry().l1;
        let rows = core::array::from_fn(|i| chains[i].jx_row(l1, T::one()) / chains[i].den(l1));
        self.largest_rate_of_rows(&rows, inputs)
    }

    /// [`Robot::largest_rate`] from the rows of `J`.
    pub(super) fn largest_rate_of_rows(
        &self,
        rows: &[RowVector4<T>; 4],
        inputs: &[(&Vector4<T>, &'static str)],
    ) -> &'static str {
        let mut worst: Option<(T, &'static str)> = None;
        for (n, (x, name)) in inputs.iter().enumerate() {
            let mut scale = T::zero();
            for row in rows {
                let s = row
                    .iter()
                    .zip(x.iter())
                    .fold(T::zero(), |s, (r, x)| s + r.abs() * x.abs());
                scale = scale.max(s);
            }
            let per_order = scale.ln() / crate::real::c((n + 1) as f64);
            if worst.is_none_or(|(w, _)| per_order > w) {
                worst = Some((per_order, name));
            }
        }
        worst.map_or("velocity", |(_, name)| name)
    }

    /// The 4x4 Jacobian `J` of eq. (5): `alpha' = J x'` (rows in rad per
    /// m, last column rad per rad).
    pub fn jacobian(&self, x: &Vector4<T>) -> Result<Matrix4<T>, Error> {
        let ch = self.chains(x)?;
        let l1 = self.geometry().l1;
        let mut j = Matrix4::zeros();
        for (i, k) in ch.iter().enumerate() {
            let row = k.jx_row(l1, T::one()) / k.den(l1);
            if !row.iter().all(|v| v.is_finite()) {
                return Err(Error::SerialSingularity { chain: i as u8 + 1 });
            }
            j.set_row(i, &row);
        }
        Ok(j)
    }

    /// Condition number, transmission indices and the parallel-singularity
    /// measure at pose `x` (no margin is applied: a pose below
    /// `min_parallel` is reported, not refused).
    ///
    /// Fails like [`Robot::inverse`] where the pose is out of reach, and
    /// with [`Error::ParallelSingularity`] where J is singular (the
    /// condition number would be infinite).
    pub fn conditioning(&self, x: &Vector4<T>) -> Result<Conditioning<T>, Error> {
        let ch = self.chains(x)?;
        let g = self.geometry();
        let mut scaled = Matrix4::zeros();
        let mut jx = Matrix4::zeros();
        let mut transmission = Vector4::zeros();
        for (i, k) in ch.iter().enumerate() {
            let row = k.jx_row(g.l1, g.r2);
            jx.set_row(i, &row);
            scaled.set_row(i, &(row / k.den(g.l1)));
            transmission[i] = (k.den(g.l1) / (g.l1 * g.l2)).abs();
        }
        let sv = singular_values(scaled);
        let condition = sv.max() / sv.min();
        if !condition.is_finite() {
            return Err(Error::ParallelSingularity);
        }
        Ok(Conditioning {
            condition,
            transmission,
            parallel: parallel_measure(&jx),
        })
    }
}

/// Singular values of a 4x4 matrix by one-sided Jacobi rotations
/// (Hestenes): plane rotations of column pairs until every pair is
/// orthogonal to rounding; the singular values are then the column norms.
/// Each rotation makes one pair orthogonal and keeps the sum of squares,
/// so the sweeps converge (quadratically, in a handful for 4x4); the cap
/// of 32 sweeps only bounds the work for non-finite input, for which the
/// result is non-finite. Never panics (unlike a general SVD on NaN).
fn singular_values<T: Real>(mut a: Matrix4<T>) -> Vector4<T> {
    let eps = T::default_epsilon();
    for _ in 0..32 {
        let mut rotated = false;
        for p in 0..3 {
            for q in p + 1..4 {
                let (alpha, beta) = (a.column(p).norm_squared(), a.column(q).norm_squared());
                let gamma = a.column(p).dot(&a.column(q));
                if !(gamma.abs() > eps * (alpha * beta).sqrt()) {
                    continue;
                }
                rotated = true;
                // The rotation angle that zeroes the pair's inner product:
                // tan(phi) = t, the smaller root of t^2 + 2 zeta t - 1 = 0.
                let zeta = (beta - alpha) / (gamma + gamma);
                let t = zeta.signum() / (zeta.abs() + (T::one() + zeta * zeta).sqrt());
                let cs = T::one() / (T::one() + t * t).sqrt();
                let sn = cs * t;
                for i in 0..4 {
                    let (ap, aq) = (a[(i, p)], a[(i, q)]);
                    a[(i, p)] = cs * ap - sn * aq;
                    a[(i, q)] = sn * ap + cs * aq;
                }
            }
        }
        if !rotated {
            break;
        }
    }
    Vector4::from_fn(|i, _| a.column(i).norm())
}

/// |det| of a matrix after scaling every row to unit length (Hadamard
/// ratio, in [0, 1]).
#[inline(always)]
pub(super) fn parallel_measure<T: Real>(m: &Matrix4<T>) -> T {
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
    use super::{determinant, singular_values};
    use nalgebra::{Matrix4, Vector4};

    #[test]
    fn singular_values_agree_with_the_svd_and_never_panic() {
        let mut seed = 9u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for _ in 0..1000 {
            let m = Matrix4::from_fn(|_, _| next());
            let mut ours = singular_values(m).as_slice().to_vec();
            let mut svd = m.svd(false, false).singular_values.as_slice().to_vec();
            ours.sort_by(f64::total_cmp);
            svd.sort_by(f64::total_cmp);
            for (a, b) in ours.iter().zip(&svd) {
                assert!((a - b).abs() < 1e-13 * svd[3], "{ours:?} vs {svd:?}");
            }
        }
        // Rank 3: the smallest is zero to rounding.
        let mut m = Matrix4::from_fn(|_, _| next());
        let (c0, c1) = (m.column(0).into_owned(), m.column(1).into_owned());
        m.set_column(3, &(c0 * 2.0 - c1));
        let sv = singular_values(m);
        assert!(sv.min() < 1e-14 * sv.max());
        // Non-finite input gives non-finite output, no panic.
        let mut m = Matrix4::<f64>::identity();
        m[(1, 2)] = f64::NAN;
        assert!(singular_values(m).iter().any(|v| v.is_nan()));
        assert_eq!(singular_values(Matrix4::<f64>::zeros()), Vector4::zeros());
    }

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
