//! Positions-only sampling of a plan at a fixed period into flat float64
//! buffers: the core's block path ([`Setpoints::positions_into`]),
//! compiled for the machine's widest SIMD unit.
//!
//! The core is compiled for the baseline of the target (SSE2 on x86-64),
//! which a wheel must assume. The same core code is instantiated here a
//! second and a third time with AVX2 + FMA and AVX-512 (+ FMA) enabled,
//! and chosen at run time by what the CPU reports ([`Simd::current`]; the
//! environment variable `RRSS_SIMD` lowers it, for tests and
//! comparisons). The baseline gives the core's values bit for bit; the
//! two wider levels evaluate the polynomials with fused multiply-adds
//! ([`Fused`]), which changes the last bits (the tests bound the
//! difference) and gives the same bits on both.

use crate::error::{Fail, Res};
use nalgebra::Vector4;
use pyo3::pyfunction;
use rrss_core::lanes::Fused;
use rrss_core::stream::setpoints::{Setpoint, Setpoints};
use rrss_core::{Error, GatePlan};

/// An instruction-set level of the sampler, narrowest first.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Simd {
    /// The target's baseline (SSE2 on x86-64).
    Baseline,
    /// AVX2 and FMA (x86-64).
    Avx2,
    /// AVX-512F and FMA (x86-64).
    Avx512,
}

/// The names of the levels, as `RRSS_SIMD` takes them.
const NAMES: [(&str, Simd); 3] = [
    ("baseline", Simd::Baseline),
    ("avx2", Simd::Avx2),
    ("avx512", Simd::Avx512),
];

impl Simd {
    /// The level's name.
    pub fn name(self) -> &'static str {
        NAMES
            .iter()
            .find(|(_, s)| *s == self)
            .map_or("baseline", |(n, _)| n)
    }

    /// The widest level this CPU supports.
    fn supported() -> Simd {
        #[cfg(target_arch = "x86_64")]
        {
            if !is_x86_feature_detected!("fma") {
                return Simd::Baseline;
            }
            if is_x86_feature_detected!("avx512f") {
                return Simd::Avx512;
            }
            if is_x86_feature_detected!("avx2") {
                return Simd::Avx2;
            }
        }
        Simd::Baseline
    }

    /// The level in use: the widest supported, lowered to `RRSS_SIMD`
    /// when that is set (`baseline`, `avx2` or `avx512`).
    pub fn current() -> Res<Simd> {
        let supported = Simd::supported();
        let Some(asked) = std::env::var_os("RRSS_SIMD") else {
            return Ok(supported);
        };
        let asked = asked.to_string_lossy();
        match NAMES.iter().find(|(n, _)| *n == asked) {
            Some(&(_, level)) => Ok(level.min(supported)),
            None => Err(Fail::arg(format!(
                "RRSS_SIMD must be one of baseline, avx2, avx512 (got {asked:?})"
            ))),
        }
    }
}

/// The SIMD instruction set that :meth:`GatePlan.sample` uses for
/// ``positions_only=True`` on this machine: ``"avx512"``, ``"avx2"`` or
/// ``"baseline"`` (the widest the CPU supports; the environment variable
/// ``RRSS_SIMD`` lowers it). ``"baseline"`` gives the values of the Rust
/// core (and the ``rrss`` command) bit for bit; ``"avx2"`` and
/// ``"avx512"`` use fused multiply-adds in the polynomials and agree with
/// each other bit for bit and with ``"baseline"`` to within a few units
/// in the last place.
#[pyfunction]
pub fn simd_level() -> Res<&'static str> {
    Ok(Simd::current()?.name())
}

/// Samples `t_i = i dt` of `stream` into `t` (s, n), `pose` (4 n, m and
/// rad) and `q` (4 n, rad), n = `t.len()`, at SIMD level `simd`; on error
/// the index of the first setpoint that fails and why.
pub fn positions(
    simd: Simd,
    stream: &Setpoints<'_, f64, GatePlan<f64>>,
    t: &mut [f64],
    pose: &mut [f64],
    q: &mut [f64],
) -> Result<(), (u32, Error)> {
    let pose: &mut [Vector4<f64>] = bytemuck::cast_slice_mut(pose);
    let q: &mut [Vector4<f64>] = bytemuck::cast_slice_mut(q);
    #[cfg(target_arch = "x86_64")]
    match simd {
        // SAFETY (both): the CPU has the instruction sets, checked in the
        // same arm (`is_x86_feature_detected!` caches its answer).
        Simd::Avx512 if is_x86_feature_detected!("avx512f") && is_x86_feature_detected!("fma") => {
            return unsafe { avx512::positions(stream, t, pose, q) }
        }
        Simd::Avx2 if is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma") => {
            return unsafe { avx2::positions(stream, t, pose, q) }
        }
        _ => {}
    }
    let _ = simd;
    stream.positions_into(0, t, pose, q)
}

/// Full-state setpoints `first, first + 1, ..` of `stream` into `out` at
/// SIMD level `simd` (the same values, bit for bit, at every level); on
/// error the index of the first setpoint that fails and why.
pub fn setpoints(
    simd: Simd,
    stream: &Setpoints<'_, f64, GatePlan<f64>>,
    first: u32,
    out: &mut [Setpoint<f64>],
) -> Result<(), (u32, Error)> {
    #[cfg(target_arch = "x86_64")]
    match simd {
        // SAFETY (both): as in `positions`.
        Simd::Avx512 if is_x86_feature_detected!("avx512f") && is_x86_feature_detected!("fma") => {
            return unsafe { avx512::setpoints(stream, first, out) }
        }
        Simd::Avx2 if is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma") => {
            return unsafe { avx2::setpoints(stream, first, out) }
        }
        _ => {}
    }
    let _ = simd;
    stream.setpoints_into(first, out)
}

/// `$level`: [`positions`] and [`setpoints`] compiled with the
/// instruction sets `$feature`, the positions' polynomials with fused
/// multiply-adds.
macro_rules! simd_level {
    ($level:ident, $feature:literal) => {
        #[cfg(target_arch = "x86_64")]
        mod $level {
            use super::*;

            #[target_feature(enable = $feature)]
            pub(super) fn positions(
                stream: &Setpoints<'_, f64, GatePlan<f64>>,
                t: &mut [f64],
                pose: &mut [Vector4<f64>],
                q: &mut [Vector4<f64>],
            ) -> Result<(), (u32, Error)> {
                stream.positions_into_with::<Fused>(0, t, pose, q)
            }

            #[target_feature(enable = $feature)]
            pub(super) fn setpoints(
                stream: &Setpoints<'_, f64, GatePlan<f64>>,
                first: u32,
                out: &mut [Setpoint<f64>],
            ) -> Result<(), (u32, Error)> {
                stream.setpoints_into(first, out)
            }
        }
    };
}

simd_level!(avx512, "avx512f,fma");
simd_level!(avx2, "avx2,fma");
