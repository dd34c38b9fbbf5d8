#!/usr/bin/env bash
# Regenerates every chart and table of the study into docs/:
#   docs/study.md, docs/study/points.csv, docs/study/wp_<scenario>.png   (work-precision)
#   docs/stability.md, docs/stability.png                                (stability map)
#   docs/figures/*.png                                                   (the paper's Figs 4-12)
# It makes its own Python environment (study/out/venv, pinned numpy/scipy) for the SciPy peers.
# Usage: scripts/study.sh [--quick]      (--quick: a tiny sweep, writes docs/study/quick.md only)
set -euo pipefail
cd "$(dirname "$0")/.."
export CARGO_TERM_COLOR=never
QUICK="${1:-}"

echo "== machine"
grep -m1 "model name" /proc/cpuinfo || true
echo "cores: $(nproc)"

echo "== Python environment study/out/venv (numpy 2.4.6, scipy 1.17.1)"
if [ ! -x study/out/venv/bin/python ]; then
  python3 -m venv study/out/venv
fi
study/out/venv/bin/pip install --quiet --disable-pip-version-check -r study/python/requirements.txt

echo "== build (release)"
cargo build --release --locked -p avalanche-study -p avalanche-simsol

mkdir -p study/out
if [ "$QUICK" = "--quick" ]; then
  echo "== SciPy peers (quick)"
  study/out/venv/bin/python study/python/scipy_peers.py --quick --out study/out/scipy-quick.json
  echo "== Rust study (quick)"
  target/release/avalanche-study --quick --scipy study/out/scipy-quick.json --out docs
  exit 0
fi

echo "== SciPy peers (RK45, DOP853, Radau, LSODA)"
study/out/venv/bin/python study/python/scipy_peers.py --out study/out/scipy.json

echo "== Rust study: our methods, ode_solvers, the stability map"
target/release/avalanche-study --scipy study/out/scipy.json --out docs

echo "== the paper's figures"
target/release/avalanche-simsol figures --examples examples --out docs/figures
echo "done: docs/study.md, docs/stability.md, docs/figures.md"
