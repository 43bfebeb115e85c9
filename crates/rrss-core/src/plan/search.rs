//! The fastest move: k_mix and the legs' accelerations chosen together to
//! minimize the total time within the arm and motor limits (not in the
//! paper, which gives all three legs one acceleration and picks k_mix by
//! a heuristic).
//!
//! Every point the search visits is a plan of
//! [`fastest`](super::scaling::fastest): the spec's shape (its laws and
//! the ratios of its accelerations) at one k_mix, scaled as fast as the
//! limits allow. Every point is therefore feasible and the result is the
//! fastest point visited; the search only decides which shapes to try.
//! The points are compared by their time, each scanned for the peaks its
//! limits bound alone (the same scale and plan as `fastest`'s); only the
//! result is scanned for the unlimited jerk and torque too, which cost
//! about ten times as much.
//!
//! k_mix is searched as `v`, its height above the smallest k_mix of the
//! shape that keeps the [`Clearance`] (or `k_mix_min` without one): the
//! lowest height in the guarded region does not decrease with k_mix (a
//! later traverse starts higher on the lift and ends higher on the
//! descent), so that floor is found by bisection on the path alone
//! (the scale does not change the path), and every point `v >= 0` keeps
//! the clearance.
//!
//! - [`Accelerations::Common`] keeps the spec's ratios and searches k_mix
//!   alone: a grid of [`K_GRID`] values from the floor to 1, then
//!   golden-section refinement around the best grid point (the total time
//!   need not be unimodal in k_mix: the binding limit changes along it).
//! - [`Accelerations::PerLeg`] starts there and also varies the lift's and
//!   the descent's acceleration relative to the traverse's (the rotation
//!   keeps its ratio to the traverse): a pattern search on
//!   `(ln a_lift / a_lift0, ln a_descent / a_descent0, v)` that polls the
//!   26 neighbours of the point on a cube of steps, moves to the first
//!   faster one, and halves the steps when none is, down to 0.5 % in the
//!   ratios and 0.001 in k_mix. Moves along the diagonals matter: along
//!   one axis alone the time can stay flat where the binding peak passes
//!   from one leg to another. It is a local search: it can stop at a
//!   local minimum, but never above the common result it starts from.

use super::arm_peaks::{arm_peaks, ArmLimits};
use super::gate::{GateLegs, GateMove, GatePlan, GateSpec};
use super::kmix::{clearance_z, Clearance};
use super::scaling::{fastest_within, Fastest};
use crate::error::Limit;
use crate::maximize::golden;
use crate::real::{c, Real};
use crate::robot::Robot;
use crate::Error;
use core::cell::Cell;

/// k_mix grid of the common-acceleration search.
pub const K_GRID: usize = 21;
/// Golden-section steps after the grid (the bracket of two grid
/// intervals shrinks to 0.618^16 of itself, 2e-5 of [0, 1]).
const K_REFINE: usize = 16;
/// Initial steps of the per-leg search in the log ratios and in k_mix,
/// and the share of them at which it stops (0.5 % and 0.001).
const STEP: (f64, f64) = (0.5, 0.1);
const FINEST: f64 = 0.01;
/// Bisections of the k_mix floor (2^-40 of [0, 1]).
const FLOOR_STEPS: usize = 40;
/// Cap on the per-leg search's evaluations of [`fastest`](super::scaling::fastest).
const MAX_EVALUATIONS: usize = 400;

/// What [`fastest_move`] may change besides k_mix.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Accelerations {
    /// One factor on all the spec's accelerations (their ratios kept).
    Common,
    /// The lift's and the descent's accelerations each on their own.
    PerLeg,
}

/// The result of [`fastest_move`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FastestMove<T> {
    /// The fastest plan found, with its spec, peaks and binding limit.
    /// Its `scale` is the factor on the spec's traverse (and rotation)
    /// acceleration; the legs' own are in its `spec`.
    pub fastest: Fastest<T>,
    /// Evaluations of [`fastest`](super::scaling::fastest) the search made.
    pub evaluations: usize,
}

/// The fastest plan of `gate` with the laws of `spec` within `limits`
/// (and `clearance`, if given), searching k_mix and, with
/// [`Accelerations::PerLeg`], the vertical legs' accelerations (module
/// docs). The spec's accelerations are the starting shape; its legs must
/// not have velocity limits.
///
/// If no k_mix of the spec's shape is feasible the error is that of
/// k_mix = 1 (the limit that binds), or the clearance's when even
/// k_mix = 1 does not keep it.
pub fn fastest_move<T: Real>(
    robot: &Robot<T>,
    gate: &GateMove<T>,
    spec: &GateSpec<T>,
    limits: &ArmLimits<T>,
    clearance: Option<&Clearance<T>>,
    accelerations: Accelerations,
) -> Result<FastestMove<T>, Error> {
    let search = Search {
        robot,
        gate,
        spec,
        limits,
        clearance,
        evaluations: Cell::new(0),
    };
    // The common search over k_mix, from its floor to 1.
    let floor = search.k_floor(&GateLegs::plan(gate, spec)?)?;
    let v_at = |i: usize| (T::one() - floor) * c::<T>(i as f64 / (K_GRID - 1) as f64);
    let mut best: Option<(usize, Fastest<T>)> = None;
    let mut at_one = Ok(());
    for i in 0..K_GRID {
        match search.at(T::zero(), T::zero(), v_at(i)) {
            Ok(f) => {
                if best.is_none_or(|(_, b)| f.plan.duration() < b.plan.duration()) {
                    best = Some((i, f));
                }
            }
            Err(e) if i == K_GRID - 1 => at_one = Err(e),
            Err(_) => {}
        }
    }
    let Some((i, best)) = best else {
        at_one?;
        // Not reached: k_mix = 1 was feasible, so `best` is set.
        return Err(Error::NoConvergence);
    };
    // Golden-section refinement over the two grid intervals around it.
    let best = Cell::new(best);
    let time = |v: T| match search.at(T::zero(), T::zero(), v) {
        Ok(f) => {
            if f.plan.duration() < best.get().plan.duration() {
                best.set(f);
            }
            -f.plan.duration()
        }
        Err(_) => -T::max_value().unwrap_or(T::one()),
    };
    let (lo, hi) = (v_at(i.saturating_sub(1)), v_at((i + 1).min(K_GRID - 1)));
    golden(&time, lo, hi, K_REFINE);
    let mut best = best.get();
    if accelerations == Accelerations::PerLeg {
        best = search.pattern(best, best.plan.k_mix() - floor);
    }
    // The points compare by their time; the one found gets all its peaks.
    best.peaks = arm_peaks(robot, &best.plan)?;
    Ok(FastestMove {
        fastest: best,
        evaluations: search.evaluations.get(),
    })
}

/// The fixed inputs of a search and its count of evaluations.
struct Search<'a, T: Real> {
    robot: &'a Robot<T>,
    gate: &'a GateMove<T>,
    spec: &'a GateSpec<T>,
    limits: &'a ArmLimits<T>,
    clearance: Option<&'a Clearance<T>>,
    evaluations: Cell<usize>,
}

impl<T: Real> Search<'_, T> {
    /// The fastest plan of the shape with the lift's and the descent's
    /// accelerations `exp(u)` and `exp(w)` times the spec's, at k_mix `v`
    /// above the shape's floor (at most 1).
    fn at(&self, u: T, w: T, v: T) -> Result<Fastest<T>, Error> {
        self.evaluations.set(self.evaluations.get() + 1);
        let mut spec = *self.spec;
        spec.lift.a_max *= u.exp();
        spec.descent.a_max *= w.exp();
        let legs = GateLegs::plan(self.gate, &spec)?;
        let k = (self.k_floor(&legs)? + v).min(T::one());
        // Only the peaks the limits bound: the rest are the result's alone.
        fastest_within(self.robot, self.gate, &spec, k, self.limits)
    }

    /// The smallest k_mix of `legs` that keeps the clearance, to
    /// [`FLOOR_STEPS`] bisections (module docs); `k_mix_min` without one.
    fn k_floor(&self, legs: &GateLegs<T>) -> Result<T, Error> {
        let (mut lo, mut hi) = (legs.k_mix_min(), T::one());
        let Some(cl) = self.clearance else {
            return Ok(lo);
        };
        let keeps = |k: T| -> Result<bool, Error> {
            let plan = GatePlan::new(*legs, k)?;
            Ok(clearance_z(&plan, cl).is_none_or(|z| z >= cl.z_min))
        };
        if keeps(lo)? {
            return Ok(lo);
        }
        if !keeps(hi)? {
            return Err(Error::Infeasible {
                limit: Limit::Clearance,
            });
        }
        for _ in 0..FLOOR_STEPS {
            let mid = (lo + hi) * c(0.5);
            if keeps(mid)? {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        Ok(hi)
    }

    /// Pattern search from `start` (at `u = w = 0`, k_mix `v` above the
    /// floor) over the vertical legs' log ratios and `v` (module docs).
    fn pattern(&self, start: Fastest<T>, v: T) -> Fastest<T> {
        // The 26 neighbours of a point on the cube of the steps.
        let mut directions = [[0i8; 3]; 26];
        let mut n = 0;
        for code in 0..27 {
            if code != 13 {
                directions[n] = [code / 9 - 1, code / 3 % 3 - 1, code % 3 - 1];
                n += 1;
            }
        }
        let mut best = start;
        let mut point = [T::zero(), T::zero(), v];
        let scale = [c(STEP.0), c(STEP.0), c(STEP.1)];
        let mut h = T::one();
        // The direction that worked last is tried first.
        let mut first = 0;
        while self.evaluations.get() < MAX_EVALUATIONS {
            let mut moved = false;
            for j in 0..directions.len() {
                let dir = directions[(first + j) % directions.len()];
                let mut p: [T; 3] =
                    core::array::from_fn(|d| point[d] + c::<T>(dir[d].into()) * scale[d] * h);
                p[2] = p[2].max(T::zero()).min(T::one());
                if p == point {
                    continue;
                }
                if let Ok(f) = self.at(p[0], p[1], p[2]) {
                    if f.plan.duration() < best.plan.duration() {
                        (best, point) = (f, p);
                        first = (first + j) % directions.len();
                        moved = true;
                        break;
                    }
                }
            }
            if !moved {
                if h <= c(FINEST) {
                    break;
                }
                h = (h * c(0.5)).max(c(FINEST));
            }
        }
        best
    }
}
