"""Gate moves, k_mix rules, the sweep, fastest-feasible scaling and sampling."""

import re
import threading
import time

import numpy as np
import pytest
from reference import closure_residual

import rrss

A_MAX = 25.0


@pytest.fixture(scope="module")
def fixed(standard):
    return rrss.plan_gate(*standard, a_max=A_MAX, k_mix=0.73)


def test_standard_move():
    pick, place, lift = rrss.standard_move()
    assert pick.tolist() == [-0.15, 0.0, -0.45, 0.0]
    assert place.tolist() == [0.15, 0.0, -0.45, 0.0]
    assert lift == 0.025
    assert rrss.standard_move(-0.5)[0][2] == -0.5


def test_timing_eq20(fixed):
    t1, t2, t3 = fixed.leg_durations
    assert t1 == pytest.approx(t3)
    law = rrss.Law("345-corrected")
    assert t1 == pytest.approx(law.plan(0.025, a_max=A_MAX).duration, rel=1e-12)
    assert t2 == pytest.approx(law.plan(0.3, a_max=A_MAX).duration, rel=1e-12)
    k = fixed.k_mix
    assert k == 0.73
    assert fixed.duration == pytest.approx(t2 + 2 * k * t1, rel=1e-12)
    assert fixed.starts == pytest.approx((0.0, k * t1, t2 - t1 * (1 - 2 * k)), rel=1e-12)
    assert fixed.k_mix_min == pytest.approx(max(0.0, 1 - t2 / (2 * t1)))
    assert fixed.a_max == (A_MAX, A_MAX, A_MAX)


def test_evaluate_superposition(fixed):
    t = np.linspace(-0.01, fixed.duration + 0.01, 777)
    pose, vel, acc = fixed.evaluate(t)
    assert pose.shape == vel.shape == acc.shape == (777, 4)
    np.testing.assert_allclose(pose[0], fixed.pick)
    np.testing.assert_allclose(pose[-1], fixed.place)
    # Eq. 20: z is lift plus descent, x the traverse, each a 345-corrected profile.
    law = rrss.Law("345-corrected")
    t21, t32 = fixed.starts[1:]
    up = law.plan(0.025, a_max=A_MAX).evaluate(t)
    across = law.plan(0.3, a_max=A_MAX).evaluate(t - t21)
    down = law.plan(0.025, a_max=A_MAX).evaluate(t - t32)
    inside = t < fixed.duration
    np.testing.assert_allclose(pose[inside, 2], (-0.45 + up[0] - down[0])[inside], atol=1e-15)
    np.testing.assert_allclose(pose[inside, 0], (-0.15 + across[0])[inside], atol=1e-15)
    np.testing.assert_allclose(acc[inside, 2], (up[2] - down[2])[inside], atol=1e-12)
    np.testing.assert_allclose(vel[inside, 0], across[1][inside], atol=1e-14)


def test_sample_columns(fixed, robot):
    dt = 1e-4
    s = fixed.sample(dt)
    assert set(s) == {"t", "pose", "velocity", "acceleration", "q", "qd", "qdd"}
    n = len(s["t"])
    assert n == int(np.ceil(fixed.duration / dt)) + 1
    assert all(v.dtype == np.float64 for v in s.values())
    assert all(s[k].shape == (n, 4) for k in s if k != "t")
    np.testing.assert_allclose(s["t"], np.arange(n) * dt, rtol=0, atol=1e-15)
    pose, vel, acc = fixed.evaluate(s["t"])
    np.testing.assert_array_equal(s["pose"], pose)
    np.testing.assert_array_equal(s["velocity"], vel)
    np.testing.assert_array_equal(s["acceleration"], acc)
    np.testing.assert_array_equal(s["q"], robot.ik(pose))
    q, qd, qdd = robot.joint_state(pose, vel, acc)
    np.testing.assert_array_equal(s["qd"], qd)
    np.testing.assert_array_equal(s["qdd"], qdd)
    assert closure_residual(s["pose"], s["q"], robot.geometry).max() < 1e-12
    np.testing.assert_array_equal(s["pose"][-1], fixed.place)
    # Peaks from the dense samples agree with the plan's analytic peaks.
    assert np.abs(s["qdd"]).max() == pytest.approx(fixed.peaks.qdd, rel=2e-3)
    assert np.abs(s["qd"]).max() == pytest.approx(fixed.peaks.qd, rel=1e-4)
    fast = fixed.sample(dt, positions_only=True)
    assert set(fast) == {"t", "pose", "q"}
    # Bit for bit at the baseline level, to a few ulp at the fused ones
    # (test_simd_levels_agree).
    np.testing.assert_allclose(fast["q"], s["q"], rtol=0, atol=8 * np.finfo(np.float64).eps * np.pi)


SIMD_LEVELS = ["baseline", "avx2", "avx512"]


def test_simd_levels_agree(fixed, monkeypatch):
    native = rrss.simd_level()
    assert native in SIMD_LEVELS
    full = fixed.sample(1e-4)
    samples = {}
    for level in SIMD_LEVELS:
        monkeypatch.setenv("RRSS_SIMD", level)
        # Lowered to the level asked for, never raised above the CPU's.
        assert SIMD_LEVELS.index(rrss.simd_level()) == min(SIMD_LEVELS.index(level), SIMD_LEVELS.index(native))
        samples[rrss.simd_level()] = fixed.sample(1e-4, positions_only=True)
        # The full state is the same bits at every level (nothing fused).
        for key, column in fixed.sample(1e-4).items():
            np.testing.assert_array_equal(column.view(np.uint64), full[key].view(np.uint64), err_msg=f"{level} {key}")
    bits = {level: {key: s[key].view(np.uint64) for key in ("t", "pose", "q")} for level, s in samples.items()}
    # The baseline is the core's one-at-a-time stream, bit for bit.
    for key in ("t", "pose", "q"):
        np.testing.assert_array_equal(bits["baseline"][key], full[key].view(np.uint64), err_msg=key)
    # The fused levels (the inverse kinematics alone): the same times and
    # poses, arm angles within a few units in the last place of pi (rad),
    # and the same bits as each other.
    for level in ("avx2", "avx512"):
        if level not in samples:
            continue
        s = samples[level]
        np.testing.assert_array_equal(bits[level]["t"], bits["baseline"]["t"])
        np.testing.assert_array_equal(bits[level]["pose"], bits["baseline"]["pose"])
        eps = np.finfo(np.float64).eps
        assert np.abs(s["q"] - full["q"]).max() <= 8 * eps * np.pi, level
    if "avx2" in samples and "avx512" in samples:
        for key in ("t", "pose", "q"):
            np.testing.assert_array_equal(bits["avx2"][key], bits["avx512"][key], err_msg=key)
    monkeypatch.setenv("RRSS_SIMD", "sse9")
    for call in (rrss.simd_level, lambda: fixed.sample(1e-4, positions_only=True)):
        with pytest.raises(rrss.PlanError, match=r'RRSS_SIMD must be one of baseline, avx2, avx512 \(got "sse9"\)'):
            call()


def test_entropy_rules_pick_extremes_of_the_sweep(standard):
    best = rrss.plan_gate(*standard, a_max=A_MAX, k_mix="entropy")
    literal = rrss.plan_gate(*standard, a_max=A_MAX, k_mix="entropy-literal")
    sweep = rrss.sweep_kmix(*standard, a_max=A_MAX)
    assert set(sweep) == {"k_mix", "duration", "peak_qd", "peak_qdd", "score"}
    k = sweep["k_mix"]
    assert k[0] == pytest.approx(best.k_mix_min) and k[-1] == 1.0
    np.testing.assert_allclose(np.diff(k)[:-1], 0.01, atol=1e-12)
    assert best.k_mix == k[np.argmax(sweep["score"])]
    assert literal.k_mix == k[np.argmin(sweep["score"])]
    for key in sweep:
        np.testing.assert_array_equal(best.sweep[key], sweep[key])
    # Longer overlap, shorter move: duration grows with k_mix.
    assert np.all(np.diff(sweep["duration"]) > 0)
    idx = np.argmin(np.abs(k - 0.73))
    fixed = rrss.plan_gate(*standard, a_max=A_MAX, k_mix=float(k[idx]))
    assert fixed.duration == pytest.approx(sweep["duration"][idx], rel=1e-12)
    assert fixed.peaks.qdd == pytest.approx(sweep["peak_qdd"][idx], rel=1e-9)


def test_constrained_is_the_smallest_feasible_grid_point(standard):
    sweep = rrss.sweep_kmix(*standard, a_max=A_MAX)
    # A limit halfway between two neighbouring peaks of the sweep: at a limit
    # equal to a grid point's scanned peak, the true peak may exceed it by the
    # scan's error and the rule may reject that point (kmix::constrained).
    peaks = np.unique(sweep["peak_qdd"])
    i = int(0.4 * len(peaks))
    qdd_max = float(0.5 * (peaks[i] + peaks[i + 1]))
    plan = rrss.plan_gate(*standard, a_max=A_MAX, k_mix="constrained", qdd_max=qdd_max)
    assert plan.peaks.qdd <= qdd_max
    assert plan.sweep is None
    feasible = sweep["k_mix"][(sweep["peak_qdd"] <= qdd_max) & (sweep["peak_qd"] <= 15.0)]
    assert plan.k_mix == pytest.approx(feasible.min(), abs=1e-12)
    # The robot's own arm limits are the default.
    strict = rrss.Robot(qdd_max=qdd_max)
    assert rrss.plan_gate(*standard, a_max=A_MAX, robot=strict).k_mix == plan.k_mix
    # The default rule is "constrained" with the robot's own limits
    # (15 rad/s, 150 rad/s^2); with loose limits it gives k_mix_min.
    default = rrss.plan_gate(*standard, a_max=A_MAX)
    explicit = rrss.plan_gate(*standard, a_max=A_MAX, k_mix="constrained", qd_max=15.0, qdd_max=150.0)
    assert default.k_mix == explicit.k_mix > default.k_mix_min
    loose = rrss.plan_gate(*standard, a_max=A_MAX, qd_max=20.0, qdd_max=1000.0)
    assert loose.k_mix == pytest.approx(loose.k_mix_min)


def test_constrained_with_clearance(standard):
    z_min, radius = -0.428, 0.005

    def lowest_guarded(plan):
        t = np.linspace(0, plan.duration, 20001)
        pose = plan.evaluate(t)[0]
        guarded = (np.abs(pose[:, 0] - plan.pick[0]) > radius) & (np.abs(pose[:, 0] - plan.place[0]) > radius)
        return pose[guarded, 2].min()

    # Loose arm limits, so that the clearance alone decides.
    loose = dict(qd_max=20.0, qdd_max=1000.0)
    plan = rrss.plan_gate(*standard, a_max=A_MAX, z_min=z_min, radius=radius, **loose)
    assert lowest_guarded(plan) >= z_min - 1e-12
    assert plan.k_mix > rrss.plan_gate(*standard, a_max=A_MAX, **loose).k_mix
    # One grid step lower, the path dips below z_min in the guarded region.
    below = rrss.plan_gate(*standard, a_max=A_MAX, k_mix=plan.k_mix - 0.01)
    assert lowest_guarded(below) < z_min
    with pytest.raises(rrss.PlanError, match="radius needs z_min"):
        rrss.plan_gate(*standard, a_max=A_MAX, radius=radius)


def test_infeasible_constraints_name_the_limit(standard):
    with pytest.raises(rrss.PlanError, match="arm angular acceleration limit"):
        rrss.plan_gate(*standard, a_max=A_MAX, qdd_max=1.0)


def test_fastest_feasible(standard):
    f = rrss.fastest_feasible(*standard, a_max=A_MAX, k_mix=0.73, qd_max=20.0, qdd_max=300.0)
    assert f.binding in ("qd_max", "qdd_max")
    peaks = f.plan.peaks
    at_limit = peaks.qdd if f.binding == "qdd_max" else peaks.qd
    assert at_limit == pytest.approx(300.0 if f.binding == "qdd_max" else 20.0, rel=1e-3)
    assert f.plan.a_max == pytest.approx((A_MAX * f.scale,) * 3)
    assert f.plan.k_mix == 0.73
    ref = rrss.plan_gate(*standard, a_max=A_MAX, k_mix=0.73)
    # Time scales by 1/sqrt(scale).
    assert f.plan.duration == pytest.approx(ref.duration / np.sqrt(f.scale), rel=1e-9)
    assert "scale=" in repr(f)


def test_per_leg_laws_and_limits(standard):
    plan = rrss.plan_gate(
        *standard,
        a_max=(10.0, A_MAX, 20.0),
        law=("345", rrss.Law("345-corrected"), "cycloidal"),
        v_max=(None, 1.0, None),
        k_mix=1.0,
    )
    t1, t2, t3 = plan.leg_durations
    assert t1 == pytest.approx(rrss.Law("345").plan(0.025, a_max=10.0).duration)
    assert t2 == pytest.approx(rrss.Law("345-corrected").plan(0.3, a_max=A_MAX, v_max=1.0).duration)
    assert t3 == pytest.approx(rrss.Law("cycloidal").plan(0.025, a_max=20.0).duration)
    assert plan.duration == pytest.approx(t1 + t2 + t3)


def test_rotation_during_traverse(robot):
    pick = [-0.1, 0.0, -0.45, -0.3]
    place = [0.1, 0.05, -0.42, 0.3]
    plan = rrss.plan_gate(pick, place, 0.05, a_max=A_MAX, rotation_a_max=50.0, k_mix=0.8)
    s = plan.sample(5e-4)
    np.testing.assert_allclose(s["pose"][-1], place, atol=1e-15)
    assert s["pose"][:, 3].min() == pytest.approx(-0.3) and s["pose"][:, 3].max() == pytest.approx(0.3)
    assert np.abs(plan.robot.ik(s["pose"]) - s["q"]).max() == 0.0


def test_threads_share_the_module(standard):
    # The long calls release the GIL: several threads can run them at once.
    out = {}

    def work(i):
        out[i] = rrss.plan_gate(*standard, a_max=A_MAX, k_mix="entropy").k_mix

    threads = [threading.Thread(target=work, args=(i,)) for i in range(4)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    assert len(set(out.values())) == 1 and len(out) == 4


def longest_stall(call) -> tuple[float, float]:
    """Runs call() in a worker thread while this thread loops; returns the
    call's duration and the longest time this thread went without running
    (s). A call that keeps the GIL stalls this thread for its whole length."""
    started, done = threading.Event(), threading.Event()
    t0, duration = [0.0], [0.0]

    def work():
        t0[0] = time.perf_counter()
        started.set()
        call()
        duration[0] = time.perf_counter() - t0[0]
        done.set()

    worker = threading.Thread(target=work)
    worker.start()
    started.wait()
    # Counted from the worker's start: if the call keeps the GIL, this
    # thread cannot even return from wait() until the call is over.
    last = t0[0]
    stall = 0.0
    while not done.is_set():
        now = time.perf_counter()
        stall = max(stall, now - last)
        last = now
    worker.join()
    return duration[0], stall


def test_stall_detector_sees_a_call_that_keeps_the_gil():
    # The re module keeps the GIL while it matches; this pattern backtracks
    # through 2^20 paths.
    text = "a" * 20
    duration, stall = longest_stall(lambda: re.search("(a+)+b", text))
    assert duration > 0.02 and stall > 0.5 * duration


@pytest.mark.parametrize(
    "call",
    [
        lambda st: rrss.sweep_kmix(*st, a_max=A_MAX, dk=0.0005),
        lambda st: rrss.plan_gate(*st, a_max=A_MAX, k_mix="entropy", dk=0.0005),
        lambda st: rrss.plan_gate(*st, a_max=A_MAX, k_mix=0.73).sample(1e-6, positions_only=True),
        lambda st: rrss.Robot().ik(np.tile(st[0], (1_000_000, 1))),
        lambda st: rrss.Law("345-corrected").plan(0.3, a_max=A_MAX).evaluate(np.linspace(0, 0.3, 2_000_000)),
    ],
    ids=["sweep_kmix", "plan_gate-entropy", "sample", "ik-batch", "profile-evaluate"],
)
def test_long_calls_release_the_gil(standard, call):
    duration, stall = longest_stall(lambda: call(standard))
    assert duration > 0.02, "the call is too short to tell"
    # Argument conversion and array output hold the GIL; the work does not.
    assert stall < 0.5 * duration, f"this thread stalled {stall:.3f} s of a {duration:.3f} s call"


def test_seeded_sweep_of_random_gate_moves(rng, robot):
    """Random moves over the workspace with random laws, limits and k_mix:
    every plan that the core accepts keeps eq. 20's timing, starts and ends
    at rest on its poses, and samples to arm angles that close every chain
    (numpy closure, independent of rrss). RRSS_CASES scales the count."""
    import os

    cases = int(os.environ.get("RRSS_CASES", "60"))
    planned = 0
    for _ in range(cases):
        pick = np.array([*rng.uniform(-0.12, 0.12, 2), rng.uniform(-0.5, -0.42), rng.uniform(-0.4, 0.4)])
        place = np.array([*rng.uniform(-0.12, 0.12, 2), rng.uniform(-0.5, -0.42), rng.uniform(-0.4, 0.4)])
        lift = max(0.0, place[2] - pick[2]) + rng.uniform(0.0, 0.04)
        laws = tuple(rng.choice(rrss.LAW_NAMES, 3))
        a_max = tuple(rng.uniform(5.0, 40.0, 3))
        try:
            probe = rrss.plan_gate(pick, place, lift, a_max=a_max, law=laws, k_mix=1.0)
        except rrss.PlanError as e:
            assert "chain" in str(e) or "singularity" in str(e), str(e)
            continue
        k = float(rng.uniform(probe.k_mix_min, 1.0))
        plan = rrss.plan_gate(pick, place, lift, a_max=a_max, law=laws, k_mix=k)
        t1, t2, t3 = plan.leg_durations
        t21 = k * t1
        t32 = max(t21 + t2 - (1 - k) * t3, t1)
        assert plan.starts == pytest.approx((0.0, t21, t32), rel=1e-12, abs=1e-15)
        assert plan.duration == pytest.approx(max(t32 + t3, t21 + t2, t1), rel=1e-12)
        try:
            s = plan.sample(1e-3)
        except rrss.PlanError as e:  # the overlapped path may leave the workspace
            assert "chain" in str(e) or "singularity" in str(e), str(e)
            continue
        planned += 1
        np.testing.assert_allclose(s["pose"][0], pick, atol=1e-15)
        np.testing.assert_array_equal(s["pose"][-1], place)
        assert not s["velocity"][-1].any() and not s["qd"][-1].any()
        assert np.isfinite(s["qdd"]).all()
        assert closure_residual(s["pose"], s["q"], robot.geometry).max() < 1e-11
    assert planned >= cases // 4, f"only {planned} of {cases} random moves were plannable"
