//! Whole pick-and-place cycles: a move, a dwell, the way back, a dwell.

use super::sequence::{pose_block_of, state_block_of, Piece};
use super::Trajectory;
use crate::lanes::{PoseBlock, BLOCK};
use crate::plan::{CartesianState, GateMove, GatePlan};
use crate::real::{c, Real};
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
                from: None,
                until: Some(t_back),
                end: None,
            }
        } else {
            Piece {
                start: t_back,
                plan: &self.back,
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
