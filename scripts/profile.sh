#!/usr/bin/env bash
# Where a full Fig. 4 solve's instructions go: counts the instructions of the study's timing
# program (study/same-run/timing.rs, release) under callgrind, once with the solve given once and
# once with it given twice, so that the difference is one solve without the program's start-up,
# and writes the breakdown by part of the code to docs/study/profile.md (which the study's
# docs/study.md includes). Instruction counts do not depend on the machine's load.
# Usage: scripts/profile.sh [METHOD] [RTOL]      (default: dopri5 1e-8)
set -euo pipefail
cd "$(dirname "$0")/.."
METHOD="${1:-dopri5}"
RTOL="${2:-1e-8}"
ATOL=$(python3 -c "print(f'{1e-3 * float(\"$RTOL\"):e}')")
command -v valgrind >/dev/null || { echo "profile.sh needs valgrind (Debian package valgrind)"; exit 1; }
cargo build --release --locked -p avalanche-study --bin study-timing
BIN=target/release/study-timing
OUT=target/profile
mkdir -p "$OUT" docs/study
# The Fig. 4 scenario of study/scenarios.json, solved as the study does (outputs every 0.1).
JOB="full $METHOD $RTOL $ATOL 0.5 1 10 40 35 35 25 0 10 0.1 - 0"
echo "$JOB" >"$OUT/once"
printf '%s\n%s\n' "$JOB" "$JOB" >"$OUT/twice"
for n in once twice; do
  valgrind --tool=callgrind --callgrind-out-file="$OUT/$n.callgrind" "$BIN" <"$OUT/$n" >"$OUT/$n.answer" 2>/dev/null
  callgrind_annotate --inclusive=no "$OUT/$n.callgrind" >"$OUT/$n.txt"
done
python3 - "$OUT" "$METHOD" "$RTOL" <<'PY'
import re, sys
out, method, rtol = sys.argv[1:]
def exclusive(path):
    d = {}
    for line in open(path):
        m = re.match(r"\s*([\d,]+) \([ \d.]+%\)\s+(.*?)(?: \[.*\])?$", line)
        if m and "PROGRAM TOTALS" not in m.group(2):
            name = m.group(2).split(":", 1)[-1]
            d[name] = d.get(name, 0) + int(m.group(1).replace(",", ""))
    return d
once, twice = exclusive(f"{out}/once.txt"), exclusive(f"{out}/twice.txt")
diff = {k: twice.get(k, 0) - once.get(k, 0) for k in set(once) | set(twice)}
rhs, steps = open(f"{out}/once.answer").read().split()[3:5]
# The parts of the code, by the functions callgrind sees, each function in the first part whose
# pattern it matches (the right-hand side is inlined into the integrator's step, so it is
# counted there).
PARTS = [
    ("step-size control", r"control::"),
    ("stiffness estimate of the explicit methods' switch", r"auto::Switching"),
    ("dense output (the output grid, event location)", r"contd|::dense|DenseStep"),
    ("integrator steps: stages with the right-hand side inlined, error norm", r"Stepper>::step$|rodas4::|lu_|nalgebra"),
    ("event screens and step guards (take_step)", r"take_step"),
    ("event functions (may_turn, locate, rates)", r"events::|switching::"),
    ("conditioning bookkeeping", r"conditioning::"),
    ("driver: advance_to, records, accept, start", r"Simulation::|simulation::"),
    ("start from rest (early-time series)", r"series::"),
    ("memory copies (memcpy, memset)", r"mem(cpy|move|set)"),
    ("the caller's loop (timing.rs)", r"study_timing"),
]
parts = {p: 0 for p, _ in PARTS}
other = 0
for name, v in diff.items():
    for p, pat in PARTS:
        if re.search(pat, name):
            parts[p] += v
            break
    else:
        other += v
total = sum(parts.values()) + other
with open("docs/study/profile.md", "w") as f:
    f.write(f"**Instruction profile** (written by `scripts/profile.sh`, callgrind, release build): one full Fig. 4 solve with {method} at rtol {rtol} (atol 1e-3 · rtol, outputs every 0.1 to t = 10, the study's solve), the difference of the program run with the solve twice and once: **{total:,} instructions**, {rhs} RHS evaluations, {steps} steps ({total / int(rhs):.0f} instructions per RHS evaluation in all).\n\n")
    f.write("| part | instructions | share |\n|---|---|---|\n")
    for p, _ in PARTS:
        f.write(f"| {p} | {parts[p]:,} | {100 * parts[p] / total:.1f} % |\n")
    f.write(f"| everything else | {other:,} | {100 * other / total:.1f} % |\n")
    f.write("\nThe functions, largest first (exclusive instructions of one solve):\n\n| function | instructions |\n|---|---|\n")
    for name, v in sorted(diff.items(), key=lambda kv: -kv[1])[:15]:
        f.write(f"| `{name[:110]}` | {v:,} |\n")
print(f"wrote docs/study/profile.md: {total:,} instructions, {rhs} RHS, {steps} steps")
PY
