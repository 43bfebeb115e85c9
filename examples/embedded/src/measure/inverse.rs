//! The inverse kinematics of the four chains alone (`inverse`), mean
//! over the poses of a stream.

use core::hint::black_box;

use super::Subject;
use crate::harness::{Meter, Out};
use crate::kernels::{inverse_once, Error, Real, Vector4};
use crate::plan::ReportError;

/// Poses computed ahead of one timed batch (as many as fit on the stack
/// comfortably).
const BATCH: usize = 64;

pub fn time<T: Real>(m: Meter<'_>, out: &mut Out, s: &Subject<'_, T>) -> Result<(), ReportError> {
    let (robot, plan, sp) = (s.robot, s.plan, &s.sp);
    let n = sp.count_total();
    let mut ik_ticks = 0;
    let mut i0 = 0;
    while i0 < n {
        let mut poses = [Vector4::<T>::zeros(); BATCH];
        let len = (n - i0).min(BATCH as u32) as usize;
        for (k, p) in poses[..len].iter_mut().enumerate() {
            *p = plan.pose(sp.time(i0 + k as u32));
        }
        let (ticks, r) = m.ticks(|| {
            for p in &poses[..len] {
                black_box(inverse_once(black_box(robot), black_box(p))?);
            }
            Ok::<(), Error>(())
        });
        r?;
        ik_ticks += ticks;
        i0 += len as u32;
    }
    s.count(m, out, "inverse", ik_ticks)?;
    Ok(())
}
