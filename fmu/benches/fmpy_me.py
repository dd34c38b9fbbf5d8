"""FMPy's Model Exchange run with CVode against its Co-Simulation run of the same FMU, the default
experiment (0 to 60 s, FMPy's default settings otherwise), both measured in this run: medians of
11 interleaved runs of each, and their ratio (target: Model Exchange within 5x).

    .venv/bin/python fmu/benches/fmpy_me.py [FMU]    (default: target/fmu/avalanche_simsol.fmu)
"""

import statistics
import sys
import time
from pathlib import Path

from fmpy import extract, read_model_description, simulate_fmu

ROOT = Path(__file__).resolve().parents[2]


def main():
    fmu = sys.argv[1] if len(sys.argv) > 1 else str(ROOT / "target" / "fmu" / "avalanche_simsol.fmu")
    md = read_model_description(fmu)
    unzipdir = extract(fmu)
    runs = {"CoSimulation": [], "ModelExchange": []}
    for _ in range(11):
        for kind in runs:
            start = time.perf_counter()
            simulate_fmu(unzipdir, model_description=md, fmi_type=kind, solver="CVode", output=["x_c"])
            runs[kind].append(time.perf_counter() - start)
    cs, me = (statistics.median(runs[k]) for k in runs)
    print(f"FMPy {md.fmiVersion} default experiment, median of 11 interleaved runs")
    print(f"Co-Simulation                  : {cs * 1e3:8.2f} ms")
    print(f"Model Exchange, CVode          : {me * 1e3:8.2f} ms  ratio {me / cs:.2f}")


if __name__ == "__main__":
    main()
