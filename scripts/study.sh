#!/usr/bin/env bash
# Regenerates every chart and table of the study into docs/:
#   docs/study.md, docs/study/points.csv, docs/study/wp_<scenario>.png   (work-precision)
#   docs/study/profile.md                                                (scripts/profile.sh)
#   docs/stability.md, docs/stability.png                                (stability map)
#   docs/figures/*.png                                                   (the paper's Figs 4-12)
# It makes its own Python environment (study/out/venv, pinned numpy/scipy) for the SciPy peers, and
# builds the timing program study/same-run/timing.rs twice: against this tree and against the
# baseline commit (BASELINE, checked out as a git worktree under target/), to compare the two in
# one run.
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

BASELINE="${BASELINE:-0a1601a}"
BASE_TREE="target/baseline-$BASELINE"
BASE_TIMING="target/study-timing/baseline"
echo "== the baseline commit $BASELINE (git worktree $BASE_TREE) and its timing program"
if [ ! -e "$BASE_TREE/.git" ]; then
  git worktree add --detach "$BASE_TREE" "$BASELINE"
fi
mkdir -p "$BASE_TIMING/src"
cp study/same-run/timing.rs "$BASE_TIMING/src/main.rs"
cat > "$BASE_TIMING/Cargo.toml" <<TOML
[package]
name = "study-timing"
version = "0.0.0"
edition = "2024"
publish = false

[dependencies]
avalanche-simsol = { path = "$PWD/$BASE_TREE", default-features = false }

[workspace]
TOML
# The baseline's own lock file pins its dependencies as they were.
[ -f "$BASE_TIMING/Cargo.lock" ] || cp "$BASE_TREE/Cargo.lock" "$BASE_TIMING/Cargo.lock"
cargo build --release --manifest-path "$BASE_TIMING/Cargo.toml"
TIMING=(--timing target/release/study-timing --baseline-timing "$BASE_TIMING/target/release/study-timing" --baseline "$BASELINE")

mkdir -p study/out
if [ "$QUICK" = "--quick" ]; then
  echo "== SciPy peers (quick)"
  study/out/venv/bin/python study/python/scipy_peers.py --quick --out study/out/scipy-quick.json
  echo "== Rust study (quick)"
  target/release/avalanche-study --quick --scipy study/out/scipy-quick.json --out docs "${TIMING[@]}"
  exit 0
fi

echo "== SciPy peers (RK45, DOP853, Radau, LSODA)"
study/out/venv/bin/python study/python/scipy_peers.py --out study/out/scipy.json

echo "== instruction profile of a Fig. 4 solve (callgrind) into docs/study/profile.md"
scripts/profile.sh dopri5 1e-8

echo "== Rust study: our methods, ode_solvers, the baseline commit, the floor, the stability map"
target/release/avalanche-study --scipy study/out/scipy.json --out docs "${TIMING[@]}"

echo "== the paper's figures"
target/release/avalanche-simsol figures --examples examples --out docs/figures
echo "done: docs/study.md, docs/stability.md, docs/figures.md"
