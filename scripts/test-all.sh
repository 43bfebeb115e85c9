#!/usr/bin/env bash
# Runs every check of the project: formatting, clippy, the Rust tests
# (unit, integration, doc, CLI), the no_std build for the Cortex-M4F
# target, the Python module's tests in a fresh virtual environment, and the
# embedded proof under QEMU. Installs what it needs (rustup components and
# target, Debian's qemu-system-arm, a Python venv); exits non-zero on the
# first failure.
#
#   bash scripts/test-all.sh            # everything
#   RRSS_SKIP=python,embedded bash scripts/test-all.sh   # leave parts out locally
#
# RRSS_CASES sets the size of the seeded property sweeps and of the random
# harness (default 100000).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
skip=",${RRSS_SKIP:-},"
if [ "${CI:-}" = "true" ] && [ "$skip" != ",," ]; then
    echo "test-all: RRSS_SKIP is not allowed in CI" >&2
    exit 2
fi

step() { printf '\n==> %s\n' "$*"; }

step "toolchain: rustfmt, clippy, thumbv7em-none-eabihf"
rustup component add rustfmt clippy >/dev/null 2>&1 || true
rustup target add thumbv7em-none-eabihf

step "cargo fmt --check"
cargo fmt --all --check

step "cargo clippy --workspace --all-targets -- -D warnings"
cargo clippy --workspace --all-targets --release -- -D warnings
# The harness is `test = false` (its own main), which --all-targets skips.
cargo clippy --profile harness -p rrss-tests --test harness -- -D warnings

step "cargo doc of the libraries, warnings as errors"
RUSTDOCFLAGS="-D warnings" cargo doc --no-deps -p rrss-core -p rrss-config -p rrss-py

step "cargo test (core, property sweeps, CLI, config) --release"
cargo test --release

step "random harness of the core's API (tests/harness.rs; overflow checks, debug assertions)"
# At least 1e7 calls (1.8e7 at the default RRSS_CASES of 100000), f32 and
# f64; prints the calls and the time. About 2 minutes on the CI machine:
# up to 2 min to build the `harness` profile from scratch, 10 s of CPU to
# run (22 s of wall time when the two cores are shared).
cargo test --profile harness -p rrss-tests --test harness

step "no_std build of rrss-core for thumbv7em-none-eabihf (libm, no alloc)"
cargo build -p rrss-core --no-default-features --features libm --target thumbv7em-none-eabihf --release

step "README main job: rrss plan --out plan.csv"
out="$(mktemp -d)"
cargo run --release -q -p rrss-cli -- plan --out "$out/plan.csv"
head -1 "$out/plan.csv"
echo "$(($(wc -l <"$out/plan.csv") - 1)) setpoints"
rm -rf "$out"

if [[ "$skip" != *,python,* ]]; then
    step "Python module: scripts/python-tests.sh"
    bash scripts/python-tests.sh
fi

if [[ "$skip" != *,embedded,* ]]; then
    step "embedded proof: scripts/embedded.sh"
    # The 1,500-instruction target of one f32 setpoint is enforced here.
    EMBEDDED_STRICT=1 bash scripts/embedded.sh
fi

step "all checks passed"
