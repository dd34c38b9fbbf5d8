"""Speed of the Python package against the native Rust loops and against an earlier revision of
the package, every ratio measured in this run.

    .venv/bin/python python/bench/bench.py [--members N] [--dask-members N] [--million N] [--baseline REV]
        [--station-members N] [--dam-million N] [--only stations]

1. Batch throughput: simulate_many on all cores against the native Rust loop (one thread, the
   same members, python/bench/native_loop.rs) times the number of cores (target >= 80 %); both
   sum the members' x_c, which must agree bit for bit.
2. A loop of single simulate calls against the native solve per call (runner::run_within keeping
   every record), the same run over the same output grid (target <= 1.3x), and the baseline
   revision's simulate.
3. simulate_many(client=...) on a LocalCluster of 2 worker processes against the local batch on
   the same members (target >= 70 %), bit for bit.
4. 10^6 Fig. 4-like members at rtol 1e-6 (target <= 1.5 s on 2 cores), against the baseline
   revision's package on the same members, interleaved; every member bit-identical to its single
   run (checked on a sample).
5. Ctrl-C: the time from SIGINT to KeyboardInterrupt in batches of 3e5, 1e6 and 1e7 members, and
   the memory a batch stopped at once holds per member, this package and the baseline's.
6. Station outputs (issue 18): dam members (examples/physical_dam.toml, Voellmy xi, bed friction
   and density drawn per member) asking for every located value of its two probes and its section
   against the same members asking for a run column only (target <= 1.5x; min and median of the
   ratio over interleaved repetitions), and 10^6 such members with stations on all cores (target
   < 15 s on 2 cores), a sample of them equal to their single runs' sol.probes()/sections().
   `--only stations` runs this section alone (no native loop, no baseline build).

The baseline (default 65a3df0, the package before the work of issues 17, 19, 20 and 23) is built
once from `git archive REV` into target/bench-baseline/ (its own cargo target directory, a cold
release build of some minutes the first time) and imported by child processes through
PYTHONPATH. Each time is the best of a few repetitions after a warm-up. Fig. 4-like members: the
paper's Fig. 4 scenario (dimensionless, t_end = 10) with eps_x, xi, zeta and the bed friction
angles drawn per member.
"""

import argparse
import io
import math
import os
import platform
import resource
import shutil
import signal
import subprocess
import sys
import tarfile
import tempfile
import threading
import time
import warnings
from pathlib import Path

import numpy as np

import avalanche_simsol as av
from avalanche_simsol import _native

ROOT = Path(__file__).resolve().parents[2]
FIG4 = ROOT / "examples" / "fig04_eps_xy_1.toml"
DAM = ROOT / "examples" / "physical_dam.toml"
# Built with the wheel's cargo profile, so that both sides of the comparison are optimised alike.
NATIVE = ROOT / "target" / "wheel" / "examples" / "native_loop"
BASELINES = ROOT / "target" / "bench-baseline"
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


def dam_members(n, seed=18):
    rng = np.random.default_rng(seed)
    return {
        "voellmy_xi_m_per_s2": rng.lognormal(np.log(1000.0), 0.4, n),
        "bed_front_deg": rng.uniform(32.0, 37.0, n),
        "density_kg_per_m3": rng.uniform(200.0, 400.0, n),
    }


def stations(args):
    """Section 6: the cost of the station outputs and 10^6 dam members with them."""
    dam = av.Scenario.from_toml(DAM)
    names = dam.station_outputs()
    params = dam_members(args.station_members)
    with_st = lambda: av.simulate_many(dam, params, outputs=[*names, "front_m"])
    without = lambda: av.simulate_many(dam, params, outputs=["front_m"])
    same = np.array_equal(with_st()["front_m"].view(np.uint64), without()["front_m"].view(np.uint64))
    ratios, t_with, t_without = [], math.inf, math.inf
    for _ in range(5):
        a, b = best(with_st, repeat=1), best(without, repeat=1)
        ratios.append(a / b)
        t_with, t_without = min(t_with, a), min(t_without, b)
    cores = os.cpu_count()
    n = args.station_members
    print(f"\n6. station outputs: {n} dam members ({len(dam.probes)} probes, {len(dam.sections)} section; {len(names)} located values each), {cores} cores, 5 interleaved repetitions")
    print(f"   without stations (front_m only): {t_without / n * 1e6:8.2f} us/member (wall, best)")
    print(f"   with every station value:        {t_with / n * 1e6:8.2f} us/member (wall, best)")
    print(f"   ratio with / without:            min {min(ratios):.2f}x, median {float(np.median(ratios)):.2f}x   (target <= 1.5x)")
    print(f"   front_m of both bit-identical:   {'yes' if same else 'NO'}")
    if shutil.which("valgrind"):
        # Instructions do not depend on the machine's load: a member of each kind, counted by
        # callgrind as the difference of batches of 2001 and 1 members.
        env = {**os.environ, "PYTHONHASHSEED": "0"}
        per = {w: per_call(lambda k, w=w: [sys.executable, __file__, "--child", "dam", k, w], calls=2000, env=env) for w in ("with", "without")}
        print(f"   instructions per member:         {per['with'] / 1e3:.1f} k with, {per['without'] / 1e3:.1f} k without: {per['with'] / per['without']:.3f}x (callgrind, 2000 members)")
    big = dam_members(args.dam_million, seed=19)
    t = time.perf_counter()
    batch = av.simulate_many(dam, big, outputs=[*names, "front_m"])
    seconds = time.perf_counter() - t
    sample = np.random.default_rng(2).choice(args.dam_million, 50, replace=False)
    alone = True
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", av.ValidityWarning)
        for i in sample:
            sol = av.simulate(dam.replace(**{k: float(v[i]) for k, v in big.items()}))
            probes = sol.probes()
            alone &= bool(np.array_equal(probes["peak_pressure"][:1], batch["dam.peak_pressure_pa"][i : i + 1], equal_nan=True))
            alone &= bool(np.array_equal(probes["arrival"][:1], batch["dam.arrival_time_s"][i : i + 1], equal_nan=True))
    reached = float(np.mean(np.isfinite(batch["dam.arrival_time_s"])))
    print(f"   {args.dam_million} dam members with every station value: {seconds:6.2f} s on {cores} cores (target < 15 s); {len(batch.errors)} failed, {reached:.1%} reach the dam")
    print(f"   50 of them equal to their single runs' sol.probes() (arrival, peak pressure): {'yes' if alone else 'NO'}")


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


def baseline_site(rev):
    """The baseline revision's package, built once: a directory to put first on PYTHONPATH."""
    home = BASELINES / rev
    site = home / "site"
    if (site / "avalanche_simsol").is_dir():
        return site
    src = home / "src"
    if not (src / "python" / "pyproject.toml").exists():
        src.mkdir(parents=True, exist_ok=True)
        archive = subprocess.run(["git", "archive", rev], cwd=ROOT, check=True, capture_output=True).stdout
        tarfile.open(fileobj=io.BytesIO(archive)).extractall(src, filter="tar")
    print(f"building the baseline {rev} into {home} (once; a cold release build) ...", flush=True)
    wheels = home / "wheels"
    maturin = Path(sys.executable).parent / "maturin"
    env = {**os.environ, "CARGO_TARGET_DIR": str(BASELINES / "target")}
    subprocess.run([str(maturin), "build", "--release", "--locked", "--quiet", "-m", str(src / "python" / "Cargo.toml"), "-o", str(wheels)], env=env, check=True)
    wheel = next(wheels.glob("*.whl"))
    subprocess.run([sys.executable, "-m", "pip", "install", "--quiet", "--no-deps", "--target", str(site), str(wheel)], check=True)
    return site


def child(site, *args):
    """Runs `bench.py --child ARGS` with the package of `site` (None: this one); its last line."""
    env = dict(os.environ)
    if site is not None:
        env["PYTHONPATH"] = f"{site}{os.pathsep}{env.get('PYTHONPATH', '')}"
    out = subprocess.run([sys.executable, __file__, "--child", *map(str, args)], env=env, check=True, capture_output=True, text=True)
    return out.stdout.strip().splitlines()[-1]


def instructions(cmd, env=None):
    """Instructions a command executes, counted by callgrind (repeatable under any load)."""
    with tempfile.TemporaryDirectory() as tmp:
        out = subprocess.run(
            ["valgrind", "--tool=callgrind", f"--callgrind-out-file={tmp}/cg.out", *map(str, cmd)],
            env=env,
            check=True,
            capture_output=True,
            text=True,
        ).stderr
    return int(next(line for line in out.splitlines() if "refs:" in line).split()[-1].replace(",", ""))


def per_call(cmd_of, calls=500, env=None):
    """Instructions per call: the difference of runs with `calls` and with 0 more calls."""
    return (instructions(cmd_of(calls + 1), env) - instructions(cmd_of(1), env)) / calls


def run_child(kind, args):
    """The measurements made in a child process, printed as one line."""
    base = av.Scenario.from_toml(FIG4)
    if kind == "version":
        print(av.__version__, Path(av.__file__).parent)
    elif kind == "rate":  # members per second of one batch (run with RAYON_NUM_THREADS=1)
        params = members(int(args[0]))
        print(int(args[0]) / best(lambda: av.simulate_many(base, params, outputs=["x_c"], dimensionless=True, rtol=RTOL), repeat=1))
    elif kind == "single":  # microseconds per simulate call, each result dropped as the native loop drops its own
        calls = int(args[0])

        def loop():
            for _ in range(calls):
                av.simulate(base, dimensionless=True)

        print(best(loop, repeat=1) / calls * 1e6)
    elif kind == "calls":  # exactly this many simulate calls (counted by callgrind)
        for _ in range(int(args[0])):
            av.simulate(base, dimensionless=True)
        print(0)
    elif kind == "dam":  # exactly this many dam members, with every station value or front_m only (callgrind)
        dam = av.Scenario.from_toml(DAM)
        outputs = [*dam.station_outputs(), "front_m"] if args[1] == "with" else ["front_m"]
        av.simulate_many(dam, dam_members(int(args[0])), outputs=outputs)
        print(0)
    elif kind == "million":  # seconds for the batch, and the members' x_c written to a file
        params = members(int(args[0]), seed=6)
        out = {}

        def once():
            out["batch"] = av.simulate_many(base, params, outputs=["x_c", "g"], dimensionless=True, rtol=RTOL)

        seconds = best(once, repeat=1)
        np.save(args[1], out["batch"]["x_c"])
        print(seconds)
    elif kind == "interrupt":  # latency of Ctrl-C and the memory held per member
        # SIGINT from another thread half a second after the batch's first look at the signals
        # (so it arrives while the batch runs, as a user's Ctrl-C does).
        n = int(args[0])
        eps = np.full(n, 0.3)
        before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
        fired = []

        def fire():
            time.sleep(0.5)
            fired.append(time.perf_counter())
            os.kill(os.getpid(), signal.SIGINT)

        def started(done):
            if not fired and threading.active_count() == 1:
                threading.Thread(target=fire, daemon=True).start()

        try:
            _native.simulate_many(base.replace(rtol=RTOL)._s, ["eps_x"], [eps], ["x_c"], True, None, started)
            print("nan nan")
        except KeyboardInterrupt:
            latency = time.perf_counter() - fired[0]
            print(latency, (resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before) * 1024 / n)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--members", type=int, default=200_000, help="members for the throughput comparison")
    ap.add_argument("--dask-members", type=int, default=100_000, help="members for the Dask comparison")
    ap.add_argument("--million", type=int, default=1_000_000, help="members of the ensemble target")
    ap.add_argument("--baseline", default="65a3df0", metavar="REV", help="the revision to compare against (default %(default)s)")
    ap.add_argument("--station-members", type=int, default=20_000, help="dam members for the station cost ratio")
    ap.add_argument("--dam-million", type=int, default=1_000_000, help="dam members with stations of the time target")
    ap.add_argument("--only", choices=["stations"], help="run only this section")
    ap.add_argument("--child", nargs="+", help=argparse.SUPPRESS)
    args = ap.parse_args()
    warnings.simplefilter("ignore", av.MemberFailureWarning)
    if args.child:
        run_child(args.child[0], args.child[1:])
        return
    if args.only == "stations":
        print(f"machine: {cpu()}, {os.cpu_count()} logical cores, load {os.getloadavg()[0]:.1f}; Python {sys.version.split()[0]}")
        stations(args)
        return
    subprocess.run(
        ["cargo", "build", "--profile", "wheel", "--quiet", "--locked", "-p", "avalanche-simsol-python", "--example", "native_loop"],
        cwd=ROOT,
        check=True,
    )
    site = baseline_site(args.baseline)
    cores = os.cpu_count()
    load = os.getloadavg()[0]
    print(f"machine: {cpu()}, {cores} logical cores, load {load:.1f}; Python {sys.version.split()[0]}")
    print(f"package: {child(None, 'version')}; baseline {args.baseline}: {child(site, 'version')}")
    base = av.Scenario.from_toml(FIG4)

    # 1. Batch throughput against the native loop, the runs interleaved so that all see the same load.
    params = members(args.members)
    with tempfile.NamedTemporaryFile(suffix=".f64") as f:
        f.write(np.concatenate(list(params.values())).astype(np.float64).tobytes())
        f.flush()
        cmd = [str(NATIVE), "batch", str(FIG4), str(RTOL), f.name, ",".join(params)]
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
            one = subprocess.run(
                [sys.executable, __file__, "--child", "rate", str(args.members)],
                env={**os.environ, "RAYON_NUM_THREADS": "1"},
                check=True,
                capture_output=True,
                text=True,
            )
            rate_1 = max(rate_1, float(one.stdout))
    print(f"\n1. batch of {args.members} Fig. 4-like members, rtol {RTOL:g} (best of 3, interleaved)")
    print(f"   native Rust loop, 1 thread:          {native_rate:12.0f} members/s")
    print(f"   native Rust loops, {cores} at once:        {parallel_rate:12.0f} members/s ({parallel_rate / native_rate:.2f}x one: what the cores give now)")
    print(f"   simulate_many on 1 thread:           {rate_1:12.0f} members/s ({rate_1 / native_rate:.1%} of the native loop)")
    print(f"   simulate_many, {cores} cores:              {rate:12.0f} members/s")
    print(f"   ratio to native x {cores} cores:           {rate / (native_rate * cores):12.1%}   (target >= 80 %)")
    print(f"   ratio to the {cores} native loops at once: {rate / parallel_rate:12.1%}")
    print(f"   same numbers as the native loop:     {'yes' if same else 'NO'} (sum of x_c, bit for bit)")

    # 2. Single simulate calls against the native solve and the baseline's simulate.
    calls = 5000
    native_us = ours = theirs = math.inf
    for _ in range(5):
        native_us = min(native_us, float(native("single", FIG4, calls)["us_per_call"]))
        ours = min(ours, float(child(None, "single", calls)))
        theirs = min(theirs, float(child(site, "single", calls)))
    print(f"\n2. single runs of {FIG4.name} (dopri5, rtol 1e-8, 101 output rows; best of 5, interleaved)")
    print(f"   native solve (runner::run_within, records kept): {native_us:8.2f} us/call")
    print(f"   simulate(dimensionless=True) loop:                {ours:8.2f} us/call, {ours / native_us:.2f}x native (target <= 1.3x)")
    print(f"   the baseline's simulate loop:                     {theirs:8.2f} us/call, {theirs / native_us:.2f}x native")
    if shutil.which("valgrind"):
        env_of = lambda where: {**os.environ, "PYTHONPATH": str(where)} if where else None
        n_native = per_call(lambda k: [NATIVE, "single", FIG4, k])
        n_ours, n_theirs = (per_call(lambda k: [sys.executable, __file__, "--child", "calls", k], env=env_of(w)) for w in (None, site))
        print(f"   instructions per call (callgrind): native {n_native:,.0f}; simulate {n_ours:,.0f} ({n_ours / n_native:.2f}x);")
        print(f"   the baseline's simulate {n_theirs:,.0f} ({n_theirs / n_native:.2f}x)")

    # 3. Dask on a LocalCluster of 2 worker processes.
    from distributed import Client, LocalCluster

    dparams = members(args.dask_members, seed=5)
    here = lambda: av.simulate_many(base, dparams, outputs=["x_c"], dimensionless=True, rtol=RTOL)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, Client(
        cluster
    ) as client:
        there = lambda: av.simulate_many(base, dparams, outputs=["x_c"], dimensionless=True, rtol=RTOL, client=client)
        same = np.array_equal(here()["x_c"].view(np.uint64), there()["x_c"].view(np.uint64))
        local = remote = math.inf
        for _ in range(3):
            local = min(local, best(here, repeat=1))
            remote = min(remote, best(there, repeat=1))
    print(f"\n3. {args.dask_members} members on a LocalCluster(n_workers=2, processes=True) (best of 3, interleaved)")
    print(f"   local simulate_many:  {args.dask_members / local:12.0f} members/s")
    print(f"   dask simulate_many:   {args.dask_members / remote:12.0f} members/s")
    print(f"   ratio dask / local:   {local / remote:12.1%}   (target >= 70 %), bit-identical: {'yes' if same else 'NO'}")

    # 4. A million members, against the baseline, interleaved; bit-identical to single runs.
    with tempfile.TemporaryDirectory() as tmp:
        ours = theirs = math.inf
        for _ in range(3):
            ours = min(ours, float(child(None, "million", args.million, f"{tmp}/ours.npy")))
            theirs = min(theirs, float(child(site, "million", args.million, f"{tmp}/theirs.npy")))
        x_ours, x_theirs = np.load(f"{tmp}/ours.npy"), np.load(f"{tmp}/theirs.npy")
    mparams = members(args.million, seed=6)
    sample = np.random.default_rng(1).choice(args.million, 200, replace=False)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", av.ValidityWarning)
        singles = [av.simulate(base.replace(**{k: float(v[i]) for k, v in mparams.items()}), dimensionless=True, rtol=RTOL)["x_c"][-1] for i in sample]
    alone = np.array_equal(np.array(singles).view(np.uint64), x_ours[sample].view(np.uint64))
    same = np.array_equal(x_ours.view(np.uint64), x_theirs.view(np.uint64))
    print(f"\n4. {args.million} Fig. 4-like members at rtol {RTOL:g} on {cores} cores (best of 3, interleaved)")
    print(f"   this package:  {ours:6.2f} s (target <= 1.5 s)")
    print(f"   the baseline:  {theirs:6.2f} s; ratio {theirs / ours:.2f}x")
    print(f"   200 members bit-identical to their single runs: {'yes' if alone else 'NO'}; to the baseline's: {'yes' if same else 'no (the core changed)'}")

    # 5. Ctrl-C latency and memory per member of a batch stopped at once.
    print("\n5. Ctrl-C half a second into a batch: latency to KeyboardInterrupt (worst of 3), memory held per member")
    for n in (300_000, 1_000_000, 10_000_000):
        for label, where in (("this package", None), ("the baseline", site)):
            runs = [tuple(map(float, child(where, "interrupt", n).split())) for _ in range(3)]
            latency, per_member = max(r[0] for r in runs), max(r[1] for r in runs)
            print(f"   {n:>10} members, {label}: {latency:6.3f} s, {per_member:6.1f} bytes/member")

    stations(args)


if __name__ == "__main__":
    main()
