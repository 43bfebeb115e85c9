//! The parameters of the dynamic model ([`super::dynamics`]): the masses
//! and inertias of the moving bodies and the motors behind their gears.

use crate::real::{c, finite, non_negative, positive, Real};
use crate::Error;

/// Masses and inertias of the moving bodies (kg, kg m^2, m, m/s^2).
///
/// [`Bodies::default`] is illustrative, plausible for the default robot's
/// size; the prototype's masses are not published. With the `serde`
/// feature it is a table of its fields (missing ones take the default's
/// values, unknown ones are errors).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(
        default,
        deny_unknown_fields,
        bound(deserialize = "T: Real + serde::Deserialize<'de>")
    )
)]
pub struct Bodies<T> {
    /// Moving platform, without the payload (kg).
    pub platform_mass: T,
    /// Moving platform's inertia about the vertical through its centre O'
    /// (kg m^2).
    pub platform_inertia: T,
    /// Payload, a point mass at the platform's centre (kg).
    pub payload_mass: T,
    /// One active arm (kg).
    pub arm_mass: T,
    /// Distance of the arm's centre of mass from its axis, along the arm
    /// (m).
    pub arm_com: T,
    /// One arm's inertia about its axis (kg m^2), also taken about every
    /// other axis through A'_i normal to the arm (a slender arm).
    pub arm_inertia: T,
    /// One fork's inertia about its vertical axis, with what it carries
    /// round that axis (kg m^2).
    pub fork_inertia: T,
    /// The rod pair (parallelogram) of one chain (kg).
    pub rod_mass: T,
    /// Share of the rod mass lumped at the platform; the rest is at the
    /// elbow (in [0, 1]).
    pub rod_platform_share: T,
    /// Gravitational acceleration, along -z (m/s^2).
    pub gravity: T,
}

impl<T: Real> Default for Bodies<T> {
    /// Platform 0.25 kg and 4.5e-4 kg m^2, payload 0.1 kg, arm 0.3 kg with
    /// its centre at l1/2 = 0.1 m and 5e-3 kg m^2, fork 2e-3 kg m^2, rod
    /// pair 0.08 kg shared half and half, g = 9.80665 m/s^2 (illustrative).
    fn default() -> Self {
        Bodies {
            platform_mass: c(0.25),
            platform_inertia: c(4.5e-4),
            payload_mass: c(0.1),
            arm_mass: c(0.3),
            arm_com: c(0.1),
            arm_inertia: c(5e-3),
            fork_inertia: c(2e-3),
            rod_mass: c(0.08),
            rod_platform_share: c(0.5),
            gravity: c(9.80665),
        }
    }
}

impl<T: Real> Bodies<T> {
    /// Checks the parameters: masses and inertias finite and >= 0, the
    /// share in [0, 1], the centre of mass and gravity finite.
    pub fn validate(&self) -> Result<(), Error> {
        for (v, name) in [
            (self.platform_mass, "platform_mass"),
            (self.platform_inertia, "platform_inertia"),
            (self.payload_mass, "payload_mass"),
            (self.arm_mass, "arm_mass"),
            (self.arm_inertia, "arm_inertia"),
            (self.fork_inertia, "fork_inertia"),
            (self.rod_mass, "rod_mass"),
        ] {
            non_negative(v, name)?;
        }
        finite(self.arm_com, "arm_com")?;
        finite(self.gravity, "gravity")?;
        let s = finite(self.rod_platform_share, "rod_platform_share")?;
        if !(s >= T::zero() && s <= T::one()) {
            return Err(Error::out_of_range(
                "rod_platform_share",
                "must lie in [0, 1]",
            ));
        }
        Ok(())
    }
}

/// A servo motor, one per arm (SI: N m, rad/s, kg m^2; its gear is the
/// drive's, [`super::Drive::gear_ratio`]).
///
/// [`Motor::default`] is an illustrative 400 W class servo. With the
/// `serde` feature it is a table of its fields (missing ones take the
/// default's values, unknown ones are errors).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(
        default,
        deny_unknown_fields,
        bound(deserialize = "T: Real + serde::Deserialize<'de>")
    )
)]
pub struct Motor<T> {
    /// Rotor inertia about its axis (kg m^2).
    pub rotor_inertia: T,
    /// Rated (continuous) torque at the motor shaft (N m, > 0): the
    /// reference of RMS use and of the drives' per-mille torque units.
    pub rated_torque: T,
    /// Peak torque at the motor shaft (N m, >= rated).
    pub peak_torque: T,
    /// Highest motor speed (rad/s, > 0).
    pub max_speed: T,
    /// Viscous friction at the motor shaft (N m s/rad, >= 0).
    pub viscous: T,
    /// Coulomb friction at the motor shaft (N m, >= 0).
    pub coulomb: T,
}

impl<T: Real> Default for Motor<T> {
    /// Rotor 3e-5 kg m^2, 1.27 N m rated, 3.8 N m peak, 3000 rpm, no
    /// friction (a 400 W class servo; illustrative).
    fn default() -> Self {
        Motor {
            rotor_inertia: c(3e-5),
            rated_torque: c(1.27),
            peak_torque: c(3.8),
            max_speed: c(3000.0 * core::f64::consts::TAU / 60.0),
            viscous: T::zero(),
            coulomb: T::zero(),
        }
    }
}

impl<T: Real> Motor<T> {
    /// Checks the parameters.
    pub fn validate(&self) -> Result<(), Error> {
        non_negative(self.rotor_inertia, "rotor_inertia")?;
        positive(self.rated_torque, "rated_torque")?;
        positive(self.peak_torque, "peak_torque")?;
        if self.peak_torque < self.rated_torque {
            return Err(Error::out_of_range(
                "peak_torque",
                "must not be below rated_torque",
            ));
        }
        positive(self.max_speed, "max_speed")?;
        non_negative(self.viscous, "viscous")?;
        non_negative(self.coulomb, "coulomb")?;
        Ok(())
    }
}

/// The dynamic model of a robot: its bodies and its motors (the gear
/// between them and the arms is the robot's [`super::Drive`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dynamics<T> {
    /// Masses and inertias.
    pub bodies: Bodies<T>,
    /// The four (identical) motors.
    pub motor: Motor<T>,
}

impl<T: Real> Default for Dynamics<T> {
    /// [`Bodies::default`] and [`Motor::default`] (illustrative).
    fn default() -> Self {
        Dynamics {
            bodies: Bodies::default(),
            motor: Motor::default(),
        }
    }
}

impl<T: Real> Dynamics<T> {
    /// Checks both parts.
    pub fn validate(&self) -> Result<(), Error> {
        self.bodies.validate()?;
        self.motor.validate()
    }
}
