#!/usr/bin/env bash
# Builds and tests the `rrss` Python module (crates/rrss-py) in a virtual
# environment that this script creates, the way the README tells users to
# install it: `pip install ./crates/rrss-py`.
#
# Needs only Rust (cargo) and Python >= 3.9 with venv; everything else comes
# from PyPI. Environment:
#   PYTHON      interpreter to create the venv with (default: python3)
#   RRSS_VENV   venv folder (default: target/venv-ci, reused between runs)
#   PYTEST_ARGS extra pytest arguments
#   CARGO_TARGET_DIR  cargo target folder of the build (default:
#               target/py, kept between runs so that a rerun only relinks)
# Exits non-zero when the build or any test fails.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
python="${PYTHON:-python3}"
venv="${RRSS_VENV:-$root/target/venv-ci}"

command -v "$python" >/dev/null || { echo "python-tests: $python not found" >&2; exit 2; }
command -v cargo >/dev/null || { echo "python-tests: cargo not found (install Rust)" >&2; exit 2; }
"$python" -c 'import sys; sys.exit(sys.version_info < (3, 9))' \
    || { echo "python-tests: Python >= 3.9 needed, $python is $("$python" -V 2>&1)" >&2; exit 2; }

if [ ! -x "$venv/bin/python" ]; then
    echo "python-tests: creating $venv"
    "$python" -m venv "$venv"
fi
py="$venv/bin/python"
export PIP_DISABLE_PIP_VERSION_CHECK=1
# A target folder of its own: the extension-module build does not fight
# over target/ with the workspace's cargo runs, and survives between runs.
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$root/target/py}"

echo "python-tests: installing maturin numpy pytest mypy matplotlib"
"$py" -m pip install --quiet maturin numpy pytest mypy matplotlib
echo "python-tests: pip install ./crates/rrss-py"
"$py" -m pip install --quiet ./crates/rrss-py

cd crates/rrss-py
# The stub check must run here, not be skipped for lack of mypy.
export RRSS_REQUIRE_STUBTEST=1
# The example script must run here too (matplotlib is installed above).
export RRSS_REQUIRE_MATPLOTLIB=1
# shellcheck disable=SC2086
exec "$py" -m pytest tests -p no:cacheprovider ${PYTEST_ARGS:-}
