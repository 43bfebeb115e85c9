//! Forward position kinematics: Newton iteration on the four closure
//! equations with their analytic Jacobian.

use crate::geometry::Robot;
use crate::kinematics::check_pose;
use crate::real::{c, non_negative, positive, Real};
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
    /// Starting pose; `None` starts at (0, 0, work_plane_z, 0).
    pub seed: Option<Vector4<T>>,
}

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

impl<T: Real> Robot<T> {
    /// Pose `(x, y, z, theta)` for the arm angles `alpha` (rad).
    ///
    /// Newton's method on `g_i(x) = (|m_i - l1 u_i|^2 - l2^2) / (2 l2) = 0`
    /// whose gradient rows are `(w_i^T, w_i.(z x (p_i - l1 u_i)))`, the
    /// rows of `J_x`. The answer is checked by running the inverse
    /// kinematics on it: a pose of another assembly mode, or no
    /// convergence within the cap, is [`Error::NoConvergence`], never a
    /// wrong answer.
    pub fn forward(&self, alpha: &Vector4<T>, options: &ForwardOptions<T>) -> Result<Vector4<T>, Error> {
        check_pose(alpha, "alpha")?;
        let tol = positive(options.tolerance, "tolerance")?;
        let g = *self.geometry();
        let mut x = options
            .seed
            .unwrap_or_else(|| Vector4::new(T::zero(), T::zero(), self.limits().work_plane_z, T::zero()));
        check_pose(&x, "seed")?;
        let arms: [(T, T); 4] = [alpha[0].sin_cos(), alpha[1].sin_cos(), alpha[2].sin_cos(), alpha[3].sin_cos()];
        for _ in 0..options.max_iterations {
            let (st, ct) = x.w.sin_cos();
            let r = x.xyz();
            let mut jac = Matrix4::zeros();
            let mut res = Vector4::zeros();
            for (i, &(sa, ca)) in arms.iter().enumerate() {
                let dir = match i {
                    0 => (ct, st),
                    1 => (-st, ct),
                    2 => (-ct, -st),
                    _ => (st, -ct),
                };
                let pl = self.platform[i];
                let p = Vector3::new(ct * pl.x - st * pl.y, st * pl.x + ct * pl.y, T::zero());
                let u = Vector3::new(dir.0 * ca, dir.1 * ca, -sa);
                let q = r + p - self.anchors[i] - u * g.l1;
                let zxpl = Vector3::new(-(p.y - g.l1 * u.y), p.x - g.l1 * u.x, T::zero());
                res[i] = (q.norm_squared() - g.l2 * g.l2) / (g.l2 + g.l2);
                jac.set_row(i, &(RowVector4::new(q.x, q.y, q.z, q.dot(&zxpl)) / g.l2));
            }
            let mut step = jac.lu().solve(&(-res)).ok_or(Error::ParallelSingularity)?;
            let len = (step.xyz().norm_squared() + g.r2 * g.r2 * step.w * step.w).sqrt();
            if !len.is_finite() {
                return Err(Error::NoConvergence);
            }
            if len > c(MAX_STEP) {
                step *= c::<T>(MAX_STEP) / len;
            }
            x += step;
            if len <= tol {
                return self.confirm(alpha, x, tol);
            }
        }
        Err(Error::NoConvergence)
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
