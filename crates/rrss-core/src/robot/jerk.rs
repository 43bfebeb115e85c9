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
//! The arm direction `u(phi, alpha) = (cos phi cos a, sin phi cos a, -sin a)`
//! depends on the fork angle `phi = theta + gamma_i` and the arm angle, so
//! by the chain rule `u''' = u_a alpha''' + R` with
//!
//! ```text
//! R = u_fff phi'^3 + 3 u_ffa phi'^2 a' + 3 u_faa phi' a'^2 + u_aaa a'^3
//!   + 3 u_ff phi' phi'' + 3 u_fa (phi'' a' + phi' a'') + 3 u_aa a' a''
//!   + u_f phi'''
//! ```
//!
//! (subscripts are partial derivatives). With `Q = q''' + l1 u_a alpha'''`,
//! the part without the unknown, `alpha''' = (q.Q + 3 q'.q'') / (l1 q.u_a)`,
//! and `l1 q.u_a = l1 q.(v x u)` is the denominator of eq. (5).

use super::jacobian::{Chain, JointLevel, JointState};
use super::Robot;
use crate::real::{c, finite_vector, Real};
use crate::Error;
use nalgebra::{Vector3, Vector4};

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
        let v = |x: T, y: T, z: T| Vector3::new(x, y, z);
        let zero = T::zero();
        let three: T = c(3.0);
        // Partial derivatives of u(phi, alpha).
        let u_f = v(-sf * ca, cf * ca, zero);
        let u_a = v(-cf * sa, -sf * sa, -ca);
        let u_ff = v(-cf * ca, -sf * ca, zero);
        let u_fa = v(sf * sa, -cf * sa, zero);
        let u_aa = v(-cf * ca, -sf * ca, sa);
        let u_fff = v(sf * ca, -cf * ca, zero);
        let u_ffa = v(cf * sa, sf * sa, zero);
        let u_faa = v(sf * ca, -cf * ca, zero);
        let u_aaa = v(cf * sa, sf * sa, ca);
        let (f1, f2, f3) = (xd.w, xdd.w, xddd.w);
        let ud = u_f * f1 + u_a * ad;
        let udd = u_ff * (f1 * f1)
            + u_fa * (c::<T>(2.0) * f1 * ad)
            + u_aa * (ad * ad)
            + u_f * f2
            + u_a * add;
        let rest = u_fff * (f1 * f1 * f1)
            + u_ffa * (three * f1 * f1 * ad)
            + u_faa * (three * f1 * ad * ad)
            + u_aaa * (ad * ad * ad)
            + u_ff * (three * f1 * f2)
            + u_fa * (three * (f2 * ad + f1 * add))
            + u_aa * (three * ad * add)
            + u_f * f3;
        let p = k.p;
        let zxp = v(-p.y, p.x, zero);
        let qd = xd.xyz() + zxp * f1 - ud * l1;
        let qdd = xdd.xyz() + zxp * f2 - p * (f1 * f1) - udd * l1;
        let known = xddd.xyz() + zxp * (f3 - f1 * f1 * f1) - p * (three * f1 * f2) - rest * l1;
        (k.q.dot(&known) + three * qd.dot(&qdd)) / (l1 * k.q.dot(&u_a))
    }
}
