"""Reproduces the paper's law comparison (Table 1), the gate comparison
(Table 2) and the arm plots of Fig. 6, 9 and 10 with rrss.

    pip install "./crates/rrss-py[plot]"      # rrss with matplotlib
    python crates/rrss-py/examples/paper_figures.py --out figures

Prints the tables (with the paper's values beside ours) and saves
fig06_adept_gate.png, fig09_kmix_index.png and fig10_superimposed.png in
--out. The robot is rrss's illustrative default robot, not the paper's
prototype (whose dimensions are not published), so arm angles and peak
accelerations differ from the paper's in value but not in kind; move
times depend only on the laws and agree with eq. 9, 10 and 16.

Units: the paper reports angular accelerations in deg/s^2; so do the
tables here. rrss itself works in rad.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

import rrss

A_MAX = 25.0  # m/s^2, the paper's peak end-effector acceleration
L = 0.025  # m, Table 1's displacement
K_MIX_PAPER = 0.73  # the paper's choice for the standard move (Fig. 9, 10)

# Table 1 of the paper: law, time (s), peak arm angular acceleration (deg/s^2).
PAPER_TABLE1 = {"345": (0.076, 6.15e3), "modified-trapezoid": (0.070, 6.21e3), "345-corrected": (0.054, 6.17e3)}
# Table 2: superimposed (k_mix = 0.73) and Adept gate: time (s), peak (deg/s^2).
PAPER_TABLE2 = {"superimposed": (0.336, 8.96e3), "adept": (0.377, 9.29e3)}


def straight(law: str, delta) -> rrss.GatePlan:
    """A straight move of the standard pick pose by delta (x, y, z, theta)
    with one law: the gate's lift leg alone (vertical) or its traverse
    alone (horizontal, lift 0)."""
    pick = rrss.standard_move()[0]
    place = pick + np.asarray(delta, dtype=float)
    lift = max(float(delta[2]), 0.0)
    return rrss.plan_gate(pick, place, lift, a_max=A_MAX, law=law, k_mix=1.0)


def table1() -> list[tuple[str, float, float, float]]:
    """Every law over L = 25 mm at 25 m/s^2: duration, Ca and the peak arm
    acceleration of a vertical and a horizontal move (deg/s^2)."""
    rows = []
    for law in rrss.LAW_NAMES:
        up = straight(law, [0.0, 0.0, L, 0.0])
        across = straight(law, [L, 0.0, 0.0, 0.0])
        rows.append((law, up.duration, math.degrees(up.peaks.qdd), math.degrees(across.peaks.qdd)))
    return rows


def print_table1(rows) -> None:
    print(f"Table 1: motion laws over L = {L * 1e3:g} mm at a_max = {A_MAX:g} m/s^2 (default robot)")
    print(f"{'law':<22} {'Ca':>7} {'time/s':>8} {'peak qdd up':>12} {'peak qdd across':>16} {'paper time':>11} {'paper peak':>11}")
    for law, t, up, across in rows:
        ca = rrss.Law(law).coefficients().ca
        paper = PAPER_TABLE1.get(law)
        pt, pp = (f"{paper[0]:.3f}", f"{paper[1]:.3g}") if paper else ("", "")
        print(f"{law:<22} {ca:7.4f} {t:8.4f} {up:12.4g} {across:16.4g} {pt:>11} {pp:>11}")
    times = {law: t for law, t, _, _ in rows}
    for ref, claim in (("345", 28.9), ("modified-trapezoid", 22.9)):
        cut = 100 * (1 - times["345-corrected"] / times[ref])
        print(f"  345-corrected vs {ref}: {cut:.1f} % shorter (paper: {claim} %)")
    print("  (peak qdd in deg/s^2; the paper's 0.054 s for the 345-corrected law contradicts its eq. 16,")
    print("   T = sqrt(4.619 L / a_max) = 0.068 s, which rrss follows)")


def table2(pick, place, lift):
    plans = {
        "superimposed": rrss.plan_gate(pick, place, lift, a_max=A_MAX, k_mix=K_MIX_PAPER),
        "adept": rrss.plan_gate(pick, place, lift, a_max=A_MAX, k_mix=1.0),
    }
    print(f"\nTable 2: standard path 25 x 300 x 25 mm, 345-corrected law at {A_MAX:g} m/s^2")
    print(f"{'path':<14} {'k_mix':>6} {'time/s':>8} {'peak qdd':>10} {'paper time':>11} {'paper peak':>11}")
    for name, plan in plans.items():
        pt, pp = PAPER_TABLE2[name]
        print(f"{name:<14} {plan.k_mix:6.2f} {plan.duration:8.4f} {math.degrees(plan.peaks.qdd):10.4g} {pt:11.3f} {pp:11.3g}")
    entropy = rrss.plan_gate(pick, place, lift, a_max=A_MAX, k_mix="entropy")
    literal = rrss.plan_gate(pick, place, lift, a_max=A_MAX, k_mix="entropy-literal")
    constrained = rrss.plan_gate(pick, place, lift, a_max=A_MAX, k_mix="constrained")
    print(
        f"  k_mix rules here: entropy {entropy.k_mix:.2f}, entropy-literal {literal.k_mix:.2f}, "
        f"constrained {constrained.k_mix:.2f} (paper: 0.73)"
    )
    return plans


def arm_figure(plt, plan: rrss.GatePlan, dt: float, title: str, path: Path) -> None:
    """Arm angle, angular velocity and angular acceleration of the four
    chains against time (deg, deg/s, deg/s^2), as in Fig. 6 and 10."""
    s = plan.sample(dt)
    fig, axes = plt.subplots(3, 1, sharex=True, figsize=(7, 8))
    labels = [("q", "angle / deg"), ("qd", "velocity / (deg/s)"), ("qdd", "acceleration / (deg/s$^2$)")]
    for ax, (key, label) in zip(axes, labels):
        for chain in range(4):
            ax.plot(s["t"], np.degrees(s[key][:, chain]), label=f"arm {chain + 1}")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    axes[0].legend(ncol=4, fontsize="small")
    axes[-1].set_xlabel("time / s")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def kmix_figure(plt, pick, place, lift, path: Path) -> None:
    """Composite entropy-weight index against k_mix (Fig. 9), with the
    duration and peak arm acceleration it weighs."""
    sw = rrss.sweep_kmix(pick, place, lift, a_max=A_MAX)
    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(7, 6))
    top.plot(sw["k_mix"], sw["score"], "k.-")
    top.set_ylabel("composite index M")
    top.axvline(sw["k_mix"][np.argmax(sw["score"])], color="tab:green", ls="--", label="entropy (max M)")
    top.axvline(sw["k_mix"][np.argmin(sw["score"])], color="tab:red", ls=":", label="entropy-literal (min M)")
    top.axvline(K_MIX_PAPER, color="tab:gray", ls="-.", label="paper: 0.73")
    top.legend(fontsize="small")
    bottom.plot(sw["k_mix"], sw["duration"], color="tab:blue")
    bottom.set_ylabel("total time / s", color="tab:blue")
    twin = bottom.twinx()
    twin.plot(sw["k_mix"], np.degrees(sw["peak_qdd"]), color="tab:orange")
    twin.set_ylabel("peak qdd / (deg/s$^2$)", color="tab:orange")
    bottom.set_xlabel("k_mix")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, default=Path("figures"), help="folder for the PNGs (default: figures)")
    parser.add_argument("--dt", type=float, default=1e-4, help="sampling period of the plots in s (default 1e-4)")
    parser.add_argument("--no-plots", action="store_true", help="print the tables only (no matplotlib needed)")
    args = parser.parse_args(argv)

    print_table1(table1())
    pick, place, lift = rrss.standard_move()
    plans = table2(pick, place, lift)
    if args.no_plots:
        return 0
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("paper_figures: the plots need matplotlib: pip install 'rrss[plot]' (or use --no-plots)", file=sys.stderr)
        return 2
    args.out.mkdir(parents=True, exist_ok=True)
    saved = [args.out / "fig06_adept_gate.png", args.out / "fig09_kmix_index.png", args.out / "fig10_superimposed.png"]
    arm_figure(plt, plans["adept"], args.dt, "Adept gate path (k_mix = 1), cf. paper Fig. 6", saved[0])
    kmix_figure(plt, pick, place, lift, saved[1])
    arm_figure(
        plt,
        plans["superimposed"],
        args.dt,
        f"Interpolated superimposed path (k_mix = {K_MIX_PAPER}), cf. paper Fig. 10",
        saved[2],
    )
    print()
    for p in saved:
        print(f"saved {p}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
