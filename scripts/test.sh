#!/usr/bin/env bash
# Runs every test of the project. Does all set-up itself: Rust build, Python virtual environment
# with pinned packages (FMPy, eclipse-zenoh, pytest, maturin, Dask, zig), zenohd for the router test,
# cargo-zigbuild and the FMU archives, the Python package's wheel.
set -euo pipefail
cd "$(dirname "$0")/.."
export CARGO_TERM_COLOR=never

echo "== Python: virtual environment .venv with pinned packages"
if [ ! -x .venv/bin/python ]; then
  python3 -m venv .venv
fi
.venv/bin/pip install --quiet --disable-pip-version-check -r tests/python/requirements.txt

echo "== Rust: house style (rustfmt.toml, [workspace.lints])"
cargo fmt --all --check
cargo clippy --workspace --all-targets --locked -- -D warnings

echo "== Rust: build and test the workspace"
cargo test --workspace --locked

echo "== Rust: the parameter sweep (4000 seeded cases per method, weighted at the edges), optimised"
SWEEP_CASES=4000 cargo test --release --locked --test sweep

echo "== zenohd 1.10.2 (the production Zenoh router, TCP only) into target/tools for the router test"
cargo install --quiet --locked zenohd@1.10.2 --root target/tools --no-default-features --features zenoh/transport_tcp
export ZENOHD="$PWD/target/tools/bin/zenohd"

echo "== FMU: build (glibc 2.17, cargo-zigbuild $(sed -n 's/^zigbuild_version=//p' scripts/build-fmu.sh) into target/tools) and package target/fmu/avalanche_simsol.fmu (FMI 2.0) and avalanche_simsol_fmi3.fmu (FMI 3.0)"
cargo test --quiet --locked -p avalanche-fmu --features package --bin package-fmu
scripts/build-fmu.sh

echo "== Python package: build the abi3 wheel (maturin from requirements.txt, cargo profile wheel, in target/) into .venv"
PATH="$PWD/.venv/bin:$PATH" MATURIN_PEP517_ARGS="--locked" \
  .venv/bin/pip install --quiet --disable-pip-version-check --no-build-isolation --no-deps --force-reinstall ./python

echo "== Python: pytest (FMPy: both FMU versions and interfaces against native runs, the C ABI programs, Zenoh subscribers, study smoke, the package)"
.venv/bin/python -m pytest -q tests/python
