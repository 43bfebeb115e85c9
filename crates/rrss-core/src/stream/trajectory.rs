//! A trajectory in Cartesian space: what a setpoint stream samples.

use crate::lanes::{full_block, lane, MulAdd, PoseBlock, Separate, BLOCK};
use crate::plan::{CartesianState, GatePlan};
use crate::real::Real;
use nalgebra::Vector4;

/// A trajectory in Cartesian space that setpoints can be drawn from.
pub trait Trajectory<T: Real> {
    /// Duration (s).
    fn duration(&self) -> T;
    /// Pose, velocity and acceleration at `t` (s), at rest outside `[0, duration]`.
    fn state(&self, t: T) -> CartesianState<T>;
    /// Pose only at `t` (s); override where it is cheaper than `state`.
    fn pose(&self, t: T) -> Vector4<T> {
        self.state(t).pose
    }
    /// [`Trajectory::pose`] at each of the [`BLOCK`] times `t` (s), into
    /// `block`; override where a block is cheaper than one pose at a time.
    /// `M` evaluates the multiply-adds of polynomials where the override
    /// has them ([`crate::lanes::Separate`]: bit for bit `pose`).
    fn pose_block<M: MulAdd>(&self, t: &[T; BLOCK], block: &mut PoseBlock<T>) {
        for (k, &t) in t.iter().enumerate() {
            let pose = self.pose(t);
            for (c, &v) in block.iter_mut().zip(pose.iter()) {
                c[k] = v;
            }
        }
    }
    /// [`Trajectory::state`] at each of the [`BLOCK`] times `t` (s): the
    /// pose, velocity and acceleration blocks; override where a block is
    /// cheaper than one state at a time.
    fn state_block(&self, t: &[T; BLOCK]) -> [PoseBlock<T>; 3] {
        let mut out = [[[T::zero(); BLOCK]; 4]; 3];
        for (k, &t) in t.iter().enumerate() {
            let s = self.state(t);
            for (block, part) in out.iter_mut().zip([s.pose, s.velocity, s.acceleration]) {
                for (c, &v) in block.iter_mut().zip(part.iter()) {
                    c[k] = v;
                }
            }
        }
        out
    }
    /// [`Trajectory::pose`] at every time of `t` (s) into `poses` (as
    /// long), a block at a time.
    #[inline(always)]
    fn poses(&self, t: &[T], poses: &mut [Vector4<T>]) {
        for (t, poses) in t.chunks(BLOCK).zip(poses.chunks_mut(BLOCK)) {
            let mut block = [[T::zero(); BLOCK]; 4];
            self.pose_block::<Separate>(&full_block(t), &mut block);
            for (k, pose) in poses.iter_mut().take(t.len()).enumerate() {
                *pose = lane(&block, k);
            }
        }
    }
}

impl<T: Real> Trajectory<T> for GatePlan<T> {
    fn duration(&self) -> T {
        GatePlan::duration(self)
    }
    fn state(&self, t: T) -> CartesianState<T> {
        GatePlan::state(self, t)
    }
    fn pose(&self, t: T) -> Vector4<T> {
        GatePlan::pose(self, t)
    }
    #[inline(always)]
    fn pose_block<M: MulAdd>(&self, t: &[T; BLOCK], block: &mut PoseBlock<T>) {
        GatePlan::pose_block::<M>(self, t, block)
    }
    #[inline(always)]
    fn state_block(&self, t: &[T; BLOCK]) -> [PoseBlock<T>; 3] {
        GatePlan::state_block(self, t)
    }
}
