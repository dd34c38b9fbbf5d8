#!/usr/bin/env bash
# Builds the FMU's shared library in release mode and writes both archives with the packager
# (fmu/src/bin/package-fmu.rs): target/fmu/avalanche_simsol.fmu (FMI 2.0: modelDescription.xml,
# binaries/linux64) and target/fmu/avalanche_simsol_fmi3.fmu (FMI 3.0: binaries/x86_64-linux),
# each with documentation/index.html. One library serves both versions and both interfaces.
set -euo pipefail
cd "$(dirname "$0")/.."

target="${CARGO_TARGET_DIR:-target}"
cargo build --release --locked -p avalanche-fmu --lib
cargo run --quiet --locked -p avalanche-fmu --features package --bin package-fmu -- \
  "$target/release/libavalanche_fmu.so" "$target/fmu"
