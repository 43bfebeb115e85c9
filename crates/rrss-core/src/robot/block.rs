//! Many poses at once: the inverse kinematics of a whole sampled move,
//! for analysis and for precomputed setpoint tables.
//!
//! [`Robot::inverse`] solves the four chains of one pose side by side,
//! which leaves most of a wide SIMD unit idle and every pose waiting on
//! the latency of its own square roots and divisions. Here poses are
//! taken in blocks of [`BLOCK`], transposed into one array per
//! coordinate ([`PoseBlock`]), and eq. (4) runs as one loop over the
//! block with the four chains in its body, so that every SIMD lane holds
//! another pose; the checks come after, without branches, and pose by
//! pose in the order of [`Robot::inverse`] only when one fails. The
//! arithmetic is the same, operation for operation (Rust never contracts
//! `a * b + c` into a fused multiply-add), so the angles are bit for bit
//! those of [`Robot::inverse`]. The setpoint stream's block fill
//! ([`crate::stream::Setpoints::fill`]) solves its blocks here as they
//! come from the motion laws: positions only through the solver of
//! [`Robot::inverse_many`], which can evaluate the multiply-adds fused
//! instead ([`crate::lanes::MulAdd`], the one place they are not as
//! written), and the full state adding the arm velocities and
//! accelerations of [`Robot::joint_state`] the same way.
//!
//! The block functions are `#[inline(always)]`: a caller compiled for a
//! wider SIMD unit than the target's baseline (the AVX2 and AVX-512
//! instances of the Python module) then compiles the whole path for it.
//! Working memory is on the stack: about `14 BLOCK` scalars.

use super::dynamics::Torques;
use super::inverse::PoseTerms;
use super::jacobian::{parallel_measure, DynamicTerms, JointState};
use super::Robot;
use crate::elementary::{atan2, atan2_with, sin_cos, sin_cos_kernel_with};
use crate::lanes::{lane, MulAdd, PoseBlock, Separate, BLOCK};
use crate::real::Real;
use crate::Error;
use nalgebra::{Matrix4, Vector3, Vector4};

/// The sines and cosines of a block of platform angles (rad). Within
/// +-pi/4 (the usual case) `sin_cos` is its kernel, which vectorizes;
/// the full function otherwise. Two loops, not one test per angle: the
/// kernel's loop vectorizes.
#[inline(always)]
fn sin_cos_block<T: Real, M: MulAdd>(theta: &[T; BLOCK], st: &mut [T; BLOCK], ct: &mut [T; BLOCK]) {
    let small = theta
        .iter()
        .fold(true, |ok, &th| ok & (th.abs() <= T::frac_pi_4()));
    if small {
        for k in 0..BLOCK {
            (st[k], ct[k]) = sin_cos_kernel_with::<T, M>(theta[k]);
        }
    } else {
        for k in 0..BLOCK {
            (st[k], ct[k]) = sin_cos(theta[k]);
        }
    }
}

/// The four chains of a block of poses at the velocity level, one array
/// per quantity and chain: what [`Robot::joint_state`] computes.
struct ChainRates<T> {
    /// D^2 of eq. (4) (m^4).
    d2: [[T; BLOCK]; 4],
    /// alpha, alpha', alpha'' (rad, rad/s, rad/s^2).
    q: [[T; BLOCK]; 4],
    qd: [[T; BLOCK]; 4],
    qdd: [[T; BLOCK]; 4],
    /// The rows of J_x (`rows[chain][column]`).
    rows: [[[T; BLOCK]; 4]; 4],
    /// What the torques need beside: `l1 q.(v x u)` (m^2), sin and cos of
    /// alpha, the platform point p_i turned by theta (m).
    den: [[T; BLOCK]; 4],
    sin_alpha: [[T; BLOCK]; 4],
    cos_alpha: [[T; BLOCK]; 4],
    px: [[T; BLOCK]; 4],
    py: [[T; BLOCK]; 4],
}

/// Whether lane `k` of four arrays is finite.
#[inline(always)]
fn finite_at<T: Real>(arrays: &[[T; BLOCK]; 4], k: usize) -> bool {
    arrays.iter().fold(true, |f, c| f & c[k].is_finite())
}

impl<T: Real> Robot<T> {
    /// Arm angles `q[k]` of every pose `poses[k]` (m, rad), eq. (1), (4):
    /// the values and the errors of [`Robot::inverse`], pose by pose,
    /// faster on long inputs, the more so the wider the SIMD unit (see
    /// the module docs).
    ///
    /// On error returns the index of the first pose that fails and why;
    /// `q` then holds the angles of every pose before it (later entries
    /// are unspecified). `q` must be at least as long as `poses`
    /// ([`Error::BufferTooSmall`] at index `q.len()` otherwise).
    ///
    /// ```
    /// use rrss_core::Robot;
    /// use nalgebra::Vector4;
    /// let robot = Robot::<f64>::default();
    /// let poses: Vec<_> = (0..100)
    ///     .map(|i| Vector4::new(0.001 * i as f64, 0.0, -0.45, 0.0))
    ///     .collect();
    /// let mut q = vec![Vector4::zeros(); poses.len()];
    /// robot.inverse_many(&poses, &mut q).unwrap();
    /// assert_eq!(q[42], robot.inverse(&poses[42]).unwrap());
    /// ```
    #[inline(always)]
    pub fn inverse_many(
        &self,
        poses: &[Vector4<T>],
        q: &mut [Vector4<T>],
    ) -> Result<(), (usize, Error)> {
        if q.len() < poses.len() {
            let needed = poses.len();
            return Err((q.len(), Error::BufferTooSmall { needed }));
        }
        for (b, (x, q)) in poses.chunks(BLOCK).zip(q.chunks_mut(BLOCK)).enumerate() {
            // Transposed; lanes past the end keep zeros (solved and ignored).
            let mut block = [[T::zero(); BLOCK]; 4];
            for (k, x) in x.iter().enumerate() {
                for (c, &v) in block.iter_mut().zip(x.iter()) {
                    c[k] = v;
                }
            }
            self.inverse_block::<Separate>(&block, &mut q[..x.len()])
                .map_err(|(k, e)| (b * BLOCK + k, e))?;
        }
        Ok(())
    }

    /// Arm angles `q[k]` of the first `q.len()` (at most [`BLOCK`]) poses
    /// of `block`; later lanes of `block` are solved and ignored. `M`
    /// evaluates the multiply-adds of the polynomials.
    #[inline(always)]
    pub(crate) fn inverse_block<M: MulAdd>(
        &self,
        block: &PoseBlock<T>,
        q: &mut [Vector4<T>],
    ) -> Result<(), (usize, Error)> {
        let zero = T::zero();
        let (mut st, mut ct) = ([zero; BLOCK], [zero; BLOCK]);
        sin_cos_block::<T, M>(&block[3], &mut st, &mut ct);
        let (mut d2, mut alpha) = ([[zero; BLOCK]; 4], [[zero; BLOCK]; 4]);
        let [x, y, z, _] = block;
        for k in 0..BLOCK {
            let terms = self.pose_terms_with::<M>(Vector3::new(x[k], y[k], z[k]), st[k], ct[k]);
            self.chain_at::<M, 0>(k, &terms, &mut d2, &mut alpha);
            self.chain_at::<M, 1>(k, &terms, &mut d2, &mut alpha);
            self.chain_at::<M, 2>(k, &terms, &mut d2, &mut alpha);
            self.chain_at::<M, 3>(k, &terms, &mut d2, &mut alpha);
        }
        // Every check at once, without branches; the exact error (the
        // first pose, in the order of `inverse`) only when one fails.
        let margin2 = self.reach_margin2();
        let mut ok = true;
        for k in 0..q.len().min(BLOCK) {
            ok &= finite_at(block, k) & self.chains_pass(&d2, &alpha, k, margin2);
        }
        if !ok {
            // Cold: pose by pose, the one-pose solver's values and errors.
            for (k, q) in q.iter_mut().take(BLOCK).enumerate() {
                *q = self.inverse(&lane(block, k)).map_err(|e| (k, e))?;
            }
            return Ok(());
        }
        for (k, q) in q.iter_mut().take(BLOCK).enumerate() {
            *q = lane(&alpha, k);
        }
        Ok(())
    }

    /// Whether every chain of pose `k` passes [`Robot::check_reach`] and
    /// [`Robot::check_angle`], without branches.
    #[inline(always)]
    fn chains_pass(
        &self,
        d2: &[[T; BLOCK]; 4],
        alpha: &[[T; BLOCK]; 4],
        k: usize,
        margin2: T,
    ) -> bool {
        (0..4).fold(true, |ok, i| {
            ok & self.chain_passes(d2[i][k], alpha[i][k], margin2)
        })
    }

    /// [`Robot::joint_state`] (and, into `torques` when given, the
    /// torques of [`Robot::joint_state_and_torques`]) of the first
    /// `out.len()` (at most
    /// [`BLOCK`]) lanes of the poses `x`, velocities `xd` and
    /// accelerations `xdd` (m, rad and their derivatives): the same
    /// values, bit for bit, or the index and error of the first that
    /// fails (`out` then holds the states before it). Every lane is
    /// solved; those past `out` must hold copies of one before them.
    #[inline(always)]
    pub(crate) fn joint_state_block(
        &self,
        x: &PoseBlock<T>,
        xd: &PoseBlock<T>,
        xdd: &PoseBlock<T>,
        out: &mut [JointState<T>],
        torques: Option<&mut [Torques<T>]>,
    ) -> Result<(), (usize, Error)> {
        let (mut st, mut ct) = ([T::zero(); BLOCK], [T::zero(); BLOCK]);
        sin_cos_block::<T, Separate>(&x[3], &mut st, &mut ct);
        let zero = [[T::zero(); BLOCK]; 4];
        let mut r = ChainRates {
            d2: zero,
            q: zero,
            qd: zero,
            qdd: zero,
            rows: [zero; 4],
            den: zero,
            sin_alpha: zero,
            cos_alpha: zero,
            px: zero,
            py: zero,
        };
        for k in 0..BLOCK {
            let terms = self.pose_terms(Vector3::new(x[0][k], x[1][k], x[2][k]), st[k], ct[k]);
            let (xd, xdd) = (lane(xd, k), lane(xdd, k));
            self.chain_rates_at::<0>(k, &terms, x[2][k], &xd, &xdd, &mut r);
            self.chain_rates_at::<1>(k, &terms, x[2][k], &xd, &xdd, &mut r);
            self.chain_rates_at::<2>(k, &terms, x[2][k], &xd, &xdd, &mut r);
            self.chain_rates_at::<3>(k, &terms, x[2][k], &xd, &xdd, &mut r);
        }
        // Every check at once, without branches; the exact error (the
        // first setpoint, in the order of `joint_state`) only when one
        // fails.
        let (margin2, min_parallel) = (self.reach_margin2(), self.limits().min_parallel);
        let mut ok = true;
        for k in 0..BLOCK {
            let jx = Matrix4::from_fn(|i, j| r.rows[i][j][k]);
            ok &= parallel_measure(&jx) >= min_parallel;
            ok &= finite_at(x, k) & finite_at(xd, k) & finite_at(xdd, k);
            ok &= self.chains_pass(&r.d2, &r.q, k, margin2);
            ok &= finite_at(&r.qd, k) & finite_at(&r.qdd, k);
        }
        if !ok {
            // Cold: a failing block ends the stream; the one-pose values
            // and errors.
            let mut torques = torques;
            for k in 0..out.len() {
                let (x, xd, xdd) = (lane(x, k), lane(xd, k), lane(xdd, k));
                match torques.as_deref_mut() {
                    Some(tau) => {
                        (out[k], tau[k]) = self
                            .joint_state_and_torques(&x, &xd, &xdd)
                            .map_err(|e| (k, e))?
                    }
                    None => out[k] = self.joint_state(&x, &xd, &xdd).map_err(|e| (k, e))?,
                }
            }
            return Ok(());
        }
        for (k, out) in out.iter_mut().enumerate() {
            *out = JointState {
                q: lane(&r.q, k),
                qd: lane(&r.qd, k),
                qdd: lane(&r.qdd, k),
            };
        }
        if let Some(torques) = torques {
            for (k, (tau, state)) in torques.iter_mut().zip(out.iter()).enumerate() {
                let terms = DynamicTerms {
                    state: *state,
                    jx: Matrix4::from_fn(|i, j| r.rows[i][j][k]),
                    den: core::array::from_fn(|i| r.den[i][k]),
                    sin_alpha: core::array::from_fn(|i| r.sin_alpha[i][k]),
                    cos_alpha: core::array::from_fn(|i| r.cos_alpha[i][k]),
                    p: core::array::from_fn(|i| (r.px[i][k], r.py[i][k])),
                };
                *tau = self
                    .torques(&terms, &lane(xd, k), &lane(xdd, k))
                    .map_err(|e| (k, e))?;
            }
        }
        Ok(())
    }

    /// Chain `I` (0..3) at setpoint `k` of a block, at the velocity
    /// level, into `r`; `z` is the pose's height (m).
    #[inline(always)]
    fn chain_rates_at<const I: usize>(
        &self,
        k: usize,
        terms: &PoseTerms<T>,
        z: T,
        xd: &Vector4<T>,
        xdd: &Vector4<T>,
        r: &mut ChainRates<T>,
    ) {
        let c = self.chain_closure(I, terms);
        let alpha = atan2(c.rs, c.rc);
        let chain = self.chain(&c, alpha, z);
        let (qd, qdd, row) = self.chain_rates(&chain, xd, xdd);
        (r.d2[I][k], r.q[I][k], r.qd[I][k], r.qdd[I][k]) = (c.d2, alpha, qd, qdd);
        r.den[I][k] = chain.den(self.geometry().l1);
        (r.sin_alpha[I][k], r.cos_alpha[I][k]) = (chain.sa, chain.ca);
        (r.px[I][k], r.py[I][k]) = (chain.p.x, chain.p.y);
        for (column, &v) in r.rows[I].iter_mut().zip(row.iter()) {
            column[k] = v;
        }
    }

    /// `D^2` and the arm angle of chain `I` (0..3) at pose `k` of a block;
    /// `I` is a constant so that the fork direction's quarter turn folds
    /// away and the loop over `k` vectorizes.
    #[inline(always)]
    fn chain_at<M: MulAdd, const I: usize>(
        &self,
        k: usize,
        terms: &PoseTerms<T>,
        d2: &mut [[T; BLOCK]; 4],
        alpha: &mut [[T; BLOCK]; 4],
    ) {
        let c = self.chain_closure_with::<M>(I, terms);
        d2[I][k] = c.d2;
        alpha[I][k] = atan2_with::<T, M>(c.rs, c.rc);
    }
}
