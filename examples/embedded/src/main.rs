//! rrss-core on a Cortex-M4F: plans the standard move in f32 and f64,
//! streams its setpoints, and reports them and what they cost.
//!
//! Run under QEMU (`cargo run --release` here, see `.cargo/config.toml`;
//! `scripts/embedded.sh` runs it and checks it against the host):
//!
//! ```text
//! qemu-system-arm -machine mps2-an386 -cpu cortex-m4 -nographic \
//!     -semihosting-config enable=on,target=native -icount shift=0 \
//!     -kernel target/thumbv7em-none-eabihf/release/rrss-embedded
//! ```
//!
//! Everything is printed over semihosting; the program exits through
//! semihosting with status 0, or 1 after an error or a panic.
//!
//! With `-append profile` (the semihosting command line) it instead calls
//! each setpoint operation once at a few setpoints, between `mark_begin`
//! and `mark_end`, for `profile.sh`'s instruction trace; with
//! `-append "profile timed"` it also times those calls with SysTick.
//!
//! # Instruction counting
//!
//! Under `-icount shift=0` QEMU's virtual clock advances exactly 1 ns per
//! executed guest instruction. The SysTick timer of mps2-an386, clocked
//! from the 25 MHz system clock, counts that virtual time, so one tick is
//! 40 instructions. The firmware does not take this on trust: it times
//! two runs of its own `subs; bne` loop (`spin`), whose lengths in
//! instructions are known exactly, and converts ticks with the ratio it
//! finds (`calibration` line). Operations shorter than a few ticks are
//! timed in a loop over the whole stream and divided, so their mean is
//! exact to well below one instruction; the slowest single call is found
//! by timing each setpoint 16 times in a row (resolution 2.5
//! instructions). SysTick runs without interrupts and is restarted for
//! each measurement, so nothing else executes while one is taken.
#![no_std]
#![no_main]

mod plan;

use core::fmt::{self, LowerExp, Write};
use core::hint::black_box;
use core::sync::atomic::{AtomicBool, Ordering};

use cortex_m::peripheral::syst::SystClkSource;
use cortex_m::peripheral::SYST;
use cortex_m_rt::entry;
use cortex_m_semihosting::{debug, hio};
use nalgebra::Vector4;
use plan::{plan_constrained, plan_fixed, plan_turning, report, stream, ReportError, TURN};
use rrss_core::{CartesianState, GatePlan, Positions, Real, Robot, Setpoint};

// ---------------------------------------------------------------- output

/// Semihosting stdout with a line buffer: one host call per line instead
/// of one per formatted fragment.
struct Out {
    host: Option<hio::HostStream>,
    buf: [u8; 512],
    len: usize,
}

impl Out {
    fn new() -> Self {
        Out {
            host: hio::hstdout().ok(),
            buf: [0; 512],
            len: 0,
        }
    }

    fn flush(&mut self) {
        if let Some(h) = self.host.as_mut() {
            let _ = h.write_all(&self.buf[..self.len]);
        }
        self.len = 0;
    }
}

impl Write for Out {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        for &b in s.as_bytes() {
            if self.len == self.buf.len() {
                self.flush();
            }
            self.buf[self.len] = b;
            self.len += 1;
            if b == b'\n' {
                self.flush();
            }
        }
        Ok(())
    }
}

// ----------------------------------------------------------------- clock

/// SysTick reload: the full 24-bit range. Every measurement restarts the
/// counter, so one may last up to 2^24 ticks (671 million instructions at
/// 40 instructions per tick); the longest here is under 2 million ticks.
const RELOAD: u32 = 0x00FF_FFFF;
/// COUNTFLAG of SYST_CSR: the counter reached 0 since the last read.
const COUNTFLAG: u32 = 1 << 16;

/// Set when a measurement outlasted the 24-bit counter (it is then
/// wrong, and the run fails).
static OVERRUN: AtomicBool = AtomicBool::new(false);

/// SysTick as a stopwatch: no interrupt, no wrap. Each measurement
/// reloads the down-counter, reads it before and after, and checks with
/// COUNTFLAG that it did not pass zero in between.
struct Clock {
    _syst: SYST,
}

impl Clock {
    fn new(mut syst: SYST) -> Self {
        syst.disable_counter();
        syst.disable_interrupt();
        syst.set_clock_source(SystClkSource::Core);
        syst.set_reload(RELOAD);
        syst.clear_current();
        syst.enable_counter();
        Clock { _syst: syst }
    }

    #[inline(always)]
    fn csr() -> u32 {
        // SAFETY: a read of SYST_CSR; `Clock` owns the SysTick. Reading
        // clears COUNTFLAG, which only this type looks at.
        unsafe { (*SYST::PTR).csr.read() }
    }

    /// Ticks taken by `f`.
    #[inline(always)]
    fn ticks<R>(&self, f: impl FnOnce() -> R) -> (u64, R) {
        // SAFETY: a write to SYST_CVR, which reloads the counter (any
        // value written clears it and COUNTFLAG).
        unsafe { (*SYST::PTR).cvr.write(0) };
        // The counter reads 0 until its next tick loads RELOAD.
        while SYST::get_current() == 0 {}
        let _ = Self::csr();
        let t0 = SYST::get_current();
        let r = f();
        let t1 = SYST::get_current();
        if Self::csr() & COUNTFLAG != 0 {
            OVERRUN.store(true, Ordering::Relaxed);
        }
        (u64::from(t0.wrapping_sub(t1) & RELOAD), r)
    }
}

/// Conversion from ticks to instructions, measured at start-up.
#[derive(Clone, Copy)]
struct Calibration {
    /// Instructions per tick, times 1000 (rounded).
    milli_instr_per_tick: u64,
}

/// A loop of exactly `2 * n` instructions (`n >= 1`): `n` turns of
/// `subs; bne`. Written out here so that its length does not depend on
/// any library's code generation.
#[inline(always)]
fn spin(n: u32) {
    // SAFETY: only counts a register down to zero.
    unsafe {
        core::arch::asm!(
            "2:",
            "subs {0}, #1",
            "bne 2b",
            inout(reg) n => _,
            options(nomem, nostack),
        );
    }
}

/// Times two loops of known length; their difference cancels the clock
/// reads and everything else around the loops.
fn calibrate(clock: &Clock, out: &mut Out) -> Calibration {
    const SHORT: u32 = 200_000;
    const LONG: u32 = 2_200_000;
    let (a, ()) = clock.ticks(|| spin(black_box(SHORT)));
    let (b, ()) = clock.ticks(|| spin(black_box(LONG)));
    let (z, ()) = clock.ticks(|| ());
    let instr = 2 * u64::from(LONG - SHORT);
    let ticks = b - a;
    let milli = (instr * 1000 + ticks / 2) / ticks;
    let _ = writeln!(
        out,
        "calibration loop_instructions={} ticks={} milli_instructions_per_tick={} empty_ticks={}",
        instr, ticks, milli, z
    );
    Calibration {
        milli_instr_per_tick: milli,
    }
}

// ----------------------------------------------------------------- stack

/// Bytes painted below the current stack pointer for a setpoint call
/// and for a planning call.
const PAINT_SETPOINT: usize = 8 * 1024;
const PAINT_PLAN: usize = 128 * 1024;
const PAINT: u32 = 0xDEAD_BEEF;

/// Worst-case stack use of `f` in bytes, by stack painting: fill the
/// `depth` bytes below the current stack pointer with a pattern, run `f`,
/// and find the lowest word that changed. Interrupts are masked so that
/// no exception frame lands in the painted area. A result equal to
/// `depth` means the call used at least that much.
#[inline(never)]
fn stack_use(depth: usize, f: impl FnOnce()) -> usize {
    cortex_m::interrupt::free(|_| {
        // The bytes below SP belong to no Rust object; they are the free
        // part of the stack that `f` is about to grow into. The loop is
        // inline code of this function, whose frame is above SP, and it
        // calls nothing, so writing there clobbers no live data.
        let sp = cortex_m::register::msp::read() as usize & !3;
        let bottom = sp - depth;
        let mut a = bottom;
        while a < sp {
            // SAFETY: `a` is word-aligned, inside RAM (the stack starts at
            // the top of 4 MiB of SRAM and the statics use a few bytes at
            // its bottom) and below SP, i.e. in stack memory that no live
            // frame uses; see above.
            unsafe { core::ptr::write_volatile(a as *mut u32, PAINT) };
            a += 4;
        }
        f();
        let mut a = bottom;
        // SAFETY: same region as above, read back after `f` returned.
        while a < sp && unsafe { core::ptr::read_volatile(a as *const u32) } == PAINT {
            a += 4;
        }
        sp - a
    })
}

// ------------------------------------------------------------- measuring

type Stream<'a, T> = rrss_core::Setpoints<'a, T, GatePlan<T>>;

/// One positions-only setpoint, as an application would call it from its
/// servo interrupt (kept out of line so that the measured code is the
/// code such a call gets).
#[inline(never)]
fn positions_once<T: Real>(sp: &Stream<'_, T>, i: u32) -> Result<Positions<T>, rrss_core::Error> {
    sp.at(i)
}

/// One full-state setpoint (pose, velocity, acceleration and the joint
/// angles, velocities and accelerations), setpoint `i` of the stream.
#[inline(never)]
fn full_once<T: Real>(sp: &Stream<'_, T>, i: u32) -> Result<Setpoint<T>, rrss_core::Error> {
    sp.at(i)
}

/// The pose alone at time `t`: the motion-law part of a setpoint.
#[inline(never)]
fn pose_once<T: Real>(plan: &GatePlan<T>, t: T) -> Vector4<T> {
    plan.pose(t)
}

/// The inverse kinematics of the four chains alone, at pose `x`.
#[inline(never)]
fn inverse_once<T: Real>(robot: &Robot<T>, x: &Vector4<T>) -> Result<Vector4<T>, rrss_core::Error> {
    robot.inverse(x)
}

/// Pose, velocity and acceleration at time `t`: the motion-law part of a
/// full setpoint.
#[inline(never)]
fn cartesian_once<T: Real>(plan: &GatePlan<T>, t: T) -> CartesianState<T> {
    plan.state(t)
}

/// Times planning and setpoints in scalar type `T`, measures the stack
/// the setpoint calls need, then prints the plan reports.
fn run<T: Real + LowerExp>(
    tag: &str,
    clock: &Clock,
    cal: Calibration,
    out: &mut Out,
) -> Result<(), ReportError> {
    let robot = Robot::<T>::default();
    writeln!(
        out,
        "sizeof {} robot={} gate_plan={} setpoints={} setpoint={} (bytes)",
        tag,
        core::mem::size_of::<Robot<T>>(),
        core::mem::size_of::<GatePlan<T>>(),
        core::mem::size_of::<Stream<'_, T>>(),
        core::mem::size_of::<Setpoint<T>>()
    )?;

    // Planning: mean over a few repetitions.
    const PLAN_REPS: u64 = 10;
    let (ticks, plan) = clock.ticks(|| {
        let mut p = plan_fixed::<T>(black_box(&robot));
        for _ in 1..PLAN_REPS {
            p = plan_fixed::<T>(black_box(&robot));
        }
        p
    });
    let fixed = plan?;
    count(out, tag, &"plan_fixed", cal, ticks, PLAN_REPS)?;

    const CPLAN_REPS: u64 = 2;
    let (ticks, plan) = clock.ticks(|| {
        let mut p = plan_constrained::<T>(black_box(&robot));
        for _ in 1..CPLAN_REPS {
            p = plan_constrained::<T>(black_box(&robot));
        }
        p
    });
    let constrained = plan?;
    count(out, tag, &"plan_constrained", cal, ticks, CPLAN_REPS)?;

    let turning = plan_turning(&robot, TURN)?;
    for (name, plan) in [
        ("fixed", &fixed),
        ("constrained", &constrained),
        ("turning", &turning),
    ] {
        let sp = stream(&robot, plan)?;
        let n = sp.count_total();
        // The motion-law parts alone.
        let (ticks, ()) = clock.ticks(|| {
            for i in 0..n {
                black_box(pose_once(black_box(plan), sp.time(i)));
            }
        });
        count(out, tag, &Op("gate_pose", name), cal, ticks, u64::from(n))?;
        let (ticks, ()) = clock.ticks(|| {
            for i in 0..n {
                black_box(cartesian_once(black_box(plan), sp.time(i)));
            }
        });
        count(out, tag, &Op("gate_state", name), cal, ticks, u64::from(n))?;
        // The inverse kinematics alone, at the poses of the stream
        // (computed beforehand in batches that fit on the stack).
        let mut ik_ticks = 0;
        let mut i0 = 0;
        while i0 < n {
            const BATCH: usize = 64;
            let mut poses = [Vector4::<T>::zeros(); BATCH];
            let m = (n - i0).min(BATCH as u32) as usize;
            for (k, p) in poses[..m].iter_mut().enumerate() {
                *p = plan.pose(sp.time(i0 + k as u32));
            }
            let (ticks, r) = clock.ticks(|| {
                for p in &poses[..m] {
                    black_box(inverse_once(black_box(&robot), black_box(p))?);
                }
                Ok::<(), rrss_core::Error>(())
            });
            r?;
            ik_ticks += ticks;
            i0 += m as u32;
        }
        count(out, tag, &Op("inverse", name), cal, ik_ticks, u64::from(n))?;
        // Whole streams: mean per setpoint.
        let (ticks, r) = clock.ticks(|| {
            for i in 0..n {
                black_box(positions_once(black_box(&sp), i)?);
            }
            Ok::<(), rrss_core::Error>(())
        });
        r?;
        count(
            out,
            tag,
            &Op("setpoint_positions", name),
            cal,
            ticks,
            u64::from(n),
        )?;
        // The iterator, as a firmware would drain it.
        let (ticks, r) = clock.ticks(|| {
            for s in stream(black_box(&robot), black_box(plan))? {
                black_box(s?);
            }
            Ok::<(), rrss_core::Error>(())
        });
        r?;
        count(
            out,
            tag,
            &Op("setpoint_full_iter", name),
            cal,
            ticks,
            u64::from(n),
        )?;
        let (ticks, r) = clock.ticks(|| {
            for i in 0..n {
                black_box(full_once(black_box(&sp), i)?);
            }
            Ok::<(), rrss_core::Error>(())
        });
        r?;
        count(
            out,
            tag,
            &Op("setpoint_full", name),
            cal,
            ticks,
            u64::from(n),
        )?;

        // Slowest single call: each setpoint of the stream repeated
        // WORST_REPS times in a row, so that one tick (40 instructions) is
        // resolved to 40 / WORST_REPS instructions.
        const WORST_REPS: u64 = 16;
        let mut worst = [(0u64, 0u32); 2];
        for i in 0..n {
            let (tp, _) = clock.ticks(|| {
                for _ in 0..WORST_REPS {
                    black_box(positions_once(black_box(&sp), black_box(i)).ok());
                }
            });
            let (tf, _) = clock.ticks(|| {
                for _ in 0..WORST_REPS {
                    black_box(full_once(black_box(&sp), black_box(i)).ok());
                }
            });
            if tp > worst[0].0 {
                worst[0] = (tp, i);
            }
            if tf > worst[1].0 {
                worst[1] = (tf, i);
            }
        }
        // Tenths of an instruction per call.
        let per =
            |ticks: u64| (ticks * cal.milli_instr_per_tick / 100 + WORST_REPS / 2) / WORST_REPS;
        writeln!(
            out,
            "worst {} {} setpoint_positions={}.{} setpoint_full={}.{} (instructions; at setpoints {} and {})",
            tag,
            name,
            per(worst[0].0) / 10,
            per(worst[0].0) % 10,
            per(worst[1].0) / 10,
            per(worst[1].0) % 10,
            worst[0].1,
            worst[1].1
        )?;

        // Stack: the deepest of all setpoint calls of the stream.
        let mut deepest = [0usize; 2];
        for i in 0..n {
            deepest[0] = deepest[0].max(stack_use(PAINT_SETPOINT, || {
                black_box(positions_once(black_box(&sp), i).ok());
            }));
            deepest[1] = deepest[1].max(stack_use(PAINT_SETPOINT, || {
                black_box(full_once(black_box(&sp), black_box(i)).ok());
            }));
        }
        writeln!(
            out,
            "stack {} {} setpoint_positions={} setpoint_full={} (bytes)",
            tag, name, deepest[0], deepest[1]
        )?;
    }
    let plan_stack = [
        stack_use(PAINT_PLAN, || {
            black_box(plan_fixed::<T>(black_box(&robot)).ok());
        }),
        stack_use(PAINT_PLAN, || {
            black_box(plan_constrained::<T>(black_box(&robot)).ok());
        }),
    ];
    writeln!(
        out,
        "stack {} plan plan_fixed={} plan_constrained={} (bytes)",
        tag, plan_stack[0], plan_stack[1]
    )?;

    report(out, tag, "fixed", &robot, &fixed)?;
    report(out, tag, "constrained", &robot, &constrained)?;
    report(out, tag, "turning", &robot, &turning)?;
    Ok(())
}

/// An operation name with the plan it ran on, e.g. `setpoint_full/fixed`.
struct Op<'a>(&'a str, &'a str);

impl fmt::Display for Op<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.0, self.1)
    }
}

/// Mean cost of the float functions the planner leans on, over `N`
/// different arguments, less the cost of the bare loop.
fn primitives<T: Real + LowerExp>(
    tag: &str,
    clock: &Clock,
    cal: Calibration,
    out: &mut Out,
) -> fmt::Result {
    const N: usize = 256;
    let arg = |k: usize| -> T { nalgebra::convert(0.05 + 0.011 * k as f64) };
    let args: [T; N] = core::array::from_fn(arg);
    let args = black_box(args);
    let time = |f: &dyn Fn(T, T) -> T| {
        clock
            .ticks(|| {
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
        count(out, tag, &name, cal, ticks, N as u64)?;
    }
    Ok(())
}

/// The FPU's own square root (`vsqrt.f32`, one instruction, 14 cycles on
/// a Cortex-M4F), for comparison with libm's `sqrtf`, which is integer
/// code: what rrss-core would save by using it.
fn vsqrt(x: f32) -> f32 {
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

fn primitives_hw(clock: &Clock, cal: Calibration, out: &mut Out) -> fmt::Result {
    const N: usize = 256;
    let args: [f32; N] = black_box(core::array::from_fn(|k| 0.05 + 0.011 * k as f32));
    let time = |f: &dyn Fn(f32) -> f32| {
        clock
            .ticks(|| {
                for a in &args {
                    black_box(f(black_box(*a)));
                }
            })
            .0
    };
    let base = time(&|x| x);
    let ticks = time(&vsqrt).saturating_sub(base);
    count(out, "f32", &"sqrt_vsqrt", cal, ticks, N as u64)
}

fn count(
    out: &mut Out,
    tag: &str,
    op: &dyn fmt::Display,
    cal: Calibration,
    ticks: u64,
    reps: u64,
) -> fmt::Result {
    // Mean instructions per call with one decimal: ticks * ipt / reps.
    let tenths = (ticks * cal.milli_instr_per_tick / 100 + reps / 2) / reps;
    writeln!(
        out,
        "count {} {} {}.{} (ticks={} reps={})",
        tag,
        op,
        tenths / 10,
        tenths % 10,
        ticks,
        reps
    )
}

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

/// Runs `f` once between the marks and names it on stdout (the names come
/// out in the order of the bracketed runs in the trace); then times it
/// with SysTick, as the measuring run does, for comparison.
fn traced<R>(
    out: &mut Out,
    timed: Option<(&Clock, Calibration)>,
    name: core::fmt::Arguments<'_>,
    f: impl Fn() -> R,
) -> R {
    let _ = writeln!(out, "traced {}", name);
    mark_begin();
    let r = f();
    mark_end();
    let Some((clock, cal)) = timed else {
        return r;
    };
    const REPS: u64 = 64;
    let (ticks, ()) = clock.ticks(|| {
        for _ in 0..REPS {
            black_box(f());
        }
    });
    let _ = count(out, "systick", &name, cal, ticks, REPS);
    r
}

/// The profiling run: each operation once, at a few setpoints of its
/// stream, each between `mark_begin` and `mark_end`.
fn profile<T: Real>(
    out: &mut Out,
    timed: Option<(&Clock, Calibration)>,
    tag: &str,
) -> Result<(), rrss_core::Error> {
    let robot = Robot::<T>::default();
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

/// The command line QEMU passes with `-append` (semihosting
/// SYS_GET_CMDLINE), or nothing.
fn cmdline(buf: &mut [u8]) -> &[u8] {
    let mut block = [buf.as_mut_ptr() as usize, buf.len()];
    // SAFETY: SYS_GET_CMDLINE writes at most `block[1]` bytes to
    // `block[0]` (our buffer) and stores the length it wrote in `block[1]`.
    let r = unsafe {
        cortex_m_semihosting::syscall1(
            cortex_m_semihosting::nr::GET_CMDLINE,
            block.as_mut_ptr() as usize,
        )
    };
    if r != 0 {
        return &[];
    }
    &buf[..block[1].min(buf.len())]
}

#[entry]
fn main() -> ! {
    let mut out = Out::new();
    // `-append profile`: the profiling run instead of the measuring one
    // (same binary, so the same code is traced as is measured).
    // `-append "profile timed"`: the same, each operation also timed with
    // SysTick (too long a run to trace).
    let mut buf = [0u8; 512];
    let args = cmdline(&mut buf);
    let has = |word: &[u8]| args.split(|&b| b == b' ').any(|w| w == word);
    if has(b"profile") {
        let ok = match cortex_m::Peripherals::take() {
            Some(p) => {
                let clock = Clock::new(p.SYST);
                let timed = if has(b"timed") {
                    Some((&clock, calibrate(&clock, &mut out)))
                } else {
                    None
                };
                profile::<f32>(&mut out, timed, "f32").is_ok()
                    && profile::<f64>(&mut out, timed, "f64").is_ok()
            }
            None => false,
        };
        debug::exit(if ok {
            debug::EXIT_SUCCESS
        } else {
            debug::EXIT_FAILURE
        });
    }
    let _ = writeln!(
        out,
        "rrss-embedded 1 (thumbv7em-none-eabihf, QEMU mps2-an386)"
    );
    let status = match cortex_m::Peripherals::take() {
        Some(p) => {
            let mut ok = true;
            let clock = Clock::new(p.SYST);
            let cal = calibrate(&clock, &mut out);
            for r in [
                primitives::<f32>("f32", &clock, cal, &mut out).map_err(ReportError::from),
                primitives::<f64>("f64", &clock, cal, &mut out).map_err(ReportError::from),
                primitives_hw(&clock, cal, &mut out).map_err(ReportError::from),
                run::<f32>("f32", &clock, cal, &mut out),
                run::<f64>("f64", &clock, cal, &mut out),
            ] {
                if let Err(e) = r {
                    let _ = writeln!(out, "error {e}");
                    ok = false;
                }
            }
            if OVERRUN.load(Ordering::Relaxed) {
                let _ = writeln!(out, "error a measurement outlasted the 24-bit SysTick");
                ok = false;
            }
            ok
        }
        None => false,
    };
    let _ = writeln!(out, "end {}", if status { "ok" } else { "failed" });
    debug::exit(if status {
        debug::EXIT_SUCCESS
    } else {
        debug::EXIT_FAILURE
    });
    loop {
        cortex_m::asm::wfi();
    }
}

#[panic_handler]
fn panic(info: &core::panic::PanicInfo) -> ! {
    let mut out = Out::new();
    let _ = writeln!(out, "panic {info}");
    debug::exit(debug::EXIT_FAILURE);
    loop {
        cortex_m::asm::wfi();
    }
}
