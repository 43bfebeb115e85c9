//! The gate (Adept) move with interpolation superposition (paper
//! section 4, eq. 18-20, Fig. 5 and 7).
//!
//! A gate move lifts from the pick pose, traverses horizontally (turning
//! theta on the way) and descends onto the place pose. Each leg is a
//! point-to-point motion law; with superposition the traverse starts
//! before the lift ends and the descent before the traverse ends, and the
//! three displacements are added (eq. 20).
//!
//! ## Timing, generalized to different lift and descent durations
//! The traverse starts at `t21 = k_mix T1` (eq. 20). The descent starts
//! so that the second overlap is the time mirror of the first: the
//! traverse ends when the descent has run `(1 - k_mix) T3`, i.e.
//! `t32 = k_mix T1 + T2 - (1 - k_mix) T3` and the move lasts
//! `T_sum = k_mix (T1 + T3) + T2`. For `T1 = T3` this is the paper's
//! `t32 = T2 - T1 (1 - 2 k_mix)`, `T_sum = T2 + 2 k_mix T1`. Reversing
//! time swaps the two corners and keeps `k_mix`.
//!
//! ## Lower bound on k_mix (eq. 18-19, generalized)
//! The descent must not start before the lift ends, `t32 >= T1`, so
//! `k_mix >= 1 - T2 / (T1 + T3)` (eq. 19 for `T1 = T3`), and `k_mix >= 0`.

use crate::error::{Error, LegId, Param};
use crate::lanes::{PoseBlock, BLOCK};
use crate::motion::profile::{
    acceleration_limit, distance, reason, velocity_limit, OffRange, WorkingRange,
};
use crate::motion::{Law, Profile};
use crate::real::{c, finite_vector, Real};
use nalgebra::Vector4;

/// A pose coordinate beyond the working range.
const POSE_FAR: &str =
    "has a coordinate beyond the working range of distances (1e6 in f32, 1e12 in f64; m or rad)";
/// A lift whose leg would be shorter than the working range.
const LIFT_SHORT: &str = "is too short for lift.a_max: the lift would last less than the working range's shortest duration (1e-5 s in f32, 1e-9 s in f64)";
/// A traverse shorter than the working range.
const TRAVERSE_SHORT: &str = "is too close to the pick pose: the traverse would last less than the working range's shortest duration (1e-5 s in f32, 1e-9 s in f64)";
/// A descent shorter than the working range.
const DESCENT_SHORT: &str = "is too close below the traverse height: the descent would last less than the working range's shortest duration (1e-5 s in f32, 1e-9 s in f64)";
/// A traverse beyond the working range of distances.
const TRAVERSE_FAR: &str = "is too far from the pick pose: the traverse is beyond the working range of distances (1e6 in f32, 1e12 in f64; m or rad)";
/// A descent beyond the working range of distances.
const DESCENT_FAR: &str = "is too far below the traverse height: the descent is beyond the working range of distances (1e6 in f32, 1e12 in f64)";

/// A pick-and-place gate move. Poses are `(x, y, z, theta)` (m, rad).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GateMove<T> {
    /// Start pose.
    pub pick: Vector4<T>,
    /// End pose.
    pub place: Vector4<T>,
    /// Lift height above the pick pose (m, >= 0). The traverse runs at
    /// `pick.z + lift`; the descent height is derived from it.
    pub lift: T,
}

impl<T: Real> GateMove<T> {
    /// The paper's standard cycle path, 25 x 300 x 25 mm: from
    /// (-0.15, 0, z) to (0.15, 0, z) at the work plane `z`, theta 0.
    pub fn standard(work_plane_z: T) -> Self {
        let z = T::zero();
        GateMove {
            pick: Vector4::new(c(-0.15), z, work_plane_z, z),
            place: Vector4::new(c(0.15), z, work_plane_z, z),
            lift: c(0.025),
        }
    }

    /// Descent height above the place pose (m): `pick.z + lift - place.z`,
    /// taken as exactly 0 when it is no larger than the rounding of that
    /// sum (four units in the last place of its largest operand), so that
    /// a lift to exactly the place height is not refused because
    /// `-0.45 + 0.03` rounds below `-0.42`.
    pub fn descent(&self) -> T {
        let d = self.pick.z + self.lift - self.place.z;
        if d.abs() <= self.rounding() {
            T::zero()
        } else {
            d
        }
    }

    /// The rounding error that `pick.z + lift - place.z` may carry: four
    /// units in the last place of its largest operand (m).
    fn rounding(&self) -> T {
        let largest = self
            .pick
            .z
            .abs()
            .max(self.lift.abs())
            .max(self.place.z.abs());
        largest * T::default_epsilon() * c(4.0)
    }

    /// The way back: from place to pick, lifting by this move's descent.
    pub fn reversed(&self) -> Self {
        GateMove {
            pick: self.place,
            place: self.pick,
            lift: self.descent(),
        }
    }

    /// Checks the move: finite poses whose coordinates (m, rad) lie in the
    /// working range of distances ([`crate::motion::WorkingRange`]), a
    /// lift >= 0 in it too, and a traverse height not below the place.
    pub fn validate(&self) -> Result<(), Error> {
        let range = WorkingRange::<T>::of_scalar().distance_max;
        for (pose, name) in [(&self.pick, "pick"), (&self.place, "place")] {
            finite_vector(pose, name)?;
            if !(pose.amax() <= range) {
                return Err(Error::out_of_range(name, POSE_FAR));
            }
        }
        distance(self.lift, "lift")?;
        if self.descent() < T::zero() {
            return Err(Error::out_of_range(
                "lift",
                "is too low: the traverse height pick.z + lift is below the place pose",
            ));
        }
        Ok(())
    }
}

/// Motion law and limits of one leg.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LegSpec<T> {
    /// Motion law of the leg.
    pub law: Law<T>,
    /// Peak Cartesian acceleration (m/s^2).
    pub a_max: T,
    /// Optional peak Cartesian velocity (m/s).
    pub v_max: Option<T>,
}

/// Laws and limits of the three legs and of the rotation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GateSpec<T> {
    /// Leg 1, the lift (A to B).
    pub lift: LegSpec<T>,
    /// Leg 2, the horizontal traverse (B to C), which also turns theta.
    pub traverse: LegSpec<T>,
    /// Leg 3, the descent (C to D).
    pub descent: LegSpec<T>,
    /// Peak angular acceleration of the rotation about z (rad/s^2).
    pub rotation_a_max: T,
    /// Optional peak angular velocity of the rotation (rad/s).
    pub rotation_v_max: Option<T>,
}

impl<T: Real> GateSpec<T> {
    /// All three legs with one law and one peak acceleration, no velocity
    /// limits, and a rotation limit of 100 rad/s^2.
    pub fn uniform(law: Law<T>, a_max: T) -> Self {
        let leg = LegSpec {
            law,
            a_max,
            v_max: None,
        };
        GateSpec {
            lift: leg,
            traverse: leg,
            descent: leg,
            rotation_a_max: c(100.0),
            rotation_v_max: None,
        }
    }

    /// The law and limits of leg `leg`.
    pub fn leg(&self, leg: LegId) -> &LegSpec<T> {
        match leg {
            LegId::Lift => &self.lift,
            LegId::Traverse => &self.traverse,
            LegId::Descent => &self.descent,
        }
    }

    /// The same spec with every acceleration limit multiplied by `scale`.
    pub fn scaled(&self, scale: T) -> Self {
        let mut s = *self;
        for leg in [&mut s.lift, &mut s.traverse, &mut s.descent] {
            leg.a_max *= scale;
        }
        s.rotation_a_max *= scale;
        s
    }
}

/// The limit that sets a leg's timing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LegLimit {
    /// The translation's peak acceleration (`a_max` of the leg).
    TranslationAcceleration,
    /// The translation's peak velocity (`v_max` of the leg).
    TranslationVelocity,
    /// The rotation's peak angular acceleration (traverse only).
    RotationAcceleration,
    /// The rotation's peak angular velocity (traverse only).
    RotationVelocity,
}

impl LegLimit {
    /// The parameter of leg `leg` that sets this limit: its `a_max` or
    /// `v_max` (`traverse.a_max`), or the rotation's `rotation_a_max` or
    /// `rotation_v_max`.
    fn param(self, leg: LegId) -> Param {
        match self {
            LegLimit::TranslationAcceleration => Param::new("a_max").of_leg(leg),
            LegLimit::TranslationVelocity => Param::new("v_max").of_leg(leg),
            LegLimit::RotationAcceleration => Param::new("rotation_a_max"),
            LegLimit::RotationVelocity => Param::new("rotation_v_max"),
        }
    }
}

/// Units of the scalar's epsilon of a gate's duration that every phase of
/// its legs in which the acceleration varies must last ([`GateLegs::plan`]).
const RESOLVED: f64 = 16384.0;

/// A leg's phases too short beside the other legs to resolve.
const UNRESOLVED: &str = "is too small beside the other legs: the plan's times would not resolve their shortest phases in this scalar type (below 16384 epsilon of the move's duration; use f64, or closer limits)";
/// A leg's 3-4-5 pieces too short beside its own cruise to resolve.
const UNRESOLVED_PIECES: &str = "is too small for the leg's cruise: the 3-4-5 pieces would last less than 16384 epsilon of the move's duration in this scalar type (use f64, or a larger lambda1)";

/// One planned leg: its displacement is `direction * profile.s(t)`.
///
/// Translation and rotation follow one profile shape, so the leg is a
/// straight line in (x, y, z, theta) and both axes start, peak and stop
/// together, each below its own limits; the limit that allows the
/// slowest shape sets the timing ([`Leg::binding`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Leg<T> {
    /// Motion along the leading axis (m, or rad when the rotation's
    /// acceleration limit is the tighter one).
    pub profile: Profile<T>,
    /// Displacement of (x, y, z, theta) per unit of `profile` distance.
    pub direction: Vector4<T>,
    /// The limit that sets the leg's timing.
    pub binding: LegLimit,
}

impl<T: Real> Leg<T> {
    /// Plans the displacement `delta` (m, rad) of leg `leg` with the law
    /// and limits of `spec` for the translation and, on the traverse,
    /// `rot` = (peak angular acceleration, optional peak angular velocity)
    /// for theta (both checked by the caller).
    ///
    /// With a common shape of unit distance, axis k of length `L_k` peaks
    /// at `L_k` times the shape's acceleration and velocity, so the shape
    /// may use `min_k a_k / L_k` and `min_k v_k / L_k`. The profile runs
    /// along the axis with the smallest acceleration ratio, at that
    /// axis's own limit, with the smallest velocity ratio scaled to its
    /// distance; every other axis then stays below its limits.
    ///
    /// Errors name the leg's parameters (`traverse.a_max`), the
    /// rotation's (`rotation_v_max`), or for a distance outside the
    /// working range ([`crate::motion::WorkingRange`]) the field of the
    /// [`GateMove`] that sets it: `lift` for the lift, `place` for the
    /// traverse and the descent.
    fn plan(
        spec: &LegSpec<T>,
        delta: Vector4<T>,
        rot: Option<(T, Option<T>)>,
        leg: LegId,
    ) -> Result<Self, Error> {
        let of_leg = |e: Error| e.of_leg(leg);
        spec.law.validate().map_err(of_leg)?;
        acceleration_limit(spec.a_max, "a_max").map_err(of_leg)?;
        spec.v_max
            .map(|v| velocity_limit(v, "v_max"))
            .transpose()
            .map_err(of_leg)?;
        let d = delta.xyz().norm();
        let turn = match rot {
            Some((ra, rv)) if delta.w != T::zero() => Some((delta.w.abs(), ra, rv)),
            _ => None,
        };
        let (length, a_max, by_acceleration) = match turn {
            Some((dth, ra, _)) if !(d > T::zero()) || ra / dth < spec.a_max / d => {
                (dth, ra, LegLimit::RotationAcceleration)
            }
            _ => (d, spec.a_max, LegLimit::TranslationAcceleration),
        };
        // The smallest velocity ratio, and whose it is.
        let ratio = |v: Option<T>, l: T| v.filter(|_| l > T::zero()).map(|v| v / l);
        let by_velocity = match (
            ratio(spec.v_max, d),
            turn.and_then(|(dth, _, rv)| ratio(rv, dth)),
        ) {
            (Some(a), Some(b)) if b < a => Some((b, LegLimit::RotationVelocity)),
            (Some(a), _) => Some((a, LegLimit::TranslationVelocity)),
            (None, b) => b.map(|b| (b, LegLimit::RotationVelocity)),
        };
        // Scales outside the working range, in the words of the gate.
        let name = |limit: LegLimit| limit.param(leg);
        let velocity = by_velocity.map_or(by_acceleration, |(_, l)| l);
        let off = |o: OffRange| {
            let (param, reason) = match o {
                OffRange::Short { by_velocity: false } => (
                    Param::new(if leg == LegId::Lift { "lift" } else { "place" }),
                    match leg {
                        LegId::Lift => LIFT_SHORT,
                        LegId::Traverse => TRAVERSE_SHORT,
                        LegId::Descent => DESCENT_SHORT,
                    },
                ),
                OffRange::Long { by_velocity: false } => {
                    (name(by_acceleration), reason::ACCELERATION_SLOW)
                }
                OffRange::Long { by_velocity: true } => (name(velocity), reason::VELOCITY_SLOW),
                OffRange::Short { by_velocity: true } | OffRange::Weak => {
                    (name(velocity), reason::VELOCITY_RAMP)
                }
            };
            Error::OutOfRange { param, reason }
        };
        if length > WorkingRange::<T>::of_scalar().distance_max {
            let reason = if leg == LegId::Traverse {
                TRAVERSE_FAR
            } else {
                DESCENT_FAR
            };
            return Err(Error::OutOfRange {
                param: Param::new("place"),
                reason,
            });
        }
        let free = Profile::plan(spec.law, length, a_max, None).map_err(off)?;
        let (profile, binding) = match by_velocity {
            Some((v, limit)) => {
                let limited =
                    Profile::plan(spec.law, length, a_max, Some(v * length)).map_err(off)?;
                if limited.duration() > free.duration() {
                    (limited, limit)
                } else {
                    (free, by_acceleration)
                }
            }
            None => (free, by_acceleration),
        };
        let direction = if length > T::zero() {
            delta / length
        } else {
            Vector4::zeros()
        };
        Ok(Leg {
            profile,
            direction,
            binding,
        })
    }

    /// Duration of the leg (s).
    pub fn duration(&self) -> T {
        self.profile.duration()
    }
}

/// The three legs of a gate move, planned but not yet overlapped.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GateLegs<T> {
    /// The move they were planned for.
    pub gate: GateMove<T>,
    /// Lift, traverse, descent.
    pub legs: [Leg<T>; 3],
}

impl<T: Real> GateLegs<T> {
    /// Plans the three legs of `gate` with the laws and limits of `spec`.
    ///
    /// An error about a leg's law or limit names the leg
    /// ([`Error::leg`]; `traverse.a_max`, `lift.lambda1`); the rotation's
    /// limits are `rotation_a_max` and `rotation_v_max`. Limits, poses and
    /// the legs' profiles must lie in the working range of the scalar
    /// type ([`crate::motion::WorkingRange`]); a leg too short or too far
    /// for it names the field of the move that sets it (`lift`, or
    /// `place` for the traverse and the descent), never a distance the
    /// caller did not pass.
    pub fn plan(gate: &GateMove<T>, spec: &GateSpec<T>) -> Result<Self, Error> {
        gate.validate()?;
        acceleration_limit(spec.rotation_a_max, "rotation_a_max")?;
        if let Some(v) = spec.rotation_v_max {
            velocity_limit(v, "rotation_v_max")?;
        }
        let z = T::zero();
        let up = Vector4::new(z, z, gate.lift, z);
        let down = Vector4::new(z, z, -gate.descent(), z);
        let d = gate.place - gate.pick;
        let across = Vector4::new(d.x, d.y, z, d.w);
        let plan = |leg: LegId, delta, rot| Leg::plan(spec.leg(leg), delta, rot, leg);
        let legs = GateLegs {
            gate: *gate,
            legs: [
                plan(LegId::Lift, up, None)?,
                plan(
                    LegId::Traverse,
                    across,
                    Some((spec.rotation_a_max, spec.rotation_v_max)),
                )?,
                plan(LegId::Descent, down, None)?,
            ],
        };
        legs.check_resolution()?;
        Ok(legs)
    }

    /// The times of a plan resolve to epsilon of its duration (at most
    /// `T1 + T2 + T3`): every phase of a leg in which its acceleration
    /// varies must last [`RESOLVED`] units of it, or the samples of the
    /// arm peaks and their differences fall below the resolution of the
    /// time (in f32, where a leg far shorter than the others, or a 3-4-5
    /// piece far shorter than its leg's cruise, would; in f64 only at
    /// ratios of 1e12). Blames the limit that makes the longest leg long,
    /// or the `lambda1` of a leg too short for its own cruise.
    fn check_resolution(&self) -> Result<(), Error> {
        let [t1, t2, t3] = self.durations();
        let floor = (t1 + t2 + t3) * T::default_epsilon() * c(RESOLVED);
        let longest = (0..3).fold(0, |m, i| {
            if self.legs[i].duration() > self.legs[m].duration() {
                i
            } else {
                m
            }
        });
        for (i, leg) in self.legs.iter().enumerate() {
            let p = &leg.profile;
            let short = p
                .segments()
                .iter()
                .zip(p.segment_durations())
                .any(|(s, &d)| {
                    let varies = s.harmonic.amplitude != T::zero()
                        || s.poly[3..].iter().any(|&k| k != T::zero());
                    varies && d < floor
                });
            if !short {
                continue;
            }
            let id = LegId::ALL[i];
            return Err(match p.law() {
                Law::Corrected345 { .. } if i == longest => Error::OutOfRange {
                    param: Param::new("lambda1").of_leg(id),
                    reason: UNRESOLVED_PIECES,
                },
                _ => Error::OutOfRange {
                    param: self.legs[longest].binding.param(LegId::ALL[longest]),
                    reason: UNRESOLVED,
                },
            });
        }
        Ok(())
    }

    /// Leg durations T1, T2, T3 (s).
    pub fn durations(&self) -> [T; 3] {
        [
            self.legs[0].duration(),
            self.legs[1].duration(),
            self.legs[2].duration(),
        ]
    }

    /// Lower bound of k_mix, `max(0, 1 - T2 / (T1 + T3))` (eq. 19, generalized).
    pub fn k_mix_min(&self) -> T {
        let [t1, t2, t3] = self.durations();
        if t1 + t3 > T::zero() {
            (T::one() - t2 / (t1 + t3)).max(T::zero())
        } else {
            T::zero()
        }
    }
}

/// Pose, velocity and acceleration of the end effector
/// (`(x, y, z, theta)` and derivatives: m, m/s, m/s^2, rad, rad/s, rad/s^2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CartesianState<T> {
    /// Pose.
    pub pose: Vector4<T>,
    /// Velocity.
    pub velocity: Vector4<T>,
    /// Acceleration.
    pub acceleration: Vector4<T>,
}

/// All zero (a buffer's initial value).
impl<T: Real> Default for CartesianState<T> {
    fn default() -> Self {
        let z = Vector4::zeros();
        CartesianState {
            pose: z,
            velocity: z,
            acceleration: z,
        }
    }
}

/// A gate move with its legs overlapped by `k_mix` (eq. 20).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GatePlan<T> {
    legs: GateLegs<T>,
    k_mix: T,
    starts: [T; 3],
    duration: T,
}

/// The overlap of `legs` with `k_mix` (checked against eq. 19's bound and
/// 1): k_mix, the legs' starts (s) and the total time (s).
fn timing<T: Real>(legs: &GateLegs<T>, k_mix: T) -> Result<(T, [T; 3], T), Error> {
    let k = crate::real::finite(k_mix, "k_mix")?;
    // A rounding-level tolerance, so that a grid point computed as
    // k_min + i dk is not refused.
    let slack: T = T::default_epsilon() * c(64.0);
    if k > T::one() + slack {
        return Err(Error::out_of_range("k_mix", "must not exceed 1"));
    }
    if k < legs.k_mix_min() - slack {
        return Err(Error::out_of_range(
            "k_mix",
            "is below the lower bound 1 - T2/(T1 + T3) of eq. 19: the descent would start before the lift ends",
        ));
    }
    let k = k.min(T::one()).max(legs.k_mix_min());
    let [t1, t2, t3] = legs.durations();
    let t21 = k * t1;
    let t32 = (t21 + t2 - (T::one() - k) * t3).max(t1);
    let duration = (t32 + t3).max(t21 + t2).max(t1);
    Ok((k, [T::zero(), t21, t32], duration))
}

impl<T: Real> GatePlan<T> {
    /// Overlaps the legs with `k_mix` in `[k_mix_min, 1]`; 1 is the
    /// unblended Adept gate.
    pub fn new(legs: GateLegs<T>, k_mix: T) -> Result<Self, Error> {
        let (k_mix, starts, duration) = timing(&legs, k_mix)?;
        Ok(GatePlan {
            legs,
            k_mix,
            starts,
            duration,
        })
    }

    /// The same legs overlapped with another `k_mix` (as [`GatePlan::new`]),
    /// in place: a k_mix search moves along its grid without copying the
    /// legs (about 1.4 KB in f32) for every point. On an error the plan is
    /// unchanged.
    pub fn set_k_mix(&mut self, k_mix: T) -> Result<(), Error> {
        (self.k_mix, self.starts, self.duration) = timing(&self.legs, k_mix)?;
        Ok(())
    }

    /// The overlap ratio.
    pub fn k_mix(&self) -> T {
        self.k_mix
    }

    /// Total time `T_sum` (s).
    pub fn duration(&self) -> T {
        self.duration
    }

    /// The legs.
    pub fn legs(&self) -> &GateLegs<T> {
        &self.legs
    }

    /// Start times of the three legs (0, t21, t32) (s).
    pub fn starts(&self) -> [T; 3] {
        self.starts
    }

    /// Pose, velocity and acceleration at time `t` (s), clamped to the
    /// move: at and after the end it is exactly the place pose at rest.
    #[inline]
    pub fn state(&self, t: T) -> CartesianState<T> {
        // The jerk's sums fold away once inlined.
        self.state_with_jerk(t).0
    }

    /// Jerk of the end effector at time `t` (s): the third derivative of
    /// the pose (m/s^3, rad/s^3). Zero at rest; where a law's acceleration
    /// jumps (the constant-acceleration law and the holds of the
    /// 345-corrected trapezoid at their ends) the impulses are left out.
    pub fn jerk(&self, t: T) -> Vector4<T> {
        self.state_with_jerk(t).1
    }

    /// [`GatePlan::state`] and [`GatePlan::jerk`] at time `t` (s) in one
    /// evaluation of the legs.
    #[inline]
    pub fn state_with_jerk(&self, t: T) -> (CartesianState<T>, Vector4<T>) {
        let gate = &self.legs.gate;
        let z = Vector4::zeros();
        if t >= self.duration {
            let rest = CartesianState {
                pose: gate.place,
                velocity: z,
                acceleration: z,
            };
            return (rest, z);
        }
        let mut out = CartesianState {
            pose: gate.pick,
            velocity: z,
            acceleration: z,
        };
        let mut jerk = z;
        for (leg, &start) in self.legs.legs.iter().zip(self.starts.iter()) {
            let m = leg.profile.state(t - start);
            out.pose += leg.direction * m.s;
            out.velocity += leg.direction * m.v;
            out.acceleration += leg.direction * m.a;
            jerk += leg.direction * m.j;
        }
        (out, jerk)
    }

    /// Pose only at time `t` (s): `state(t).pose`, computed alone.
    #[inline]
    pub fn pose(&self, t: T) -> Vector4<T> {
        self.pose_inlined(t)
    }

    /// [`GatePlan::pose`], inlined into its caller: the positions-only
    /// setpoint's (through [`crate::stream::Trajectory::pose`]).
    #[inline(always)]
    pub(crate) fn pose_inlined(&self, t: T) -> Vector4<T> {
        let gate = &self.legs.gate;
        if t >= self.duration {
            return gate.place;
        }
        let mut pose = gate.pick;
        let [lift, traverse, descent] = &self.legs.legs;
        let [t1, t2, t3] = self.starts;
        pose += lift.direction * lift.profile.position(t - t1);
        pose += traverse.direction * traverse.profile.position(t - t2);
        pose += descent.direction * descent.profile.position(t - t3);
        pose
    }

    /// [`GatePlan::pose`] at each of the [`BLOCK`] times `t` (s), into
    /// `block`: the same values, bit for bit, evaluated leg by leg for the
    /// whole block (see [`Profile::positions`]).
    #[inline(always)]
    pub fn pose_block(&self, t: &[T; BLOCK], block: &mut PoseBlock<T>) {
        let gate = &self.legs.gate;
        // From the pick pose, plus each leg's displacement in the order
        // of `pose`.
        for (c, &v) in block.iter_mut().zip(gate.pick.iter()) {
            *c = [v; BLOCK];
        }
        let mut s = [T::zero(); BLOCK];
        for (leg, &start) in self.legs.legs.iter().zip(self.starts.iter()) {
            let local = t.map(|t| t - start);
            leg.profile.positions(&local, &mut s);
            for (c, &d) in block.iter_mut().zip(leg.direction.iter()) {
                for (a, &s) in c.iter_mut().zip(&s) {
                    *a += d * s;
                }
            }
        }
        for (k, &t) in t.iter().enumerate() {
            if t >= self.duration {
                for (c, &v) in block.iter_mut().zip(gate.place.iter()) {
                    c[k] = v;
                }
            }
        }
    }

    /// [`GatePlan::state`] at each of the [`BLOCK`] times `t` (s): pose,
    /// velocity and acceleration, one block each, the same values bit for
    /// bit, evaluated leg by leg for the whole block.
    #[inline(always)]
    pub fn state_block(&self, t: &[T; BLOCK]) -> [PoseBlock<T>; 3] {
        let gate = &self.legs.gate;
        let zero = [[T::zero(); BLOCK]; 4];
        let pose = core::array::from_fn(|c| [gate.pick[c]; BLOCK]);
        let mut out = [pose, zero, zero];
        for (leg, &start) in self.legs.legs.iter().zip(self.starts.iter()) {
            let m = leg.profile.state_block(&t.map(|t| t - start));
            // `state` adds direction * s, * v, * a in this order.
            for (block, m) in out.iter_mut().zip(&m) {
                for (c, &d) in block.iter_mut().zip(leg.direction.iter()) {
                    for (a, &m) in c.iter_mut().zip(m) {
                        *a += d * m;
                    }
                }
            }
        }
        for (k, &t) in t.iter().enumerate() {
            if t >= self.duration {
                for (c, &v) in out[0].iter_mut().zip(gate.place.iter()) {
                    c[k] = v;
                }
                for block in &mut out[1..] {
                    for c in block.iter_mut() {
                        c[k] = T::zero();
                    }
                }
            }
        }
        out
    }

    /// Every time (s) at which some leg changes segment, starts or ends:
    /// the places where joint accelerations may have kinks. Calls `f`
    /// once per time, in no particular order.
    pub fn for_each_breakpoint(&self, mut f: impl FnMut(T)) {
        for (leg, &start) in self.legs.legs.iter().zip(self.starts.iter()) {
            for seg in leg.profile.segments() {
                f(start + seg.start);
            }
            f(start + leg.duration());
        }
    }
}
