//! The profiling run (`-append profile`, for `profile.sh`): each setpoint
//! operation once at a few setpoints of each stream, each between the
//! trace marks, instead of measuring. It is the same binary as the
//! measuring run, so the code traced is the code measured.

use core::hint::black_box;

use crate::harness::{traced, Meter, Out};
use crate::kernels::{cartesian_once, full_once, inverse_once, positions_once, Error, Real, Robot};
use crate::plan::{plan_fixed, plan_turning, stream, TURN};
use crate::scalar::F32;

/// Profiles f32, f32 with the FPU's square root (`f32hw`), then f64; with a meter each call is also timed with
/// SysTick (`-append "profile timed"`). Returns whether all went well.
pub fn all(out: &mut Out, timed: Option<Meter<'_>>) -> bool {
    run::<f32>(out, timed, "f32").is_ok()
        && run::<F32>(out, timed, "f32hw").is_ok()
        && run::<f64>(out, timed, "f64").is_ok()
}

fn run<T: Real>(out: &mut Out, timed: Option<Meter<'_>>, tag: &str) -> Result<(), Error> {
    let robot = Robot::<T>::default();
    if tag == "f32hw" {
        traced(out, timed, format_args!("{tag} constrained plan"), || {
            black_box(crate::plan::plan_constrained(black_box(&robot)))
        })?;
    }
    let fixed = plan_fixed(&robot)?;
    let turning = plan_turning(&robot, TURN)?;
    for (name, plan) in [("fixed", &fixed), ("turning", &turning)] {
        let sp = stream(&robot, plan)?;
        let n = sp.count_total();
        for i in [n / 2, n / 5, (4 * n) / 5] {
            let t = sp.time(i);
            let pose = plan.pose(t);
            traced(
                out,
                timed,
                format_args!("{tag} positions/{name} setpoint {i}"),
                || black_box(positions_once(black_box(&sp), black_box(i))),
            )?;
            traced(
                out,
                timed,
                format_args!("{tag} gate_state/{name} setpoint {i}"),
                || black_box(cartesian_once(black_box(plan), black_box(t))),
            );
            traced(
                out,
                timed,
                format_args!("{tag} inverse/{name} setpoint {i}"),
                || black_box(inverse_once(black_box(&robot), black_box(&pose))),
            )?;
            traced(
                out,
                timed,
                format_args!("{tag} full/{name} setpoint {i}"),
                || black_box(full_once(black_box(&sp), black_box(i))),
            )?;
        }
    }
    Ok(())
}
