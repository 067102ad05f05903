#!/usr/bin/env bash
# What lavapipe's JIT made of the spectrum stage's hot loop: samples a long `stochspec spectrum` run with perf,
# dumps the JIT code region it spends its time in with gdb, disassembles it, finds the loop (the longest run of
# hot 256-byte blocks) and counts its instructions by kind. The instruction mix in docs/performance.md was measured this way.
# A diagnostic for CPU drivers only; needs perf, gdb, objdump (Debian: linux-perf, gdb, binutils) and ptrace
# rights (root).
#
#   bench/jit_mix.sh [STOCHSPEC] [MODE]      defaults: build/stochspec exact32
set -euo pipefail
binary=${1:-build/stochspec} mode=${2:-exact32}
work=$(mktemp -d)
"$binary" spectrum -s random -n 256 -m 3000 --precision "$mode" --out "$work/run" >/dev/null 2>&1 &
pid=$!
trap 'kill $pid 2>/dev/null || true; rm -rf "$work"' EXIT
sleep 3  # past pipeline creation and the first batches
perf record -q -e cpu-clock -F 4000 -p $pid -o "$work/perf.data" -- sleep 3 >/dev/null 2>&1
perf report -i "$work/perf.data" --no-children --sort sym -g none 2>/dev/null |
  awk '$1 ~ /%$/ && $3 ~ /^0x/ {print $1, $3}' >"$work/samples"
hot=$(awk '{share = $1 + 0; if (share > best) {best = share; address = $2}} END {print address}' "$work/samples")
# The mapping that holds the hottest address: the JIT code of the outer product.
read -r lo hi < <(/usr/bin/python3 -c '
import sys
hot = int(sys.argv[1], 16)
for line in open(sys.argv[2]):
    lo, hi = (int(x, 16) for x in line.split()[0].split("-"))
    if lo <= hot < hi: print(hex(lo), hex(hi))' "$hot" "/proc/$pid/maps")
gdb -p $pid -batch -ex "dump binary memory $work/jit.bin $lo $hi" >/dev/null 2>&1
kill $pid
objdump -D -b binary -m i386:x86-64 --adjust-vma="$lo" "$work/jit.bin" >"$work/jit.s"
/usr/bin/python3 - "$work" <<'EOF'
import collections, re, sys
work = sys.argv[1]
samples = collections.Counter()
for line in open(f"{work}/samples"):
    share, address = line.split()
    samples[int(address, 16) // 256] += float(share[:-1])
total = sum(samples.values())
hot = sorted(b for b, s in samples.items() if s >= 0.005 * total)  # blocks with ≥ 0.5 % of the region's samples
runs, start = [], hot[0]
for prev, cur in zip(hot, hot[1:] + [None]):
    if cur is None or cur > prev + 2:  # a gap of more than one cold block ends the loop
        runs.append((start, prev))
        start = cur
lo, hi = max(runs, key=lambda r: r[1] - r[0])
texel = {"vpextrd", "vpextrq", "cltq", "movslq", "vinserti128", "vinserti32x4", "vextracti128", "vextracti32x4",
         "vpunpckldq", "vpunpckhdq", "vpunpcklqdq", "vpunpckhqdq", "vmovd", "vmovq", "vpcmpltud", "vpmovm2d",
         "vpand", "vpandd", "vpslld"}
kinds = collections.Counter()
for line in open(f"{work}/jit.s"):
    m = re.match(r"\s*([0-9a-f]+):\s+(?:[0-9a-f]{2} )+\s*(\S+)\s*(.*)", line)
    if not m or not (lo * 256 <= int(m.group(1), 16) < (hi + 1) * 256):
        continue
    op, args = m.group(2), m.group(3)
    if op in ("00", "02", "06", "data16", "(bad)") or (op == "add" and "(%rax)" in args):
        continue  # padding between blocks decoded as instructions
    if op in ("vmulps", "vaddps", "vmulpd", "vaddpd", "vsubps", "vsubpd"):
        kinds["multiplies and adds"] += 1
    elif op.startswith("vblendv"):
        kinds["exec-mask blends"] += 1
    elif op.startswith("vmov") and "rsp" in args:
        kinds["stack loads and stores"] += 1
    elif op in texel or (op == "vmovdqa" and "(%r" in args):
        kinds["texel fetch (addresses, loads, transposes)"] += 1
    else:
        kinds["other"] += 1
share = sum(s for b, s in samples.items() if lo <= b <= hi)
print(f"loop {lo * 256:#x}-{(hi + 1) * 256:#x}: {(hi + 1 - lo) * 256} bytes, {share:.0f} % of all samples, "
      f"{sum(kinds.values())} instructions")
for kind, count in kinds.most_common():
    print(f"  {count:5d}  {kind}")
EOF
