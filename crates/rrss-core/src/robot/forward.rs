//! Forward position kinematics: Newton iteration on the four closure
//! equations with their analytic Jacobian.

use super::inverse::fork_dir;
use super::Robot;
use crate::real::{c, finite_vector, positive, Real};
use crate::Error;
use nalgebra::{Matrix4, RowVector4, Vector3, Vector4};

/// Options of [`Robot::forward`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ForwardOptions<T> {
    /// Largest difference between the given arm angles and those of the
    /// returned pose (rad): the answer is checked against it.
    pub tolerance: T,
    /// Iteration cap of Newton's method.
    pub max_iterations: u32,
    /// Starting pose for Newton's method (the previous pose, in a
    /// controller); `None` scans theta over +-[`THETA_SCAN`] rad and
    /// returns the solution nearest theta = 0 (see [`Robot::forward`]).
    pub seed: Option<Vector4<T>>,
}

/// Half-width of the default seed scan in theta (rad).
pub const THETA_SCAN: f64 = 1.0;
/// Grid intervals of the default seed scan on each side of theta = 0
/// (a step of 0.05 rad).
const SCAN_STEPS: i32 = 20;
/// Regula falsi (Illinois) steps of the one-dimensional solve in theta.
const BRACKET_STEPS: usize = 60;

impl<T: Real> Default for ForwardOptions<T> {
    /// Tolerance 100 machine epsilons (rad), 50 iterations, default seed.
    fn default() -> Self {
        ForwardOptions {
            tolerance: T::default_epsilon() * c(100.0),
            max_iterations: 50,
            seed: None,
        }
    }
}

/// Largest Newton step, as a share of the arm length l1.
const MAX_STEP: f64 = 0.25;
/// Largest Newton step in theta (rad).
const MAX_TURN: f64 = 0.1;

/// The two points that close chains 1-3 at one theta, on either side of
/// the plane of the three sphere centres c_1, c_2, c_3: along
/// `(c_1 - c_3) x (c_2 - c_3)` or against it. Unlike "below" and "above",
/// this labelling is continuous in theta, also where the plane is vertical.
#[derive(Clone, Copy)]
enum Side {
    Along,
    Against,
}

impl<T: Real> Robot<T> {
    /// Pose `(x, y, z, theta)` for the arm angles `alpha` (rad).
    ///
    /// Newton's method on `g_i(x) = (|m_i - l1 u_i|^2 - l2^2) / (2 l2) = 0`
    /// whose gradient rows are `(w_i^T, w_i.(z x (p_i - l1 u_i)))`, the
    /// rows of `J_x`, from `options.seed` or, without one, from a scan of
    /// theta (below). The four angles can close at more than one pose
    /// (assembly modes that differ in theta): a seed near the true pose
    /// (the previous cycle's, in a controller) returns that pose; the
    /// default returns the one nearest theta = 0 within +-[`THETA_SCAN`].
    /// The answer is checked by running the inverse kinematics on it: no
    /// convergence within the cap, or a pose whose angles differ from
    /// `alpha` by more than `options.tolerance`, is
    /// [`Error::NoConvergence`], never a wrong answer.
    pub fn forward(
        &self,
        alpha: &Vector4<T>,
        options: &ForwardOptions<T>,
    ) -> Result<Vector4<T>, Error> {
        finite_vector(alpha, "alpha")?;
        let tol = positive(options.tolerance, "tolerance")?;
        let arms = [
            alpha[0].sin_cos(),
            alpha[1].sin_cos(),
            alpha[2].sin_cos(),
            alpha[3].sin_cos(),
        ];
        // Newton stops on steps below what moves an arm by a tenth of the
        // tolerance, or below the rounding of the pose's coordinates.
        let g = self.geometry();
        let step_tol = (tol * g.l1 * c(0.1)).max(T::default_epsilon() * (g.l1 + g.l2) * c(4.0));
        if let Some(seed) = options.seed {
            finite_vector(&seed, "seed")?;
            return self
                .newton(&arms, seed, step_tol, options.max_iterations)
                .and_then(|x| self.confirm(alpha, x, tol));
        }
        // Default seeds. For a fixed theta the translation is closed
        // form: the platform centre is a rod length l2 from the three
        // points c_i = a_i + l1 u_i - p_i(theta) of chains 1-3 (the
        // trilateration of a delta robot), on either side of their plane
        // ([`Side`]).
        // What is left is one equation in theta per side,
        // g(theta) = |r(theta) - c_4| - l2 = 0, whose sign changes on a
        // grid of SCAN_STEP bracket every assembly mode with
        // |theta| <= THETA_SCAN. Each bracket is solved in theta alone
        // (regula falsi, the root stays inside it), Newton on all four
        // equations polishes the pose, and of the confirmed poses the one
        // nearest theta = 0 is returned.
        let step = c::<T>(THETA_SCAN / SCAN_STEPS as f64);
        let mut result: Result<Vector4<T>, Error> = Err(Error::NoConvergence);
        // Rings of brackets outward from theta = 0: (0, +-step), then
        // (+-step, +-2 step), ...; a root found in one ring is nearer
        // theta = 0 than any in the next.
        for ring in 0..SCAN_STEPS {
            for sign in [1, -1] {
                let (t0, t1) = (
                    step * c(f64::from(sign * ring)),
                    step * c(f64::from(sign * (ring + 1))),
                );
                for side in [Side::Along, Side::Against] {
                    let Some(theta) = self.bracketed_root(&arms, side, t0, t1) else {
                        continue;
                    };
                    let Some((r, _)) = self.trilaterate(&arms, theta, side) else {
                        continue;
                    };
                    let seed = Vector4::new(r.x, r.y, r.z, theta);
                    let found = self
                        .newton(&arms, seed, step_tol, options.max_iterations)
                        .and_then(|x| self.confirm(alpha, x, tol))
                        // The polished pose must be the bracket's root,
                        // not a mode Newton wandered off to.
                        .and_then(|x| {
                            let (lo, hi) = (t0.min(t1) - step, t0.max(t1) + step);
                            if x.w >= lo && x.w <= hi {
                                Ok(x)
                            } else {
                                Err(Error::NoConvergence)
                            }
                        });
                    match (found, result) {
                        (Ok(x), Ok(best)) if x.w.abs() >= best.w.abs() => {}
                        (Err(_), Ok(_)) => {}
                        (found, _) => result = found,
                    }
                }
            }
            if result.is_ok() {
                break;
            }
        }
        result
    }

    /// The root in theta of the closure error of chain 4 on `side` inside
    /// `[t0, t1]` (rad), if its sign changes there: regula falsi with the
    /// Illinois modification, which keeps the root bracketed.
    fn bracketed_root(&self, arms: &[(T, T); 4], side: Side, t0: T, t1: T) -> Option<T> {
        let g = |theta: T| self.trilaterate(arms, theta, side).map(|(_, g)| g);
        let (mut a, mut b) = (t0, t1);
        // Where the three spheres stop meeting inside the bracket, its end
        // moves to the last theta where they still do (bisection on that
        // edge), so a root between the edge and the other end is kept.
        match (g(a), g(b)) {
            (Some(_), Some(_)) => {}
            (Some(_), None) => b = self.meeting_edge(arms, side, a, b),
            (None, Some(_)) => a = self.meeting_edge(arms, side, b, a),
            (None, None) => return None,
        }
        let (mut ga, mut gb) = (g(a)?, g(b)?);
        if ga * gb > T::zero() {
            return None;
        }
        let half: T = c(0.5);
        let mut last = 0i8;
        for _ in 0..BRACKET_STEPS {
            if ga == gb || (b - a).abs() <= T::default_epsilon() * (a.abs() + b.abs()) {
                break;
            }
            let m = b - gb * (b - a) / (gb - ga);
            let Some(gm) = g(m) else { break };
            if gm == T::zero() {
                return Some(m);
            }
            if gm * gb < T::zero() {
                (a, ga) = (b, gb);
                last = 0;
            } else {
                // The same end kept twice: halve its value (Illinois).
                if last == 1 {
                    ga *= half;
                }
                last = 1;
            }
            (b, gb) = (m, gm);
        }
        Some(if ga.abs() < gb.abs() { a } else { b })
    }

    /// The theta between `inside` (where chains 1-3 close) and `outside`
    /// (where they do not) nearest `outside` at which they still close,
    /// by bisection to the scalar's resolution.
    fn meeting_edge(&self, arms: &[(T, T); 4], side: Side, mut inside: T, mut outside: T) -> T {
        for _ in 0..BRACKET_STEPS {
            let mid = (inside + outside) * c(0.5);
            if mid == inside || mid == outside {
                break;
            }
            if self.trilaterate(arms, mid, side).is_some() {
                inside = mid;
            } else {
                outside = mid;
            }
        }
        inside
    }

    /// Translation at rotation `theta` closing chains 1-3 (the point on
    /// `side` of their sphere centres' plane), and the closure error of
    /// chain 4 there (m); `None` if the three spheres do not meet.
    fn trilaterate(&self, arms: &[(T, T); 4], theta: T, side: Side) -> Option<(Vector3<T>, T)> {
        let g = self.geometry();
        let (st, ct) = theta.sin_cos();
        let centre = |i: usize| {
            let (sa, ca) = arms[i];
            let dir = fork_dir(i, st, ct);
            self.anchor(i) + Vector3::new(dir.0 * ca, dir.1 * ca, -sa) * g.l1
                - self.platform_point(i, st, ct)
        };
        let (c1, c2, c3) = (centre(0), centre(1), centre(2));
        // Circumcentre o of the triangle c1 c2 c3 and the unit normal n of
        // its plane; the points a distance l2 from all three are o +- h n.
        let (a, b) = (c1 - c3, c2 - c3);
        let axb = a.cross(&b);
        let area2 = axb.norm_squared();
        if area2 <= T::default_epsilon() * (a.norm_squared() * b.norm_squared()) {
            return None;
        }
        let o = c3 + (b * a.norm_squared() - a * b.norm_squared()).cross(&axb) / (area2 + area2);
        let h2 = g.l2 * g.l2 - (c1 - o).norm_squared();
        if h2 < T::zero() {
            return None;
        }
        let n = match side {
            Side::Along => axb / area2.sqrt(),
            Side::Against => -axb / area2.sqrt(),
        };
        let r = o + n * h2.sqrt();
        Some((r, (r - centre(3)).norm() - g.l2))
    }

    /// Damped Newton iteration on the closure equations from `x`, until a
    /// step is below `tol` (m) or the residuals are at the rounding level
    /// of the robot's dimensions (where a shallow closure, a poorly
    /// conditioned pose, would make the steps rounding noise).
    fn newton(
        &self,
        arms: &[(T, T); 4],
        mut x: Vector4<T>,
        tol: T,
        iterations: u32,
    ) -> Result<Vector4<T>, Error> {
        let g = self.geometry();
        let (r2, max_step) = (g.r2, c::<T>(MAX_STEP) * g.l1);
        let noise = T::default_epsilon() * (g.l1 + g.l2) * c(2.0);
        let mut res = self.closure(arms, &x).0;
        for _ in 0..iterations {
            if res.amax() <= noise {
                return Ok(x);
            }
            let jac = self.closure(arms, &x).1;
            let mut step = jac.lu().solve(&(-res)).ok_or(Error::NoConvergence)?;
            let len = (step.xyz().norm_squared() + r2 * r2 * step.w * step.w).sqrt();
            if !len.is_finite() {
                return Err(Error::NoConvergence);
            }
            if len > max_step {
                step *= max_step / len;
            }
            if step.w.abs() > c(MAX_TURN) {
                step *= c::<T>(MAX_TURN) / step.w.abs();
            }
            // Backtrack until the residual decreases (or the step is tiny).
            let norm = res.norm();
            let mut trial = x + step;
            let mut trial_res = self.closure(arms, &trial).0;
            for _ in 0..30 {
                if trial_res.norm() < norm || len <= tol {
                    break;
                }
                step *= c::<T>(0.5);
                trial = x + step;
                trial_res = self.closure(arms, &trial).0;
            }
            x = trial;
            res = trial_res;
            if len <= tol {
                return Ok(x);
            }
        }
        Err(Error::NoConvergence)
    }

    /// Closure residuals `g_i(x)` (m) and their gradient rows at `x`.
    fn closure(&self, arms: &[(T, T); 4], x: &Vector4<T>) -> (Vector4<T>, Matrix4<T>) {
        let g = self.geometry();
        let (st, ct) = x.w.sin_cos();
        let r = x.xyz();
        let mut jac = Matrix4::zeros();
        let mut res = Vector4::zeros();
        for (i, &(sa, ca)) in arms.iter().enumerate() {
            let dir = fork_dir(i, st, ct);
            let p = self.platform_point(i, st, ct);
            let u = Vector3::new(dir.0 * ca, dir.1 * ca, -sa);
            let q = r + p - self.anchor(i) - u * g.l1;
            // d q / d theta = z x (p - l1 u).
            let zxpl = Vector3::new(-(p.y - g.l1 * u.y), p.x - g.l1 * u.x, T::zero());
            res[i] = (q.norm_squared() - g.l2 * g.l2) / (g.l2 + g.l2);
            jac.set_row(i, &(RowVector4::new(q.x, q.y, q.z, q.dot(&zxpl)) / g.l2));
        }
        (res, jac)
    }

    /// Accepts `x` only if the inverse kinematics returns `alpha` there,
    /// to `tol` (rad).
    fn confirm(&self, alpha: &Vector4<T>, x: Vector4<T>, tol: T) -> Result<Vector4<T>, Error> {
        let back = self.inverse(&x).map_err(|_| Error::NoConvergence)?;
        if (back - alpha).amax() <= tol {
            Ok(x)
        } else {
            Err(Error::NoConvergence)
        }
    }
}
