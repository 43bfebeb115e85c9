"""The Python examples of the READMEs run as written.

Every ```python block of crates/rrss-py/README.md and of the repository's
README.md (when it has any) runs in a fresh interpreter in an empty folder.
"""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

CRATE = Path(__file__).resolve().parents[1]
READMES = [CRATE / "README.md", CRATE.parents[1] / "README.md"]
BLOCK = re.compile(r"^```python[ \t]*\n(.*?)^```[ \t]*$", re.S | re.M)


def blocks(path: Path) -> list[str]:
    if not path.is_file():
        return []
    return BLOCK.findall(path.read_text(encoding="utf-8"))


CASES = [
    pytest.param(path, i, code, id=f"{path.relative_to(CRATE.parents[1])}-{i}")
    for path in READMES
    for i, code in enumerate(blocks(path))
]


def test_crate_readme_has_the_example():
    found = blocks(READMES[0])
    assert found, "crates/rrss-py/README.md has no ```python block"
    first = found[0]
    assert "import rrss" in first and "plan_gate" in first and ".sample(" in first


@pytest.mark.parametrize("path,index,code", CASES)
def test_readme_python_block_runs(path, index, code, tmp_path):
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path, timeout=600)
    assert run.returncode == 0, f"{path} block {index} failed:\n{run.stderr}"
    if path == READMES[0] and index == 0:
        assert "total time" in run.stdout and "peak arm acceleration" in run.stdout, run.stdout
