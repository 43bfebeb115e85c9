"""What the ``rrss`` command does, Python does (issue 19, item 17): a
k_mix the caller fixed is planned and its limit violations reported
(the command's "LIMIT EXCEEDED"), not refused; setpoints in drive counts
through the robot file's drive table, as ``--units counts`` writes them;
cycles and sequences sample in the same units."""

from __future__ import annotations

import numpy as np
import pytest

import rrss

ST = rrss.standard_move()
PICK, PLACE, LIFT = ST

DRIVE_TOML = """
[drive]
counts_per_rev = 131072
gear_ratio = 7.5
sign = [1, -1, 1, -1]
zero_offset = [0.1, -0.2, 0.0, 0.05]
"""


def test_a_fixed_k_mix_with_limits_is_planned_and_reports_what_it_exceeds():
    free = rrss.plan_gate(*ST, a_max=25.0, k_mix=0.5, qd_max=100.0, qdd_max=1e4)
    assert free.violations == ()
    assert free.limits == {"qd_max": 100.0, "qdd_max": 1e4}
    qdd_max = 0.9 * free.peaks.qdd
    plan = rrss.plan_gate(*ST, a_max=25.0, k_mix=0.5, qdd_max=qdd_max)
    # The same plan as without the limit (the caller's k_mix), reported.
    assert plan.k_mix == 0.5 and plan.duration == free.duration and plan.peaks == free.peaks
    assert plan.violations == ("qdd_max",)
    assert plan.limits == {"qd_max": 15.0, "qdd_max": qdd_max}
    both = rrss.plan_gate(*ST, a_max=25.0, k_mix=0.5, qd_max=0.5 * plan.peaks.qd, qdd_max=qdd_max)
    assert both.violations == ("qd_max", "qdd_max")
    # At the limit is within it.
    at = rrss.plan_gate(*ST, a_max=25.0, k_mix=0.5, qd_max=free.peaks.qd, qdd_max=free.peaks.qdd)
    assert at.violations == ()
    # Without overrides the robot's arm limits are checked.
    strict = rrss.Robot(qdd_max=qdd_max)
    assert rrss.plan_gate(*ST, a_max=25.0, k_mix=0.5, robot=strict).violations == ("qdd_max",)


def test_the_robot_files_jerk_limit_is_reported_too():
    plan = rrss.plan_gate(*ST, a_max=25.0, k_mix=0.5)
    assert plan.peaks.qddd is not None and plan.peaks.torque is not None
    robot = rrss.Robot.from_toml_str(f"[arm_limits]\nqddd_max = {0.5 * plan.peaks.qddd}\n")
    jerky = rrss.plan_gate(*ST, a_max=25.0, k_mix=0.5, robot=robot)
    assert plan.peaks.qdd > 150.0  # k_mix = 0.5 exceeds the default 150 rad/s^2 as well
    assert jerky.violations == ("qdd_max", "qddd_max")
    assert jerky.limits["qddd_max"] == 0.5 * plan.peaks.qddd


def test_entropy_rules_report_against_the_limits():
    plan = rrss.plan_gate(*ST, a_max=25.0, k_mix="entropy", qdd_max=100.0)
    assert plan.k_mix == rrss.plan_gate(*ST, a_max=25.0, k_mix="entropy").k_mix
    assert plan.violations == (("qdd_max",) if plan.peaks.qdd > 100.0 else ())


def guarded_min_z(plan: rrss.GatePlan, radius: float) -> float:
    """Lowest z of the path farther than `radius` (horizontally) from the
    pick and the place point, on a dense grid."""
    t = np.linspace(0.0, plan.duration, 200_001)
    pose = plan.evaluate(t)[0]
    far = lambda p: np.hypot(pose[:, 0] - p[0], pose[:, 1] - p[1]) > radius  # noqa: E731
    guarded = far(plan.pick) & far(plan.place)
    return float(pose[guarded, 2].min())


def test_a_fixed_k_mix_reports_the_clearance():
    plan = rrss.plan_gate(*ST, a_max=25.0, k_mix=0.3, qdd_max=1e4)
    low = guarded_min_z(plan, 0.01)
    assert plan.violations == ()
    above = rrss.plan_gate(*ST, a_max=25.0, k_mix=0.3, qdd_max=1e4, z_min=low - 1e-4, radius=0.01)
    below = rrss.plan_gate(*ST, a_max=25.0, k_mix=0.3, qdd_max=1e4, z_min=low + 1e-4, radius=0.01)
    assert above.violations == () and below.violations == ("z_min",)
    assert below.limits["z_min"] == low + 1e-4 and below.limits["radius"] == 0.01
    # The constrained rule keeps what it is given.
    kept = rrss.plan_gate(*ST, a_max=25.0, z_min=low + 1e-4, radius=0.01, qdd_max=1e4)
    assert kept.violations == () and guarded_min_z(kept, 0.01) >= low + 1e-4 - 1e-9


def test_constrained_and_fastest_never_report_violations():
    plan = rrss.plan_gate(*ST, a_max=25.0)
    assert plan.violations == () and plan.limits == {"qd_max": 15.0, "qdd_max": 150.0}
    f = rrss.fastest_feasible(*ST, a_max=25.0, k_mix=0.78, qdd_max=200.0)
    assert f.plan.violations == () and f.plan.limits["qdd_max"] == 200.0


@pytest.fixture(scope="module")
def drive_robot() -> rrss.Robot:
    return rrss.Robot.from_toml_str(DRIVE_TOML)


def counts_formula(robot: rrss.Robot, q: np.ndarray) -> np.ndarray:
    d = robot.drive
    per_rad = np.array(d["sign"]) * d["gear_ratio"] * d["counts_per_rev"] / (2 * np.pi)
    return per_rad * (q - np.array(d["zero_offset"]))


def test_drive_table_of_the_robot_file(drive_robot):
    assert drive_robot.drive == {
        "counts_per_rev": 131072,
        "gear_ratio": 7.5,
        "sign": (1, -1, 1, -1),
        "zero_offset": (0.1, -0.2, 0.0, 0.05),
    }
    assert rrss.Robot().drive["counts_per_rev"] == 1 << 20


@pytest.mark.parametrize("units", ["rad", "deg", "counts"])
def test_samples_in_drive_counts(drive_robot, units):
    plan = rrss.plan_gate(*ST, a_max=25.0, k_mix=0.8, robot=drive_robot)
    rad = plan.sample(1e-3)
    s = plan.sample(1e-3, units=units)
    for key in ("t", "pose", "velocity", "acceleration"):
        np.testing.assert_array_equal(s[key], rad[key])
    d = drive_robot.drive
    per_rad = np.array(d["sign"]) * d["gear_ratio"] * d["counts_per_rev"] / (2 * np.pi)
    if units == "rad":
        expected = {k: rad[k] for k in ("q", "qd", "qdd")}
    elif units == "deg":
        expected = {k: np.degrees(rad[k]) for k in ("q", "qd", "qdd")}
    else:
        # Positions in whole counts (rounded half away from zero, as the
        # command writes them), rates in counts/s and counts/s^2.
        exact = counts_formula(drive_robot, rad["q"])
        expected = {"q": np.copysign(np.floor(np.abs(exact) + 0.5), exact), "qd": per_rad * rad["qd"], "qdd": per_rad * rad["qdd"]}
        assert np.all(s["q"] == np.round(s["q"]))
        np.testing.assert_array_equal(s["q"], drive_robot.to_counts(rad["q"]))
        np.testing.assert_allclose(drive_robot.from_counts(s["q"]), rad["q"], rtol=0, atol=0.5 / per_rad.__abs__().min())
    for key, want in expected.items():
        np.testing.assert_allclose(s[key], want, rtol=1e-15, atol=1e-9, err_msg=key)
    fast = plan.sample(1e-3, positions_only=True, units=units)
    np.testing.assert_allclose(fast["q"], s["q"], rtol=0, atol=1.0 if units == "counts" else 1e-12)


def test_cycles_and_sequences_sample_in_counts(drive_robot):
    there = rrss.plan_gate(*ST, a_max=25.0, k_mix=0.8, robot=drive_robot)
    back = rrss.plan_gate(PLACE, PICK, LIFT, a_max=25.0, k_mix=0.8, robot=drive_robot)
    for path in (rrss.Cycle(there, back, 0.05), rrss.Sequence([there, back], [0.02, 0.05])):
        rad = path.sample(1e-3)
        counts = path.sample(1e-3, units="counts")
        np.testing.assert_array_equal(counts["q"], drive_robot.to_counts(rad["q"]))
        # At rest in the dwells: constant counts, zero rates.
        resting = np.all(rad["velocity"] == 0, axis=1)
        assert resting.sum() > 40
        assert not counts["qd"][resting].any() and not counts["qdd"][resting].any()
        np.testing.assert_array_equal(counts["q"][0], drive_robot.to_counts(drive_robot.ik(PICK)))
        if isinstance(path, rrss.Cycle):  # back at the pick pose
            np.testing.assert_array_equal(counts["q"][-1], counts["q"][0])


def test_to_counts_and_back(drive_robot, rng):
    q = rng.uniform(-1.0, 1.4, size=(1000, 4))
    c = drive_robot.to_counts(q)
    assert c.shape == (1000, 4) and np.all(c == np.round(c))
    np.testing.assert_array_equal(c, np.copysign(np.floor(np.abs(counts_formula(drive_robot, q)) + 0.5), counts_formula(drive_robot, q)))
    back = drive_robot.from_counts(counts_formula(drive_robot, q))
    np.testing.assert_allclose(back, q, rtol=0, atol=1e-13)
    assert drive_robot.to_counts(q[0]).shape == (4,)
