//! Gate moves: `rrss.standard_move`, `rrss.plan_gate`, `rrss.sweep_kmix`
//! and `rrss.fastest_feasible` (the plan they return is in [`crate::plan`]).

use crate::convert::{array, opt, Num};
use crate::error::{Fail, Res};
use crate::gate_args::{
    arm_limits, check_gate_duration, choice_failed, clearance, move_args, rule, sweep_dict, swept,
    LimitArgs,
};
use crate::plan::{all_peaks, PyFastest, PyGatePlan};
use crate::robot::PyRobot;
use crate::signals::{interruptible, Signals};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rrss_core::kmix::{self, DEFAULT_DK};
use rrss_core::plan::scaling::fastest;
use rrss_core::{
    fastest_move as core_fastest_move, Accelerations, Constraints, GateLegs, GateMove, KMix, Robot,
    SweepRow,
};

/// The paper's standard cycle path, 25 mm up, 300 mm across, 25 mm down:
/// ``(pick, place, lift)`` with pick = (-0.15, 0, z, 0), place =
/// (0.15, 0, z, 0) (m, rad) and lift = 0.025 m, at the work plane
/// ``work_plane_z`` (m; default: the default robot's, -0.45).
#[pyfunction]
#[pyo3(signature = (work_plane_z=None))]
pub fn standard_move<'py>(
    py: Python<'py>,
    work_plane_z: Option<Num>,
) -> Res<(Bound<'py, PyAny>, Bound<'py, PyAny>, f64)> {
    let z = opt(work_plane_z).unwrap_or_else(|| Robot::<f64>::default().limits().work_plane_z);
    if !z.is_finite() {
        return Err(Fail::arg(
            "work_plane_z must be finite (got NaN or infinity)",
        ));
    }
    let g = GateMove::standard(z);
    Ok((
        array(py, g.pick.as_slice().to_vec(), &[4])?,
        array(py, g.place.as_slice().to_vec(), &[4])?,
        g.lift,
    ))
}

/// Plans a gate (up, across, down) move from ``pick`` to ``place`` (poses
/// (x, y, z, theta), m and rad) lifting by ``lift`` (m), with the legs
/// overlapped by k_mix (interpolation superposition, paper eq. 18-20).
///
/// ``law`` (default "345-corrected"), ``a_max`` (peak Cartesian
/// acceleration, m/s^2) and ``v_max`` (peak velocity, m/s, default none)
/// are one value for every leg or a sequence (lift, traverse, descent).
/// ``rotation_a_max`` (rad/s^2, default 100) and ``rotation_v_max``
/// (rad/s) limit the turn of theta during the traverse.
///
/// ``k_mix`` chooses the overlap: a number in [k_mix_min, 1] (1 is the
/// plain Adept gate); "constrained" (default), the shortest move on the
/// grid whose arm peaks stay within ``qd_max`` (rad/s), ``qdd_max``
/// (rad/s^2) and, if set, ``qddd_max`` (arm jerk, rad/s^3) and
/// ``torque_max`` (motor torque, N m at the shaft) (each by default the
/// robot's ``arm_limits``) and, with ``z_min`` (m), whose path
/// stays at or above z_min farther than ``radius`` (m, default 0) from the
/// pick and place points; "entropy", the entropy-weight method's best
/// compromise (largest composite index); "entropy-literal", the paper's
/// printed rule (smallest index). The grid runs from k_mix_min to 1 in
/// steps of ``dk`` (default 0.01). ``robot`` defaults to ``Robot()``.
///
/// With a fixed or an entropy k_mix the limits do not choose the plan:
/// the plan reports the ones it exceeds (``GatePlan.violations``), as
/// the ``rrss`` command reports "LIMIT EXCEEDED". Every plan's
/// :attr:`GatePlan.peaks` has the peak arm jerk and motor torque too. The pick and place
/// poses must pass the robot's reachability test (errors name ``pick`` or
/// ``place`` and the chain); a move longer than :data:`rrss.MAX_DURATION`
/// is refused, naming the limit that times it.
#[pyfunction]
#[pyo3(signature = (pick, place, lift, *, a_max, robot=None, law=None, v_max=None, rotation_a_max=None,
    rotation_v_max=None, k_mix=None, qd_max=None, qdd_max=None, qddd_max=None, torque_max=None,
    z_min=None, radius=None, dk=None))]
#[allow(clippy::too_many_arguments)]
pub fn plan_gate(
    py: Python<'_>,
    pick: &Bound<'_, PyAny>,
    place: &Bound<'_, PyAny>,
    lift: Num,
    a_max: &Bound<'_, PyAny>,
    robot: Option<PyRef<'_, PyRobot>>,
    law: Option<&Bound<'_, PyAny>>,
    v_max: Option<&Bound<'_, PyAny>>,
    rotation_a_max: Option<Num>,
    rotation_v_max: Option<Num>,
    k_mix: Option<&Bound<'_, PyAny>>,
    qd_max: Option<Num>,
    qdd_max: Option<Num>,
    qddd_max: Option<Num>,
    torque_max: Option<Num>,
    z_min: Option<Num>,
    radius: Option<Num>,
    dk: Option<Num>,
) -> Res<PyGatePlan> {
    let m = move_args(
        pick,
        place,
        lift.0,
        robot.as_deref(),
        law,
        a_max,
        v_max,
        opt(rotation_a_max),
        opt(rotation_v_max),
    )?;
    let limit_args = LimitArgs {
        qd_max: opt(qd_max),
        qdd_max: opt(qdd_max),
        qddd_max: opt(qddd_max),
        torque_max: opt(torque_max),
    };
    let rule = rule(&m.robot, k_mix, limit_args, opt(z_min), opt(radius))?;
    let dk = opt(dk).unwrap_or(DEFAULT_DK);
    py.detach(|| -> Res<PyGatePlan> {
        let robot = &m.robot.inner;
        let legs = GateLegs::plan(&m.gate, &m.spec)?;
        check_gate_duration(&legs, &m.spec)?;
        let failed = |e| choice_failed(robot, &legs, e);
        let (sel, sweep) = match rule.kmix {
            KMix::Entropy | KMix::EntropyLiteral => {
                // The sweep in pieces (Ctrl-C), then the core's choice.
                let rows = swept(robot, &legs, dk, &mut Signals::new())?;
                let best = kmix::entropy_choice(&rule.kmix, &rows).unwrap_or(0);
                let k = KMix::Fixed(rows[best].k_mix);
                let sel = kmix::select(robot, &legs, &k, dk, &mut []).map_err(failed)?;
                (sel, Some(rows))
            }
            _ => (
                kmix::select(robot, &legs, &rule.kmix, dk, &mut []).map_err(failed)?,
                None,
            ),
        };
        Ok(PyGatePlan {
            plan: sel.plan,
            // The constrained rule measures the jerk and the torque only
            // under their limits.
            peaks: all_peaks(robot, &sel.plan, sel.peaks)?,
            robot: m.robot.clone(),
            spec: m.spec,
            limits: rule.limits,
            sweep,
        })
    })
}

/// Sweeps k_mix over its grid (k_mix_min to 1 in steps of ``dk``, default
/// 0.01) for the gate move of ``pick``, ``place``, ``lift`` (arguments as
/// in :func:`plan_gate`). Returns a dict of float64 arrays, one entry per
/// grid point: ``k_mix``, ``duration`` (s), ``peak_qd`` (rad/s),
/// ``peak_qdd`` (rad/s^2) and ``score`` (the composite entropy-weight
/// index of paper eq. 25; larger is better).
#[pyfunction]
#[pyo3(signature = (pick, place, lift, *, a_max, robot=None, law=None, v_max=None, rotation_a_max=None,
    rotation_v_max=None, dk=None))]
#[allow(clippy::too_many_arguments)]
pub fn sweep_kmix<'py>(
    py: Python<'py>,
    pick: &Bound<'py, PyAny>,
    place: &Bound<'py, PyAny>,
    lift: Num,
    a_max: &Bound<'py, PyAny>,
    robot: Option<PyRef<'py, PyRobot>>,
    law: Option<&Bound<'py, PyAny>>,
    v_max: Option<&Bound<'py, PyAny>>,
    rotation_a_max: Option<Num>,
    rotation_v_max: Option<Num>,
    dk: Option<Num>,
) -> Res<Bound<'py, PyDict>> {
    let m = move_args(
        pick,
        place,
        lift.0,
        robot.as_deref(),
        law,
        a_max,
        v_max,
        opt(rotation_a_max),
        opt(rotation_v_max),
    )?;
    let dk = opt(dk).unwrap_or(DEFAULT_DK);
    let rows = py.detach(|| -> Res<Vec<SweepRow<f64>>> {
        let legs = GateLegs::plan(&m.gate, &m.spec)?;
        check_gate_duration(&legs, &m.spec)?;
        swept(&m.robot.inner, &legs, dk, &mut Signals::new())
    })?;
    sweep_dict(py, &rows)
}

/// The fastest feasible acceleration: the largest common factor ``scale``
/// of every acceleration limit (``a_max`` of each leg and
/// ``rotation_a_max``) for which the gate move at the fixed ``k_mix``
/// (default 1, the plain gate) keeps the arm limits ``qd_max`` (rad/s),
/// ``qdd_max`` (rad/s^2) and, if set, ``qddd_max`` (rad/s^3) and
/// ``torque_max`` (N m at the motor shaft) (each by default the robot's
/// ``arm_limits``). Velocity limits are not allowed (a cruise does not
/// scale). Other arguments as in :func:`plan_gate`;
/// :func:`fastest_move` also searches k_mix.
#[pyfunction]
#[pyo3(signature = (pick, place, lift, *, a_max, robot=None, law=None, rotation_a_max=None, k_mix=Num(1.0),
    qd_max=None, qdd_max=None, qddd_max=None, torque_max=None),
    text_signature = "(pick, place, lift, *, a_max, robot=None, law=None, rotation_a_max=None, k_mix=1.0, qd_max=None, qdd_max=None, qddd_max=None, torque_max=None)")]
#[allow(clippy::too_many_arguments)]
pub fn fastest_feasible(
    py: Python<'_>,
    pick: &Bound<'_, PyAny>,
    place: &Bound<'_, PyAny>,
    lift: Num,
    a_max: &Bound<'_, PyAny>,
    robot: Option<PyRef<'_, PyRobot>>,
    law: Option<&Bound<'_, PyAny>>,
    rotation_a_max: Option<Num>,
    k_mix: Num,
    qd_max: Option<Num>,
    qdd_max: Option<Num>,
    qddd_max: Option<Num>,
    torque_max: Option<Num>,
) -> Res<PyFastest> {
    let m = move_args(
        pick,
        place,
        lift.0,
        robot.as_deref(),
        law,
        a_max,
        None,
        opt(rotation_a_max),
        None,
    )?;
    let limits = arm_limits(
        &m.robot,
        LimitArgs {
            qd_max: opt(qd_max),
            qdd_max: opt(qdd_max),
            qddd_max: opt(qddd_max),
            torque_max: opt(torque_max),
        },
    );
    py.detach(|| -> Res<PyFastest> {
        let robot = &m.robot.inner;
        let legs = GateLegs::plan(&m.gate, &m.spec)?;
        check_gate_duration(&legs, &m.spec)?;
        let f = fastest(robot, &m.gate, &m.spec, k_mix.0, &limits)
            .map_err(|e| choice_failed(robot, &legs, e))?;
        Ok(PyFastest {
            scale: f.scale,
            binding: f.binding,
            plan: PyGatePlan {
                plan: f.plan,
                peaks: f.peaks,
                robot: m.robot.clone(),
                spec: f.spec,
                limits: Constraints {
                    arms: limits,
                    clearance: None,
                },
                sweep: None,
            },
            evaluations: None,
        })
    })
}

/// The fastest move: k_mix and the legs' accelerations chosen together
/// to minimize the move's time within the arm limits ``qd_max``
/// (rad/s), ``qdd_max`` (rad/s^2) and, if set, ``qddd_max`` (rad/s^3)
/// and ``torque_max`` (N m at the motor shaft) (each by default the
/// robot's ``arm_limits``), and with ``z_min`` (m) the clearance of
/// :func:`plan_gate`. Every point the search visits is a plan of
/// :func:`fastest_feasible` (the shape of ``a_max`` and ``law`` at one
/// k_mix, scaled as fast as the limits allow), so the result keeps the
/// limits; the search decides which shapes to try.
///
/// ``accelerations="common"`` (default) keeps the ratios of ``a_max``
/// and ``rotation_a_max`` and searches k_mix alone (a grid of 21 values,
/// then golden-section refinement); ``"per-leg"`` starts there and also
/// varies the lift's and the descent's acceleration on their own
/// (a local pattern search, never slower than the common result). The
/// result's plan has the accelerations found (:attr:`GatePlan.a_max`,
/// per leg), its ``scale`` is the factor on the traverse's (and the
/// rotation's) acceleration, ``binding`` the limit that binds and
/// ``evaluations`` the plans the search scaled. Velocity limits are not
/// allowed. The search runs on a thread of its own: Ctrl-C returns at
/// once (the thread finishes in the background). Other arguments as in
/// :func:`plan_gate`.
#[pyfunction]
#[pyo3(signature = (pick, place, lift, *, a_max, robot=None, law=None, rotation_a_max=None,
    accelerations="common", qd_max=None, qdd_max=None, qddd_max=None, torque_max=None, z_min=None,
    radius=None))]
#[allow(clippy::too_many_arguments)]
pub fn fastest_move(
    py: Python<'_>,
    pick: &Bound<'_, PyAny>,
    place: &Bound<'_, PyAny>,
    lift: Num,
    a_max: &Bound<'_, PyAny>,
    robot: Option<PyRef<'_, PyRobot>>,
    law: Option<&Bound<'_, PyAny>>,
    rotation_a_max: Option<Num>,
    accelerations: &str,
    qd_max: Option<Num>,
    qdd_max: Option<Num>,
    qddd_max: Option<Num>,
    torque_max: Option<Num>,
    z_min: Option<Num>,
    radius: Option<Num>,
) -> Res<PyFastest> {
    let mode = match accelerations {
        "common" => Accelerations::Common,
        "per-leg" => Accelerations::PerLeg,
        other => {
            return Err(Fail::arg(format!(
                "accelerations must be \"common\" or \"per-leg\" (got {other:?})"
            )))
        }
    };
    let m = move_args(
        pick,
        place,
        lift.0,
        robot.as_deref(),
        law,
        a_max,
        None,
        opt(rotation_a_max),
        None,
    )?;
    let limits = Constraints {
        arms: arm_limits(
            &m.robot,
            LimitArgs {
                qd_max: opt(qd_max),
                qdd_max: opt(qdd_max),
                qddd_max: opt(qddd_max),
                torque_max: opt(torque_max),
            },
        ),
        clearance: clearance(opt(z_min), opt(radius))?,
    };
    limits.validate()?;
    let legs = py.detach(|| -> Res<GateLegs<f64>> {
        let legs = GateLegs::plan(&m.gate, &m.spec)?;
        check_gate_duration(&legs, &m.spec)?;
        Ok(legs)
    })?;
    let (robot, gate, spec) = (m.robot.inner, m.gate, m.spec);
    let found = interruptible(py, move || {
        core_fastest_move(
            &robot,
            &gate,
            &spec,
            &limits.arms,
            limits.clearance.as_ref(),
            mode,
        )
    })?
    .map_err(|e| choice_failed(&robot, &legs, e))?;
    let f = found.fastest;
    Ok(PyFastest {
        scale: f.scale,
        binding: f.binding,
        plan: PyGatePlan {
            plan: f.plan,
            peaks: f.peaks,
            robot: m.robot.clone(),
            spec: f.spec,
            limits,
            sweep: None,
        },
        evaluations: Some(found.evaluations),
    })
}
