#!/usr/bin/env python3
"""SciPy peers of the work-precision study (solve_ivp: RK45, DOP853, Radau, LSODA).

The model is the independent oracle's (tests/oracle/make_reference.py, written from docs/model.md
alone): the same equations, the same early-time series, the same switch rules and the stick mode.
Each peer gets the events the way solve_ivp allows them: terminal events located on the dense
output, and a restart in the new mode after each (the oracle's loop). Outputs come from
`t_eval` (the peer's own dense output), which is what a user of solve_ivp would do.

Usage (from the repository root):

    python study/python/scipy_peers.py --out study/out/scipy.json [--quick] [--scenarios a,b]
    python study/python/scipy_peers.py --reference slope_flattens   # writes study/data/reference

Timing: median of repeated solves in this one process (warm: one untimed solve first), with
min/max/quartiles. A solve that exceeds the wall-time budget or the event budget is reported as
failed with its reason, never dropped.
"""

import argparse
import json
import math
import os
import platform
import signal
import statistics
import sys
import time

import numpy as np
import scipy
from scipy.integrate import solve_ivp

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "tests", "oracle"))
import make_reference as oracle  # noqa: E402  (the independent model: Model, Series, decide)

U_STOP = oracle.U_STOP
METHODS = ["RK45", "DOP853", "Radau", "LSODA"]
RTOLS = [1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12]
ATOL_FACTOR = 1e-3  # atol = ATOL_FACTOR * rtol, the same for every method of the study


class Budget(Exception):
    pass


def _alarm(signum, frame):
    raise Budget("wall-time budget exceeded")


def load_scenarios(path=None):
    path = path or os.path.join(ROOT, "study", "scenarios.json")
    with open(path) as fh:
        return json.load(fh)["scenarios"]


def make_model(sc, zeta_deg):
    s = oracle.Scenario(sc["name"], sc["eps_x"], sc["eps_xy"], sc["xi"], zeta_deg, sc["phi_deg"],
                        sc["delta_front_deg"], sc["delta_rear_deg"], sc["u0"], "spreading",
                        sc["t_end"], sc["output_dt"])
    return oracle.Model(s)


def grid(sc):
    n = int(round(sc["t_end"] / sc["output_dt"]))
    return [k * sc["output_dt"] for k in range(n + 1)]


def decide_modes(m, y, xmode, ymode):
    """Modes for axes whose rate is 0 (start, or a re-anchor after a slope change)."""
    if y[3] == 0.0:
        xmode = oracle.decide(m.gdd0(y, m.kx_act), m.gdd0(y, m.kx_pass))
    elif xmode not in ("extend", "contract"):
        xmode = "extend" if y[3] > 0 else "contract"
    if y[5] == 0.0:
        kx = m.kx(xmode)
        ymode = oracle.decide(m.fdd0(y, m.ky(kx, "extend")), m.fdd0(y, m.ky(kx, "contract")))
    return xmode, ymode


def solve(sc, method, rtol, atol, stop_at_outputs=False, max_events=2000):
    """One full solve. Returns dict(y=[[6]...], events=[[kind, t]...], nfev, njev, nlu)."""
    times = grid(sc)
    n_out = len(times) - 1
    schedule = [tuple(c) for c in sc.get("slope_schedule", [])]
    zeta = sc["zeta_deg"]
    m = make_model(sc, zeta)
    rows = [None] * (n_out + 1)
    events = []
    nfev = njev = nlu = 0
    y = np.array([0.0, float(sc["u0"]), 1.0, 0.0, 1.0, 0.0])
    t = 0.0
    k = 0  # next output index to fill
    xmode, ymode = decide_modes(m, y, "extend", "extend")
    moving = True
    if sc["u0"] != 0.0:
        rows[0] = y.tolist()
        k = 1
    if sc["u0"] == 0.0:
        if m.A <= m.C:
            moving = False
        else:
            t_s = oracle.handover_time(m)
            series = oracle.Series(m, xmode, ymode)
            while k <= n_out and times[k] <= t_s:
                rows[k] = series(times[k]).tolist()
                k += 1
            y = series(t_s)
            t = t_s
    deposited = not moving

    def fill_frozen(upto_t):
        nonlocal k
        while k <= n_out and times[k] <= upto_t + 1e-12:
            rows[k] = y.tolist()
            k += 1

    while k <= n_out:
        # the next stop: a slope change or the end
        t_change = None
        for (tc, zc) in schedule:
            if tc > t + 1e-12:
                t_change = (tc, zc)
                break
        t_stop = t_change[0] if t_change else sc["t_end"]
        if deposited:
            fill_frozen(t_stop)
        while not deposited and t < t_stop - 1e-15:
            evs = oracle.event_list(m, xmode, ymode)
            xm, ym, mm = xmode, ymode, m
            fun = lambda tt, yy: mm.rhs(tt, yy, xm, ym)  # noqa: E731
            if stop_at_outputs:
                # the oracle's way: integrate to each output time (every row is a step end)
                while k <= n_out and times[k] <= t + 1e-15:
                    k += 1
                t_target = min(times[k], t_stop) if k <= n_out else t_stop
                t_eval = None
            else:
                t_target = t_stop
                t_eval = [tt for tt in times[k:] if t < tt <= t_stop + 1e-12]
                if not t_eval or t_eval[-1] < t_stop:
                    t_eval.append(t_stop)
            sol = solve_ivp(fun, (t, t_target), y, method=method, rtol=rtol, atol=atol,
                            events=evs, t_eval=t_eval)
            nfev += sol.nfev
            njev += sol.njev
            nlu += sol.nlu
            if sol.status == -1:
                raise RuntimeError(f"integration failed at t = {t}: {sol.message}")
            # rows reached before the end of this segment
            if stop_at_outputs:
                if sol.status == 0:
                    if k <= n_out and abs(times[k] - t_target) < 1e-12:
                        rows[k] = sol.y[:, -1].tolist()
                        k += 1
            else:
                for j, tt in enumerate(sol.t):
                    if k <= n_out and abs(times[k] - tt) < 1e-12:
                        rows[k] = sol.y[:, j].tolist()
                        k += 1
            if sol.status == 0:
                t, y = t_target, sol.y[:, -1].copy()
                continue
            t, tag, y = oracle.first_event(sol, evs)
            if len(events) > max_events:
                raise Budget(f"more than {max_events} events (chattering)")
            if tag == "deposit":
                events.append(["deposit", float(t)])
                y[1] = y[3] = y[5] = 0.0
                deposited = True
                fill_frozen(t_stop)
                break
            xmode, ymode, _, _ = oracle.apply_switch(m, tag, y, xmode, ymode)
            events.append(["x_switch" if tag.startswith("x") else "y_switch", float(t)])
        if t_change and t >= t_change[0] - 1e-12:
            t = t_change[0]
            m = make_model(sc, t_change[1])
            xmode, ymode = decide_modes(m, y, xmode, ymode)
            if deposited and m.A > m.C:
                raise RuntimeError("restart after a deposit is not part of the study")
        elif not t_change:
            break
    fill_frozen(sc["t_end"])
    return dict(y=rows, events=events, nfev=int(nfev), njev=int(njev), nlu=int(nlu))


def timed(sc, method, rtol, atol, budget_s, min_repeats=3, max_repeats=15, target_s=1.0):
    """Repeated solves in this process; returns the result dict with timing fields."""
    old = signal.signal(signal.SIGALRM, _alarm)
    try:
        signal.setitimer(signal.ITIMER_REAL, budget_s)
        t0 = time.perf_counter()
        try:
            res = solve(sc, method, rtol, atol)  # warm-up, also the checked result
        except Budget as e:
            return dict(status=f"failed: {e} ({budget_s:.0f} s)", wall=[time.perf_counter() - t0])
        except Exception as e:  # noqa: BLE001 (a failed solve is data)
            return dict(status=f"failed: {e}", wall=[time.perf_counter() - t0])
        finally:
            signal.setitimer(signal.ITIMER_REAL, 0)
        first = time.perf_counter() - t0
        walls = []
        n = max(min_repeats, min(max_repeats, int(target_s / max(first, 1e-9))))
        if first * min_repeats > budget_s:
            n = 1
        for _ in range(n):
            t1 = time.perf_counter()
            solve(sc, method, rtol, atol)
            walls.append(time.perf_counter() - t1)
        res.update(status="ok", wall=walls)
        return res
    finally:
        signal.signal(signal.SIGALRM, old)


def run_study(args):
    scenarios = load_scenarios()
    if args.scenarios:
        keep = args.scenarios.split(",")
        scenarios = [s for s in scenarios if s["name"] in keep]
    rtols = [1e-3, 1e-6] if args.quick else RTOLS
    methods = args.methods.split(",") if args.methods else METHODS
    runs = []
    total = len(scenarios) * len(methods) * len(rtols)
    done = 0
    tty = sys.stderr.isatty()
    for sc in scenarios:
        for meth in methods:
            skip_rest = False
            for rtol in rtols:
                done += 1
                label = f"[{done}/{total}] scipy {meth:6s} {sc['name']:15s} rtol {rtol:.0e}"
                if skip_rest:
                    r = dict(status="skipped: a looser tolerance already exceeded the budget", wall=[])
                else:
                    r = timed(sc, meth, rtol, ATOL_FACTOR * rtol, args.budget)
                    if r["status"].startswith("failed: wall-time"):
                        skip_rest = True
                r.update(scenario=sc["name"], solver=f"scipy/{meth}", rtol=rtol, atol=ATOL_FACTOR * rtol)
                runs.append(r)
                med = statistics.median(r["wall"]) if r["wall"] else float("nan")
                msg = f"{label}  {r['status'][:60]:s}  median {med * 1e3:9.3f} ms  nfev {r.get('nfev', '-')}"
                print(("\r" if tty else "") + msg, file=sys.stderr, flush=True)
    out = dict(python=platform.python_version(), numpy=np.__version__, scipy=scipy.__version__,
               atol_factor=ATOL_FACTOR, runs=runs)
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    with open(args.out, "w") as fh:
        json.dump(out, fh)
    print(f"wrote {args.out} ({len(runs)} runs)", file=sys.stderr)


def write_reference(name):
    """High-accuracy reference for a study scenario the oracle does not cover (DOP853 at the
    oracle's rtol 1e-13, atol 1e-14, integration stopped at every output time; Radau check)."""
    sc = next(s for s in load_scenarios() if s["name"] == name)
    ref = solve(sc, "DOP853", oracle.RTOL, oracle.ATOL, stop_at_outputs=True)
    chk = solve(sc, "Radau", oracle.RTOL, oracle.ATOL, stop_at_outputs=True)
    a, b = np.array(ref["y"]), np.array(chk["y"])
    scale = np.maximum(np.abs(a).max(axis=0), 1e-300)
    d = float((np.abs(a - b) / scale).max())
    de = max((abs(x[1] - y[1]) for x, y in zip(ref["events"], chk["events"])), default=0.0)
    print(f"{name}: DOP853 vs Radau at rtol 1e-13: max relative state difference {d:.2e}, "
          f"event times {de:.2e}", file=sys.stderr)
    if d > 1e-10 or len(ref["events"]) != len(chk["events"]):
        sys.exit("reference self-check failed")
    outdir = os.path.join(ROOT, "study", "data", "reference")
    os.makedirs(outdir, exist_ok=True)
    with open(os.path.join(outdir, f"{name}.csv"), "w") as fh:
        fh.write("t,x_c,u_c,g,g_dot,f,f_dot\n")
        for t, row in zip(grid(sc), ref["y"]):
            fh.write(",".join(repr(float(v)) for v in [t, *row]) + "\n")
    with open(os.path.join(outdir, f"{name}_events.csv"), "w") as fh:
        fh.write("t,kind,detail\n")
        for kind, t in ref["events"]:
            fh.write(f"{float(t)!r},{kind},DOP853 rtol 1e-13 (Radau agrees to {de:.1e})\n")
    print(f"wrote {outdir}/{name}.csv and {name}_events.csv", file=sys.stderr)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default=os.path.join(ROOT, "study", "out", "scipy.json"))
    ap.add_argument("--quick", action="store_true", help="two tolerances only (smoke test)")
    ap.add_argument("--scenarios", help="comma-separated scenario names (default: all)")
    ap.add_argument("--methods", help="comma-separated solve_ivp methods (default: all four)")
    ap.add_argument("--budget", type=float, default=30.0, help="wall-time budget of one solve [s]")
    ap.add_argument("--reference", metavar="NAME", help="write the reference of scenario NAME")
    args = ap.parse_args()
    if args.reference:
        write_reference(args.reference)
    else:
        run_study(args)


if __name__ == "__main__":
    main()
