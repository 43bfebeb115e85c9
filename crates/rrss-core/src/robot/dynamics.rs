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

use super::jacobian::{JointLevel, JointState};
use super::Robot;
use crate::real::Real;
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
    pub fn arm_motion(
        &self,
        x: &Vector4<T>,
        xd: &Vector4<T>,
        xdd: &Vector4<T>,
        xddd: &Vector4<T>,
    ) -> Result<ArmMotion<T>, Error> {
        let level = self.joint_level(x, xd, xdd)?;
        let qddd = self.joint_jerk_of(&level, xd, xdd, xddd)?;
        Ok(ArmMotion {
            joints: level.state,
            qddd,
            torques: self.torques(&level, xd, xdd)?,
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
        let level = self.joint_level(x, xd, xdd)?;
        self.torques(&level, xd, xdd)
    }

    /// The torques of the module docs from a solved joint level: finite,
    /// or an error naming what overflows them (the bodies, when even the
    /// torques at rest overflow; else the larger of the rates).
    pub(super) fn torques(
        &self,
        k: &JointLevel<T>,
        xd: &Vector4<T>,
        xdd: &Vector4<T>,
    ) -> Result<Torques<T>, Error> {
        let out = self.torque_values(k, xd, xdd)?;
        let finite = |t: &Torques<T>| t.motor.iter().chain(t.arm.iter()).all(|v| v.is_finite());
        if finite(&out) {
            return Ok(out);
        }
        let zero = Vector4::zeros();
        let mut rest = *k;
        rest.state.qd = zero;
        rest.state.qdd = zero;
        if !self
            .torque_values(&rest, &zero, &zero)
            .is_ok_and(|t| finite(&t))
        {
            return Err(Error::out_of_range(
                "bodies",
                "are too heavy for the scalar type: the torques that hold the robot at rest overflow",
            ));
        }
        Err(Error::out_of_range(
            self.largest_rate(&k.chains, &[(xd, "velocity"), (xdd, "acceleration")]),
            "is too large for the robot's masses: the torques it needs overflow the scalar type",
        ))
    }

    /// The torques of [`Robot::torques`], finite or not;
    /// [`Error::ParallelSingularity`] where `J_x` is singular.
    fn torque_values(
        &self,
        k: &JointLevel<T>,
        xd: &Vector4<T>,
        xdd: &Vector4<T>,
    ) -> Result<Torques<T>, Error> {
        let (b, m) = (&self.dynamics().bodies, &self.dynamics().motor);
        let (l1, r2) = (self.geometry().l1, self.geometry().r2);
        let (thd, thdd) = (xd.w, xdd.w);
        let elbow = (T::one() - b.rod_platform_share) * b.rod_mass;
        let at_platform = b.rod_platform_share * b.rod_mass;
        let inertia = b.arm_inertia + elbow * l1 * l1;
        let moment = b.arm_mass * b.arm_com + elbow * l1;
        let g = b.gravity;
        // The platform's demand (F, M_z) plus the chains' theta demand.
        let rdd = xdd.xyz();
        let weight = rdd + Vector3::z() * g;
        let mut force = weight * (b.platform_mass + b.payload_mass);
        let mut moment_z = b.platform_inertia * thdd;
        let mut q_alpha = Vector4::zeros();
        for i in 0..4 {
            let chain = &k.chains[i];
            let (px, py) = (chain.p.x, chain.p.y);
            let (sa, ca) = (chain.sa, chain.ca);
            let (ad, add) = (k.state.qd[i], k.state.qdd[i]);
            // P'_i: a = r'' + theta'' z x p - theta'^2 p (p horizontal).
            let zxp = Vector3::new(-py, px, T::zero());
            let p = Vector3::new(px, py, T::zero());
            force += (weight + zxp * thdd - p * (thd * thd)) * at_platform;
            moment_z += at_platform * (zxp.dot(&rdd) + (px * px + py * py) * thdd);
            q_alpha[i] = inertia * (add + thd * thd * sa * ca) - g * moment * ca;
            moment_z +=
                inertia * (thdd * ca * ca - (thd + thd) * ad * sa * ca) + b.fork_inertia * thdd;
        }
        // J_x^T w = (F, M_z) with J_x's rotation column divided by r2.
        let demand = Vector4::new(force.x, force.y, force.z, moment_z / r2);
        let w = solve_transposed(&k.jx, &demand).ok_or(Error::ParallelSingularity)?;
        let mut out = Torques::default();
        let gear = self.drive().gear_ratio;
        for i in 0..4 {
            let tau = q_alpha[i] + k.den[i] * w[i];
            let speed = gear * k.state.qd[i];
            let coulomb = if speed > T::zero() {
                m.coulomb
            } else if speed < T::zero() {
                -m.coulomb
            } else {
                T::zero()
            };
            out.arm[i] = tau;
            out.motor_speed[i] = speed;
            out.motor[i] =
                tau / gear + m.rotor_inertia * gear * k.state.qdd[i] + m.viscous * speed + coulomb;
        }
        Ok(out)
    }
}

/// `w` with `a^T w = y`, `None` when `a` is singular.
fn solve_transposed<T: Real>(a: &Matrix4<T>, y: &Vector4<T>) -> Option<Vector4<T>> {
    a.transpose().lu().solve(y)
}
