//! The fixed-period setpoint stream for the drives (paper section 5).
//!
//! [`Setpoints`] samples a [`Trajectory`] at `t_i = i dt` in three ways,
//! which give the same values bit for bit (`tests/blocks.rs`):
//!
//! * as an iterator of full-state [`Setpoint`]s;
//! * one setpoint by its index, [`Setpoints::at`]: the full state
//!   ([`Setpoint`]) or the positions only ([`Positions`]: pose and arm
//!   angles, what a servo interrupt asks for, at a quarter of the cost);
//! * many setpoints into the caller's slices, [`Setpoints::fill`] with
//!   [`Columns`] (positions only or full state): [`BLOCK`] setpoints at a
//!   time, each SIMD lane another setpoint; for tables and arrays.

use super::Trajectory;
use crate::lanes::{full_block, lane, MulAdd, BLOCK};
use crate::plan::CartesianState;
use crate::real::{c, positive, Real};
use crate::robot::{JointState, Robot, Torques};
use crate::Error;
use nalgebra::Vector4;

/// One full-state setpoint for the drives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Setpoint<T> {
    /// Time (s).
    pub t: T,
    /// End-effector pose, velocity and acceleration (m, rad and their
    /// time derivatives).
    pub cartesian: CartesianState<T>,
    /// Arm angles, angular velocities and accelerations (rad, rad/s,
    /// rad/s^2).
    pub joints: JointState<T>,
    /// Arm and motor torques (N m) and motor speeds (rad/s): the torque
    /// feedforward of the drives ([`Robot::inverse_dynamics`]).
    pub torques: Torques<T>,
}

/// All zero (a buffer's initial value).
impl<T: Real> Default for Setpoint<T> {
    fn default() -> Self {
        Setpoint {
            t: T::zero(),
            cartesian: CartesianState::default(),
            joints: JointState::default(),
            torques: Torques::default(),
        }
    }
}

/// One positions-only setpoint: the pose and the arm angles, without
/// rates (the motion laws' positions and the inverse kinematics alone).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Positions<T> {
    /// Time (s).
    pub t: T,
    /// End-effector pose (x, y, z, theta) (m, rad).
    pub pose: Vector4<T>,
    /// Arm angles (rad).
    pub q: Vector4<T>,
}

/// All zero (a buffer's initial value).
impl<T: Real> Default for Positions<T> {
    fn default() -> Self {
        Positions {
            t: T::zero(),
            pose: Vector4::zeros(),
            q: Vector4::zeros(),
        }
    }
}

mod sealed {
    use crate::real::Real;
    use crate::robot::Robot;
    use crate::stream::Trajectory;
    use crate::Error;

    /// How a kind of setpoint is computed from a trajectory at one time.
    pub trait Eval<T: Real>: Sized {
        /// The setpoint of `path` at time `t` (s).
        fn eval<P: Trajectory<T>>(robot: &Robot<T>, path: &P, t: T) -> Result<Self, Error>;
    }
}

/// What [`Setpoints::at`] computes: [`Setpoint`] (the full state) or
/// [`Positions`] (positions only). Implemented by these two alone.
pub trait SetpointKind<T: Real>: sealed::Eval<T> {}

impl<T: Real> SetpointKind<T> for Setpoint<T> {}
impl<T: Real> SetpointKind<T> for Positions<T> {}

impl<T: Real> sealed::Eval<T> for Setpoint<T> {
    #[inline]
    fn eval<P: Trajectory<T>>(robot: &Robot<T>, path: &P, t: T) -> Result<Self, Error> {
        let cartesian = path.state(t);
        let (joints, torques) = robot.joint_state_and_torques(
            &cartesian.pose,
            &cartesian.velocity,
            &cartesian.acceleration,
        )?;
        Ok(Setpoint {
            t,
            cartesian,
            joints,
            torques,
        })
    }
}

impl<T: Real> sealed::Eval<T> for Positions<T> {
    #[inline]
    fn eval<P: Trajectory<T>>(robot: &Robot<T>, path: &P, t: T) -> Result<Self, Error> {
        let pose = path.pose(t);
        Ok(Positions {
            t,
            pose,
            q: robot.inverse_inlined(&pose)?,
        })
    }
}

/// Where [`Setpoints::fill`] writes: one slice per quantity (a column of
/// a table, a numpy array), setpoint `first + k` at index `k` of each.
/// The length of `t` is the number of setpoints filled; every other slice
/// must be at least as long (entries past it are left alone).
#[derive(Debug)]
pub enum Columns<'a, T> {
    /// Positions only: the values of [`Positions`].
    Positions {
        /// Times (s).
        t: &'a mut [T],
        /// Poses (x, y, z, theta) (m, rad).
        pose: &'a mut [Vector4<T>],
        /// Arm angles (rad).
        q: &'a mut [Vector4<T>],
    },
    /// The full state: the values of [`Setpoint`].
    Full {
        /// Times (s).
        t: &'a mut [T],
        /// Poses (x, y, z, theta) (m, rad).
        pose: &'a mut [Vector4<T>],
        /// Pose velocities (m/s, rad/s).
        velocity: &'a mut [Vector4<T>],
        /// Pose accelerations (m/s^2, rad/s^2).
        acceleration: &'a mut [Vector4<T>],
        /// Arm angles (rad).
        q: &'a mut [Vector4<T>],
        /// Arm angular velocities (rad/s).
        qd: &'a mut [Vector4<T>],
        /// Arm angular accelerations (rad/s^2).
        qdd: &'a mut [Vector4<T>],
        /// Motor torques (N m), if wanted: [`Torques::motor`].
        motor_torque: Option<&'a mut [Vector4<T>]>,
        /// Arm torques (N m), if wanted: [`Torques::arm`].
        arm_torque: Option<&'a mut [Vector4<T>]>,
    },
}

/// A setpoint that fails: [`Setpoints::first_failure`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Failure<T> {
    /// Index of the setpoint in its stream.
    pub index: u32,
    /// Its time (s).
    pub t: T,
    /// The trajectory's pose there (x, y, z, theta) (m, rad).
    pub pose: Vector4<T>,
    /// Why the robot cannot follow it.
    pub error: Error,
}

/// The setpoints of a trajectory at a fixed period.
///
/// Setpoint `i` is at `t_i = i dt` (computed in the scalar type,
/// [`Setpoints::time`]) for `i = 0 ..= n`, with `n` the first index whose
/// time is at or after the trajectory's end `T`: `ceil(T / dt)`, or one
/// more where `dt ceil(T / dt)` rounds below `T`. So the last setpoint is
/// exactly on the final pose at rest.
/// As an iterator it yields every full-state [`Setpoint`] in turn and
/// stops after the first error.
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

/// Most setpoints one stream may have in the scalar type `T`: 2^30
/// ([`MAX_SETPOINTS`]) in f64, 2^22 in f32, where the times `i dt` of
/// more setpoints would no longer increase from one to the next (the
/// integer `i` and the step `dt` would fall below the resolution of the
/// time, `epsilon` times it).
pub fn max_setpoints<T: Real>() -> u32 {
    // 2^k with 2^k epsilon <= 1/2.
    let mut n = MAX_SETPOINTS;
    while n > 1 && c::<T>(f64::from(n)) * T::default_epsilon() > c(0.5) {
        n /= 2;
    }
    n
}

impl<'a, T: Real, P: Trajectory<T>> Setpoints<'a, T, P> {
    /// A stream of `path` at period `dt` (s, > 0), of at most
    /// [`max_setpoints`] setpoints.
    pub fn new(robot: &'a Robot<T>, path: &'a P, dt: T) -> Result<Self, Error> {
        let dt = positive(dt, "dt")?;
        let duration = path.duration();
        let intervals = (duration / dt).ceil();
        let intervals = nalgebra::try_convert::<T, f64>(intervals).unwrap_or(f64::INFINITY);
        let most = max_setpoints::<T>();
        let too_many = || {
            Error::out_of_range(
                "dt",
                "is too small for the duration: more than 2^30 setpoints (2^22 in f32)",
            )
        };
        if !(intervals < f64::from(most - 1)) {
            return Err(too_many());
        }
        // The first time at or after the end: `ceil(T / dt)` rounded in
        // the scalar type may be one interval short (`dt ceil(T / dt)`
        // below T) or, where T / dt rounds up past an integer, one too
        // many. Below `max_setpoints` dt exceeds the resolution of the
        // times, so a step or two settles it.
        let mut last = intervals as u32;
        for _ in 0..2 {
            if last > 0 && time(dt, last - 1) >= duration {
                last -= 1;
            } else if time(dt, last) < duration {
                last += 1;
            }
        }
        Ok(Setpoints {
            robot,
            path,
            dt,
            next: 0,
            count: last + 1,
        })
    }

    /// The robot the setpoints are solved for.
    pub fn robot(&self) -> &'a Robot<T> {
        self.robot
    }

    /// The trajectory sampled.
    pub fn path(&self) -> &'a P {
        self.path
    }

    /// Number of setpoints the stream has in all.
    pub fn count_total(&self) -> u32 {
        self.count
    }

    /// Time (s) of setpoint `i`: `i dt`.
    #[inline]
    pub fn time(&self, i: u32) -> T {
        time(self.dt, i)
    }

    /// Setpoint `i`, at `t_i = i dt`, as [`Setpoint`] (the full state, the
    /// iterator's item) or [`Positions`] (pose and arm angles only):
    ///
    /// ```
    /// # use rrss_core::{GateLegs, GateMove, GatePlan, GateSpec, Law, Robot, Setpoints};
    /// use rrss_core::stream::{Positions, Setpoint};
    /// # let robot = Robot::<f32>::default();
    /// # let gate = GateMove::standard(robot.limits().work_plane_z);
    /// # let legs = GateLegs::plan(&gate, &GateSpec::uniform(Law::corrected345(), 25.0))?;
    /// # let plan = GatePlan::new(legs, 0.73)?;
    /// let stream = Setpoints::new(&robot, &plan, 0.25e-3)?;
    /// let p: Positions<f32> = stream.at(42)?; // t, pose, q
    /// let s: Setpoint<f32> = stream.at(42)?; // t, pose, q and their rates
    /// assert_eq!((p.pose, p.q), (s.cartesian.pose, s.joints.q));
    /// # Ok::<(), rrss_core::Error>(())
    /// ```
    ///
    /// Any `i` is allowed: past the end the trajectory rests at its end.
    /// Errors name the chain that cannot reach the pose (and, for the full
    /// state, a parallel singularity).
    #[inline]
    pub fn at<S: SetpointKind<T>>(&self, i: u32) -> Result<S, Error> {
        S::eval(self.robot, self.path, self.time(i))
    }

    /// Setpoints `first, first + 1, ..` into the slices of `out`, as many
    /// as its `t` is long: the values of [`Setpoints::at`], bit for bit
    /// (with [`crate::lanes::Separate`]), and faster: a block of [`BLOCK`]
    /// setpoints at a time, each SIMD lane another setpoint, the poses
    /// handed from [`Trajectory::pose_block`] or
    /// [`Trajectory::state_block`] to the block solvers of the inverse
    /// kinematics in the layout they are computed in.
    ///
    /// `arithmetic` rounds the multiply-adds of a positions-only fill's
    /// inverse kinematics (eq. 4 and the polynomials of its `atan2` and
    /// `sin_cos`): [`crate::lanes::Separate`], as written, for the bits of
    /// [`Setpoints::at`]; [`crate::lanes::Fused`] in code compiled for a
    /// CPU with fused multiply-add (the Python module's AVX2 and AVX-512
    /// paths), about a sixth faster and within a few ulp of them (an arm
    /// angle within rounding of a reach or joint limit may then pass in
    /// one and fail in the other). A full-state fill is always as written.
    ///
    /// On error returns the index of the first setpoint that fails and
    /// why; the entries before it are filled. Asking past the end of the
    /// stream is [`Error::OutOfRange`] on `first`; a slice shorter than
    /// `t` is [`Error::BufferTooSmall`] at `first`.
    ///
    /// ```
    /// # use rrss_core::{GateLegs, GateMove, GatePlan, GateSpec, Law, Robot, Setpoints};
    /// use nalgebra::Vector4;
    /// use rrss_core::lanes::Separate;
    /// use rrss_core::stream::{Columns, Positions};
    /// # let robot = Robot::<f64>::default();
    /// # let gate = GateMove::standard(robot.limits().work_plane_z);
    /// # let legs = GateLegs::plan(&gate, &GateSpec::uniform(Law::corrected345(), 25.0))?;
    /// # let plan = GatePlan::new(legs, 0.73)?;
    /// let stream = Setpoints::new(&robot, &plan, 1e-4)?;
    /// let n = stream.count_total() as usize;
    /// let (mut t, mut pose, mut q) = (vec![0.0; n], vec![Vector4::zeros(); n], vec![Vector4::zeros(); n]);
    /// let out = Columns::Positions { t: &mut t, pose: &mut pose, q: &mut q };
    /// stream.fill(0, out, Separate).map_err(|(_, e)| e)?;
    /// let p: Positions<f64> = stream.at(100)?;
    /// assert_eq!((t[100], pose[100], q[100]), (p.t, p.pose, p.q));
    /// # Ok::<(), rrss_core::Error>(())
    /// ```
    #[inline(always)]
    pub fn fill<M: MulAdd>(
        &self,
        first: u32,
        out: Columns<'_, T>,
        arithmetic: M,
    ) -> Result<(), (u32, Error)> {
        let _ = arithmetic;
        match out {
            Columns::Positions { t, pose, q } => self.fill_positions::<M>(first, t, pose, q),
            Columns::Full {
                t,
                pose,
                velocity,
                acceleration,
                q,
                qd,
                qdd,
                motor_torque,
                arm_torque,
            } => self.fill_full(
                first,
                t,
                [pose, velocity, acceleration],
                [q, qd, qdd],
                [motor_torque, arm_torque],
            ),
        }
    }

    /// [`Setpoints::fill`] of positions only.
    #[inline(always)]
    fn fill_positions<M: MulAdd>(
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
            self.path.pose_block(&full_block(t), &mut block);
            for (k, pose) in poses.iter_mut().enumerate() {
                *pose = lane(&block, k);
            }
            self.robot
                .inverse_block::<M>(&block, q)
                .map_err(|(k, e)| (start + k as u32, e))?;
        }
        Ok(())
    }

    /// [`Setpoints::fill`] of the full state: the Cartesian columns (pose,
    /// velocity, acceleration), the arm columns (angle, angular velocity
    /// and acceleration) and, if given, the motor and arm torques.
    #[inline(always)]
    fn fill_full(
        &self,
        first: u32,
        t: &mut [T],
        cartesian: [&mut [Vector4<T>]; 3],
        arms: [&mut [Vector4<T>]; 3],
        mut torque_columns: [Option<&mut [Vector4<T>]>; 2],
    ) -> Result<(), (u32, Error)> {
        let n = t.len();
        self.check_range(first, n)?;
        let short = |c: &[Vector4<T>]| c.len() < n;
        if cartesian.iter().chain(&arms).any(|c| short(c))
            || torque_columns.iter().flatten().any(|c| short(c))
        {
            return Err((first, Error::BufferTooSmall { needed: n }));
        }
        let with_torques = torque_columns.iter().any(Option::is_some);
        let [pose, velocity, acceleration] = cartesian;
        let [q, qd, qdd] = arms;
        for (b, t) in t.chunks_mut(BLOCK).enumerate() {
            let (lo, m) = (b * BLOCK, t.len());
            let start = first + lo as u32;
            for (k, t) in t.iter_mut().enumerate() {
                *t = self.time(start + k as u32);
            }
            let [x, xd, xdd] = &self.path.state_block(&full_block(t));
            let columns = [&mut *pose, &mut *velocity, &mut *acceleration];
            for (column, block) in columns.into_iter().zip([x, xd, xdd]) {
                for (k, v) in column[lo..lo + m].iter_mut().enumerate() {
                    *v = lane(block, k);
                }
            }
            let mut joints = [JointState::default(); BLOCK];
            let mut torques = [Torques::default(); BLOCK];
            let wanted = with_torques.then_some(&mut torques[..m]);
            let solved = self
                .robot
                .joint_state_block(x, xd, xdd, &mut joints[..m], wanted);
            for (k, j) in joints[..m].iter().enumerate() {
                (q[lo + k], qd[lo + k], qdd[lo + k]) = (j.q, j.qd, j.qdd);
            }
            for (column, pick) in torque_columns.iter_mut().zip([
                (|t: &Torques<T>| t.motor) as fn(&Torques<T>) -> Vector4<T>,
                |t: &Torques<T>| t.arm,
            ]) {
                if let Some(column) = column {
                    for (k, tau) in torques[..m].iter().enumerate() {
                        column[lo + k] = pick(tau);
                    }
                }
            }
            solved.map_err(|(k, e)| (start + k as u32, e))?;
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

    /// The first setpoint of the stream that the robot cannot follow (the
    /// iterator's error: out of reach, a joint limit, a serial or a
    /// parallel singularity), with its time and pose; `None` when every
    /// setpoint is inside the workspace. What to report when a path
    /// leaves the workspace between the samples a plan was checked at.
    pub fn first_failure(&self) -> Option<Failure<T>> {
        (0..self.count).find_map(|i| {
            let error = self.at::<Setpoint<T>>(i).err()?;
            let t = self.time(i);
            Some(Failure {
                index: i,
                t,
                pose: self.path.pose(t),
                error,
            })
        })
    }
}

/// The time of setpoint `i` of a stream of period `dt` (s): `i dt`.
#[inline(always)]
fn time<T: Real>(dt: T, i: u32) -> T {
    dt * c(i as f64)
}

impl<T: Real, P: Trajectory<T>> Iterator for Setpoints<'_, T, P> {
    type Item = Result<Setpoint<T>, Error>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.next >= self.count {
            return None;
        }
        let out = self.at(self.next);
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
