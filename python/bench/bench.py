"""Speed of the Python package against the native Rust loops, every ratio measured in this run.

    .venv/bin/python python/bench/bench.py [--members N] [--dask-members N] [--million N]

1. Batch throughput: simulate_many on all cores against the native Rust loop (one thread, the
   same members, python/bench/native_loop.rs) times the number of cores (target >= 80 %); both
   sum the members' x_c, which must agree bit for bit.
2. A loop of single simulate calls against the native solve per call, the same run over the same
   output grid (target < 3x).
3. avalanche_simsol.dask on a LocalCluster of 2 worker processes against the local batch on the
   same members (target >= 70 %).
4. 10^6 Fig. 4-like members at rtol 1e-6 (target < 10 s).

Each time is the best of a few repetitions after a warm-up. Fig. 4-like members: the paper's
Fig. 4 scenario (dimensionless, t_end = 10) with eps_x, xi, zeta and the bed friction angles drawn
per member.
"""

import argparse
import math
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import avalanche_simsol as av
import avalanche_simsol.dask as avd

ROOT = Path(__file__).resolve().parents[2]
FIG4 = ROOT / "examples" / "fig04_eps_xy_1.toml"
NATIVE = ROOT / "target" / "release" / "examples" / "native_loop"
RTOL = 1e-6


def members(n, seed=4):
    rng = np.random.default_rng(seed)
    return {
        "eps_x": rng.uniform(0.1, 0.5, n),
        "xi": rng.lognormal(np.log(10.0), 0.5, n),
        "zeta_deg": rng.uniform(35.0, 45.0, n),
        "delta_front_deg": rng.uniform(30.0, 35.0, n),
        "delta_rear_deg": rng.uniform(20.0, 28.0, n),
    }


def best(f, repeat=3):
    f()
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return min(times)


def native(*args):
    out = subprocess.run([str(NATIVE), *map(str, args)], check=True, capture_output=True, text=True).stdout.split()
    return dict(zip(out[::2], out[1::2]))


def cpu():
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--members", type=int, default=200_000, help="members for the throughput comparison")
    ap.add_argument("--dask-members", type=int, default=100_000)
    ap.add_argument("--million", type=int, default=1_000_000, help="members of the last target")
    ap.add_argument("--one-thread-batch", type=int, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.one_thread_batch:  # a child: the batch's members per second (run with RAYON_NUM_THREADS=1)
        base, params = av.Scenario.from_toml(FIG4), members(args.one_thread_batch)
        print(args.one_thread_batch / best(lambda: av.simulate_many(base, params, outputs=["x_c"], dimensionless=True, rtol=RTOL), repeat=1))
        return
    subprocess.run(
        ["cargo", "build", "--release", "--quiet", "--locked", "-p", "avalanche-simsol-python", "--example", "native_loop"],
        cwd=ROOT,
        check=True,
    )
    cores = os.cpu_count()
    print(f"machine: {cpu()}, {cores} logical cores; Python {sys.version.split()[0]}, avalanche_simsol {av.__version__}")
    base = av.Scenario.from_toml(FIG4)

    # 1. Batch throughput against the native loop, the runs interleaved so that all see the same load.
    params = members(args.members)
    with tempfile.NamedTemporaryFile(suffix=".f64") as f:
        f.write(np.concatenate(list(params.values())).astype(np.float64).tobytes())
        f.flush()
        cmd = [str(NATIVE), "batch", str(FIG4), str(RTOL), f.name, ",".join(params)]
        one_thread = [sys.executable, __file__, "--one-thread-batch", str(args.members)]
        native_rate = parallel_rate = rate = rate_1 = 0.0
        run_batch = lambda: av.simulate_many(base, params, outputs=["x_c"], dimensionless=True, rtol=RTOL)
        batch = run_batch()
        same = float(sum(batch["x_c"][batch.ok].tolist())) == float(native(*cmd[1:])["sum_x_c"])
        for _ in range(3):
            native_rate = max(native_rate, float(native(*cmd[1:])["members_per_s"]))
            # The machine's own parallel ceiling now: one native loop per core at once.
            procs = [subprocess.Popen(cmd, stdout=subprocess.PIPE, text=True) for _ in range(cores)]
            outs = [p.communicate()[0].split() for p in procs]
            parallel_rate = max(parallel_rate, sum(float(dict(zip(o[::2], o[1::2]))["members_per_s"]) for o in outs))
            t = time.perf_counter()
            run_batch()
            rate = max(rate, args.members / (time.perf_counter() - t))
            out = subprocess.run(one_thread, env={**os.environ, "RAYON_NUM_THREADS": "1"}, check=True, capture_output=True, text=True)
            rate_1 = max(rate_1, float(out.stdout))
    print(f"\n1. batch of {args.members} Fig. 4-like members, rtol {RTOL:g} (best of 3, interleaved)")
    print(f"   native Rust loop, 1 thread:          {native_rate:12.0f} members/s")
    print(f"   native Rust loops, {cores} at once:        {parallel_rate:12.0f} members/s ({parallel_rate / native_rate:.2f}x one: what the cores give now)")
    print(f"   simulate_many on 1 thread:           {rate_1:12.0f} members/s ({rate_1 / native_rate:.1%} of the native loop)")
    print(f"   simulate_many, {cores} cores:              {rate:12.0f} members/s")
    print(f"   ratio to native x {cores} cores:           {rate / (native_rate * cores):12.1%}   (target >= 80 %)")
    print(f"   ratio to the {cores} native loops at once: {rate / parallel_rate:12.1%}")
    print(f"   same numbers as the native loop:     {'yes' if same else 'NO'} (sum of x_c, bit for bit)")

    # 2. Single simulate calls against the native solve.
    calls = 5000
    native_us, us = math.inf, {True: math.inf, False: math.inf}
    for _ in range(5):
        native_us = min(native_us, float(native("single", FIG4, calls)["us_per_call"]))
        for dim in (True, False):
            us[dim] = min(us[dim], best(lambda: [av.simulate(base, dimensionless=dim) for _ in range(calls)], repeat=1) / calls * 1e6)
    print(f"\n2. single runs of {FIG4.name} (dopri5, rtol 1e-8, 101 output rows; best of 5, interleaved)")
    print(f"   native solve (runner::run_within, records kept): {native_us:8.2f} us/call")
    for dim in (True, False):
        label = "dimensionless" if dim else "physical"
        print(f"   simulate(dimensionless={dim!s:5}) loop ({label:13}): {us[dim]:8.2f} us/call, {us[dim] / native_us:.2f}x native (target < 3x)")

    # 3. Dask on a LocalCluster of 2 worker processes.
    from distributed import Client, LocalCluster

    dparams = members(args.dask_members, seed=5)
    here = lambda: av.simulate_many(base, dparams, outputs=["x_c"], dimensionless=True, rtol=RTOL)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, Client(
        cluster
    ) as client:
        there = lambda: avd.simulate_many(base, dparams, outputs=["x_c"], dimensionless=True, rtol=RTOL, client=client)
        same = np.array_equal(here()["x_c"].view(np.uint64), there()["x_c"].view(np.uint64))
        local = remote = math.inf
        for _ in range(3):
            local = min(local, best(here, repeat=1))
            remote = min(remote, best(there, repeat=1))
    print(f"\n3. {args.dask_members} members on a LocalCluster(n_workers=2, processes=True) (best of 3, interleaved)")
    print(f"   local simulate_many:  {args.dask_members / local:12.0f} members/s")
    print(f"   dask simulate_many:   {args.dask_members / remote:12.0f} members/s")
    print(f"   ratio dask / local:   {local / remote:12.1%}   (target >= 70 %), bit-identical: {'yes' if same else 'NO'}")

    # 4. A million members.
    mparams = members(args.million, seed=6)
    t = best(lambda: av.simulate_many(base, mparams, outputs=["x_c", "g"], dimensionless=True, rtol=RTOL), repeat=1)
    print(f"\n4. {args.million} Fig. 4-like members at rtol {RTOL:g} on {cores} cores: {t:.2f} s (target < 10 s)")


if __name__ == "__main__":
    main()
