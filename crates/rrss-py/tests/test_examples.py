"""The example script and the benchmark run, and the benchmark's numpy
pipeline (written from the paper, independently of rrss) reproduces rrss."""

from __future__ import annotations

import importlib.util
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import rrss

CRATE = Path(__file__).resolve().parents[1]
FIGURES = CRATE / "examples" / "paper_figures.py"
POOL = CRATE / "examples" / "process_pool_sweep.py"
BENCH = CRATE / "benches" / "bench_sampling.py"


def load(path: Path):
    spec = importlib.util.spec_from_file_location(path.stem, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_paper_figures_tables_without_matplotlib(tmp_path):
    run = subprocess.run(
        [sys.executable, str(FIGURES), "--no-plots"], capture_output=True, text=True, cwd=tmp_path, timeout=600
    )
    assert run.returncode == 0, run.stderr
    assert "Table 1" in run.stdout and "Table 2" in run.stdout
    for law in rrss.LAW_NAMES:
        assert law in run.stdout


def test_process_pool_sweep_runs_and_matches_the_serial_loop(tmp_path):
    run = subprocess.run(
        [sys.executable, str(POOL), "--workers", "2", "--check"], capture_output=True, text=True, cwd=tmp_path, timeout=600
    )
    assert run.returncode == 0, run.stderr
    assert "12 cycles from 2 workers equal the serial loop's" in run.stdout
    assert "cycles/min" in run.stdout


def test_paper_figures_saves_pngs(tmp_path):
    if importlib.util.find_spec("matplotlib") is None:
        if os.environ.get("RRSS_REQUIRE_MATPLOTLIB") == "1":
            pytest.fail("matplotlib is not installed but RRSS_REQUIRE_MATPLOTLIB=1")
        pytest.skip("matplotlib not installed (pip install 'rrss[plot]')")
    out = tmp_path / "figs"
    env = dict(os.environ, MPLBACKEND="Agg", MPLCONFIGDIR=str(tmp_path / "mpl"))
    run = subprocess.run(
        [sys.executable, str(FIGURES), "--out", str(out), "--dt", "5e-4"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        env=env,
        timeout=600,
    )
    assert run.returncode == 0, run.stderr
    names = ["fig06_adept_gate.png", "fig09_kmix_index.png", "fig10_superimposed.png"]
    for name in names:
        png = out / name
        assert png.is_file() and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", name
        assert png.stat().st_size > 10_000


def test_paper_table_values():
    figures = load(FIGURES)
    rows = {law: (t, up, across) for law, t, up, across in figures.table1()}
    # Times depend on the laws only: T = sqrt(Ca L / a_max).
    assert rows["345"][0] == pytest.approx(np.sqrt(10 / np.sqrt(3) * 0.025 / 25), rel=1e-12)
    assert rows["345"][0] == pytest.approx(0.076, abs=5e-4)  # the paper's Table 1
    assert rows["modified-trapezoid"][0] == pytest.approx(0.070, abs=5e-4)
    assert rows["345-corrected"][0] == pytest.approx(np.sqrt(4.619 * 0.025 / 25), rel=1e-2)  # eq. 16
    assert all(up > 0 and across > 0 for _, up, across in rows.values())


def test_benchmark_numpy_pipeline_matches_rrss():
    bench = load(BENCH)
    pick, place, lift = rrss.standard_move()
    robot = rrss.Robot()
    for k_mix in (0.0, 0.73, 1.0):
        plan = rrss.plan_gate(pick, place, lift, a_max=25.0, k_mix=k_mix)
        ref = bench.NumpyGate(pick, place, lift, 25.0, k_mix, robot.geometry, robot.limits)
        assert ref.duration == pytest.approx(plan.duration, rel=1e-12)
        s = plan.sample(2e-4, positions_only=True)
        t, pose, q = ref.sample(2e-4)
        np.testing.assert_allclose(t, s["t"], atol=1e-15)
        np.testing.assert_allclose(pose, s["pose"], atol=1e-13)
        np.testing.assert_allclose(q, s["q"], atol=1e-10)


def test_benchmark_runs():
    run = subprocess.run(
        [sys.executable, str(BENCH), "--dt", "1e-3", "--repeat", "1"], capture_output=True, text=True, timeout=600
    )
    assert run.returncode == 0, run.stderr
    assert "ratio numpy / rrss" in run.stdout
