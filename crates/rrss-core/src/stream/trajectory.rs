//! A trajectory in Cartesian space: what a setpoint stream samples.

use crate::lanes::{PoseBlock, BLOCK};
use crate::plan::time_optimal::TimeOptimal;
use crate::plan::{CartesianState, GatePlan, TrackedPlan};
use crate::real::Real;
use nalgebra::Vector4;

/// A trajectory in Cartesian space that setpoints can be drawn from
/// ([`crate::stream::Setpoints`]): poses `(x, y, z, theta)` (m, rad) and
/// their first two time derivatives.
///
/// `state` and `pose` are the one-at-a-time evaluations; `pose_block` and
/// `state_block` evaluate [`BLOCK`] times at once for the block fill
/// ([`crate::stream::Setpoints::fill`]) and must give the same values
/// bit for bit (their defaults call the one-at-a-time functions).
pub trait Trajectory<T: Real> {
    /// Duration (s).
    fn duration(&self) -> T;
    /// Pose, velocity and acceleration at `t` (s); outside `[0, duration]`
    /// it holds its end states (at rest, or moving on at a tracked move's
    /// end velocity).
    fn state(&self, t: T) -> CartesianState<T>;
    /// Pose only at `t` (s): `state(t).pose` bit for bit; override where
    /// it is cheaper than `state` (the positions-only setpoint).
    fn pose(&self, t: T) -> Vector4<T> {
        self.state(t).pose
    }
    /// [`Trajectory::pose`] at each of the [`BLOCK`] times `t` (s), into
    /// `block` (one array per coordinate); override where a block is
    /// cheaper than one pose at a time.
    fn pose_block(&self, t: &[T; BLOCK], block: &mut PoseBlock<T>) {
        poses_one_by_one(t, block, |t| self.pose(t));
    }
    /// [`Trajectory::state`] at each of the [`BLOCK`] times `t` (s): the
    /// pose, velocity and acceleration blocks; override where a block is
    /// cheaper than one state at a time.
    fn state_block(&self, t: &[T; BLOCK]) -> [PoseBlock<T>; 3] {
        states_one_by_one(t, |t| self.state(t))
    }
}

/// `pose(t[k])` into lane `k` of `block`, for every `k`.
#[inline(always)]
pub(super) fn poses_one_by_one<T: Real>(
    t: &[T; BLOCK],
    block: &mut PoseBlock<T>,
    pose: impl Fn(T) -> Vector4<T>,
) {
    for (k, &t) in t.iter().enumerate() {
        let pose = pose(t);
        for (c, &v) in block.iter_mut().zip(pose.iter()) {
            c[k] = v;
        }
    }
}

/// `state(t[k])` into lane `k` of the pose, velocity and acceleration
/// blocks, for every `k`.
#[inline(always)]
pub(super) fn states_one_by_one<T: Real>(
    t: &[T; BLOCK],
    state: impl Fn(T) -> CartesianState<T>,
) -> [PoseBlock<T>; 3] {
    let mut out = [[[T::zero(); BLOCK]; 4]; 3];
    for (k, &t) in t.iter().enumerate() {
        let s = state(t);
        for (block, part) in out.iter_mut().zip([s.pose, s.velocity, s.acceleration]) {
            for (c, &v) in block.iter_mut().zip(part.iter()) {
                c[k] = v;
            }
        }
    }
    out
}

impl<T: Real> Trajectory<T> for GatePlan<T> {
    fn duration(&self) -> T {
        GatePlan::duration(self)
    }
    fn state(&self, t: T) -> CartesianState<T> {
        GatePlan::state(self, t)
    }
    #[inline(always)]
    fn pose(&self, t: T) -> Vector4<T> {
        self.pose_inlined(t)
    }
    #[inline(always)]
    fn pose_block(&self, t: &[T; BLOCK], block: &mut PoseBlock<T>) {
        GatePlan::pose_block(self, t, block)
    }
    #[inline(always)]
    fn state_block(&self, t: &[T; BLOCK]) -> [PoseBlock<T>; 3] {
        GatePlan::state_block(self, t)
    }
}

impl<T: Real> Trajectory<T> for TimeOptimal<'_, T> {
    fn duration(&self) -> T {
        TimeOptimal::duration(self)
    }
    fn state(&self, t: T) -> CartesianState<T> {
        TimeOptimal::state(self, t)
    }
    fn pose(&self, t: T) -> Vector4<T> {
        self.plan().pose(self.path_state(t).3)
    }
}

impl<T: Real> Trajectory<T> for TrackedPlan<T> {
    fn duration(&self) -> T {
        TrackedPlan::duration(self)
    }
    fn state(&self, t: T) -> CartesianState<T> {
        self.state_with_jerk(t).0
    }
    fn pose(&self, t: T) -> Vector4<T> {
        TrackedPlan::pose(self, t)
    }
}
