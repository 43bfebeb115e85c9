//! The arms' angular jerk: the third time derivative of the inverse
//! kinematics along a trajectory (not in the paper).
//!
//! Differentiating the closure `q.q = l2^2` (module [`super::inverse`])
//! three times: `q.q''' + 3 q'.q'' = 0`, with `q = r + p(theta) - a - l1 u`
//! and, p being horizontal and turning with theta (`(z x p)' = -theta' p`),
//!
//! ```text
//! q'   = r'   + theta' z x p - l1 u'
//! q''  = r''  + theta'' z x p - theta'^2 p - l1 u''
//! q''' = r''' + theta''' z x p - 3 theta' theta'' p - theta'^3 z x p - l1 u'''
//! ```
//!
//! The arm direction `u = cos(alpha) h - sin(alpha) z` turns with the
//! fork angle `phi = theta + gamma_i` (its radial direction `h = (cos phi,
//! sin phi, 0)` and axis `v = (-sin phi, cos phi, 0)`, `h' = phi' v`,
//! `v' = -phi' h`), so its derivatives have components along `h`, `v`
//! and `z` alone, and a vector `A h + B v + C z` has the derivative
//! `(A' - B phi') h + (B' + A phi') v + C' z`. From `u`, with `a` the arm
//! angle and `f` the fork angle (`ca`, `sa`: cos and sin of alpha):
//!
//! ```text
//! u'   = -sa a' h + ca f' v - ca a' z
//! u''  = -(ca (a'^2 + f'^2) + sa a'') h + (ca f'' - 2 sa a' f') v
//!        + (sa a'^2 - ca a'') z
//! u''' = u_a a''' + R,  u_a = -sa h - ca z,
//! R    = (sa a' (a'^2 + 3 f'^2) - 3 ca (a' a'' + f' f'')) h
//!      + (ca (f''' - f'^3 - 3 a'^2 f') - 3 sa (a' f'' + a'' f')) v
//!      + a' (ca a'^2 + 3 sa a'') z
//! ```
//!
//! With `Q = q''' + l1 u_a alpha'''`, the part without the unknown,
//! `alpha''' = (q.Q + 3 q'.q'') / (l1 q.u_a)`, and `l1 q.u_a = l1 q.(v x u)`
//! is the denominator of eq. (5). Every dot product is taken in the fork's
//! frame `(h, v, z)`, where `q` has the components `(q_h, q_v, q_z)` of
//! [`super::jacobian`] and `z x p = -p_v h + p_h v` for the horizontal
//! platform point `p`.

use super::jacobian::{Chain, JointLevel, JointState};
use super::Robot;
use crate::real::{c, finite_vector, Real};
use crate::Error;
use nalgebra::Vector4;

impl<T: Real> Robot<T> {
    /// Arm angles and their first three time derivatives (rad, rad/s,
    /// rad/s^2, rad/s^3) for a pose `x`, velocity `xd`, acceleration `xdd`
    /// and jerk `xddd` (m, rad and their derivatives); see the module docs.
    ///
    /// Fails like [`Robot::joint_state`].
    // Out of line: a caller gains nothing from a copy of its several
    // thousand instructions but flash (11 KB a scalar type on the
    // Cortex-M4F).
    #[inline(never)]
    pub fn joint_jerk(
        &self,
        x: &Vector4<T>,
        xd: &Vector4<T>,
        xdd: &Vector4<T>,
        xddd: &Vector4<T>,
    ) -> Result<(JointState<T>, Vector4<T>), Error> {
        self.with_joint_level(x, xd, xdd, |level| {
            Ok((level.terms.state, self.joint_jerk_of(level, xd, xdd, xddd)?))
        })
    }

    /// The arms' jerks at a solved joint level.
    pub(super) fn joint_jerk_of(
        &self,
        level: &JointLevel<T>,
        xd: &Vector4<T>,
        xdd: &Vector4<T>,
        xddd: &Vector4<T>,
    ) -> Result<Vector4<T>, Error> {
        finite_vector(xddd, "jerk")?;
        let state = level.terms.state;
        let mut jerk = Vector4::zeros();
        for (i, k) in level.chains.iter().enumerate() {
            jerk[i] = self.chain_jerk(k, xd, xdd, xddd, state.qd[i], state.qdd[i]);
            if !jerk[i].is_finite() {
                let inputs = [(xd, "velocity"), (xdd, "acceleration"), (xddd, "jerk")];
                return Err(self.rate_overflow(&level.chains, i, &inputs));
            }
        }
        Ok(jerk)
    }

    /// alpha''' of one chain with its rates `ad`, `add` (module docs).
    fn chain_jerk(
        &self,
        k: &Chain<T>,
        xd: &Vector4<T>,
        xdd: &Vector4<T>,
        xddd: &Vector4<T>,
        ad: T,
        add: T,
    ) -> T {
        let l1 = self.geometry().l1;
        let (cf, sf) = k.dir;
        let (ca, sa) = (k.ca, k.sa);
        let (two, three): (T, T) = (c(2.0), c(3.0));
        // A horizontal vector's components along h and v.
        let hv = |x: T, y: T| (x * cf + y * sf, y * cf - x * sf);
        let (f1, f2, f3) = (xd.w, xdd.w, xddd.w);
        let (ph, pv) = hv(k.p.x, k.p.y);
        let (qh, qv) = k.q_hv();
        // u', u'' and R of u''' (module docs), as (h, v, z) components.
        let ud = (-sa * ad, ca * f1, -ca * ad);
        let udd = (
            -(ca * (ad * ad + f1 * f1) + sa * add),
            ca * f2 - two * sa * ad * f1,
            sa * ad * ad - ca * add,
        );
        let rest = (
            sa * ad * (ad * ad + three * f1 * f1) - three * ca * (ad * add + f1 * f2),
            ca * (f3 - f1 * f1 * f1 - three * ad * ad * f1) - three * sa * (ad * f2 + add * f1),
            ad * (ca * ad * ad + three * sa * add),
        );
        // q' = r' + f' z x p - l1 u', q'' = r'' + f'' z x p - f'^2 p - l1 u''
        // and the known part of q''' = r''' + (f''' - f'^3) z x p
        // - 3 f' f'' p - l1 u''' (module docs), with z x p = (-p_v, p_h, 0).
        let (rd, rdd, rddd) = (hv(xd.x, xd.y), hv(xdd.x, xdd.y), hv(xddd.x, xddd.y));
        let qd = (
            rd.0 - pv * f1 - l1 * ud.0,
            rd.1 + ph * f1 - l1 * ud.1,
            xd.z - l1 * ud.2,
        );
        let ff = f1 * f1;
        let qdd = (
            rdd.0 - pv * f2 - ph * ff - l1 * udd.0,
            rdd.1 + ph * f2 - pv * ff - l1 * udd.1,
            xdd.z - l1 * udd.2,
        );
        let (spin, sweep) = (f3 - ff * f1, three * f1 * f2);
        let known = (
            rddd.0 - pv * spin - ph * sweep - l1 * rest.0,
            rddd.1 + ph * spin - pv * sweep - l1 * rest.1,
            xddd.z - l1 * rest.2,
        );
        let dot = |a: (T, T, T), b: (T, T, T)| a.0 * b.0 + a.1 * b.1 + a.2 * b.2;
        (dot((qh, qv, k.q.z), known) + three * dot(qd, qdd)) / k.den(l1)
    }
}
