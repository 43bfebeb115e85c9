//! Forward position kinematics: Newton iteration on the four closure
//! equations with their analytic Jacobian.

use super::inverse::fork_dir;
use super::Robot;
use crate::real::{c, finite_vector, non_negative, positive, Real};
use crate::Error;
use nalgebra::{Matrix4, RowVector4, Vector3, Vector4};

/// Options of [`Robot::forward`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ForwardOptions<T> {
    /// Convergence tolerance on the Newton step (m; the rotation step is
    /// measured as r2 * dtheta).
    pub tolerance: T,
    /// Iteration cap.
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

impl<T: Real> Default for ForwardOptions<T> {
    /// Tolerance 100 machine epsilons (m), 50 iterations, default seed.
    fn default() -> Self {
        ForwardOptions {
            tolerance: T::default_epsilon() * c(100.0),
            max_iterations: 50,
            seed: None,
        }
    }
}

/// Largest Newton step (m) before the step is shortened.
const MAX_STEP: f64 = 0.05;
/// Largest Newton step in theta (rad).
const MAX_TURN: f64 = 0.1;

impl<T: Real> Robot<T> {
    /// Pose `(x, y, z, theta)` for the arm angles `alpha` (rad).
    ///
    /// Newton's method on `g_i(x) = (|m_i - l1 u_i|^2 - l2^2) / (2 l2) = 0`
    /// whose gradient rows are `(w_i^T, w_i.(z x (p_i - l1 u_i)))`, the
    /// rows of `J_x`, from `options.seed` or, without one, from a scan of
    /// theta (below). The four angles can close at more than one pose
    /// (assembly modes that differ in theta): a seed near the true pose
    /// (the previous cycle's, in a controller) returns that pose; the
    /// default returns the one nearest theta = 0. The answer is checked
    /// by running the inverse kinematics on it: no convergence within the
    /// cap, or a pose whose angles differ from `alpha`, is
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
        if let Some(seed) = options.seed {
            finite_vector(&seed, "seed")?;
            return self
                .newton(&arms, seed, tol, options.max_iterations)
                .and_then(|x| self.confirm(alpha, x, tol));
        }
        // Default seeds. For a fixed theta the translation is closed
        // form: the platform centre is a rod length l2 from the three
        // points c_i = a_i + l1 u_i - p_i(theta) of chains 1-3 (the
        // trilateration of a delta robot), below them. What is left is
        // one equation in theta, g(theta) = |r(theta) - c_4| - l2 = 0,
        // whose sign changes on a grid of SCAN_STEP bracket every
        // assembly mode with |theta| <= THETA_SCAN. Newton on all four
        // equations polishes each bracket, and of the confirmed poses the
        // one nearest theta = 0 is returned.
        let at = |k: i32| {
            let theta = c::<T>(THETA_SCAN * k as f64 / SCAN_STEPS as f64);
            self.trilaterate(&arms, theta)
                .map(|(r, g)| (Vector4::new(r.x, r.y, r.z, theta), g))
        };
        let mut result: Result<Vector4<T>, Error> = Err(Error::NoConvergence);
        // Rings of brackets outward from theta = 0: (0, +-step), then
        // (+-step, +-2 step), ...; a root found in one ring is nearer
        // theta = 0 than any in the next.
        for ring in 0..SCAN_STEPS {
            for sign in [1, -1] {
                let (Some((x0, g0)), Some((x1, g1))) = (at(sign * ring), at(sign * (ring + 1)))
                else {
                    continue;
                };
                if g0 * g1 > T::zero() {
                    continue;
                }
                // The secant point of the bracket as the seed.
                let w = if g0 == g1 { c(0.5) } else { g0 / (g0 - g1) };
                let found = self.newton(&arms, x0 + (x1 - x0) * w, tol, options.max_iterations);
                match (found.and_then(|x| self.confirm(alpha, x, tol)), result) {
                    (Ok(x), Ok(best)) if x.w.abs() >= best.w.abs() => {}
                    (Err(_), Ok(_)) => {}
                    (found, _) => result = found,
                }
            }
            if result.is_ok() {
                break;
            }
        }
        result
    }

    /// Translation at rotation `theta` closing chains 1-3 (the lower of
    /// the two trilateration points), and the closure error of chain 4
    /// there (m); `None` if the three spheres do not meet.
    fn trilaterate(&self, arms: &[(T, T); 4], theta: T) -> Option<(Vector3<T>, T)> {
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
        let mut n = axb / area2.sqrt();
        if n.z > T::zero() {
            n = -n;
        }
        let r = o + n * h2.sqrt();
        Some((r, (r - centre(3)).norm() - g.l2))
    }

    /// Damped Newton iteration on the closure equations from `x`.
    fn newton(
        &self,
        arms: &[(T, T); 4],
        mut x: Vector4<T>,
        tol: T,
        iterations: u32,
    ) -> Result<Vector4<T>, Error> {
        let r2 = self.geometry().r2;
        let mut res = self.closure(arms, &x).0;
        for _ in 0..iterations {
            let jac = self.closure(arms, &x).1;
            let mut step = jac.lu().solve(&(-res)).ok_or(Error::ParallelSingularity)?;
            let len = (step.xyz().norm_squared() + r2 * r2 * step.w * step.w).sqrt();
            if !len.is_finite() {
                return Err(Error::NoConvergence);
            }
            if len > c(MAX_STEP) {
                step *= c::<T>(MAX_STEP) / len;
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

    /// Accepts `x` only if the inverse kinematics returns `alpha` there.
    fn confirm(&self, alpha: &Vector4<T>, x: Vector4<T>, tol: T) -> Result<Vector4<T>, Error> {
        let back = self.inverse(&x).map_err(|_| Error::NoConvergence)?;
        let worst = (back - alpha).amax();
        if worst <= non_negative(tol, "tolerance")?.sqrt() {
            Ok(x)
        } else {
            Err(Error::NoConvergence)
        }
    }
}
