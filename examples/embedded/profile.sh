#!/usr/bin/env bash
# Where the instructions of one setpoint go: runs the firmware under QEMU
# with `-append profile` (instead of measuring, it calls each operation once
# at a few setpoints, each between calls of `mark_begin` and `mark_end`),
# one instruction per translation block with an exec trace, and counts the
# executed instructions of each operation by the function they belong to.
# It is the same binary as the measuring run, so the code is the same.
#
#   examples/embedded/profile.sh            # all operations, top 12 functions
#   TOP=30 examples/embedded/profile.sh
#
# Needs what scripts/embedded.sh installs (target, qemu-system-arm).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")"
TOP="${TOP:-12}"
env -u RUSTFLAGS -u CARGO_ENCODED_RUSTFLAGS CARGO_TARGET_DIR="$PWD/target" cargo build --release >&2
ELF=target/thumbv7em-none-eabihf/release/rrss-embedded
mkdir -p target/profile
TRACE=target/profile/trace.log
LABELS=target/profile/labels.txt
qemu-system-arm -machine mps2-an386 -cpu cortex-m4 -nographic \
    -semihosting-config enable=on,target=native -icount shift=0 \
    -singlestep -d exec,nochain -D "$TRACE" -kernel "$ELF" -append profile >"$LABELS"

# Symbol sizes, for the code size of each operation (the functions it ran).
NM="$(rustc --print sysroot)/lib/rustlib/$(rustc -vV | sed -n 's/^host: //p')/bin/llvm-nm"
command -v "$NM" >/dev/null || NM=llvm-nm
"$NM" -S --defined-only "$ELF" | awk 'NF == 4 { print "size", strtonum("0x" $2), $4 }' >target/profile/sizes.txt 2>/dev/null \
    || "$NM" -S --defined-only "$ELF" | awk 'NF == 4 { print "sizehex", $2, $4 }' >target/profile/sizes.txt

# Trace lines: `Trace 0: HOST [FLAGS/PC/...] SYMBOL`; one per instruction.
awk -v top="$TOP" '
# Enough of Rust symbol demangling (legacy _ZN and v0 _R) to read a name.
function demangle(s,    out, n, i, v0) {
    if (s !~ /^_ZN/ && s !~ /^_R/) return s
    out = ""
    v0 = (s ~ /^_R/)
    if (v0) gsub(/Cs[0-9A-Za-z]+_/, "", s)
    while (match(s, /[0-9]+/)) {
        n = substr(s, RSTART, RLENGTH) + 0
        i = RSTART + RLENGTH
        if (v0 && substr(s, i, 1) == "_") { i++ }
        name = substr(s, i, n)
        s = substr(s, i + n)
        if (name ~ /^h[0-9a-f]{16}$/ || n == 0) continue
        out = out (out == "" ? "" : "::") name
    }
    gsub(/\$LT\$/, "<", out); gsub(/\$GT\$/, ">", out); gsub(/\$u20\$/, " ", out)
    gsub(/\.\./, "::", out); gsub(/\$RF\$/, "\\&", out)
    return out == "" ? s : out
}
function hex(h,    v, i, c) { v = 0; h = tolower(h); for (i = 1; i <= length(h); i++) { c = index("0123456789abcdef", substr(h, i, 1)) - 1; v = v * 16 + c }; return v }
FILENAME == ARGV[1] { if ($1 == "traced") { sub(/^traced /, ""); label[++nl] = $0 }; next }
FILENAME == ARGV[2] { symsize[$3] = ($1 == "size") ? $2 : hex($2); next }
{
    sym = $NF
    if (sym ~ /10mark_begin17h/) { inbegin = 1; next }
    if (inbegin) { inbegin = 0; on = 1; w++; n = 0; delete cnt }
    if (sym ~ /8mark_end17h/) { if (on) flush(); on = 0; next }
    if (on) { cnt[sym]++; n++ }
}
function flush(    k, m, i, j, best, bk, shown) {
    printf "\n%s: %d instructions\n", label[w], n
    m = 0
    for (k in cnt) { keys[++m] = k }
    for (i = 1; i <= m && i <= top; i++) {
        best = -1
        for (j = 1; j <= m; j++) if (keys[j] != "" && cnt[keys[j]] > best) { best = cnt[keys[j]]; bk = j }
        printf "  %7d  %5.1f%%  %s\n", best, 100 * best / n, demangle(keys[bk])
        shown += best
        keys[bk] = ""
    }
    if (n > shown) printf "  %7d  %5.1f%%  (other)\n", n - shown, 100 * (n - shown) / n
    code = 0; nf = 0
    # Not the caller of the traced operation: main, or the profiling run
    # inlined into a function of its own (the call and its loop).
    for (k in cnt) if (k !~ /cortex_m_rt_main|13rrss_embedded7profile/) { code += symsize[k]; nf++ }
    printf "  code: %d bytes in the %d functions it ran (besides the caller)\n", code, nf
    delete keys
}
' "$LABELS" target/profile/sizes.txt "$TRACE"
