"""Cycles and sequences of gate moves: against the plans they are made of,
shifted in time, at rest in the dwells, continuous at the joins, and
sampled like a plan."""

import numpy as np
import pytest

import rrss

A_MAX = 25.0
EPS = np.finfo(np.float64).eps
FULL = ("t", "pose", "velocity", "acceleration", "q", "qd", "qdd")


def bits(a):
    return np.ascontiguousarray(a).view(np.uint64)


@pytest.fixture(scope="module")
def three():
    """A to B (the standard move), B to C (across, up and turning), C to A."""
    a, b, lift = rrss.standard_move()
    c = np.array([0.05, 0.1, -0.43, 0.1])
    return [
        rrss.plan_gate(a, b, lift, a_max=A_MAX, k_mix=0.73),
        rrss.plan_gate(b, c, 0.03, a_max=A_MAX, k_mix=0.73),
        rrss.plan_gate(c, a, 0.01, a_max=A_MAX, k_mix=0.73),
    ]


@pytest.fixture(scope="module")
def cycle_plans(standard):
    pick, place, lift = standard
    forward = rrss.plan_gate(pick, place, lift, a_max=A_MAX, k_mix=0.73)
    back = rrss.plan_gate(place, pick, lift, a_max=A_MAX, k_mix=0.73)
    return forward, back


def test_sequence_is_its_plans_shifted_in_time(three):
    dwells = [0.05, 0.0, 0.1]
    seq = rrss.Sequence(three, dwells)
    assert len(seq) == 3
    assert seq.dwells == dwells
    starts = np.concatenate([[0.0], np.cumsum([p.duration + d for p, d in zip(three, dwells)])])
    np.testing.assert_array_equal(seq.starts, starts[:3])
    assert seq.duration == starts[3]
    assert all(a is b for a, b in zip(seq.plans, three))
    t = np.linspace(-0.01, seq.duration + 0.01, 5001)
    pose, vel, acc = seq.evaluate(t)
    i = np.clip(np.searchsorted(starts[:3], t, side="right") - 1, 0, 2)
    for k, plan in enumerate(three):
        here = i == k
        p, v, a = plan.evaluate(t[here] - starts[k])
        np.testing.assert_array_equal(pose[here], p)
        np.testing.assert_array_equal(vel[here], v)
        np.testing.assert_array_equal(acc[here], a)
        # In its dwell: at rest at its place pose.
        rest = here & (t >= starts[k] + plan.duration)
        np.testing.assert_array_equal(pose[rest], np.broadcast_to(plan.place, (rest.sum(), 4)))
        assert not vel[rest].any() and not acc[rest].any()
    np.testing.assert_array_equal(pose[0], three[0].pick)
    np.testing.assert_array_equal(pose[-1], three[2].place)


def test_sequence_is_continuous_at_the_joins(three):
    seq = rrss.Sequence(three)
    for join in seq.starts[1:]:
        for h in (1e-4, 1e-5):
            (before, after), vel, acc = seq.evaluate(np.array([join - h, join + h]))
            # Every move starts and ends at rest: pose, velocity and
            # acceleration go to their values at the join like h^3, h^2, h,
            # with a jerk below J = 1e5 m/s^3 (Cj L / T^3 = 97 L / T^3 is
            # at most 1.3e4 on these legs).
            jerk = 1e5
            assert np.abs(before - after).max() < jerk * h**3
            assert np.abs(vel).max() < jerk * h**2
            assert np.abs(acc).max() < jerk * h


def test_sequence_samples_like_a_plan(three, robot):
    seq = rrss.Sequence(three, 0.02)
    dt = 1e-4
    s = seq.sample(dt)
    assert set(s) == set(FULL)
    n = len(s["t"])
    assert n == int(np.ceil(seq.duration / dt)) + 1
    pose, vel, acc = seq.evaluate(s["t"])
    np.testing.assert_array_equal(s["pose"], pose)
    np.testing.assert_array_equal(s["velocity"], vel)
    np.testing.assert_array_equal(s["acceleration"], acc)
    np.testing.assert_array_equal(s["q"], robot.ik(pose))
    q, qd, qdd = robot.joint_state(pose, vel, acc)
    np.testing.assert_array_equal(s["qd"], qd)
    np.testing.assert_array_equal(s["qdd"], qdd)
    fast = seq.sample(dt, positions_only=True)
    assert set(fast) == {"t", "pose", "q"}
    np.testing.assert_array_equal(bits(fast["t"]), bits(s["t"]))
    np.testing.assert_array_equal(bits(fast["pose"]), bits(s["pose"]))
    np.testing.assert_allclose(fast["q"], s["q"], rtol=0, atol=8 * EPS * np.pi)


def test_a_sequence_of_one_plan_is_the_plan(three):
    plan = three[1]
    one = rrss.Sequence([plan]).sample(1e-4)
    for key, column in plan.sample(1e-4).items():
        np.testing.assert_array_equal(bits(one[key]), bits(column), err_msg=key)
    fast = rrss.Sequence([plan]).sample(1e-4, positions_only=True)
    for key, column in plan.sample(1e-4, positions_only=True).items():
        np.testing.assert_array_equal(bits(fast[key]), bits(column), err_msg=key)


def test_cycle_is_there_dwell_back_dwell(cycle_plans):
    forward, back = cycle_plans
    dwell = 0.05
    cycle = rrss.Cycle(forward, back, dwell)
    assert cycle.forward is forward and cycle.back is back and cycle.dwell == dwell
    assert cycle.duration == pytest.approx(forward.duration + back.duration + 2 * dwell, rel=1e-15)
    assert cycle.cycles_per_minute == pytest.approx(60.0 / cycle.duration, rel=1e-15)
    # The same trajectory as the sequence forward, back with the dwells.
    seq = rrss.Sequence([forward, back], dwell)
    t = np.linspace(-0.01, cycle.duration + 0.01, 3001)
    for a, b in zip(cycle.evaluate(t), seq.evaluate(t)):
        np.testing.assert_array_equal(bits(a), bits(b))
    pose = cycle.evaluate(t)[0]
    at_place = (t >= forward.duration) & (t < forward.duration + dwell)
    np.testing.assert_array_equal(pose[at_place], np.broadcast_to(forward.place, (at_place.sum(), 4)))
    np.testing.assert_array_equal(pose[-1], forward.pick)


def test_cycle_samples_like_a_plan(cycle_plans, robot):
    cycle = rrss.Cycle(*cycle_plans, 0.03)
    s = cycle.sample(1e-4)
    assert len(s["t"]) == int(np.ceil(cycle.duration / 1e-4)) + 1
    pose, vel, acc = cycle.evaluate(s["t"])
    np.testing.assert_array_equal(s["pose"], pose)
    np.testing.assert_array_equal(s["q"], robot.ik(pose))
    np.testing.assert_array_equal(s["qdd"], robot.joint_state(pose, vel, acc)[2])
    fast = cycle.sample(1e-4, positions_only=True)
    np.testing.assert_array_equal(bits(fast["pose"]), bits(s["pose"]))
    np.testing.assert_allclose(fast["q"], s["q"], rtol=0, atol=8 * EPS * np.pi)


@pytest.mark.parametrize("level", ["baseline", "avx2", "avx512"])
def test_simd_levels_give_the_core_values(three, cycle_plans, monkeypatch, level):
    paths = [rrss.Sequence(three, [0.0, 0.01, 0.0]), rrss.Cycle(*cycle_plans, 0.02)]
    reference = [p.sample(1e-4) for p in paths]
    monkeypatch.setenv("RRSS_SIMD", level)
    for path, full in zip(paths, reference):
        # The full state is the same bits at every level.
        for key, column in path.sample(1e-4).items():
            np.testing.assert_array_equal(bits(column), bits(full[key]), err_msg=key)
        fast = path.sample(1e-4, positions_only=True)
        np.testing.assert_array_equal(bits(fast["pose"]), bits(full["pose"]))
        if rrss.simd_level() == "baseline":
            np.testing.assert_array_equal(bits(fast["q"]), bits(full["q"]))
        else:
            np.testing.assert_allclose(fast["q"], full["q"], rtol=0, atol=8 * EPS * np.pi)


def test_bad_sequences_and_cycles_name_the_argument(three, cycle_plans):
    forward, back = cycle_plans
    cases = [
        (lambda: rrss.Sequence([]), r"plans must not be empty"),
        (lambda: rrss.Sequence([three[0], three[2]]), r"pick .*plans\[1\]"),
        (lambda: rrss.Sequence(three, [0.0, -1.0, 0.0]), r"dwell must not be negative \(at dwell\[1\]\)"),
        (lambda: rrss.Sequence(three, [0.0, float("nan"), 0.0]), r"dwell must be finite .*\(at dwell\[1\]\)"),
        (lambda: rrss.Sequence(three, [0.0, 1.0]), r"dwell must have one value per plan \(3\), got 2"),
        (lambda: rrss.Sequence(three).sample(0.0), r"dt must be greater than zero"),
        (lambda: rrss.Sequence(three).evaluate([float("inf")]), r"t must be finite"),
        (lambda: rrss.Cycle(forward, forward), r"back .*place back to its pick"),
        (lambda: rrss.Cycle(forward, back, -0.1), r"dwell must not be negative"),
        (lambda: rrss.Cycle(forward, back).sample(-1.0), r"dt must be greater than zero"),
    ]
    for call, pattern in cases:
        with pytest.raises(rrss.PlanError, match=pattern):
            call()
    # Plans for different robots cannot be sampled together.
    other = rrss.Robot(l2=0.46)
    pick, place, lift = rrss.standard_move()
    back_other = rrss.plan_gate(place, pick, lift, a_max=A_MAX, k_mix=0.73, robot=other)
    with pytest.raises(rrss.PlanError, match="another robot"):
        rrss.Sequence([forward, back_other])
    with pytest.raises(rrss.PlanError, match="another robot"):
        rrss.Cycle(forward, back_other)
    with pytest.raises(TypeError):
        rrss.Sequence([forward, "not a plan"])  # type: ignore[list-item]
    with pytest.raises(TypeError, match="dwell must be a number or a sequence"):
        rrss.Sequence(three, "x")  # type: ignore[arg-type]
