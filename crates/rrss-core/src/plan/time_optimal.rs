//! The time-optimal traversal of a plan's path: the shortest time in
//! which the robot can follow the same curve of poses from rest to rest
//! within the arm velocity and acceleration limits and, if set, the motor
//! torque limit (not in the paper). It bounds every plan on that path
//! from below, and tells how much cycle time a smooth plan leaves.
//!
//! ## Path and its parameter
//! The path is the plan's own curve of poses `(x, y, z, theta)`, corners
//! included, parametrized by its arc length `s` with the rotation counted
//! at the platform radius `r2` (so `|dx/ds| = 1` in the metric
//! `dx^2 + dy^2 + dz^2 + (r2 dtheta)^2`). From the plan at its own time
//! `tau`, with velocity `v`, acceleration `a` and speed `w = |v|`: the
//! tangent `x_s = v / w` and `x_ss = (a - (t.a) t) / w^2` (the curvature
//! vector, `t = x_s`). The arc length makes the parametrization regular
//! where the plan is slow: a timing `s(t)` starts and ends at rest with
//! `s' = 0`, and a sharp corner (the tangent turning with no length in
//! between, the unblended gate's) is a point where `s'` must be 0.
//!
//! With [`PathPoint`] at each `s` the arm rates and motor torques are
//! linear in `(s'', s'^2)`: `alpha'' = q_s s'' + q_ss s'^2`,
//! `tau = A s'' + B s'^2 + C`, and `|alpha'| <= qd_max` is
//! `s'^2 <= (qd_max / |q_s|)^2`.
//!
//! ## Reachability analysis (TOPP-RA)
//! On a grid `s_0 .. s_N` with `x_i = s'^2` at the nodes and `s''` = `u_i`
//! constant between them, `x_{i+1} = x_i + 2 (s_{i+1} - s_i) u_i`
//! (Pham and Pham, "A new approach to time-optimal path parameterization
//! based on reachability analysis", IEEE T-RO 2018). A backward pass
//! computes, from `x_N = 0`, the interval `K_i` of `x_i` from which the
//! end can be reached at rest; a forward pass from `x_0 = 0` takes the
//! largest `u_i` that keeps the constraints and lands in `K_{i+1}`. The
//! constraints of a step are those of both its nodes, the end's written
//! through the start's (TOPP-RA's first-order interpolation), so the
//! step's constant `u` keeps them at both ends. Both passes need only
//! one-dimensional work: for a given `x` each constraint bounds `u` above
//! or below by a line in `x`, so `x` is feasible exactly where every upper
//! line is above every lower line, and each pair gives a half-line of
//! `x`. The time is `sum 2 (s_{i+1} - s_i) / (sqrt(x_i) + sqrt(x_{i+1}))`.
//!
//! The nodes follow the pieces of [`super::sampling`], with a node just
//! before every breakpoint (a law's jump in acceleration is a jump between
//! two nodes), denser where the plan's speed changes fast. Between the
//! nodes the timing is bang-bang in the path acceleration and its jerk
//! unbounded: not a trajectory for the drives as is (its setpoints,
//! through [`crate::stream::Trajectory`], say so by what they are), but
//! the bound on what any smooth plan of the path can do. The jerk limit is
//! not a constraint here (it is not linear in `s''`), nor is the viscous
//! friction.

use super::arm_peaks::ArmLimits;
use super::gate::{CartesianState, GatePlan};
use super::sampling::piece_ends;
use crate::real::{c, Real};
use crate::robot::{PathPoint, Robot};
use crate::Error;
use nalgebra::Vector4;

/// Grid intervals of [`time_optimal`] for the standard use.
pub const DEFAULT_NODES: usize = 1000;
/// Where the node of a piece's left limit is, as a share of its length
/// before its end.
const LEFT_LIMIT: f64 = 1e-6;
/// Pre-samples of the node-placing monitor per piece.
const PRE: usize = 32;
/// Where the monitor's first and last pre-samples of a piece are, as a
/// share of a pre-sample interval inside it.
const ONE_SIDED_PRE: f64 = 1e-6;
/// The speed below which the plan counts as at rest, as a share of its
/// peak speed: the monitor's cap.
const REST_FLOOR: f64 = 1e-3;
/// A turn of the tangent between two nodes (in the metric) above which,
/// with less than [`CORNER_LENGTH`] of arc between them, the path has a
/// sharp corner there.
const CORNER_TURN: f64 = 0.05;
/// Arc length (m) below which two nodes are at the same point of the path.
const CORNER_LENGTH: f64 = 1e-9;
/// Newton steps (with bisection) to the plan's time at an arc length.
const TAU_STEPS: usize = 16;
/// Newton steps to an end of a step's feasible interval (each activates
/// a new pair of the at most 18 x 18 lines).
const NEWTON_STEPS: usize = 64;

/// One node of the grid: where it is on the path and its arms there,
/// what the backward pass found reachable there, and the timing the
/// forward pass chose.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Node<T> {
    /// The plan's time at the node (s).
    pub tau: T,
    /// Path parameter: the arc length from the start, rotation counted at
    /// the platform radius (m).
    pub s: T,
    /// The arms' rates and torques per unit path speed and acceleration.
    pub point: PathPoint<T>,
    /// Lowest and highest `s'^2` from which the end is reachable at rest
    /// (m^2/s^2).
    pub reachable: (T, T),
    /// `s'^2` of the time-optimal timing (m^2/s^2).
    pub x: T,
    /// `s''` from this node to the next (m/s^2).
    pub u: T,
    /// Time of the time-optimal timing at this node (s).
    pub t: T,
}

/// All zero (a buffer's initial value).
impl<T: Real> Default for Node<T> {
    fn default() -> Self {
        let z = Vector4::zeros();
        Node {
            tau: T::zero(),
            s: T::zero(),
            point: PathPoint {
                q_s: z,
                q_ss: z,
                torque_a: z,
                torque_b: z,
                torque_c: z,
            },
            reachable: (T::zero(), T::zero()),
            x: T::zero(),
            u: T::zero(),
            t: T::zero(),
        }
    }
}

/// The time-optimal traversal of a plan's path ([`time_optimal`]).
#[derive(Clone, Copy, Debug)]
pub struct TimeOptimal<'a, T> {
    plan: &'a GatePlan<T>,
    nodes: &'a [Node<T>],
    rho: T,
}

/// The tangent and curvature vector of the path at one point.
struct Geometry<T> {
    tangent: Vector4<T>,
    curvature: Vector4<T>,
}

/// `|v|` in the metric `dx^2 + dy^2 + dz^2 + (rho dtheta)^2`.
fn metric_norm<T: Real>(v: &Vector4<T>, rho: T) -> T {
    (v.xyz().norm_squared() + rho * rho * v.w * v.w).sqrt()
}

/// The path's geometry at the plan's time `tau`; where the plan rests
/// (its ends, a corner of the unblended gate) the tangent is the one of
/// the motion just after (`toward` > 0) or just before (< 0) and the
/// curvature 0.
fn geometry_at<T: Real>(plan: &GatePlan<T>, rho: T, tau: T, toward: T) -> Geometry<T> {
    let st = plan.state(tau);
    let speed = metric_norm(&st.velocity, rho);
    let floor = c::<T>(1e-12);
    if speed > floor {
        let t = st.velocity / speed;
        let a = st.acceleration;
        let along = t.xyz().dot(&a.xyz()) + rho * rho * t.w * a.w;
        return Geometry {
            tangent: t,
            curvature: (a - t * along) / (speed * speed),
        };
    }
    // At rest: the direction of the motion on the given side (within the
    // plan).
    let nudge = plan.duration() * c(1e-6);
    let forward = (toward > T::zero() && tau + nudge < plan.duration()) || tau < nudge;
    let near = if forward { tau + nudge } else { tau - nudge };
    let v = plan.state(near).velocity;
    let w = metric_norm(&v, rho);
    Geometry {
        tangent: if w > T::zero() {
            v / w
        } else {
            Vector4::zeros()
        },
        curvature: Vector4::zeros(),
    }
}

/// Arc length of the path between the plan's times `a` and `b` (m):
/// three-point Gauss-Legendre on the speed.
fn arc_length<T: Real>(plan: &GatePlan<T>, rho: T, a: T, b: T) -> T {
    let (mid, half) = ((a + b) * c(0.5), (b - a) * c(0.5));
    let node: T = c(0.774_596_669_241_483_4);
    let speed = |t: T| metric_norm(&plan.state(t).velocity, rho);
    (speed(mid - half * node) * c(5.0 / 9.0)
        + speed(mid) * c(8.0 / 9.0)
        + speed(mid + half * node) * c(5.0 / 9.0))
        * half
}

/// A constraint on a step, `lo <= a u + b x <= hi` in the step's `s''`
/// (`u`) and its start's `s'^2` (`x`).
#[derive(Clone, Copy)]
struct Row<T> {
    a: T,
    b: T,
    lo: T,
    hi: T,
}

/// The constraints of the step from node `i` to node `i + 1` (length `d`
/// in s): those of both ends, the end's written through
/// `x_{i+1} = x_i + 2 d u` (the first-order interpolation of TOPP-RA), so
/// that the constant `u` of the step keeps the limits at both ends.
struct Step<T> {
    d: T,
    x_max: T,
    rows: [Row<T>; 17],
    len: usize,
}

impl<T: Real> Step<T> {
    fn new(here: &PathPoint<T>, there: &PathPoint<T>, d: T, limits: &ArmLimits<T>) -> Self {
        let zero = T::zero();
        let blank = Row {
            a: zero,
            b: zero,
            lo: zero,
            hi: zero,
        };
        let huge = T::max_value().unwrap_or(T::one());
        let mut out = Step {
            d,
            x_max: huge,
            rows: [blank; 17],
            len: 0,
        };
        let two_d = d + d;
        let speed_cap = |p: &PathPoint<T>| {
            (0..4).fold(huge, |m, i| {
                let v = p.q_s[i].abs();
                if v > zero {
                    let r = limits.qd_max / v;
                    m.min(r * r)
                } else {
                    m
                }
            })
        };
        out.x_max = speed_cap(here);
        // x_{i+1} = x + 2 d u <= the end's speed cap.
        out.push(Row {
            a: two_d,
            b: T::one(),
            lo: -huge,
            hi: speed_cap(there),
        });
        // Each end's rows `lo <= a u + b x_end <= hi`, the end's x written
        // through the start's.
        let mut both = |at_end: bool, a: &Vector4<T>, b: &Vector4<T>, lo: [T; 4], hi: [T; 4]| {
            for i in 0..4 {
                let a = if at_end { a[i] + two_d * b[i] } else { a[i] };
                out.push(Row {
                    a,
                    b: b[i],
                    lo: lo[i],
                    hi: hi[i],
                });
            }
        };
        let qdd = limits.qdd_max;
        both(false, &here.q_s, &here.q_ss, [-qdd; 4], [qdd; 4]);
        both(true, &there.q_s, &there.q_ss, [-qdd; 4], [qdd; 4]);
        if let Some(tau) = limits.torque_max {
            let lo = |p: &PathPoint<T>| core::array::from_fn(|i| -tau - p.torque_c[i]);
            let hi = |p: &PathPoint<T>| core::array::from_fn(|i| tau - p.torque_c[i]);
            both(false, &here.torque_a, &here.torque_b, lo(here), hi(here));
            both(true, &there.torque_a, &there.torque_b, lo(there), hi(there));
        }
        out
    }

    fn push(&mut self, row: Row<T>) {
        self.rows[self.len] = row;
        self.len += 1;
    }

    /// Every bound on `u` as a line `u <= p x + q` (upper) or
    /// `u >= p x + q` (lower), with the next node's reachable set `next`;
    /// rows with `a = 0` bound `x` alone and narrow `x_range`. Calls
    /// `f(upper, lower, x_range)` with the lines and the narrowed range.
    fn lines<R>(
        &self,
        next: (T, T),
        mut x_range: (T, T),
        f: impl FnOnce(&[(T, T)], &[(T, T)], (T, T)) -> R,
    ) -> R {
        let zero = T::zero();
        let two_d = self.d + self.d;
        let mut upper = [(zero, zero); 18];
        let mut lower = [(zero, zero); 18];
        let (mut nu, mut nl) = (0, 0);
        for r in &self.rows[..self.len] {
            if r.a == zero {
                // lo <= b x <= hi.
                if r.b > zero {
                    x_range.0 = x_range.0.max(r.lo / r.b);
                    x_range.1 = x_range.1.min(r.hi / r.b);
                } else if r.b < zero {
                    x_range.0 = x_range.0.max(r.hi / r.b);
                    x_range.1 = x_range.1.min(r.lo / r.b);
                } else if !(r.lo <= zero && r.hi >= zero) {
                    x_range = (T::one(), zero);
                }
                continue;
            }
            let (p, q_hi, q_lo) = (-r.b / r.a, r.hi / r.a, r.lo / r.a);
            if r.a > zero {
                upper[nu] = (p, q_hi);
                lower[nl] = (p, q_lo);
            } else {
                upper[nu] = (p, q_lo);
                lower[nl] = (p, q_hi);
            }
            nu += 1;
            nl += 1;
        }
        if two_d > zero {
            upper[nu] = (-T::one() / two_d, next.1 / two_d);
            lower[nl] = (-T::one() / two_d, next.0 / two_d);
            nu += 1;
            nl += 1;
        } else {
            // No step: the next node's x is this one's.
            x_range.0 = x_range.0.max(next.0);
            x_range.1 = x_range.1.min(next.1);
        }
        f(&upper[..nu], &lower[..nl], x_range)
    }

    /// The `x` in `[0, x_max]` from which some `u` keeps every constraint
    /// and lands in `next`: an interval, empty when its low end is above
    /// its high end.
    ///
    /// Some `u` exists at `x` where the gap `g(x) = min upper(x) - max
    /// lower(x)` is not negative. `g` is concave and piecewise linear, so
    /// its set `g >= 0` is an interval, and Newton's method on `g` from an
    /// end of the range moves monotonically to the interval's end, one
    /// active pair of lines at a time: exact in a few steps, where testing
    /// every pair of lines would take `upper x lower` products.
    fn feasible(&self, next: (T, T)) -> (T, T) {
        let zero = T::zero();
        let empty = (T::one(), zero);
        self.lines(next, (zero, self.x_max), |upper, lower, range| {
            // g and its slope at x, from the lowest upper and the highest
            // lower line there.
            let gap = |x: T| {
                let lowest = upper.iter().map(|&(p, q)| (p * x + q, p)).reduce(|a, b| {
                    if b.0 < a.0 {
                        b
                    } else {
                        a
                    }
                });
                let highest = lower.iter().map(|&(p, q)| (p * x + q, p)).reduce(|a, b| {
                    if b.0 > a.0 {
                        b
                    } else {
                        a
                    }
                });
                match (lowest, highest) {
                    (Some(u), Some(l)) => (u.0 - l.0, u.1 - l.1),
                    _ => (T::one(), zero),
                }
            };
            // From the range's end `x` toward the other end (`toward` = 1
            // to the right, -1 to the left): the first x with g >= 0.
            let end = |mut x: T, toward: T, stop: T| -> Option<T> {
                for _ in 0..NEWTON_STEPS {
                    let (g, slope) = gap(x);
                    if g >= zero {
                        return Some(x);
                    }
                    // g rises only toward the interval: elsewhere it is empty.
                    if !(slope * toward > zero) {
                        return None;
                    }
                    let moved = x - g / slope;
                    if !((moved - x) * toward > zero) {
                        // Below the resolution of x: the root is here.
                        return Some(x);
                    }
                    if (moved - stop) * toward > zero {
                        return None;
                    }
                    x = moved;
                }
                None
            };
            if !(range.0 <= range.1) {
                return empty;
            }
            match (
                end(range.0, T::one(), range.1),
                end(range.1, -T::one(), range.0),
            ) {
                (Some(lo), Some(hi)) => (lo, hi),
                _ => empty,
            }
        })
    }

    /// The largest `u` at `x` that keeps every constraint and lands in
    /// `next`.
    fn largest_u(&self, x: T, next: (T, T)) -> T {
        let huge = T::max_value().unwrap_or(T::one());
        self.lines(next, (T::zero(), self.x_max), |upper, _, _| {
            upper.iter().fold(huge, |best, &(p, q)| best.min(p * x + q))
        })
    }
}

/// The time-optimal traversal of `plan`'s path within `limits` (its jerk
/// limit is not used), on a grid of `nodes.len() - 1` intervals
/// ([`DEFAULT_NODES`] is the usual count): the bound below every timing of
/// the path, and the bang-bang timing that reaches it (module docs).
///
/// Errors: a kinematic failure of the path; [`Error::Infeasible`] with the
/// motor torque limit when no timing keeps it (the weight alone exceeds
/// it somewhere on the path); [`Error::BufferTooSmall`] for fewer nodes
/// than two per piece of the plan and one.
pub fn time_optimal<'a, T: Real>(
    robot: &Robot<T>,
    plan: &'a GatePlan<T>,
    limits: &ArmLimits<T>,
    nodes: &'a mut [Node<T>],
) -> Result<TimeOptimal<'a, T>, Error> {
    limits.validate()?;
    let n = nodes.len();
    place_nodes(plan, nodes).map_err(|needed| Error::BufferTooSmall { needed })?;
    let rho = robot.geometry().r2;
    let zero = T::zero();
    let huge = T::max_value().unwrap_or(T::one());
    // Arc length, tangent and curvature at the nodes, and their arms.
    let mut previous_tangent = Vector4::zeros();
    for i in 0..n {
        if i > 0 {
            nodes[i].s = nodes[i - 1].s + arc_length(plan, rho, nodes[i - 1].tau, nodes[i].tau);
        }
        // A node just before the next is a piece's left limit: its
        // tangent, where the plan rests, is the one of the motion before.
        let left = i + 1 < n && nodes[i + 1].tau - nodes[i].tau < plan.duration() * c(1e-5);
        let toward = if left { -T::one() } else { T::one() };
        let g = geometry_at(plan, rho, nodes[i].tau, toward);
        let pose = plan.pose(nodes[i].tau);
        nodes[i].point = robot.path_point(&pose, &g.tangent, &g.curvature)?;
        nodes[i].reachable = (zero, huge);
        // A sharp corner: the tangent turns with no length between the
        // nodes; the robot must stop there.
        if i > 0 {
            let turn = metric_norm(&(g.tangent - previous_tangent), rho);
            if turn > c(CORNER_TURN) && nodes[i].s - nodes[i - 1].s < c(CORNER_LENGTH) {
                nodes[i].reachable = (zero, zero);
            }
        }
        previous_tangent = g.tangent;
    }
    let infeasible = || Error::Infeasible {
        limit: if limits.torque_max.is_some() {
            crate::Limit::MotorTorque
        } else {
            crate::Limit::ArmAcceleration
        },
    };
    let step = |nodes: &[Node<T>], i: usize| {
        let d = nodes[i + 1].s - nodes[i].s;
        Step::new(&nodes[i].point, &nodes[i + 1].point, d, limits)
    };
    // Backward: from rest at the end.
    nodes[n - 1].reachable = (zero, zero);
    for i in (0..n - 1).rev() {
        let r = step(nodes, i).feasible(nodes[i + 1].reachable);
        let cap = nodes[i].reachable.1;
        if !(r.0 <= r.1) {
            return Err(infeasible());
        }
        nodes[i].reachable = (r.0.max(zero), r.1.min(cap));
        if nodes[i].reachable.0 > nodes[i].reachable.1 {
            return Err(infeasible());
        }
    }
    if nodes[0].reachable.0 > zero {
        return Err(infeasible());
    }
    // Forward: from rest at the start, as fast as the reachable sets let.
    let mut x = zero;
    let mut t = zero;
    for i in 0..n - 1 {
        let next = nodes[i + 1].reachable;
        let d = nodes[i + 1].s - nodes[i].s;
        let u = step(nodes, i).largest_u(x, next);
        let x_next = (x + (d + d) * u).max(next.0).min(next.1).max(zero);
        // The step's u from the clamped end, so that the timing is exact.
        let u = if d > zero {
            (x_next - x) / (d + d)
        } else {
            zero
        };
        nodes[i].x = x;
        nodes[i].u = u;
        nodes[i].t = t;
        let speed = x.sqrt() + x_next.sqrt();
        if d > zero {
            if speed > zero {
                t += (d + d) / speed;
            } else {
                // At rest at both ends (a step between two stops): speed
                // up and slow down at the step's largest s'' from rest.
                let most = step(nodes, i).largest_u(zero, (zero, huge));
                if !(most > zero) {
                    return Err(infeasible());
                }
                t += c::<T>(2.0) * (d / most).sqrt();
            }
        }
        x = x_next;
    }
    nodes[n - 1].x = x;
    nodes[n - 1].u = zero;
    nodes[n - 1].t = t;
    if !t.is_finite() {
        return Err(infeasible());
    }
    Ok(TimeOptimal { plan, nodes, rho })
}

/// Puts the nodes on the plan's pieces, denser where the plan's speed or
/// direction changes fast (module docs): each piece gets a share of the
/// nodes by its integral over the plan's time of the monitor
/// `1/T + |a| / (|v| + v_floor)` (which bounds both the rate of change of
/// the log of the speed and the turning rate of the tangent; `v_floor`,
/// a thousandth of the peak speed, caps it where the plan rests) and a
/// node just before its end (its left limit: a law's acceleration may jump
/// at the breakpoint), and inside a piece the nodes split that integral
/// evenly; the last node is the plan's end.
/// `Err(needed)` when there are too few nodes.
fn place_nodes<T: Real>(plan: &GatePlan<T>, nodes: &mut [Node<T>]) -> Result<(), usize> {
    let total = plan.duration();
    let (ends, count) = piece_ends(plan);
    let ends = &ends[..count];
    let pieces = ends.windows(2).filter(|w| w[1] > w[0]).count();
    let n = nodes.len();
    if n < 2 * pieces + 1 {
        return Err(2 * pieces + 1);
    }
    // The monitor on a pre-sampling of every piece, and its integrals.
    let mut peak_speed = T::zero();
    let speed = |s: T| {
        let st = plan.state(s);
        let v = st.velocity;
        (v.xyz().norm_squared() + v.w * v.w).sqrt()
    };
    for w in ends.windows(2) {
        for j in 0..=PRE {
            peak_speed = peak_speed.max(speed(w[0] + (w[1] - w[0]) * c(j as f64 / PRE as f64)));
        }
    }
    let floor = peak_speed * c(REST_FLOOR);
    let monitor = |s: T| {
        let st = plan.state(s);
        let (v, a) = (st.velocity, st.acceleration);
        let speed = (v.xyz().norm_squared() + v.w * v.w).sqrt();
        let accel = (a.xyz().norm_squared() + a.w * a.w).sqrt();
        T::one() / total + accel / (speed + floor)
    };
    let mut integral = [[T::zero(); PRE + 1]; super::sampling::MAX_PIECES];
    let mut sum = T::zero();
    for (p, w) in ends.windows(2).filter(|w| w[1] > w[0]).enumerate() {
        let h = (w[1] - w[0]) / c(PRE as f64);
        let mut prev = monitor(w[0] + h * c(ONE_SIDED_PRE));
        for j in 1..=PRE {
            let here = monitor(
                w[0] + h * c(j as f64)
                    - if j == PRE {
                        h * c(ONE_SIDED_PRE)
                    } else {
                        T::zero()
                    },
            );
            integral[p][j] = integral[p][j - 1] + (prev + here) * h * c(0.5);
            prev = here;
        }
        sum += integral[p][PRE];
    }
    // Nodes per piece: one plus its share of the spare ones (the largest
    // remainders get the rounding), so that all n are used, strictly
    // increasing.
    let spare = n - 1 - 2 * pieces;
    let mut counts = [1usize; super::sampling::MAX_PIECES];
    let mut left = spare;
    let mut remainders = [0.0f64; super::sampling::MAX_PIECES];
    for p in 0..pieces {
        let share = nalgebra::try_convert::<T, f64>(integral[p][PRE] / sum).unwrap_or(0.0);
        let exact = spare as f64 * share;
        // `as` truncates, which is the floor of a non-negative share.
        let whole = (exact as usize).min(left);
        counts[p] += whole;
        left -= whole;
        remainders[p] = exact - whole as f64;
    }
    while left > 0 {
        let p = (0..pieces)
            .max_by(|&a, &b| remainders[a].total_cmp(&remainders[b]))
            .unwrap_or(0);
        counts[p] += 1;
        remainders[p] = -1.0;
        left -= 1;
    }
    let mut k = 0;
    for (p, w) in ends.windows(2).filter(|w| w[1] > w[0]).enumerate() {
        let (a, b) = (w[0], w[1]);
        let (piece, m) = (integral[p][PRE], counts[p]);
        let h = (b - a) / c(PRE as f64);
        let mut seg = 0;
        for j in 0..m {
            // Where the integral reaches j/m of the piece's.
            let target = piece * c(j as f64 / m as f64);
            while seg < PRE - 1 && integral[p][seg + 1] < target {
                seg += 1;
            }
            let (lo, hi) = (integral[p][seg], integral[p][seg + 1]);
            let f = if hi > lo {
                (target - lo) / (hi - lo)
            } else {
                T::zero()
            };
            nodes[k].tau = a + h * (c::<T>(seg as f64) + f);
            k += 1;
        }
        nodes[k].tau = b - (b - a) * c(LEFT_LIMIT);
        k += 1;
    }
    for node in &mut nodes[k..] {
        node.tau = total;
    }
    Ok(())
}

impl<T: Real> TimeOptimal<'_, T> {
    /// The time-optimal duration (s): the bound.
    pub fn duration(&self) -> T {
        self.nodes[self.nodes.len() - 1].t
    }

    /// The plan whose path it follows.
    pub fn plan(&self) -> &GatePlan<T> {
        self.plan
    }

    /// The grid, with the timing at each node.
    pub fn nodes(&self) -> &[Node<T>] {
        self.nodes
    }

    /// The plan's time at which the path is `s` (m of arc) into the
    /// interval of nodes `i` and `i + 1`: Newton's method on the arc
    /// length, kept inside the interval.
    fn tau_at(&self, i: usize, s: T) -> T {
        let (a, b) = (&self.nodes[i], &self.nodes[i + 1]);
        if !(b.s > a.s) {
            return a.tau;
        }
        let (mut lo, mut hi) = (a.tau, b.tau);
        let frac = (s - a.s) / (b.s - a.s);
        let mut tau = a.tau + (b.tau - a.tau) * frac;
        for _ in 0..TAU_STEPS {
            let f = a.s + arc_length(self.plan, self.rho, a.tau, tau) - s;
            if f == T::zero() {
                // An exact root (the query on a node, most often).
                return tau;
            }
            if f > T::zero() {
                hi = tau;
            } else {
                lo = tau;
            }
            let w = metric_norm(&self.plan.state(tau).velocity, self.rho);
            let newton = if w > T::zero() { tau - f / w } else { lo };
            let next = if newton > lo && newton < hi {
                newton
            } else {
                (lo + hi) * c(0.5)
            };
            if next == tau || !(hi > lo) {
                // Converged to the resolution of the time.
                return next;
            }
            tau = next;
        }
        tau
    }

    /// Arc length, its speed and acceleration, and the plan's time there,
    /// at time `t` (s) of the timing: `(s, s', s'', tau)`.
    pub fn path_state(&self, t: T) -> (T, T, T, T) {
        let nodes = self.nodes;
        let last = nodes.len() - 1;
        if !(t > T::zero()) {
            return (T::zero(), T::zero(), T::zero(), T::zero());
        }
        if t >= nodes[last].t {
            return (nodes[last].s, T::zero(), T::zero(), nodes[last].tau);
        }
        // The interval holding t, by bisection on the node times.
        let (mut lo, mut hi) = (0, last);
        while hi - lo > 1 {
            let mid = (lo + hi) / 2;
            if nodes[mid].t <= t {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let node = &nodes[lo];
        let dt = t - node.t;
        let v0 = node.x.sqrt();
        let speed = (v0 + node.u * dt).max(T::zero());
        let s = (node.s + v0 * dt + node.u * dt * dt * c(0.5)).min(nodes[hi].s);
        (s, speed, node.u, self.tau_at(lo, s))
    }

    /// The pose, velocity `x_s s'` and acceleration `x_s s'' + x_ss s'^2`
    /// of the time-optimal timing at `t` (s).
    pub fn state(&self, t: T) -> CartesianState<T> {
        let (_, sd, sdd, tau) = self.path_state(t);
        let g = geometry_at(self.plan, self.rho, tau, T::one());
        CartesianState {
            pose: self.plan.pose(tau),
            velocity: g.tangent * sd,
            acceleration: g.tangent * sdd + g.curvature * (sd * sd),
        }
    }
}
