"""A design study fanned out over worker processes.

For every candidate robot (the rod length l2) and lift height, the fastest
pick-and-place cycle the arm limits allow: the largest common scale of the
acceleration limits at k_mix = 0.78 (``rrss.fastest_feasible``) for the
way there and the way back, with a 50 ms dwell at each end.

Every rrss object is a picklable value, so the robots go to the workers
and the cycles (with their plans and peaks) come back through
``concurrent.futures.ProcessPoolExecutor`` (or ``multiprocessing``, Dask,
Ray, ...); the results equal those of the serial loop (``--check``).

    python examples/process_pool_sweep.py              # 2 worker processes
    python examples/process_pool_sweep.py --workers 0  # serial
    python examples/process_pool_sweep.py --check      # pool == serial
"""

from __future__ import annotations

import argparse
from concurrent.futures import ProcessPoolExecutor

import rrss

L2 = (0.42, 0.45, 0.48, 0.51)  # rod lengths (m) of the candidate robots
LIFTS = (0.015, 0.025, 0.04)  # lift heights (m)
A_MAX = 25.0  # m/s^2, scaled by fastest_feasible
K_MIX = 0.78
DWELL = 0.05  # s at each end


def design_points() -> list[tuple[rrss.Robot, float]]:
    """The candidates: (robot, lift) for every rod length and lift."""
    return [(rrss.Robot(l2=l2), lift) for l2 in L2 for lift in LIFTS]


def fastest_cycle(point: tuple[rrss.Robot, float]) -> rrss.Cycle:
    """The fastest cycle of one candidate (runs in a worker process)."""
    robot, lift = point
    pick, place, _ = rrss.standard_move(robot.limits["work_plane_z"])
    there = rrss.fastest_feasible(pick, place, lift, a_max=A_MAX, robot=robot, k_mix=K_MIX)
    back = rrss.fastest_feasible(place, pick, lift, a_max=A_MAX, robot=robot, k_mix=K_MIX)
    return rrss.Cycle(there.plan, back.plan, DWELL)


def study(workers: int) -> list[rrss.Cycle]:
    """Every candidate's cycle, on `workers` processes (0: in this one)."""
    points = design_points()
    if workers <= 0:
        return [fastest_cycle(p) for p in points]
    with ProcessPoolExecutor(max_workers=workers) as pool:
        return list(pool.map(fastest_cycle, points))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, default=2, help="worker processes (0: serial)")
    parser.add_argument("--check", action="store_true", help="compare with the serial loop")
    args = parser.parse_args()
    cycles = study(args.workers)
    print(f"{'l2 (m)':>7} {'lift (m)':>8} {'a_max (m/s^2)':>13} {'cycle (s)':>9} {'cycles/min':>10} {'peak qdd':>9}")
    for (robot, lift), cycle in zip(design_points(), cycles):
        plan = cycle.forward
        print(
            f"{robot.geometry['l2']:7.3f} {lift:8.3f} {plan.a_max[1]:13.2f} {cycle.duration:9.4f}"
            f" {cycle.cycles_per_minute:10.1f} {plan.peaks.qdd:9.1f}"
        )
    if args.check:
        serial = study(0)
        assert cycles == serial, "the process pool and the serial loop disagree"
        print(f"{len(cycles)} cycles from {args.workers} workers equal the serial loop's")


if __name__ == "__main__":
    main()
