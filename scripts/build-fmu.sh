#!/usr/bin/env bash
# Builds the FMU's shared library in release mode and writes target/fmu/<modelIdentifier>.fmu
# with modelDescription.xml (the shipped one, at the top of the repository),
# binaries/linux64/<modelIdentifier>.so and documentation/index.html.
set -euo pipefail
cd "$(dirname "$0")/.."

cargo build --release --locked -p avalanche-fmu --lib

python3 - <<'PY'
import os, re, sys, zipfile

md_path = "modelDescription.xml"
with open(md_path, encoding="utf-8") as f:
    md = f.read()
m = re.search(r'<CoSimulation[^>]*\smodelIdentifier="([^"]+)"', md)
if not m:
    sys.exit("build-fmu: no CoSimulation modelIdentifier in modelDescription.xml")
ident = m.group(1)
target = os.environ.get("CARGO_TARGET_DIR", "target")
lib = os.path.join(target, "release", "libavalanche_fmu.so")
out_dir = os.path.join(target, "fmu")
os.makedirs(out_dir, exist_ok=True)
out = os.path.join(out_dir, ident + ".fmu")
tmp = out + ".tmp"
with zipfile.ZipFile(tmp, "w", compression=zipfile.ZIP_DEFLATED) as z:
    z.write(md_path, "modelDescription.xml")
    z.write(lib, f"binaries/linux64/{ident}.so")
    z.write("fmu/documentation/index.html", "documentation/index.html")
os.replace(tmp, out)
print(f"build-fmu: wrote {out}")
PY
