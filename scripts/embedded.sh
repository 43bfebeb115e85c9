#!/usr/bin/env bash
# Embedded proof of rrss-core (see docs/embedded.md).
#
# Builds the Cortex-M4F firmware in examples/embedded (thumbv7em-none-eabihf),
# runs it under QEMU (mps2-an386, -icount shift=0), plans the same moves on
# the host with the same code (crates/rrss-core/examples/embedded_reference.rs,
# which includes examples/embedded/src/plan.rs), and compares every setpoint:
# f64 to 1e-12 rad, f32 to 1e-4 rad. Prints the measured instruction counts,
# flash, static RAM and stack.
#
# Installs what it needs: the rustup target, llvm-tools (for llvm-size) and
# Debian's qemu-system-arm (with apt-get; through sudo when not root).
#
# Exits non-zero when a tool cannot be installed, the build or the QEMU run
# fails, or any setpoint differs beyond the tolerances. With
# EMBEDDED_STRICT=1 it also fails when one f32 positions-only setpoint (with
# libm's or the FPU's square root) costs 1,500 instructions or more (mean or
# worst case of any plan), or, with the FPU's square root, more than 800 at
# worst (issue 16). The 150,000-instruction goal of a constrained f32 plan
# is reported, not enforced (not met).
#
# It then runs the same firmware as a servo controller (-append servo) and
# checks, on the target and here from the printed setpoints, that no period
# was missed and that the setpoints are continuous; with EMBEDDED_STRICT=1 a
# miss, a jump or a failed target fails the script (a run that does not
# finish always does).
#
# Environment: QEMU_TIMEOUT (seconds, default 600), EMBEDDED_STRICT.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
FW_DIR="$ROOT/examples/embedded"
TARGET=thumbv7em-none-eabihf
ELF="$FW_DIR/target/$TARGET/release/rrss-embedded"
HOST_TARGET_DIR="$FW_DIR/target/host"
OUT_DIR="$FW_DIR/target/embedded"
QEMU_TIMEOUT="${QEMU_TIMEOUT:-600}"

say() { printf '\n== %s\n' "$*"; }
die() { printf 'embedded.sh: FAILED: %s\n' "$*" >&2; exit 1; }

# ------------------------------------------------------------------ tools
say "tools"
command -v cargo >/dev/null || die "cargo not found"
command -v rustup >/dev/null || die "rustup not found (needed for the $TARGET target)"

if ! rustup target list --installed | grep -qx "$TARGET"; then
    rustup target add "$TARGET" || die "rustup target add $TARGET"
fi

if ! command -v qemu-system-arm >/dev/null; then
    if [ "$(id -u)" -eq 0 ]; then
        SUDO=()
    elif command -v sudo >/dev/null; then
        SUDO=(sudo -n)
    else
        die "qemu-system-arm is missing and this is not root and there is no sudo"
    fi
    export DEBIAN_FRONTEND=noninteractive
    # On a fresh machine the package lists may be empty: update and retry.
    ${SUDO[@]+"${SUDO[@]}"} apt-get install -y --no-install-recommends qemu-system-arm \
        || { ${SUDO[@]+"${SUDO[@]}"} apt-get update && ${SUDO[@]+"${SUDO[@]}"} apt-get install -y --no-install-recommends qemu-system-arm; } \
        || die "apt-get install qemu-system-arm"
fi
command -v qemu-system-arm >/dev/null || die "qemu-system-arm still missing"
qemu-system-arm -machine help | grep -q '^mps2-an386' || die "this qemu-system-arm has no mps2-an386 machine"

# llvm-size from rustup's llvm-tools; else any size tool that reads ARM ELF.
SYSROOT_BIN="$(rustc --print sysroot)/lib/rustlib/$(rustc -vV | sed -n 's/^host: //p')/bin"
if [ ! -x "$SYSROOT_BIN/llvm-size" ]; then
    rustup component add llvm-tools >/dev/null 2>&1 || rustup component add llvm-tools-preview >/dev/null 2>&1 || true
fi
SIZE=""
for s in "$SYSROOT_BIN/llvm-size" llvm-size arm-none-eabi-size size; do
    if command -v "$s" >/dev/null 2>&1; then SIZE="$s"; break; fi
done
[ -n "$SIZE" ] || die "no size tool (llvm-tools, llvm-size, arm-none-eabi-size or binutils size)"
echo "rustc: $(rustc --version)"
echo "qemu:  $(qemu-system-arm --version | head -n1)"
echo "size:  $SIZE"

mkdir -p "$OUT_DIR"

# ------------------------------------------------------------------ build
say "build firmware ($TARGET, release)"
# From its own directory: examples/embedded/.cargo/config.toml sets the
# target and target-cpu (build.rs adds cortex-m-rt's link.x). RUSTFLAGS
# from the environment would replace those flags and change the measured
# code, so it is unset here; the target directory is fixed for the same
# reason (the ELF path below).
(cd "$FW_DIR" && env -u RUSTFLAGS -u CARGO_ENCODED_RUSTFLAGS CARGO_TARGET_DIR="$FW_DIR/target" \
    cargo build --release) || die "firmware build"
[ -f "$ELF" ] || die "no firmware ELF at $ELF"
# The minimal firmware (src/bin/minimal.rs) once more, optimized for size.
(cd "$FW_DIR" && env -u RUSTFLAGS -u CARGO_ENCODED_RUSTFLAGS CARGO_TARGET_DIR="$FW_DIR/target" \
    cargo build --profile minimal --bin rrss-minimal) || die "minimal firmware build"
MIN_ELF="$FW_DIR/target/$TARGET/minimal/rrss-minimal"
MIN_ELF_O3="$FW_DIR/target/$TARGET/release/rrss-minimal"
[ -f "$MIN_ELF" ] && [ -f "$MIN_ELF_O3" ] || die "no minimal firmware ELF"

say "build host reference"
(cd "$ROOT" && CARGO_TARGET_DIR="$HOST_TARGET_DIR" \
    cargo build --release -p rrss-core --example embedded_reference) || die "host reference build"
REF="$HOST_TARGET_DIR/release/examples/embedded_reference"

# ------------------------------------------------------------------ run
say "run firmware under QEMU (mps2-an386, -icount shift=0)"
FW_OUT="$OUT_DIR/firmware.txt"
set +e
timeout "$QEMU_TIMEOUT" qemu-system-arm -machine mps2-an386 -cpu cortex-m4 -nographic \
    -semihosting-config enable=on,target=native -icount shift=0 \
    -kernel "$ELF" >"$FW_OUT" 2>"$OUT_DIR/qemu-stderr.txt" </dev/null
rc=$?
set -e
echo "firmware output: $FW_OUT ($(wc -l <"$FW_OUT") lines), QEMU exit status $rc"
if [ "$rc" -ne 0 ]; then
    grep -E '^(error|panic|end)' "$FW_OUT" || true
    tail -n 5 "$FW_OUT" || true
    cat "$OUT_DIR/qemu-stderr.txt" >&2 || true
    [ "$rc" -eq 124 ] && die "QEMU timed out after ${QEMU_TIMEOUT}s"
    die "firmware run (exit status $rc)"
fi
grep -q '^end ok$' "$FW_OUT" || die "firmware did not report 'end ok'"

# ------------------------------------------------------------------ compare
say "compare with the host (f64 1e-12 rad, f32 1e-4 rad)"
"$REF" >"$OUT_DIR/host.txt" || die "host reference run"
"$REF" --compare "$FW_OUT" || die "firmware setpoints differ from the host's"

# ------------------------------------------------------------------ measure
say "measurements (instructions under -icount shift=0)"
grep '^calibration' "$FW_OUT"
grep -q 'milli_instructions_per_tick=40000 ' "$FW_OUT" \
    || echo "note: SysTick is not 40 instructions per tick here; the counts use the measured ratio"
"$REF" --table "$FW_OUT" | tee "$OUT_DIR/table.md"

say "flash and static RAM ($SIZE -A)"
"$SIZE" -A "$ELF" | tee "$OUT_DIR/size.txt" | grep -E '^(section|\.vector_table|\.text|\.rodata|\.data|\.bss|\.uninit) ' || true
# Flash: vector table, text, rodata and data; static RAM: data, bss, uninit.
size_of() { # ELF -> "flash ram"
    "$SIZE" -A "$1" | awk '
        $1 == ".vector_table" || $1 == ".text" || $1 == ".rodata" { flash += $2 }
        $1 == ".data" { flash += $2; ram += $2 }
        $1 == ".bss" || $1 == ".uninit" { ram += $2 }
        END { print flash + 0, ram + 0 }'
}
read -r FLASH RAM < <(size_of "$ELF")
echo "flash (vector table + text + rodata + data): $FLASH bytes"
echo "static RAM (data + bss + uninit, without stack): $RAM bytes"
grep -E '^stack ' "$FW_OUT"

# ------------------------------------------------------------------ target
# f32: libm's square root; f32hw: the firmware's f32 newtype with the FPU's
# vsqrt.f32 (examples/embedded/src/scalar.rs).
worst_of() { # tag plan
    awk -v t="$1" -v p="$2" '$1 == "worst" && $2 == t && $3 == p { sub("setpoint_positions=", "", $4); print $4 }' "$FW_OUT"
}
mean_of() { # tag plan
    awk -v t="$1" -v p="setpoint_positions/$2" '$1 == "count" && $2 == t && $3 == p { print $4 }' "$FW_OUT"
}
say "acceptance: one f32 positions-only setpoint < 1500 instructions"
verdict=MET
for tag in f32 f32hw; do
    for plan in fixed constrained turning; do
        mean=$(mean_of "$tag" "$plan")
        worst=$(worst_of "$tag" "$plan")
        [ -n "$mean" ] && [ -n "$worst" ] || die "no $tag setpoint_positions/$plan count in the firmware output"
        v=$(awk -v m="$mean" -v w="$worst" 'BEGIN { print (m < 1500 && w < 1500) ? "MET" : "NOT MET" }')
        printf '  %-6s %-12s mean %7s  worst %7s instructions  %s\n' "$tag" "$plan" "$mean" "$worst" "$v"
        [ "$v" = MET ] || verdict="NOT MET"
        if [ "$plan" = fixed ]; then
            eval "${tag}_mean=\$mean; ${tag}_worst=\$worst"
        fi
    done
done
echo "target (mean and worst case of every plan): $verdict"

# Issue 16's target with the FPU's square root, enforced with
# EMBEDDED_STRICT=1 (docs/embedded.md, "The 800-instruction target").
say "target: one f32 positions-only setpoint with vsqrt.f32 <= 800 instructions at worst"
hw_worst=0
for plan in fixed constrained turning; do
    hw_worst=$(awk -v a="$hw_worst" -v b="$(worst_of f32hw "$plan")" 'BEGIN { print (b > a) ? b : a }')
done
hw_target=$(awk -v w="$hw_worst" 'BEGIN { print (w <= 800) ? "MET" : "NOT MET" }')
echo "  worst of all plans: $hw_worst instructions (libm sqrt: $f32_worst on the standard move): $hw_target"
[ "$hw_target" = MET ] || echo "  $(awk -v w="$hw_worst" 'BEGIN { printf "%.1f", w - 800 }') instructions more than the target"

# Issue 16's planning target: a constrained plan inside one 1 ms servo
# period at 168 MHz, f32 under 150,000 instructions. Reported, not enforced
# (not met: docs/embedded.md, "Planning in one servo period").
say "goal: a constrained f32 plan (vsqrt.f32) < 150000 instructions"
plan_of() { # tag
    awk -v t="$1" '$1 == "count" && $2 == t && $3 == "plan_constrained" { print $4 }' "$FW_OUT"
}
plan_hw=$(plan_of f32hw)
[ -n "$plan_hw" ] || die "no f32hw plan_constrained count in the firmware output"
plan_goal=$(awk -v n="$plan_hw" 'BEGIN { print (n < 150000) ? "MET" : "NOT MET" }')
echo "  constrained plan: $plan_hw instructions (libm sqrt: $(plan_of f32)): $plan_goal"
if [ "$plan_goal" != MET ]; then
    echo "  $(awk -v n="$plan_hw" 'BEGIN { printf "%.1f", n / 150000 }') times the goal; what it would take: docs/embedded.md,"
    echo "  \"Planning in one servo period\" (one joint state per rejected grid point is about its size alone)"
fi

# ------------------------------------------------------------------ minimal
# The f32 planning and streaming path alone (src/bin/minimal.rs: a
# constrained plan of the standard move with vsqrt.f32, its setpoints at
# 1 ms, no formatting, no f64 scalar, no harness): it must run (exit status
# 0: ended on the place pose), and its size is issue 16's item 4 (aim:
# under 48 KiB of flash).
say "minimal firmware: f32 planning and streaming only"
set +e
timeout "$QEMU_TIMEOUT" qemu-system-arm -machine mps2-an386 -cpu cortex-m4 -nographic \
    -semihosting-config enable=on,target=native -icount shift=0 \
    -kernel "$MIN_ELF" >"$OUT_DIR/minimal.txt" 2>&1 </dev/null
rc=$?
set -e
[ "$rc" -eq 0 ] || die "minimal firmware run (exit status $rc: an error, a panic, or not on the place pose)"
read -r MIN_FLASH MIN_RAM < <(size_of "$MIN_ELF")
read -r MIN_FLASH_O3 _ < <(size_of "$MIN_ELF_O3")
min_goal=$(awk -v f="$MIN_FLASH" 'BEGIN { print (f < 48 * 1024) ? "MET" : "NOT MET" }')
echo "  planned, streamed and ended on the place pose under QEMU"
echo "  flash $MIN_FLASH B (opt-level z; $MIN_FLASH_O3 B at the measured opt-level 3), static RAM $MIN_RAM B"
echo "  aim: under 49152 B of flash: $min_goal"

# ------------------------------------------------------------------ servo
# The firmware as a controller (examples/embedded/src/servo): SysTick every
# 168,000 instructions (1 kHz at 168 MHz) streams the queued moves while the
# main loop plans the next ones from targets that arrive during the run.
say "servo run under QEMU (-append servo: SysTick at 1 kHz, planning in the main loop)"
SERVO_OUT="$OUT_DIR/servo.txt"
set +e
timeout "$QEMU_TIMEOUT" qemu-system-arm -machine mps2-an386 -cpu cortex-m4 -nographic \
    -semihosting-config enable=on,target=native -icount shift=0 \
    -kernel "$ELF" -append servo >"$SERVO_OUT" 2>"$OUT_DIR/qemu-servo-stderr.txt" </dev/null
src=$?
set -e
echo "servo output: $SERVO_OUT ($(wc -l <"$SERVO_OUT") lines), QEMU exit status $src"
[ "$src" -eq 124 ] && die "the servo run timed out after ${QEMU_TIMEOUT}s"
if ! grep -q '^servo result ' "$SERVO_OUT"; then
    grep -E '^(error|panic)' "$SERVO_OUT" || true
    tail -n 5 "$SERVO_OUT" || true
    cat "$OUT_DIR/qemu-servo-stderr.txt" >&2 || true
    die "the servo run did not finish (exit status $src)"
fi
grep -E '^error' "$SERVO_OUT" || true
awk '$1 == "move" {
        for (i = 3; i <= NF; i++) { split($i, kv, "="); f[kv[1]] = kv[2] }
        printf "  move %-2s %-8s arrived at period %5s, planned from %5s in %6s periods, starts %.3f s (waited %.3f s), lasts %.3f s\n",
            $2, f["kind"], f["arrive"], f["planned_from"], f["latency_periods"], f["start"], f["wait"], f["duration"]
    }' "$SERVO_OUT"
grep -E '^servo (periods|continuity|isr|isr_parts|planning|result) ' "$SERVO_OUT"

# The host's own check of the printed setpoints: every period present, in
# order; every step within v_max * dt (pose, um) and qd_max * dt (arm
# angles, urad), with 2 units for the rounding to integers; and every pose
# step the mean of its two velocities times dt (the trapezoid rule, to
# step_tolerance plus the rounding), which a lost, repeated or shifted
# period breaks at any speed above 0.01 m/s.
host_servo=$(awk '
    $1 == "servo" && $2 == "config" {
        for (i = 3; i <= NF; i++) { split($i, kv, "="); cfg[kv[1]] = kv[2] + 0 }
        dt = cfg["dt"]; dp = cfg["v_max"] * dt * 1e6 + 2; dq = cfg["qd_max"] * dt * 1e6 + 2
        de = cfg["step_tolerance"] * 1e6 + 2
        next
    }
    $1 == "t" {
        if (n == 0) { if ($2 != 0) gaps++ }
        else {
            if ($2 != pk + 1) gaps++
            step = sqrt(($3 - p[3])^2 + ($4 - p[4])^2 + ($5 - p[5])^2)
            if (step > dp) jumps++
            if (step > smax) smax = step
            for (i = 7; i <= 10; i++) {
                d = $i - p[i]; if (d < 0) d = -d
                if (d > dq) jumps++
                if (d > qmax) qmax = d
            }
            for (i = 0; i < 3; i++) {
                e = ($(3 + i) - p[3 + i]) - 0.5 * ($(11 + i) + p[11 + i]) * dt; if (e < 0) e = -e
                if (e > de) jumps++
                if (e > emax) emax = e
            }
        }
        pk = $2; for (i = 3; i <= 13; i++) p[i] = $i; n++
    }
    END {
        if (dp == 0) { print "FAILED no servo config line"; exit }
        printf "%s %d setpoints, %d gaps, %d jumps; largest pose step %.0f um (bound %.0f), arm-angle step %.0f urad (bound %.0f), trapezoid-rule deviation %.1f um (bound %.0f)\n",
            (n > 0 && gaps == 0 && jumps == 0) ? "ok" : "FAILED", n, gaps, jumps, smax, dp, qmax, dq, emax, de
    }' "$SERVO_OUT")
echo "host check of the printed setpoints: $host_servo"
servo_ticks=$(awk '$1 == "servo" && $2 == "periods" { sub("ticks=", "", $3); print $3 }' "$SERVO_OUT")
servo_verdict=MET
grep -q '^servo result ok$' "$SERVO_OUT" || servo_verdict="NOT MET"
case "$host_servo" in ok*) ;; *) servo_verdict="NOT MET" ;; esac
case "$host_servo" in "ok $servo_ticks setpoints"*) ;; *) servo_verdict="NOT MET" ;; esac
echo "servo: no missed period, continuity, every target planned: $servo_verdict"

say "summary"
echo "embedded: firmware ran under QEMU, setpoints match the host; flash $FLASH B, static RAM $RAM B;"
echo "          f32 positions-only setpoint, standard move: mean $f32_mean / worst $f32_worst instructions"
echo "          (with vsqrt.f32: mean $f32hw_mean / worst $f32hw_worst; target <= 800 at worst: $hw_target)"
echo "          (target < 1500 for the mean and worst case of every plan: $verdict)"
echo "          constrained f32 plan with vsqrt.f32: $plan_hw instructions (goal < 150000: $plan_goal)"
echo "          minimal firmware (f32 planning and streaming): flash $MIN_FLASH B, static RAM $MIN_RAM B (aim < 48 KiB: $min_goal)"
echo "          servo run: $(grep '^servo periods ' "$SERVO_OUT" | cut -d' ' -f3-4), $(grep '^servo isr ' "$SERVO_OUT" | cut -d' ' -f3); $servo_verdict"
echo "          full output in $OUT_DIR"
if [ "${EMBEDDED_STRICT:-0}" = 1 ] && [ "$verdict" != MET ]; then
    die "EMBEDDED_STRICT=1 and the 1500-instruction target is not met"
fi
if [ "${EMBEDDED_STRICT:-0}" = 1 ] && [ "$hw_target" != MET ]; then
    die "EMBEDDED_STRICT=1 and the 800-instruction target with vsqrt.f32 is not met ($hw_worst at worst)"
fi
if [ "${EMBEDDED_STRICT:-0}" = 1 ] && [ "$servo_verdict" != MET ]; then
    die "EMBEDDED_STRICT=1 and the servo run missed a period, broke continuity or failed a target"
fi
