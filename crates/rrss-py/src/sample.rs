//! Positions-only sampling of a plan at a fixed period into flat float64
//! buffers: the core's block path ([`Setpoints::positions_into`]),
//! compiled for the machine's widest SIMD unit.
//!
//! The core is compiled for the baseline of the target (SSE2 on x86-64),
//! which a wheel must assume. The same core code is instantiated here a
//! second and a third time with AVX2 and AVX-512 enabled, and chosen at
//! run time by what the CPU reports. Every instance performs the same
//! IEEE operations (Rust never fuses a multiply and an add on its own),
//! so the samples are bit for bit those of the core on any CPU.

use nalgebra::Vector4;
use rrss_core::setpoint::Setpoints;
use rrss_core::{Error, GatePlan};

/// Samples `t_i = i dt` of `stream` into `t` (s, n), `pose` (4 n, m and
/// rad) and `q` (4 n, rad), n = `t.len()`, on the widest SIMD unit the
/// CPU has; on error the index of the first setpoint that fails and why.
pub fn positions(
    stream: &Setpoints<'_, f64, GatePlan<f64>>,
    t: &mut [f64],
    pose: &mut [f64],
    q: &mut [f64],
) -> Result<(), (u32, Error)> {
    let pose: &mut [Vector4<f64>] = bytemuck::cast_slice_mut(pose);
    let q: &mut [Vector4<f64>] = bytemuck::cast_slice_mut(q);
    #[cfg(target_arch = "x86_64")]
    {
        if is_x86_feature_detected!("avx512f") {
            // SAFETY: the CPU supports AVX-512F, checked just above.
            return unsafe { positions_avx512(stream, t, pose, q) };
        }
        if is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU supports AVX2, checked just above.
            return unsafe { positions_avx2(stream, t, pose, q) };
        }
    }
    stream.positions_into(0, t, pose, q)
}

/// [`positions`] compiled with AVX-512F.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn positions_avx512(
    stream: &Setpoints<'_, f64, GatePlan<f64>>,
    t: &mut [f64],
    pose: &mut [Vector4<f64>],
    q: &mut [Vector4<f64>],
) -> Result<(), (u32, Error)> {
    stream.positions_into(0, t, pose, q)
}

/// [`positions`] compiled with AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn positions_avx2(
    stream: &Setpoints<'_, f64, GatePlan<f64>>,
    t: &mut [f64],
    pose: &mut [Vector4<f64>],
    q: &mut [Vector4<f64>],
) -> Result<(), (u32, Error)> {
    stream.positions_into(0, t, pose, q)
}
