#!/usr/bin/env bash
# Builds the FMU's shared library in release mode against glibc 2.17 (the oldest glibc Rust
# supports: the library loads on any Linux distribution of the last decade) and writes both
# archives with the packager (fmu/src/bin/package-fmu.rs): target/fmu/avalanche_simsol.fmu
# (FMI 2.0: modelDescription.xml, binaries/linux64) and target/fmu/avalanche_simsol_fmi3.fmu
# (FMI 3.0: binaries/x86_64-linux), each with documentation/. One library serves both versions and
# both interfaces.
#
# The glibc 2.17 build links with zig (the `ziglang` package of tests/python/requirements.txt, in
# .venv) through cargo-zigbuild (installed into target/tools on first use, like zenohd).
#
# Binaries for other platforms, built elsewhere (see fmu/README.md, "Platforms"), are added with
#   FMU_EXTRA_BINARIES="x86_64-windows=path/avalanche_simsol.dll aarch64-linux=path/libavalanche_fmu.so"
# (FMI 3.0 platform tuples; each file is checked to be a library of its platform).
set -euo pipefail
cd "$(dirname "$0")/.."

target="${CARGO_TARGET_DIR:-target}"
zigbuild_version=0.24.0
tools="$PWD/target/tools"
if ! "$tools/bin/cargo-zigbuild" --version 2>/dev/null | grep -q " $zigbuild_version\$"; then
  cargo install --quiet --locked "cargo-zigbuild@$zigbuild_version" --root "$tools"
fi
if [ ! -x .venv/bin/python ] || ! .venv/bin/python -m ziglang version >/dev/null 2>&1; then
  echo "build-fmu.sh: zig is missing: python3 -m venv .venv && .venv/bin/pip install -r tests/python/requirements.txt" >&2
  exit 1
fi
# cargo-zigbuild runs `python3 -m ziglang` when there is no `zig` on the PATH: the venv's.
PATH="$PWD/.venv/bin:$PATH" "$tools/bin/cargo-zigbuild" zigbuild --quiet --release --locked \
  -p avalanche-fmu --lib --target x86_64-unknown-linux-gnu.2.17

extra=()
for spec in ${FMU_EXTRA_BINARIES:-}; do
  extra+=(--binary "$spec")
done
cargo run --quiet --locked -p avalanche-fmu --features package --bin package-fmu -- \
  "$target/x86_64-unknown-linux-gnu/release/libavalanche_fmu.so" "$target/fmu" "${extra[@]}"
