//! Marks for `profile.sh`'s instruction trace.
//!
//! `profile.sh` runs the firmware under `qemu-system-arm -singlestep -d
//! exec,nochain` and counts the instructions executed between a call of
//! `mark_begin` and the next call of `mark_end`, which it finds by their
//! symbol names (so keep both names, and keep them out of line).

use core::fmt::{Arguments, Write};
use core::hint::black_box;

use super::{Meter, Out};

/// Brackets one operation of the profiling run in its trace.
#[inline(never)]
fn mark_begin() {
    cortex_m::asm::nop();
}

#[inline(never)]
fn mark_end() {
    cortex_m::asm::nop();
    cortex_m::asm::nop();
}

/// Runs `f` once between the marks and names it on stdout (`traced`
/// lines: the names come out in the order of the bracketed runs in the
/// trace). With a meter, then times it with SysTick as the measuring run
/// does, for comparison (`count systick` lines).
pub fn traced<R>(
    out: &mut Out,
    timed: Option<Meter<'_>>,
    name: Arguments<'_>,
    f: impl Fn() -> R,
) -> R {
    let _ = writeln!(out, "traced {}", name);
    mark_begin();
    let r = f();
    mark_end();
    let Some(m) = timed else {
        return r;
    };
    const REPS: u64 = 64;
    let (ticks, ()) = m.ticks(|| {
        for _ in 0..REPS {
            black_box(f());
        }
    });
    let _ = m.count(out, "systick", &name, ticks, REPS);
    r
}
