//! The float functions the planner leans on (`add`, `div`, `sqrt`, `sin`,
//! `sin_cos`, `atan2`, from libm through `Real`), and the FPU's own
//! square root for comparison (`sqrt_vsqrt`): mean over `N` different
//! arguments, less the cost of the bare loop.

use core::fmt;
use core::hint::black_box;

use crate::harness::{Meter, Out};
use crate::kernels::Real;

/// Arguments per function.
const N: usize = 256;

/// Mean of each libm function in scalar type `T` (`tag`). Out of line,
/// like the other timed loops (see the module `measure`).
#[inline(never)]
pub fn libm<T: Real>(tag: &str, m: Meter<'_>, out: &mut Out) -> fmt::Result {
    let arg = |k: usize| -> T { nalgebra::convert(0.05 + 0.011 * k as f64) };
    let args: [T; N] = core::array::from_fn(arg);
    let args = black_box(args);
    let time = |f: &dyn Fn(T, T) -> T| {
        m.ticks(|| {
            for k in 0..N {
                black_box(f(black_box(args[k]), black_box(args[N - 1 - k])));
            }
        })
        .0
    };
    let base = time(&|x, _| x);
    type Named<'a, T> = (&'a str, &'a dyn Fn(T, T) -> T);
    let ops: [Named<'_, T>; 6] = [
        ("add", &|x, y| x + y),
        ("div", &|x, y| x / y),
        ("sqrt", &|x, _| x.sqrt()),
        ("sin", &|x, _| x.sin()),
        ("sin_cos", &|x, _| {
            let (s, c) = x.sin_cos();
            s + c
        }),
        ("atan2", &|x, y| x.atan2(y)),
    ];
    for (name, f) in ops {
        let ticks = time(f).saturating_sub(base);
        m.count(out, tag, &name, ticks, N as u64)?;
    }
    Ok(())
}

/// `vsqrt.f32` (one instruction, 14 cycles on a Cortex-M4F), against
/// libm's `sqrtf`, which is integer code: what rrss-core would save by
/// using it.
pub fn vsqrt(m: Meter<'_>, out: &mut Out) -> fmt::Result {
    let args: [f32; N] = black_box(core::array::from_fn(|k| 0.05 + 0.011 * k as f32));
    let time = |f: &dyn Fn(f32) -> f32| {
        m.ticks(|| {
            for a in &args {
                black_box(f(black_box(*a)));
            }
        })
        .0
    };
    let base = time(&|x| x);
    let ticks = time(&hw_sqrt).saturating_sub(base);
    m.count(out, "f32", &"sqrt_vsqrt", ticks, N as u64)
}

/// The FPU's square root, through inline assembly.
#[allow(unsafe_code)]
fn hw_sqrt(x: f32) -> f32 {
    let (r, bits): (f32, u32);
    // SAFETY: a register-only FPU instruction; the eabihf target has the FPU.
    // (Through core registers and a saved s0: on stable Rust the `sreg`
    // operand class asks for the `vfp2` target feature, which this target
    // does not report.)
    unsafe {
        core::arch::asm!(
            "vpush {{s0}}",
            "vmov s0, {x}",
            "vsqrt.f32 s0, s0",
            "vmov {r}, s0",
            "vpop {{s0}}",
            x = in(reg) x.to_bits(),
            r = lateout(reg) bits,
            options(pure, nomem),
        )
    };
    r = f32::from_bits(bits);
    r
}
