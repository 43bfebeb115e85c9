"""Every class is a value (issue 19, item 19): equal to itself rebuilt
from the same inputs and unequal to a different one, pickled (every
protocol) and copied (copy, deepcopy) to an equal object that computes
the same bits, with a repr that shows its values; and a design study
fans out over a process pool with the serial loop's results."""

from __future__ import annotations

import copy
import inspect
import pickle
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np
import pytest

import rrss

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
ST = rrss.standard_move()
PICK, PLACE, LIFT = ST

DRIVE_TOML = """
[geometry]
l2 = 0.47
[arm_limits]
qdd_max = 180.0
qddd_max = 40000.0
[drive]
counts_per_rev = 131072
gear_ratio = 7.5
sign = [1, -1, 1, -1]
zero_offset = [0.1, -0.2, 0.0, 0.05]
[motor]
coulomb = 0.02
"""


def values() -> dict[str, list]:
    """Two different instances (built twice: `build()[i]` are equal
    values in different objects) of every class of the module."""
    forward = rrss.plan_gate(*ST, a_max=25.0, k_mix=0.73)
    back = rrss.plan_gate(PLACE, PICK, LIFT, a_max=25.0, k_mix=0.73)
    other = rrss.Robot.from_toml_str(DRIVE_TOML)
    mid = np.array([0.05, 0.1, -0.43, 0.1])
    return {
        "Robot": [rrss.Robot(), other],
        "Law": [rrss.Law("345"), rrss.Law("345-corrected", lambda1=0.3)],
        "Coefficients": [rrss.Law("345").coefficients(), rrss.Law("cycloidal").coefficients()],
        "Profile": [
            rrss.Law("345-corrected").plan(0.3, a_max=25.0, v_max=1.5),
            rrss.Law("cycloidal").plan(0.1, duration=0.2),
        ],
        "ArmPeaks": [forward.peaks, rrss.plan_gate(*ST, a_max=25.0, k_mix=1.0, robot=other).peaks],
        "GatePlan": [
            forward,
            rrss.plan_gate(*ST, a_max=(20.0, 25.0, 30.0), law=("345", "345-corrected", "cycloidal"),
                           v_max=(None, 1.8, None), k_mix="entropy", qdd_max=120.0, z_min=-0.44,
                           radius=0.02, robot=other),
            rrss.plan_gate(PICK, mid, 0.03, a_max=25.0, rotation_v_max=2.0, z_min=-0.43, radius=0.01),
        ],
        "Fastest": [
            rrss.fastest_feasible(*ST, a_max=25.0, k_mix=0.78),
            rrss.fastest_feasible(*ST, a_max=25.0, robot=other),
            rrss.fastest_move(*ST, a_max=25.0, accelerations="per-leg", torque_max=3.8, z_min=-0.43, radius=0.01),
        ],
        "Cycle": [rrss.Cycle(forward, back), rrss.Cycle(forward, back, 0.05)],
        "Sequence": [
            rrss.Sequence([forward]),
            rrss.Sequence([forward, back, forward], [0.0, 0.1, 0.02]),
        ],
        "MotorDuty": [forward.motor_duty(), rrss.Cycle(forward, back, 0.1).motor_duty()],
        "TimeOptimal": [forward.time_optimal(), forward.time_optimal(torque_max=0.6, nodes=300)],
        "FastestCycle": [
            rrss.Cycle.fastest(*ST, a_max=25.0, dwell=0.1),
            rrss.Cycle.fastest(*ST, a_max=25.0, dwell=0.1, robot=other, torque_rms_max=0.2),
        ],
    }


@pytest.fixture(scope="module")
def built():
    return values(), values()


def classes():
    return sorted(
        n for n in rrss.__all__ if inspect.isclass(getattr(rrss, n)) and not issubclass(getattr(rrss, n), BaseException)
    )


def test_every_class_is_covered(built):
    assert sorted(built[0]) == classes()


def same_bits(a, b):
    """Two values compute the same: the same sample and evaluation."""
    if hasattr(a, "sample"):
        for key, col in a.sample(1e-3).items():
            np.testing.assert_array_equal(col.view(np.uint64), b.sample(1e-3)[key].view(np.uint64), err_msg=key)
    if hasattr(a, "evaluate"):
        t = np.linspace(-0.01, getattr(a, "duration", 0.2) + 0.01, 101)
        for x, y in zip(a.evaluate(t), b.evaluate(t)):
            np.testing.assert_array_equal(np.asarray(x).view(np.uint64), np.asarray(y).view(np.uint64))
    if isinstance(a, rrss.Robot):
        q = a.ik(PICK)
        np.testing.assert_array_equal(q, b.ik(PICK))
        np.testing.assert_array_equal(a.to_counts(q), b.to_counts(q))
        assert a.to_toml() == b.to_toml() and a.drive == b.drive


@pytest.mark.parametrize("name", classes())
def test_equality(built, name):
    first, again = built
    for i, v in enumerate(first[name]):
        assert v == v and not (v != v)
        assert v == again[name][i] and v is not again[name][i]
        for j, w in enumerate(first[name]):
            if i != j:
                assert v != w and not (v == w)
        assert v != 1 and v != "x" and v is not None
    with pytest.raises(TypeError):
        hash(first[name][0])  # mutable-free but compared by value: not hashable


@pytest.mark.parametrize("name", classes())
def test_pickle_round_trips(built, name):
    for v in built[0][name]:
        for protocol in range(pickle.HIGHEST_PROTOCOL + 1):
            w = pickle.loads(pickle.dumps(v, protocol=protocol))
            assert type(w) is type(v)
            assert w == v, f"{name} protocol {protocol}: {w!r} != {v!r}"
            assert repr(w) == repr(v)
            same_bits(v, w)


@pytest.mark.parametrize("name", classes())
def test_copy_and_deepcopy(built, name):
    for v in built[0][name]:
        # Immutable values: a copy is the object itself, as for tuples.
        assert copy.copy(v) is v and copy.deepcopy(v) is v
        nested = copy.deepcopy({"x": [v, v]})
        assert nested["x"][0] == v


def test_unpickled_plans_keep_what_was_searched(built):
    plan = built[0]["GatePlan"][1]  # entropy, with the sweep, limits and a violation
    back = pickle.loads(pickle.dumps(plan))
    assert back.sweep is not None
    for key, col in plan.sweep.items():
        np.testing.assert_array_equal(col, back.sweep[key])
    assert back.limits == plan.limits and back.violations == plan.violations
    assert back.robot == plan.robot and back.robot.drive == plan.robot.drive
    assert back.peaks == plan.peaks
    for f in built[0]["Fastest"][1:]:
        g = pickle.loads(pickle.dumps(f))
        assert (g.scale, g.binding, g.plan, g.evaluations) == (f.scale, f.binding, f.plan, f.evaluations)
        assert g.plan.a_max == f.plan.a_max and g.plan.limits == f.plan.limits
    f = built[0]["FastestCycle"][1]
    g = pickle.loads(pickle.dumps(f))
    assert (g.scale, g.binding, g.cycle, g.duty) == (f.scale, f.binding, f.cycle, f.duty)
    assert f.binding == "torque_rms_max"
    b = built[0]["TimeOptimal"][1]
    c = pickle.loads(pickle.dumps(b))
    assert c.duration == b.duration and c.limits == b.limits == {"qd_max": 15.0, "qdd_max": 150.0, "torque_max": 0.6}
    for key, col in b.nodes.items():
        np.testing.assert_array_equal(col, c.nodes[key])
    c = built[0]["Cycle"][1]
    d = pickle.loads(pickle.dumps(c))
    assert d.forward == c.forward and d.back == c.back and d.dwell == c.dwell


def test_reprs_show_the_values(built):
    v = built[0]
    assert "l2=0.47" in repr(v["Robot"][1]) and "qdd_max=180.0" in repr(v["Robot"][1])
    assert eval(repr(v["Law"][1]), {"Law": rrss.Law}) == v["Law"][1]
    assert "lambda1=0.3" in repr(v["Law"][1])
    plan = v["GatePlan"][0]
    r = repr(plan)
    for part in ("pick=(-0.15, 0.0, -0.45, 0.0)", "place=(0.15, 0.0, -0.45, 0.0)", "lift=0.025", "k_mix=0.73",
                 f"duration={plan.duration!r}", "violations=('qdd_max',)"):
        assert part in r, (part, r)
    # (k_mix = 0.73 exceeds the robot's 150 rad/s^2; the constrained rule keeps it.)
    assert "violations=()" in repr(v["GatePlan"][2])
    assert f"scale={v['Fastest'][0].scale!r}" in repr(v["Fastest"][0])
    assert "dwell=0.05" in repr(v["Cycle"][1]) and "forward=GatePlan(" in repr(v["Cycle"][1])
    assert "dwells=[0.0, 0.1, 0.02]" in repr(v["Sequence"][1])
    assert f"qdd={plan.peaks.qdd!r}" in repr(plan.peaks)
    assert "cv=1.875" in repr(v["Coefficients"][0])
    assert "duration=0.2" in repr(v["Profile"][1])
    assert f"rms_torque=[{float(v['MotorDuty'][0].rms_torque[0])!r}" in repr(v["MotorDuty"][0])
    assert f"duration={v['TimeOptimal'][0].duration!r}" in repr(v["TimeOptimal"][0])
    assert "nodes=300" in repr(v["TimeOptimal"][1])
    assert "binding='torque_rms_max'" in repr(v["FastestCycle"][1])
    assert "evaluations=None" in repr(v["Fastest"][0]) and "evaluations=None" not in repr(v["Fastest"][2])


def study_module():
    sys.path.insert(0, str(EXAMPLES))
    try:
        import process_pool_sweep
    finally:
        sys.path.remove(str(EXAMPLES))
    return process_pool_sweep


def test_process_pool_sweep_equals_the_serial_loop():
    study = study_module()
    points = study.design_points()
    serial = [study.fastest_cycle(p) for p in points]
    with ProcessPoolExecutor(max_workers=2) as pool:
        pooled = list(pool.map(study.fastest_cycle, points))
    assert pooled == serial
    assert len({c.duration for c in serial}) == len(serial)
    # The plans computed elsewhere sample to the same bits here.
    same_bits(pooled[5], serial[5])
    # Plain plans and robots through the pool, too.
    with ProcessPoolExecutor(max_workers=2) as pool:
        plans = list(pool.map(plan_of, [rrss.Robot(l2=l2) for l2 in (0.44, 0.45, 0.46)]))
    assert plans == [plan_of(rrss.Robot(l2=l2)) for l2 in (0.44, 0.45, 0.46)]


def plan_of(robot: rrss.Robot) -> rrss.GatePlan:
    return rrss.plan_gate(*ST, a_max=25.0, robot=robot)


def test_a_plan_pickled_without_jerk_and_torque_peaks_measures_them():
    # Plans pickled before every plan measured the peak jerk and torque
    # (the constrained rule left them None) get them when loaded.
    plan = rrss.plan_gate(*ST, a_max=25.0)
    load, (state,) = plan.__reduce__()
    p = plan.peaks
    old_peaks = rrss.ArmPeaks._from_state((p.qd, p.qd_chain, p.qd_time, p.qdd, p.qdd_chain, p.qdd_time, None, None))
    assert old_peaks.qddd is None and old_peaks.torque is None
    loaded = load((*state[:7], old_peaks, *state[8:]))
    assert loaded == plan and loaded.peaks.qddd == p.qddd and loaded.peaks.torque == p.torque
