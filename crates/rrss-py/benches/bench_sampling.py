"""Sampling the standard move at dt = 0.1 ms into numpy arrays: rrss against
a vectorized pure-numpy implementation of the same trajectory and the same
inverse kinematics, in the same process.

    python crates/rrss-py/benches/bench_sampling.py [--dt 1e-4] [--repeat 15]

Both sides start from a planned move (planning is not timed) and produce
the times, the poses and the arm angles of every setpoint, with the same
checks (every chain within reach, above the transmission margin and
within the joint limits). The numpy side is written here from the paper
(eq. 1, 17 and 20), independently of rrss; the script first checks that
both agree, then times them. rrss also has a full-state sample (poses,
velocities, accelerations, arm angles, angular velocities and
accelerations: 7 arrays), timed for reference.

The calls are timed in rounds, each round timing every call in turn, so
that a slow spell of a shared machine falls on both sides alike; times
are the best round, the ratio is the median of the per-round ratios.
rrss runs at `rrss.simd_level()` (set RRSS_SIMD=avx2 or baseline to
compare the narrower levels).
"""

from __future__ import annotations

import argparse
import math
import platform
import statistics
import sys
import timeit
from typing import Callable

import numpy as np

import rrss

SQRT3 = math.sqrt(3.0)
TAU1 = (3.0 - SQRT3) / 6.0  # where the 3-4-5 acceleration peaks, per period


class Corrected345:
    """The paper's 345-corrected trapezoid with T_M = 2 T_M345 (eq. 16, 17),
    no cruise, as a piecewise quintic: acceleration pieces of eq. 17
    integrated twice in closed form, evaluated vectorized."""

    def __init__(self, distance: float, a_max: float):
        # Distance per a_max T^2: (7 sqrt 3 + 5) / 80 (Ca = 4.6717).
        self.T = math.sqrt(distance / (a_max * (7 * SQRT3 + 5) / 80))
        self.distance = distance
        t345 = self.T / 2
        k = a_max / (10 / SQRT3)

        def h(s0):
            # a_max h(s0 + u / t345) as a polynomial in u (ascending).
            p = np.polynomial.Polynomial([0, 60, -180, 120]) * k
            return p(np.polynomial.Polynomial([s0, 1 / t345]))

        pieces = [
            (TAU1 * t345, h(0.0)),
            (self.T / 4, np.polynomial.Polynomial([a_max])),
            ((0.5 - TAU1) * t345, h(TAU1)),
            ((0.5 - TAU1) * t345, h(0.5)),
            (self.T / 4, np.polynomial.Polynomial([-a_max])),
            (TAU1 * t345, h(1 - TAU1)),
        ]
        starts, coef = [], []
        t0 = s0 = v0 = 0.0
        for length, acc in pieces:
            pos = acc.integ(2) + np.polynomial.Polynomial([s0, v0])
            starts.append(t0)
            coef.append(np.pad(pos.coef, (0, 6 - len(pos.coef))))
            s0, v0 = pos(length), pos.deriv()(length)
            t0 += length
        self.starts = np.array(starts)
        self.coef = np.array(coef)  # (6 segments, degree 0..5)

    def s(self, t: np.ndarray) -> np.ndarray:
        i = np.clip(np.searchsorted(self.starts, t, side="right") - 1, 0, len(self.starts) - 1)
        u = t - self.starts[i]
        c = self.coef[i]
        out = c[:, 5]
        for k in range(4, -1, -1):
            out = out * u + c[:, k]
        return np.where(t <= 0, 0.0, np.where(t >= self.T, self.distance, out))


class NumpyGate:
    """The gate move of eq. 20 (three legs overlapped by k_mix) and the
    inverse kinematics of eq. 1, in numpy."""

    def __init__(self, pick, place, lift, a_max, k_mix, geometry, limits):
        self.pick = np.asarray(pick, float)
        place = np.asarray(place, float)
        self.up = Corrected345(lift, a_max)
        across = place[:2] - self.pick[:2]
        self.dir = np.array([*(across / np.linalg.norm(across)), 0.0, 0.0])
        self.across = Corrected345(float(np.linalg.norm(across)), a_max)
        self.down = Corrected345(self.pick[2] + lift - place[2], a_max)
        t1, t2, t3 = self.up.T, self.across.T, self.down.T
        self.t21 = k_mix * t1
        self.t32 = max(self.t21 + t2 - (1 - k_mix) * t3, t1)
        self.duration = max(self.t32 + t3, self.t21 + t2, t1)
        g, lim = geometry, limits
        i = np.arange(4)
        self.gamma = i * np.pi / 2
        eps = (i % 2).astype(float)
        self.anchor = g["r1"] * np.stack([np.cos(self.gamma + g["zeta3"]), np.sin(self.gamma + g["zeta3"])], axis=1)
        self.beta0 = (i - eps) * np.pi / 2 + eps * g["zeta1"] + g["zeta2"]
        self.g, self.lim = g, lim

    def poses(self, t: np.ndarray) -> np.ndarray:
        pose = np.tile(self.pick, (len(t), 1))
        pose[:, 2] += self.up.s(t) - self.down.s(t - self.t32)
        pose += self.across.s(t - self.t21)[:, None] * self.dir
        return pose

    def ik(self, pose: np.ndarray) -> np.ndarray:
        """Arm angles (N, 4), elbow out; raises ValueError where rrss would."""
        g, lim = self.g, self.lim
        l1, l2 = g["l1"], g["l2"]
        x, y, z, th = pose[:, 0:1], pose[:, 1:2], pose[:, 2:3], pose[:, 3:4]
        beta = self.beta0 + th
        mx = x + g["r2"] * np.cos(beta) - self.anchor[:, 0]
        my = y + g["r2"] * np.sin(beta) - self.anchor[:, 1]
        fork = th + self.gamma
        c, s = np.cos(fork), np.sin(fork)
        rho = mx * c + my * s
        k = (mx * mx + my * my + z * z + l1 * l1 - l2 * l2) / (2 * l1)
        ratio = k / np.hypot(rho, z)
        if not np.all(np.abs(ratio) <= 1.0):
            raise ValueError("pose unreachable")
        alpha = -np.arctan2(z, rho) - np.arccos(ratio)
        alpha = np.arctan2(np.sin(alpha), np.cos(alpha))
        ca, sa = np.cos(alpha), np.sin(alpha)
        transmission = np.abs((mx - l1 * c * ca) * c * sa + (my - l1 * s * ca) * s * sa + (z + l1 * sa) * ca) / l2
        if not np.all(transmission >= lim["min_transmission"]):
            raise ValueError("serial singularity")
        if not np.all((alpha >= lim["alpha_min"]) & (alpha <= lim["alpha_max"])):
            raise ValueError("joint limit")
        return alpha

    def sample(self, dt: float):
        n = int(math.ceil(self.duration / dt)) + 1
        t = np.arange(n) * dt
        pose = self.poses(t)
        return t, pose, self.ik(pose)


def best(f, repeat: int) -> float:
    """Best time of one call (s) over `repeat` rounds of auto-sized loops."""
    timer = timeit.Timer(f)
    number, _ = timer.autorange()
    return min(timer.repeat(repeat=repeat, number=number)) / number


def interleaved(calls: dict[str, Callable[[], object]], repeat: int) -> dict[str, list[float]]:
    """Times of one call (s) of each of `calls`, one list per name: `repeat`
    rounds, each timing every call in turn over a loop of about 0.2 s, so
    that a slow spell of a shared machine falls on all of them alike."""
    timers = {name: timeit.Timer(f) for name, f in calls.items()}
    numbers = {name: t.autorange()[0] for name, t in timers.items()}
    times: dict[str, list[float]] = {name: [] for name in calls}
    for _ in range(repeat):
        for name, t in timers.items():
            times[name].append(t.timeit(numbers[name]) / numbers[name])
    return times


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--dt", type=float, default=1e-4, help="sampling period (s), default 1e-4")
    ap.add_argument("--k-mix", type=float, default=0.73, help="overlap ratio, default 0.73 (the paper's)")
    ap.add_argument("--a-max", type=float, default=25.0, help="peak acceleration (m/s^2), default 25")
    ap.add_argument("--repeat", type=int, default=15, help="timing rounds, default 15")
    args = ap.parse_args(argv)

    pick, place, lift = rrss.standard_move()
    robot = rrss.Robot()
    plan = rrss.plan_gate(pick, place, lift, a_max=args.a_max, k_mix=args.k_mix, robot=robot)
    ref = NumpyGate(pick, place, lift, args.a_max, args.k_mix, robot.geometry, robot.limits)

    s = plan.sample(args.dt, positions_only=True)
    t, pose, q = ref.sample(args.dt)
    assert len(t) == len(s["t"]), (len(t), len(s["t"]))
    err_pose = float(np.abs(pose - s["pose"]).max())
    err_q = float(np.abs(q - s["q"]).max())
    print(f"standard move 25 x 300 x 25 mm, 345-corrected, a_max {args.a_max:g} m/s^2, k_mix {args.k_mix:g}")
    print(f"duration {plan.duration:.6f} s (numpy {ref.duration:.6f} s), dt {args.dt:g} s: {len(t)} setpoints")
    print(f"agreement: max |pose difference| {err_pose:.2e} m, max |arm angle difference| {err_q:.2e} rad")
    if not (err_pose < 1e-12 and err_q < 1e-9):
        print("bench_sampling: rrss and numpy disagree", file=sys.stderr)
        return 1

    dt = args.dt
    times = interleaved(
        {
            "rrss": lambda: plan.sample(dt, positions_only=True),
            "full": lambda: plan.sample(dt),
            "numpy": lambda: ref.sample(dt),
            "np_ik": lambda: ref.ik(pose),
        },
        args.repeat,
    )
    t_rrss, t_full, t_numpy, t_np_ik = (min(times[k]) for k in ("rrss", "full", "numpy", "np_ik"))
    # The ratio within each round (the same conditions for both sides).
    round_ratios = sorted(a / b for a, b in zip(times["numpy"], times["rrss"]))
    # Not the acceptance baseline: the same numpy IK called once per setpoint.
    t_loop = best(lambda: [ref.ik(pose[i : i + 1]) for i in range(len(pose))], 1)
    n = len(t)
    print(
        f"python {platform.python_version()}, numpy {np.__version__}, rrss {rrss.__version__}, "
        f"{platform.machine()}, rrss SIMD level {rrss.simd_level()}"
    )
    print(f"rrss   plan.sample(dt, positions_only=True) {t_rrss * 1e3:8.3f} ms  ({t_rrss / n * 1e9:6.1f} ns/setpoint)")
    print(f"rrss   plan.sample(dt) (all 7 arrays)       {t_full * 1e3:8.3f} ms  ({t_full / n * 1e9:6.1f} ns/setpoint)")
    print(f"numpy  trajectory + IK (same outputs)       {t_numpy * 1e3:8.3f} ms  ({t_numpy / n * 1e9:6.1f} ns/setpoint)")
    print(f"numpy  IK alone on given poses              {t_np_ik * 1e3:8.3f} ms  ({t_np_ik / n * 1e9:6.1f} ns/setpoint)")
    print(f"numpy  IK in a Python loop per setpoint    {t_loop * 1e3:8.3f} ms  ({t_loop / n * 1e9:6.1f} ns/setpoint)")
    ratio = statistics.median(round_ratios)
    print(
        f"ratio numpy / rrss (positions): {ratio:.2f}x, the median over {args.repeat} rounds "
        f"(range {round_ratios[0]:.2f}-{round_ratios[-1]:.2f}x; best times {t_numpy / t_rrss:.2f}x);"
    )
    print(f"numpy IK alone / rrss: {t_np_ik / t_rrss:.2f}x;")
    print(f"numpy positions / rrss full state: {t_numpy / t_full:.2f}x; per-setpoint numpy loop / rrss: {t_loop / t_rrss:.0f}x")
    print(f"issue 6 target (>= 20x): {'met' if ratio >= 20 else 'NOT met'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
