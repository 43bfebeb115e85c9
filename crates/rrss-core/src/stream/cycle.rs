//! Whole pick-and-place cycles: a move, a dwell, the way back, a dwell;
//! what they ask of the motors, and the fastest the motors allow.

use super::sequence::{pose_block_of, state_block_of, Piece};
use super::Trajectory;
use crate::error::Limit;
use crate::lanes::{PoseBlock, BLOCK};
use crate::plan::{
    fastest, ArmLimits, CartesianState, GateLegs, GateMove, GatePlan, GateSpec, MotorDuty, Tracking,
};
use crate::real::{c, non_negative, positive, Real};
use crate::robot::Robot;
use crate::Error;
use nalgebra::Vector4;

/// A pick-and-place cycle: pick to place, dwell, place to pick, dwell.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cycle<T> {
    /// Pick to place.
    pub forward: GatePlan<T>,
    /// Place back to pick.
    pub back: GatePlan<T>,
    /// Rest at each end (s).
    pub dwell: T,
}

impl<T: Real> Cycle<T> {
    /// A cycle of two plans and a dwell (s, from 0 to
    /// [`crate::motion::max_duration`], the longest plan). The back plan
    /// must start where the forward plan ends.
    pub fn try_new(forward: GatePlan<T>, back: GatePlan<T>, dwell: T) -> Result<Self, Error> {
        let dwell = super::sequence::dwell(dwell)?;
        let (f, b): (&GateMove<T>, &GateMove<T>) = (&forward.legs().gate, &back.legs().gate);
        if f.place != b.pick || f.pick != b.place {
            return Err(Error::out_of_range(
                "back",
                "must run from the forward move's place back to its pick",
            ));
        }
        Ok(Cycle {
            forward,
            back,
            dwell,
        })
    }

    /// The move running at cycle time `t` (s) as a [`Piece`]; the dwell
    /// at the place belongs to the forward move (at rest there), NaN to
    /// the way back.
    #[inline(always)]
    fn piece(&self, t: T) -> Piece<'_, T> {
        let t_back = self.forward.duration() + self.dwell;
        if t < t_back {
            Piece {
                start: T::zero(),
                plan: &self.forward,
                tracking: Tracking::none(),
                from: None,
                until: Some(t_back),
                end: None,
            }
        } else {
            Piece {
                start: t_back,
                plan: &self.back,
                tracking: Tracking::none(),
                from: Some(t_back),
                until: None,
                end: Some(Trajectory::duration(self)),
            }
        }
    }

    /// Cycles per minute, 60 / cycle time.
    pub fn cycles_per_minute(&self) -> T {
        c::<T>(60.0) / Trajectory::duration(self)
    }

    /// What the cycle asks of `robot`'s motors: the forward move, the
    /// dwell at the place holding against gravity, the way back, the dwell
    /// at the pick ([`MotorDuty`]); its RMS torque is the one to compare
    /// with the motors' rated torque.
    pub fn motor_duty(&self, robot: &Robot<T>) -> Result<MotorDuty<T>, Error> {
        let hold = |pose: &Vector4<T>| -> Result<MotorDuty<T>, Error> {
            let z = Vector4::zeros();
            let tau = robot.inverse_dynamics(pose, &z, &z)?.motor;
            Ok(MotorDuty::rest(tau, self.dwell))
        };
        let forward = MotorDuty::of_plan(robot, &self.forward)?;
        let back = MotorDuty::of_plan(robot, &self.back)?;
        let gate = &self.forward.legs().gate;
        Ok(forward
            .then(&hold(&gate.place)?)
            .then(&back)
            .then(&hold(&gate.pick)?))
    }
}

/// The result of [`Cycle::fastest`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FastestCycle<T> {
    /// Factor applied to every acceleration limit of the spec, both ways.
    pub scale: T,
    /// The cycle at that scale.
    pub cycle: Cycle<T>,
    /// What it asks of the motors.
    pub duty: MotorDuty<T>,
    /// The limit that binds.
    pub binding: Limit,
}

impl<T: Real> Cycle<T> {
    /// The fastest cycle between the ends of `gate` with the laws of
    /// `spec`, both ways at `k_mix` and with `dwell` (s) at each end: the
    /// largest common scale of the acceleration limits (as [`fastest`])
    /// for which both moves keep `limits` and the RMS motor torque over the
    /// cycle, dwells included, keeps `torque_rms_max` (N m, if given;
    /// [`Motor::rated_torque`](crate::robot::Motor) is the usual value).
    ///
    /// The peaks bind first on a short cycle, the RMS torque on a long
    /// duty: scaling up shortens the moves (the RMS torque of the motion
    /// grows) but not the dwells (holding against gravity), so the RMS
    /// torque grows with the scale and is found by bisection to 0.1 %.
    /// A limit below the RMS torque of holding alone is an error naming
    /// `torque_rms_max`.
    pub fn fastest(
        robot: &Robot<T>,
        gate: &GateMove<T>,
        spec: &GateSpec<T>,
        k_mix: T,
        dwell: T,
        limits: &ArmLimits<T>,
        torque_rms_max: Option<T>,
    ) -> Result<FastestCycle<T>, Error> {
        let dwell = non_negative(dwell, "dwell")?;
        if let Some(r) = torque_rms_max {
            positive(r, "torque_rms_max")?;
        }
        let there = fastest(robot, gate, spec, k_mix, limits)?;
        let back = fastest(robot, &gate.reversed(), spec, k_mix, limits)?;
        let (mut scale, binding) = if there.scale <= back.scale {
            (there.scale, there.binding)
        } else {
            (back.scale, back.binding)
        };
        let at = |scale: T| -> Result<(Cycle<T>, MotorDuty<T>), Error> {
            let spec = spec.scaled(scale);
            let plan = |g: &GateMove<T>| GatePlan::new(GateLegs::plan(g, &spec)?, k_mix);
            let cycle = Cycle::try_new(plan(gate)?, plan(&gate.reversed())?, dwell)?;
            let duty = cycle.motor_duty(robot)?;
            Ok((cycle, duty))
        };
        let (mut cycle, mut duty) = at(scale)?;
        let Some(rms_max) = torque_rms_max else {
            return Ok(FastestCycle {
                scale,
                cycle,
                duty,
                binding,
            });
        };
        let rms = |d: &MotorDuty<T>| d.rms_torque().amax();
        if rms(&duty) <= rms_max {
            return Ok(FastestCycle {
                scale,
                cycle,
                duty,
                binding,
            });
        }
        // Halve until the RMS torque keeps the limit, then bisect. The path
        // is the same at every scale, so a scale the planner refuses is
        // below its working range: the limit cannot be kept.
        let too_low = || {
            Error::out_of_range(
                "torque_rms_max",
                "is below the RMS torque of holding the robot through the dwells",
            )
        };
        let (mut lo, mut hi) = (scale, scale);
        for _ in 0..60 {
            lo *= c(0.5);
            (cycle, duty) = at(lo).map_err(|_| too_low())?;
            if rms(&duty) <= rms_max {
                break;
            }
            hi = lo;
        }
        if rms(&duty) > rms_max {
            return Err(too_low());
        }
        while hi > lo * c(1.001) {
            let mid = (lo * hi).sqrt();
            let (c_mid, d_mid) = at(mid)?;
            if rms(&d_mid) <= rms_max {
                (lo, cycle, duty) = (mid, c_mid, d_mid);
            } else {
                hi = mid;
            }
        }
        scale = lo;
        Ok(FastestCycle {
            scale,
            cycle,
            duty,
            binding: Limit::MotorRms,
        })
    }
}

impl<T: Real> Trajectory<T> for Cycle<T> {
    /// Cycle time: both moves and two dwells (s).
    fn duration(&self) -> T {
        self.forward.duration() + self.back.duration() + self.dwell + self.dwell
    }

    fn state(&self, t: T) -> CartesianState<T> {
        self.piece(t).state(t)
    }

    fn pose(&self, t: T) -> Vector4<T> {
        self.piece(t).pose(t)
    }

    #[inline(always)]
    fn pose_block(&self, t: &[T; BLOCK], block: &mut PoseBlock<T>) {
        pose_block_of(t, block, |t| self.piece(t))
    }

    #[inline(always)]
    fn state_block(&self, t: &[T; BLOCK]) -> [PoseBlock<T>; 3] {
        state_block_of(t, |t| self.piece(t))
    }
}
