//! The motion-law part of a setpoint alone: `gate_pose` (the pose) and
//! `gate_state` (pose, velocity and acceleration), mean over a stream.

use core::fmt;
use core::hint::black_box;

use super::Subject;
use crate::harness::{Meter, Out};
use crate::kernels::{cartesian_once, pose_once, Real};

/// Mean of each over the stream. Out of line, like the other timed
/// loops (see the module `measure`).
#[inline(never)]
pub fn time<T: Real>(m: Meter<'_>, out: &mut Out, s: &Subject<'_, T>) -> fmt::Result {
    let (plan, sp) = (s.plan, &s.sp);
    let n = sp.count_total();
    let (ticks, ()) = m.ticks(|| {
        for i in 0..n {
            black_box(pose_once(black_box(plan), sp.time(i)));
        }
    });
    s.count(m, out, "gate_pose", ticks)?;
    let (ticks, ()) = m.ticks(|| {
        for i in 0..n {
            black_box(cartesian_once(black_box(plan), sp.time(i)));
        }
    });
    s.count(m, out, "gate_state", ticks)
}
