//! Inverse kinematics, Jacobian and the arm velocity and acceleration
//! maps of the 4-RR(SS)2 robot (paper section 2, eq. 1-6), derived afresh.
//!
//! Pose, velocity and acceleration are `Vector4 = (x, y, z, theta)` and
//! their derivatives (m, rad; the paper's `x = (r^T, theta)^T`); arm
//! angles are `Vector4 = (alpha_1, .., alpha_4)` (rad, 0 horizontal,
//! positive down).
//!
//! ## Closure (eq. 1)
//! With `m_i = r + p_i - a_i` (from A'_i to P'_i) and the rod vector
//! `q_i = l2 w_i = m_i - l1 u_i`, every chain satisfies `|q_i|^2 = l2^2`.
//! The fork turns with the platform, so the arm direction is
//! `u_i = (c_i cos a, s_i cos a, -sin a)` with `(c_i, s_i)` the direction
//! of `theta + gamma_i`, and the arm axis is `v_i = (-s_i, c_i, 0)`;
//! `du/dalpha = v x u`, `du/dtheta = z x u`.
//!
//! ## Position (eq. 4, corrected)
//! Expanding the closure: `E cos a + F sin a = C` with
//! `E = 2 l1 (m_x c_i + m_y s_i)`, `F = -2 l1 m_z`,
//! `C = |m|^2 + l1^2 - l2^2`. With `R = sqrt(E^2 + F^2)`,
//! `D = sqrt(R^2 - C^2)` and the branch sign `s` (-1 elbow out):
//! `a = atan2(F C + s E D, E C - s F D)`, which is the half-angle form
//! `tan(a/2) = (F - s D) / (E + C)`; the paper prints the denominator
//! as `B^2 - C^2` (see docs/paper-errata.md). `D = 2 l1 l2 |w.(v x u)|`,
//! so `D / (2 l1 l2)` is the transmission index of the chain.
//!
//! ## Velocity (eq. 5)
//! Differentiating `q.q = l2^2`: `q . (m' - l1 u') = 0` with
//! `m' = r' + theta' z x p` and `u' = theta' z x u + alpha' v x u`:
//! `l1 q.(v x u) alpha' = q.r' + theta' q.(z x (p - l1 u))`.
//! So `J = J_q^-1 J_x` with `J_q = diag(l1 w.(v x u))` and the rows of
//! `J_x` equal to `(w^T, w.(z x (p - l1 u)))`; the paper prints the
//! rotation entry with the opposite sign, `z x (l1 u - p)`.
//!
//! ## Acceleration (eq. 6)
//! Differentiating again, `q.q'' + |q'|^2 = 0`, gives
//! `alpha'' = J x'' + f(x')` with
//! `f_i = (|q'|^2 - theta'^2 q.p - l1 theta' q.(z x u') - l1 alpha' q.(v' x u + v x u')) / (l1 q.(v x u))`,
//! `v' = theta' z x v`, `q' = m' - l1 u'`.

use crate::atan::atan2;
use crate::geometry::{Branch, Robot};
use crate::real::{c, Real};
use crate::Error;
use nalgebra::{Matrix4, Vector3, Vector4};

/// Arm angles, angular velocities and angular accelerations (rad, rad/s, rad/s^2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointState<T> {
    /// alpha_1..4 (rad).
    pub q: Vector4<T>,
    /// d alpha / dt (rad/s).
    pub qd: Vector4<T>,
    /// d^2 alpha / dt^2 (rad/s^2).
    pub qdd: Vector4<T>,
}

/// How far a pose is from singularities.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Conditioning<T> {
    /// 2-norm condition number of J with its rotation column divided by
    /// r2 (so that every column maps m/s to rad/s).
    pub condition: T,
    /// Transmission index `|w_i.(v_i x u_i)|` of each chain (0 serial-singular, 1 best).
    pub transmission: Vector4<T>,
    /// Normalized `|det J_x|` (unit rows, rotation column divided by r2):
    /// 0 parallel-singular, 1 best.
    pub parallel: T,
}

/// The arm angle of one chain with the intermediate results of eq. (4).
#[derive(Clone, Copy)]
struct Solved<T> {
    alpha: T,
    /// R^2 cos(alpha) and R^2 sin(alpha), and R^2.
    rc: T,
    rs: T,
    r2: T,
    dir: (T, T),
    p: Vector3<T>,
    m: Vector3<T>,
}

/// One chain solved at one pose.
#[derive(Clone, Copy)]
struct Chain<T> {
    alpha: T,
    /// Fork direction (c_i, s_i) of theta + gamma_i.
    dir: (T, T),
    /// sin, cos of alpha.
    sa: T,
    ca: T,
    p: Vector3<T>,
    q: Vector3<T>,
}

impl<T: Real> Chain<T> {
    fn u(&self) -> Vector3<T> {
        Vector3::new(self.dir.0 * self.ca, self.dir.1 * self.ca, -self.sa)
    }
    /// v x u = du/dalpha.
    fn v_cross_u(&self) -> Vector3<T> {
        Vector3::new(-self.dir.0 * self.sa, -self.dir.1 * self.sa, -self.ca)
    }
    fn v(&self) -> Vector3<T> {
        Vector3::new(-self.dir.1, self.dir.0, T::zero())
    }
}

/// z x a for a 3-vector.
#[inline]
fn zx<T: Real>(a: &Vector3<T>) -> Vector3<T> {
    Vector3::new(-a.y, a.x, T::zero())
}

/// Direction of theta + gamma_i, gamma_i = i pi/2 (i = 0..3): exact quarter turns.
#[inline]
pub(crate) fn fork_dir<T: Real>(i: usize, s: T, c: T) -> (T, T) {
    match i {
        0 => (c, s),
        1 => (-s, c),
        2 => (-c, -s),
        _ => (s, -c),
    }
}

pub(crate) fn check_pose<T: Real>(x: &Vector4<T>, name: &'static str) -> Result<(), Error> {
    if x.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(Error::NonFinite(name))
    }
}

impl<T: Real> Robot<T> {
    /// Solves the arm angle of chain `i` (0-based) at position `r` with
    /// (sin, cos) of theta; everything the velocity level needs is kept.
    #[inline]
    fn solve(&self, i: usize, r: &Vector3<T>, st: T, ct: T) -> Result<Solved<T>, Error> {
        let g = self.geometry();
        let lim = self.limits();
        let chain = (i + 1) as u8;
        let dir = fork_dir(i, st, ct);
        let pl = self.platform[i];
        let p = Vector3::new(ct * pl.x - st * pl.y, st * pl.x + ct * pl.y, T::zero());
        let m = r + p - self.anchors[i];
        let two_l1 = g.l1 + g.l1;
        let e = two_l1 * (m.x * dir.0 + m.y * dir.1);
        let f = -two_l1 * m.z;
        let cc = m.norm_squared() + g.l1 * g.l1 - g.l2 * g.l2;
        let r2 = e * e + f * f;
        let d2 = r2 - cc * cc;
        if !(d2 >= T::zero()) {
            return Err(Error::Unreachable { chain });
        }
        // Transmission D / (2 l1 l2) >= margin, compared squared.
        let margin = lim.min_transmission * two_l1 * g.l2;
        if d2 < margin * margin {
            return Err(Error::SerialSingularity { chain });
        }
        let d = d2.sqrt();
        let s = match lim.branch {
            Branch::ElbowOut => -T::one(),
            Branch::ElbowIn => T::one(),
        };
        // R^2 (cos a, sin a): the solution of E cos + F sin = C on the
        // circle of radius R = sqrt(E^2 + F^2), taken with branch sign s.
        let (rc, rs) = (e * cc - s * f * d, f * cc + s * e * d);
        let alpha = atan2(rs, rc);
        if !(alpha >= lim.alpha_min && alpha <= lim.alpha_max) {
            return Err(Error::JointLimit { chain });
        }
        Ok(Solved {
            alpha,
            rc,
            rs,
            r2,
            dir,
            p,
            m,
        })
    }

    /// Solves chain `i` with its direction vectors, for the velocity level.
    #[inline]
    fn chain(&self, i: usize, r: &Vector3<T>, st: T, ct: T) -> Result<Chain<T>, Error> {
        let k = self.solve(i, r, st, ct)?;
        let (ca, sa) = (k.rc / k.r2, k.rs / k.r2);
        let u = Vector3::new(k.dir.0 * ca, k.dir.1 * ca, -sa);
        Ok(Chain {
            alpha: k.alpha,
            dir: k.dir,
            sa,
            ca,
            p: k.p,
            q: k.m - u * self.geometry().l1,
        })
    }

    fn chains(&self, x: &Vector4<T>) -> Result<[Chain<T>; 4], Error> {
        check_pose(x, "pose")?;
        let r = x.xyz();
        let (st, ct) = x.w.sin_cos();
        Ok([
            self.chain(0, &r, st, ct)?,
            self.chain(1, &r, st, ct)?,
            self.chain(2, &r, st, ct)?,
            self.chain(3, &r, st, ct)?,
        ])
    }

    /// Arm angles for pose `x = (x, y, z, theta)` (m, rad), eq. (1), (4).
    ///
    /// Errors name the chain: out of reach, too close to a serial
    /// singularity (transmission below `min_transmission`), or outside
    /// the joint limits. Parallel singularities are not checked here (this
    /// is the hot path of the setpoint stream) but by
    /// [`Robot::inverse_checked`], [`Robot::joint_state`] and therefore by
    /// every k_mix selection, which samples the whole path.
    ///
    /// ```
    /// use rrss_core::geometry::Robot;
    /// use nalgebra::Vector4;
    /// let robot = Robot::<f64>::default();
    /// let q = robot.inverse(&Vector4::new(0.0, 0.0, -0.45, 0.0)).unwrap();
    /// assert!(q.iter().all(|a| a.cos() > 0.0));
    /// ```
    pub fn inverse(&self, x: &Vector4<T>) -> Result<Vector4<T>, Error> {
        check_pose(x, "pose")?;
        let r = x.xyz();
        let (st, ct) = x.w.sin_cos();
        Ok(Vector4::new(
            self.solve(0, &r, st, ct)?.alpha,
            self.solve(1, &r, st, ct)?.alpha,
            self.solve(2, &r, st, ct)?.alpha,
            self.solve(3, &r, st, ct)?.alpha,
        ))
    }

    /// Arm angles for pose `x` with every check, the parallel-singularity
    /// margin included: the robot's reachability test.
    pub fn inverse_checked(&self, x: &Vector4<T>) -> Result<Vector4<T>, Error> {
        let z = Vector4::zeros();
        Ok(self.joint_state(x, &z, &z)?.q)
    }

    /// Arm angles, angular velocities and angular accelerations for a
    /// pose `x`, velocity `xd` and acceleration `xdd` (eq. 4-6).
    pub fn joint_state(
        &self,
        x: &Vector4<T>,
        xd: &Vector4<T>,
        xdd: &Vector4<T>,
    ) -> Result<JointState<T>, Error> {
        check_pose(xd, "velocity")?;
        check_pose(xdd, "acceleration")?;
        let ch = self.chains(x)?;
        let l1 = self.geometry().l1;
        let (rd, thd) = (xd.xyz(), xd.w);
        let (rdd, thdd) = (xdd.xyz(), xdd.w);
        let mut out = JointState {
            q: Vector4::zeros(),
            qd: Vector4::zeros(),
            qdd: Vector4::zeros(),
        };
        let mut jx = Matrix4::zeros();
        for (i, k) in ch.iter().enumerate() {
            let u = k.u();
            let vxu = k.v_cross_u();
            let den = l1 * k.q.dot(&vxu);
            let rot = k.q.dot(&(zx(&k.p) - zx(&u) * l1));
            let ad = (k.q.dot(&rd) + thd * rot) / den;
            // Velocity-product term f_i of eq. (6).
            let ud = zx(&u) * thd + vxu * ad;
            let qd = rd + zx(&k.p) * thd - ud * l1;
            let vd = zx(&k.v()) * thd;
            let num = qd.norm_squared()
                - thd * thd * k.q.dot(&k.p)
                - l1 * thd * k.q.dot(&zx(&ud))
                - l1 * ad * k.q.dot(&(vd.cross(&u) + k.v().cross(&ud)));
            let add = (k.q.dot(&rdd) + thdd * rot + num) / den;
            out.q[i] = k.alpha;
            out.qd[i] = ad;
            out.qdd[i] = add;
            jx.set_row(
                i,
                &nalgebra::RowVector4::new(k.q.x, k.q.y, k.q.z, rot / self.geometry().r2),
            );
        }
        if parallel_measure(&jx) < self.limits().min_parallel {
            return Err(Error::ParallelSingularity);
        }
        Ok(out)
    }

    /// The 4x4 Jacobian `J` of eq. (5): `alpha' = J x'` (rows in rad per
    /// m, last column rad per rad).
    pub fn jacobian(&self, x: &Vector4<T>) -> Result<Matrix4<T>, Error> {
        let ch = self.chains(x)?;
        let l1 = self.geometry().l1;
        let mut j = Matrix4::zeros();
        for (i, k) in ch.iter().enumerate() {
            let u = k.u();
            let den = l1 * k.q.dot(&k.v_cross_u());
            let rot = k.q.dot(&(zx(&k.p) - zx(&u) * l1));
            j.set_row(
                i,
                &(nalgebra::RowVector4::new(k.q.x, k.q.y, k.q.z, rot) / den),
            );
        }
        Ok(j)
    }

    /// Condition number, transmission indices and the parallel-singularity
    /// measure at pose `x`.
    pub fn conditioning(&self, x: &Vector4<T>) -> Result<Conditioning<T>, Error> {
        let ch = self.chains(x)?;
        let g = self.geometry();
        let mut scaled = self.jacobian(x)?;
        for i in 0..4 {
            scaled[(i, 3)] /= g.r2;
        }
        let sv = scaled
            .try_svd(false, false, T::default_epsilon() * c(16.0), 200)
            .ok_or(Error::NoConvergence)?
            .singular_values;
        let mut jx = Matrix4::zeros();
        let mut transmission = Vector4::zeros();
        for (i, k) in ch.iter().enumerate() {
            let u = k.u();
            let rot = k.q.dot(&(zx(&k.p) - zx(&u) * g.l1));
            jx.set_row(
                i,
                &nalgebra::RowVector4::new(k.q.x, k.q.y, k.q.z, rot / g.r2),
            );
            transmission[i] = (k.q.dot(&k.v_cross_u()) / g.l2).abs();
        }
        Ok(Conditioning {
            condition: sv.max() / sv.min(),
            transmission,
            parallel: parallel_measure(&jx),
        })
    }
}

/// |det| of a matrix after scaling every row to unit length (Hadamard
/// ratio, in [0, 1]).
fn parallel_measure<T: Real>(m: &Matrix4<T>) -> T {
    let mut norms = T::one();
    for i in 0..4 {
        norms *= m.row(i).norm();
    }
    if norms > T::zero() {
        (m.determinant() / norms).abs()
    } else {
        T::zero()
    }
}
