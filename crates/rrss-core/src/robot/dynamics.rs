//! Inverse dynamics of the 4-RR(SS)2 robot: the lumped-mass model used
//! for Delta-type robots, by virtual work (not in the paper, which reports
//! only peak torques, Table 2). The model's parameters are in
//! [`super::bodies`].
//!
//! ## The model and its assumptions
//! Gravity `g` acts along -z (z points up; the work plane is below the
//! static platform). Every chain i has
//! * a **fork** turning about the vertical through A'_i with the platform
//!   (its direction is `theta + gamma_i`, see [`super::inverse`]): kinetic
//!   energy `I_f theta'^2 / 2`, no potential energy (its centre is on its
//!   axis). `I_f` includes whatever the fork carries round the vertical
//!   (the motor's stator, and its rotor about that axis);
//! * an **arm** of mass `m_a`, centre of mass at `c_a` along the arm
//!   (`a_i + c_a u_i`), inertia `I_a` about its axis through A'_i, taken as
//!   a slender body: the same `I_a` about every axis through A'_i normal to
//!   the arm, none about the arm's own line. Its angular velocity is
//!   `theta' z + alpha' v`, whose part normal to `u` has the squared norm
//!   `alpha'^2 + theta'^2 cos^2 alpha` (z is normal to v, and
//!   `z.u = -sin alpha`);
//! * a **rod pair** of mass `m_r`, lumped into two points: `(1 - s) m_r` at
//!   the elbow B_i (`a_i + l1 u_i`, velocity `l1 u'`,
//!   `|u'|^2 = alpha'^2 + theta'^2 cos^2 alpha`) and `s m_r` at the
//!   platform point P'_i, with the share `s` (default 1/2); the rods' own
//!   rotation is neglected;
//! * a **motor** behind a gear of ratio `G` (motor turns per arm turn,
//!   efficiency 1, [`super::Drive::gear_ratio`]) whose rotor, of inertia `I_r` about its axis, spins at
//!   `G alpha'` relative to the fork: energy `I_r (G alpha')^2 / 2`;
//!   optional viscous (`b`) and Coulomb (`tau_c`) friction at the motor.
//!
//! The **platform** carries mass `m_p` plus the payload `m_L` at its centre
//! O' (inertia `I_p` about z through O'), and the four lumped rod points.
//!
//! ## Virtual work
//! Take the pose `x = (r, theta)` as generalized coordinates; `alpha(x)`
//! by the inverse kinematics, `alpha' = J x'`. For the chain bodies, in
//! their own coordinates `(alpha_i, theta)`, the Lagrangian
//! `L_i = I_e (alpha'^2 + theta'^2 cos^2 alpha) / 2 + I_f theta'^2 / 2 + g M sin alpha`
//! with `I_e = I_a + (1 - s) m_r l1^2` and the gravity moment
//! `M = m_a c_a + (1 - s) m_r l1` gives the generalized forces
//!
//! ```text
//! Q_alpha,i = I_e (alpha'' + theta'^2 sin a cos a) - g M cos a
//! Q_theta,i = I_e (theta'' cos^2 a - 2 theta' alpha' sin a cos a) + I_f theta''
//! ```
//!
//! The platform's demand on `x`: with `a_i = r'' + theta'' z x p_i -
//! theta'^2 p_i` the acceleration of P'_i (p_i is horizontal),
//! `F = (m_p + m_L) (r'' + g z) + sum_i s m_r (a_i + g z)` and
//! `M_z = I_p theta'' + sum_i s m_r ((z x p_i).r'' + |p_i|^2 theta'')`.
//! Virtual power, `tau . alpha' = Q_alpha . alpha' + (F, M_z + sum_i
//! Q_theta,i) . x'` for every `x'`, with `alpha' = J x'`, gives the arm
//! torques
//!
//! ```text
//! tau = Q_alpha + J^-T (F, M_z + sum_i Q_theta,i)
//! ```
//!
//! and at the motor shaft, at speed `omega = G alpha'`,
//! `tau_m = tau / G + I_r G alpha'' + b omega + tau_c sign(omega)`.
//! `J^-T` is solved through `J = diag(1/den) J_x` (module
//! [`super::jacobian`]): `J_x^T w = (F, M_z)`, `tau - Q_alpha = diag(den) w`.
//!
//! The tests check this against the model's energy, written from the
//! bodies' velocities and heights alone: the motor power `sum tau_m omega`
//! equals the rate of change of kinetic plus potential energy (plus the
//! friction power), and at rest the torques balance gravity by virtual
//! work.

use super::jacobian::{DynamicTerms, JointState};
use super::Robot;
use crate::real::{c, Real};
use crate::Error;
use nalgebra::{Matrix4, Vector3, Vector4};

/// Torques and motor speeds of the four chains at one state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Torques<T> {
    /// Torque each arm needs at its joint (N m; positive drives alpha up,
    /// i.e. the arm down).
    pub arm: Vector4<T>,
    /// Torque at each motor shaft (N m): the arm's through the gear, plus
    /// the rotor's inertia and the friction.
    pub motor: Vector4<T>,
    /// Speed of each motor, `G alpha'` (rad/s).
    pub motor_speed: Vector4<T>,
}

/// All zero (a buffer's initial value).
impl<T: Real> Default for Torques<T> {
    fn default() -> Self {
        let z = Vector4::zeros();
        Torques {
            arm: z,
            motor: z,
            motor_speed: z,
        }
    }
}

/// One point of a path `x(s)` with its arms: how the arm rates and the
/// motor torques depend on the path speed `s'` and acceleration `s''`.
///
/// Along any timing `s(t)` of the path, `x' = x_s s'` and
/// `x'' = x_s s'' + x_ss s'^2`, so `alpha' = q_s s'`,
/// `alpha'' = q_s s'' + q_ss s'^2` and the motor torque (rigid bodies:
/// inertia times acceleration plus terms quadratic in velocity plus
/// weight) `tau = A s'' + B s'^2 + C + C_f sign(s')`, with `C_f` the
/// Coulomb friction; the viscous friction, linear in `s'`, is not in the
/// decomposition.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathPoint<T> {
    /// `d alpha / ds` (rad per unit of s).
    pub q_s: Vector4<T>,
    /// `d^2 alpha / ds^2`.
    pub q_ss: Vector4<T>,
    /// Motor torque per unit `s''` (N m).
    pub torque_a: Vector4<T>,
    /// Motor torque per unit `s'^2` (N m).
    pub torque_b: Vector4<T>,
    /// Motor torque at rest: the weight, plus the Coulomb friction of a
    /// forward motion, `tau_c sign(q_s)` (N m).
    pub torque_c: Vector4<T>,
}

impl<T: Real> Robot<T> {
    /// The [`PathPoint`] at pose `x` of a path whose derivatives with
    /// respect to its parameter are `x_s` and `x_ss`.
    pub fn path_point(
        &self,
        x: &Vector4<T>,
        x_s: &Vector4<T>,
        x_ss: &Vector4<T>,
    ) -> Result<PathPoint<T>, Error> {
        let moving = self.with_joint_level(x, x_s, x_ss, |level| Ok(level.terms))?;
        let z = Vector4::zeros();
        let with = |qd: Vector4<T>, qdd: Vector4<T>| {
            let mut k = moving;
            k.state.qd = qd;
            k.state.qdd = qdd;
            k
        };
        let (q_s, q_ss) = (moving.state.qd, moving.state.qdd);
        let rest = self.torques_with(&with(z, z), &z, &z, false)?.motor;
        let push = self.torques_with(&with(z, q_s), &z, x_s, false)?.motor;
        let run = self.torques_with(&moving, x_s, x_ss, false)?.motor;
        let coulomb = self.dynamics().motor.coulomb;
        let sign = |v: T| {
            if v > T::zero() {
                T::one()
            } else if v < T::zero() {
                -T::one()
            } else {
                T::zero()
            }
        };
        Ok(PathPoint {
            q_s,
            q_ss,
            torque_a: push - rest,
            torque_b: run - rest,
            torque_c: rest + q_s.map(|v| coulomb * sign(v)),
        })
    }
}

/// Everything of the arms at one instant of a trajectory: angles and
/// their first three derivatives, and the torques.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmMotion<T> {
    /// Arm angles, angular velocities and accelerations.
    pub joints: JointState<T>,
    /// Arm angular jerks (rad/s^3).
    pub qddd: Vector4<T>,
    /// Arm and motor torques and motor speeds.
    pub torques: Torques<T>,
}

impl<T: Real> Robot<T> {
    /// [`Robot::joint_jerk`] and [`Robot::inverse_dynamics`] of a pose `x`
    /// with velocity `xd`, acceleration `xdd` and jerk `xddd` (m, rad and
    /// their derivatives), the kinematics solved once.
    // Out of line, as `joint_jerk`.
    #[inline(never)]
    pub fn arm_motion(
        &self,
        x: &Vector4<T>,
        xd: &Vector4<T>,
        xdd: &Vector4<T>,
        xddd: &Vector4<T>,
    ) -> Result<ArmMotion<T>, Error> {
        self.with_joint_level(x, xd, xdd, |level| {
            Ok(ArmMotion {
                joints: level.terms.state,
                qddd: self.joint_jerk_of(level, xd, xdd, xddd)?,
                torques: self.torques(&level.terms, xd, xdd)?,
            })
        })
    }

    /// Arm and motor torques for a pose `x`, velocity `xd` and
    /// acceleration `xdd` (m, rad and their derivatives; see the module
    /// docs for the model), with the robot's [`Robot::dynamics`].
    ///
    /// Fails like [`Robot::joint_state`] where the pose is not reachable.
    ///
    /// ```
    /// use rrss_core::Robot;
    /// use nalgebra::Vector4;
    /// let robot = Robot::<f64>::default();
    /// let x = Vector4::new(0.0, 0.0, -0.45, 0.0);
    /// let t = robot.inverse_dynamics(&x, &Vector4::zeros(), &Vector4::zeros()).unwrap();
    /// // At rest the arms hold the platform up: J^T tau is an upward force.
    /// let wrench = robot.jacobian(&x).unwrap().transpose() * t.arm;
    /// assert!(wrench.z > 0.0);
    /// // and the motors see the arm torques through the gear.
    /// assert!((t.motor * 10.0 - t.arm).amax() < 1e-12);
    /// ```
    pub fn inverse_dynamics(
        &self,
        x: &Vector4<T>,
        xd: &Vector4<T>,
        xdd: &Vector4<T>,
    ) -> Result<Torques<T>, Error> {
        self.with_joint_level(x, xd, xdd, |level| self.torques(&level.terms, xd, xdd))
    }

    /// Arm angles, angular velocities and accelerations (as
    /// [`Robot::joint_state`]) and the torques (as
    /// [`Robot::inverse_dynamics`]) of one state, the kinematics solved
    /// once: a full-state setpoint's arm part.
    pub fn joint_state_and_torques(
        &self,
        x: &Vector4<T>,
        xd: &Vector4<T>,
        xdd: &Vector4<T>,
    ) -> Result<(JointState<T>, Torques<T>), Error> {
        self.with_joint_level(x, xd, xdd, |level| {
            Ok((level.terms.state, self.torques(&level.terms, xd, xdd)?))
        })
    }

    /// The torques of the module docs from the terms of a solved joint
    /// level.
    #[inline(always)]
    pub(super) fn torques(
        &self,
        k: &DynamicTerms<T>,
        xd: &Vector4<T>,
        xdd: &Vector4<T>,
    ) -> Result<Torques<T>, Error> {
        self.torques_with(k, xd, xdd, true)
    }

    /// [`Robot::torques`], with or without the motors' friction: finite,
    /// or an error naming what overflows them (the bodies, when even the
    /// torques at rest overflow; else the larger of the rates).
    #[inline(always)]
    fn torques_with(
        &self,
        k: &DynamicTerms<T>,
        xd: &Vector4<T>,
        xdd: &Vector4<T>,
        friction: bool,
    ) -> Result<Torques<T>, Error> {
        let out = self.torque_values(k, xd, xdd, friction)?;
        let finite = |t: &Torques<T>| t.motor.iter().chain(t.arm.iter()).all(|v| v.is_finite());
        if finite(&out) {
            return Ok(out);
        }
        let zero = Vector4::zeros();
        let mut rest = *k;
        rest.state.qd = zero;
        rest.state.qdd = zero;
        if !self
            .torque_values(&rest, &zero, &zero, friction)
            .is_ok_and(|t| finite(&t))
        {
            return Err(Error::out_of_range(
                "bodies",
                "are too heavy for the scalar type: the torques that hold the robot at rest overflow",
            ));
        }
        // The rows of J from the terms: J_x's rotation entries were
        // divided by r2 for the solve.
        let r2 = self.geometry().r2;
        let rows = core::array::from_fn(|i| {
            let mut row = k.jx.row(i).into_owned();
            row[3] *= r2;
            row / k.den[i]
        });
        Err(Error::out_of_range(
            self.largest_rate_of_rows(&rows, &[(xd, "velocity"), (xdd, "acceleration")]),
            "is too large for the robot's masses: the torques it needs overflow the scalar type",
        ))
    }

    /// The torques of [`Robot::torques`], finite or not, with or without
    /// friction; [`Error::ParallelSingularity`] where `J_x` is singular.
    fn torque_values(
        &self,
        k: &DynamicTerms<T>,
        xd: &Vector4<T>,
        xdd: &Vector4<T>,
        friction: bool,
    ) -> Result<Torques<T>, Error> {
        let (b, m) = (&self.dynamics().bodies, &self.dynamics().motor);
        let (l1, r2) = (self.geometry().l1, self.geometry().r2);
        let (thd, thdd) = (xd.w, xdd.w);
        let elbow = (T::one() - b.rod_platform_share) * b.rod_mass;
        let at_platform = b.rod_platform_share * b.rod_mass;
        let inertia = b.arm_inertia + elbow * l1 * l1;
        let moment = b.arm_mass * b.arm_com + elbow * l1;
        let g = b.gravity;
        let rdd = xdd.xyz();
        // The platform's demand (F, M_z) plus the chains' theta demand. The
        // rod points P'_i (a_i = r'' + theta'' z x p_i - theta'^2 p_i, p_i
        // horizontal) enter through the sums of p_i and of |p_i|^2.
        let (mut sum_px, mut sum_py, mut sum_p2) = (T::zero(), T::zero(), T::zero());
        let mut moment_z = (b.platform_inertia + c::<T>(4.0) * b.fork_inertia) * thdd;
        let mut q_alpha = Vector4::zeros();
        for i in 0..4 {
            let (px, py) = k.p[i];
            let (sa, ca) = (k.sin_alpha[i], k.cos_alpha[i]);
            let (ad, add) = (k.state.qd[i], k.state.qdd[i]);
            sum_px += px;
            sum_py += py;
            sum_p2 += px * px + py * py;
            let sc = sa * ca;
            q_alpha[i] = inertia * (add + thd * thd * sc) - g * moment * ca;
            moment_z += inertia * (thdd * ca * ca - (thd + thd) * ad * sc);
        }
        let thd2 = thd * thd;
        let mass = b.platform_mass + b.payload_mass + c::<T>(4.0) * at_platform;
        let force = Vector3::new(
            mass * rdd.x - at_platform * (sum_py * thdd + sum_px * thd2),
            mass * rdd.y + at_platform * (sum_px * thdd - sum_py * thd2),
            mass * (rdd.z + g),
        );
        moment_z += at_platform * (sum_px * rdd.y - sum_py * rdd.x + sum_p2 * thdd);
        // J_x^T w = (F, M_z) with J_x's rotation column divided by r2.
        let demand = Vector4::new(force.x, force.y, force.z, moment_z / r2);
        let w = solve_transposed(&k.jx, &demand).ok_or(Error::ParallelSingularity)?;
        let mut out = Torques::default();
        let gear = self.drive().gear_ratio;
        let per_gear = T::one() / gear;
        for i in 0..4 {
            let tau = q_alpha[i] + k.den[i] * w[i];
            let speed = gear * k.state.qd[i];
            let coulomb = if !friction {
                T::zero()
            } else if speed > T::zero() {
                m.coulomb
            } else if speed < T::zero() {
                -m.coulomb
            } else {
                T::zero()
            };
            let viscous = if friction { m.viscous } else { T::zero() };
            out.arm[i] = tau;
            out.motor_speed[i] = speed;
            out.motor[i] = tau * per_gear
                + m.rotor_inertia * gear * k.state.qdd[i]
                + viscous * speed
                + coulomb;
        }
        Ok(out)
    }
}

/// `w` with `a^T w = y`, `None` when `a` is singular: `w = (a^-1)^T y`,
/// with `a^-1` from its adjugate written in the 2x2 minors of the top and
/// bottom row pairs (Laplace expansion; the minors are shared by the
/// determinant and the sixteen cofactors, a third of the work of an LU
/// with pivoting). Well conditioned here: the parallel-singularity margin
/// keeps `a` (the rows of J_x) away from singular.
#[inline(always)]
fn solve_transposed<T: Real>(a: &Matrix4<T>, y: &Vector4<T>) -> Option<Vector4<T>> {
    let m = |r: usize, c: usize| a[(r, c)];
    let minor = |r: usize, i: usize, j: usize| m(r, i) * m(r + 1, j) - m(r + 1, i) * m(r, j);
    let s = [
        minor(0, 0, 1),
        minor(0, 0, 2),
        minor(0, 0, 3),
        minor(0, 1, 2),
        minor(0, 1, 3),
        minor(0, 2, 3),
    ];
    let k = [
        minor(2, 0, 1),
        minor(2, 0, 2),
        minor(2, 0, 3),
        minor(2, 1, 2),
        minor(2, 1, 3),
        minor(2, 2, 3),
    ];
    let det = s[0] * k[5] - s[1] * k[4] + s[2] * k[3] + s[3] * k[2] - s[4] * k[1] + s[5] * k[0];
    if det == T::zero() || !det.is_finite() {
        return None;
    }
    // The adjugate b (a^-1 = b / det), entry by entry.
    let b = [
        [
            m(1, 1) * k[5] - m(1, 2) * k[4] + m(1, 3) * k[3],
            -m(0, 1) * k[5] + m(0, 2) * k[4] - m(0, 3) * k[3],
            m(3, 1) * s[5] - m(3, 2) * s[4] + m(3, 3) * s[3],
            -m(2, 1) * s[5] + m(2, 2) * s[4] - m(2, 3) * s[3],
        ],
        [
            -m(1, 0) * k[5] + m(1, 2) * k[2] - m(1, 3) * k[1],
            m(0, 0) * k[5] - m(0, 2) * k[2] + m(0, 3) * k[1],
            -m(3, 0) * s[5] + m(3, 2) * s[2] - m(3, 3) * s[1],
            m(2, 0) * s[5] - m(2, 2) * s[2] + m(2, 3) * s[1],
        ],
        [
            m(1, 0) * k[4] - m(1, 1) * k[2] + m(1, 3) * k[0],
            -m(0, 0) * k[4] + m(0, 1) * k[2] - m(0, 3) * k[0],
            m(3, 0) * s[4] - m(3, 1) * s[2] + m(3, 3) * s[0],
            -m(2, 0) * s[4] + m(2, 1) * s[2] - m(2, 3) * s[0],
        ],
        [
            -m(1, 0) * k[3] + m(1, 1) * k[1] - m(1, 2) * k[0],
            m(0, 0) * k[3] - m(0, 1) * k[1] + m(0, 2) * k[0],
            -m(3, 0) * s[3] + m(3, 1) * s[1] - m(3, 2) * s[0],
            m(2, 0) * s[3] - m(2, 1) * s[1] + m(2, 2) * s[0],
        ],
    ];
    // w_j = sum_i (a^-1)_ij y_i.
    let inv_det = T::one() / det;
    Some(Vector4::from_fn(|j, _| {
        (b[0][j] * y[0] + b[1][j] * y[1] + b[2][j] * y[2] + b[3][j] * y[3]) * inv_det
    }))
}

#[cfg(test)]
mod tests {
    use super::solve_transposed;
    use nalgebra::{Matrix4, Vector4};

    #[test]
    fn the_transposed_solve_agrees_with_lu() {
        let mut seed = 3u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for _ in 0..1000 {
            let a = Matrix4::from_fn(|_, _| next());
            let y = Vector4::from_fn(|_, _| next());
            let ours = solve_transposed(&a, &y).unwrap();
            let lu = a.transpose().lu().solve(&y).unwrap();
            let scale = lu.amax().max(1.0) * a.transpose().try_inverse().unwrap().amax().max(1.0);
            assert!((ours - lu).amax() <= 1e-12 * scale, "{ours} vs {lu}");
        }
        assert_eq!(
            solve_transposed(&Matrix4::<f64>::zeros(), &Vector4::repeat(1.0)),
            None
        );
    }
}
