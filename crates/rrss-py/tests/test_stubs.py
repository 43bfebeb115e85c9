"""The type stub covers the module, and every public name is documented.

``test_stubtest`` runs mypy's stubtest on the installed package (it is
skipped without mypy unless RRSS_REQUIRE_STUBTEST=1, which
scripts/python-tests.sh sets); the other tests check the same coverage
with the standard library only.
"""

from __future__ import annotations

import ast
import importlib.util
import inspect
import os
import subprocess
import sys
from pathlib import Path

import pytest

import rrss
import rrss._rrss as native

PACKAGE = Path(rrss.__file__).parent
STUB = PACKAGE / "_rrss.pyi"


def public(names):
    return sorted(n for n in names if not n.startswith("_") or n == "__version__")


def stub_tree() -> ast.Module:
    return ast.parse(STUB.read_text(encoding="utf-8"))


def stub_members() -> dict[str, set[str] | None]:
    """Top-level names of the stub; classes map to their member names."""
    out: dict[str, set[str] | None] = {}
    for node in stub_tree().body:
        if isinstance(node, ast.ClassDef):
            out[node.name] = {
                n.name for n in node.body if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef))
            } | {n.target.id for n in node.body if isinstance(n, ast.AnnAssign) and isinstance(n.target, ast.Name)}
        elif isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            out[node.name] = None
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            out[node.target.id] = None
        elif isinstance(node, ast.Assign):
            for t in node.targets:
                if isinstance(t, ast.Name):
                    out[t.id] = None
    return out


def test_package_ships_stub_and_marker():
    assert STUB.is_file()
    assert (PACKAGE / "py.typed").is_file()


def test_every_public_name_has_a_stub():
    stubs = stub_members()
    runtime = public(dir(native))
    assert sorted(rrss.__all__) == sorted(native.__all__) == runtime
    missing = [n for n in runtime if n not in stubs]
    assert not missing, f"public names without a stub: {missing}"
    for name in runtime:
        obj = getattr(native, name)
        if not inspect.isclass(obj) or issubclass(obj, BaseException):
            continue
        members = stubs[name]
        assert members is not None, f"{name} is a class at runtime, not in the stub"
        own = [m for m in public(vars(obj)) if m != "__version__"]
        absent = [m for m in own if m not in members]
        assert not absent, f"{name} members without a stub: {absent}"


def test_every_public_name_is_documented():
    undocumented = []
    for name in public(dir(native)):
        obj = getattr(native, name)
        if callable(obj) and not (obj.__doc__ or "").strip():
            undocumented.append(name)
        if inspect.isclass(obj) and not issubclass(obj, BaseException):
            for m, attr in vars(obj).items():
                if m.startswith("_"):
                    continue
                if not (getattr(attr, "__doc__", None) or "").strip():
                    undocumented.append(f"{name}.{m}")
    assert not undocumented, f"no docstring: {undocumented}"


def test_stubtest(tmp_path):
    if importlib.util.find_spec("mypy") is None:
        if os.environ.get("RRSS_REQUIRE_STUBTEST") == "1":
            pytest.fail("mypy is not installed but RRSS_REQUIRE_STUBTEST=1")
        pytest.skip("mypy not installed")
    # Run outside the source tree so that the installed package is checked,
    # with mypy's cache in a temporary folder.
    env = dict(os.environ, MYPY_CACHE_DIR=str(tmp_path / "mypy-cache"))
    result = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "rrss", "--mypy-config-file", os.devnull],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        env=env,
        timeout=600,
    )
    assert result.returncode == 0, result.stdout + result.stderr


def test_examples_type_check_against_the_stub(tmp_path):
    # The README example, the example scripts and the benchmark use the
    # module only as the stub describes it.
    if importlib.util.find_spec("mypy") is None:
        if os.environ.get("RRSS_REQUIRE_STUBTEST") == "1":
            pytest.fail("mypy is not installed but RRSS_REQUIRE_STUBTEST=1")
        pytest.skip("mypy not installed")
    import re

    crate = Path(__file__).resolve().parents[1]
    readme = (crate / "README.md").read_text(encoding="utf-8")
    example = tmp_path / "readme_example.py"
    example.write_text(re.findall(r"^```python[ \t]*\n(.*?)^```", readme, re.S | re.M)[0], encoding="utf-8")
    files = [
        str(example),
        str(crate / "examples" / "paper_figures.py"),
        str(crate / "examples" / "process_pool_sweep.py"),
        str(crate / "benches" / "bench_sampling.py"),
    ]
    env = dict(os.environ, MYPY_CACHE_DIR=str(tmp_path / "mypy-cache"))
    result = subprocess.run(
        [sys.executable, "-m", "mypy", "--check-untyped-defs", "--no-incremental", "--config-file", os.devnull, *files],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        env=env,
        timeout=600,
    )
    assert result.returncode == 0, result.stdout + result.stderr


def test_version_matches_the_crate():
    from importlib.metadata import version

    cargo = Path(__file__).resolve().parents[3] / "Cargo.toml"
    text = cargo.read_text(encoding="utf-8")
    workspace = text[text.index("[workspace.package]") :]
    crate_version = workspace.split('version = "', 1)[1].split('"', 1)[0]
    assert rrss.__version__ == crate_version == version("rrss")
