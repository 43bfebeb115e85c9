//! The fixed-period setpoint stream for the drives (paper section 5).

use super::Trajectory;
use crate::lanes::{full_block, lane, MulAdd, Separate, BLOCK};
use crate::plan::CartesianState;
use crate::real::{c, positive, Real};
use crate::robot::{JointState, Robot};
use crate::Error;
use nalgebra::Vector4;

/// One setpoint for the drives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Setpoint<T> {
    /// Time (s).
    pub t: T,
    /// End-effector pose, velocity and acceleration.
    pub cartesian: CartesianState<T>,
    /// Arm angles, angular velocities and accelerations.
    pub joints: JointState<T>,
}

/// All zero (a buffer's initial value).
impl<T: Real> Default for Setpoint<T> {
    fn default() -> Self {
        Setpoint {
            t: T::zero(),
            cartesian: CartesianState::default(),
            joints: JointState::default(),
        }
    }
}

/// Full-state setpoint of `path` at time `t` (s).
#[inline]
pub fn setpoint_at<T: Real, P: Trajectory<T>>(
    robot: &Robot<T>,
    path: &P,
    t: T,
) -> Result<Setpoint<T>, Error> {
    let cartesian = path.state(t);
    let joints = robot.joint_state(
        &cartesian.pose,
        &cartesian.velocity,
        &cartesian.acceleration,
    )?;
    Ok(Setpoint {
        t,
        cartesian,
        joints,
    })
}

/// Pose and arm angles of `path` at time `t` (s): the positions-only setpoint.
#[inline]
pub fn positions_at<T: Real, P: Trajectory<T>>(
    robot: &Robot<T>,
    path: &P,
    t: T,
) -> Result<(Vector4<T>, Vector4<T>), Error> {
    let pose = path.pose(t);
    Ok((pose, robot.inverse(&pose)?))
}

/// Iterator over the setpoints of a trajectory at a fixed period.
///
/// Yields `t_i = i dt` for `i = 0 ..= ceil(T / dt)`: the last setpoint is
/// at or just after the end, exactly on the final pose at rest. Stops
/// after the first error.
#[derive(Clone, Debug)]
pub struct Setpoints<'a, T: Real, P> {
    robot: &'a Robot<T>,
    path: &'a P,
    dt: T,
    next: u32,
    count: u32,
}

/// Most setpoints one stream may have.
pub const MAX_SETPOINTS: u32 = 1 << 30;

impl<'a, T: Real, P: Trajectory<T>> Setpoints<'a, T, P> {
    /// A stream of `path` at period `dt` (s, > 0).
    pub fn new(robot: &'a Robot<T>, path: &'a P, dt: T) -> Result<Self, Error> {
        let dt = positive(dt, "dt")?;
        let intervals = (path.duration() / dt).ceil();
        let intervals = nalgebra::try_convert::<T, f64>(intervals).unwrap_or(f64::INFINITY);
        if !(intervals < MAX_SETPOINTS as f64) {
            return Err(Error::out_of_range(
                "dt",
                "is too small for the duration: more than 2^30 setpoints",
            ));
        }
        Ok(Setpoints {
            robot,
            path,
            dt,
            next: 0,
            count: intervals as u32 + 1,
        })
    }

    /// Number of setpoints the stream yields in all.
    pub fn count_total(&self) -> u32 {
        self.count
    }

    /// Time (s) of setpoint `i`.
    #[inline]
    pub fn time(&self, i: u32) -> T {
        self.dt * c(i as f64)
    }

    /// Positions-only setpoint `i`: (time, pose, arm angles).
    #[inline]
    pub fn positions(&self, i: u32) -> Result<(T, Vector4<T>, Vector4<T>), Error> {
        let t = self.time(i);
        let (pose, q) = positions_at(self.robot, self.path, t)?;
        Ok((t, pose, q))
    }

    /// Positions-only setpoints `first, first + 1, ..` into `t` (s),
    /// `poses` (m, rad) and `q` (arm angles, rad), as many as `t` is long
    /// (the other two at least as long): the values of
    /// [`Setpoints::positions`], bit for bit, and faster: a block of
    /// [`BLOCK`] setpoints at a time, [`Trajectory::pose_block`] handing
    /// its poses to the block solver of [`Robot::inverse_many`] in the
    /// layout they are computed in.
    ///
    /// On error returns the index of the first setpoint that fails and
    /// why; the entries before it are filled. Asking past the end of the
    /// stream is [`Error::OutOfRange`] on `first`.
    #[inline(always)]
    pub fn positions_into(
        &self,
        first: u32,
        t: &mut [T],
        poses: &mut [Vector4<T>],
        q: &mut [Vector4<T>],
    ) -> Result<(), (u32, Error)> {
        self.positions_into_with::<Separate>(first, t, poses, q)
    }

    /// [`Setpoints::positions_into`] with the multiply-adds of the
    /// polynomials (the motion laws' and those of `atan2` and `sin_cos`
    /// in the IK) evaluated by `M`. With [`crate::lanes::Fused`], in code
    /// compiled for a CPU with fused multiply-add, about a sixth faster
    /// and within a few ulp of [`Setpoints::positions`] instead of equal
    /// to it (the Python module's AVX2 and AVX-512 paths); a setpoint
    /// within rounding of a reach or joint limit may then pass in one and
    /// fail in the other.
    #[inline(always)]
    pub fn positions_into_with<M: MulAdd>(
        &self,
        first: u32,
        t: &mut [T],
        poses: &mut [Vector4<T>],
        q: &mut [Vector4<T>],
    ) -> Result<(), (u32, Error)> {
        let n = t.len();
        self.check_range(first, n)?;
        if poses.len() < n || q.len() < n {
            return Err((first, Error::BufferTooSmall { needed: n }));
        }
        let (poses, q) = (&mut poses[..n], &mut q[..n]);
        let blocks = t.chunks_mut(BLOCK).zip(poses.chunks_mut(BLOCK));
        for (b, ((t, poses), q)) in blocks.zip(q.chunks_mut(BLOCK)).enumerate() {
            let start = first + (b * BLOCK) as u32;
            for (k, t) in t.iter_mut().enumerate() {
                *t = self.time(start + k as u32);
            }
            let mut block = [[T::zero(); BLOCK]; 4];
            self.path.pose_block::<M>(&full_block(t), &mut block);
            for (k, pose) in poses.iter_mut().enumerate() {
                *pose = lane(&block, k);
            }
            self.robot
                .inverse_block::<M>(&block, q)
                .map_err(|(k, e)| (start + k as u32, e))?;
        }
        Ok(())
    }

    /// That the stream has setpoints `first .. first + n`
    /// ([`Error::OutOfRange`] on `first` otherwise).
    fn check_range(&self, first: u32, n: usize) -> Result<(), (u32, Error)> {
        if first as usize + n > self.count as usize {
            let why = "is past the end: the stream has fewer setpoints";
            return Err((first, Error::out_of_range("first", why)));
        }
        Ok(())
    }

    /// Full-state setpoints `first, first + 1, ..` into `out`, as many as
    /// it is long: the values of the iterator ([`setpoint_at`]), bit for
    /// bit, and faster: the arm angles, velocities and accelerations of a
    /// block of [`BLOCK`] setpoints at a time ([`Trajectory::state_block`]
    /// and the joint states side by side, each SIMD lane another
    /// setpoint).
    ///
    /// On error returns the index of the first setpoint that fails and
    /// why; the entries before it are filled. Asking past the end of the
    /// stream is [`Error::OutOfRange`] on `first`.
    #[inline(always)]
    pub fn setpoints_into(&self, first: u32, out: &mut [Setpoint<T>]) -> Result<(), (u32, Error)> {
        self.check_range(first, out.len())?;
        for (b, out) in out.chunks_mut(BLOCK).enumerate() {
            let start = first + (b * BLOCK) as u32;
            let mut t = [T::zero(); BLOCK];
            for (k, (t, out)) in t.iter_mut().zip(out.iter_mut()).enumerate() {
                *t = self.time(start + k as u32);
                out.t = *t;
            }
            let [x, xd, xdd] = &self.path.state_block(&full_block(&t[..out.len()]));
            for (k, out) in out.iter_mut().enumerate() {
                out.cartesian = CartesianState {
                    pose: lane(x, k),
                    velocity: lane(xd, k),
                    acceleration: lane(xdd, k),
                };
            }
            let mut joints = [JointState::default(); BLOCK];
            let solved = self
                .robot
                .joint_state_block(x, xd, xdd, &mut joints[..out.len()]);
            for (out, joints) in out.iter_mut().zip(&joints) {
                out.joints = *joints;
            }
            solved.map_err(|(k, e)| (start + k as u32, e))?;
        }
        Ok(())
    }
}

impl<T: Real, P: Trajectory<T>> Iterator for Setpoints<'_, T, P> {
    type Item = Result<Setpoint<T>, Error>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.next >= self.count {
            return None;
        }
        let t = self.time(self.next);
        let out = setpoint_at(self.robot, self.path, t);
        self.next = if out.is_ok() {
            self.next + 1
        } else {
            self.count
        };
        Some(out)
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        let n = (self.count - self.next) as usize;
        (n, Some(n))
    }
}

impl<T: Real, P: Trajectory<T>> ExactSizeIterator for Setpoints<'_, T, P> {}
