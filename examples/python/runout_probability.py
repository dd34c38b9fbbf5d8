"""How far does the avalanche run, and what does it do at the dam? The probability that the front
passes each distance down a run-out zone and the distribution of the deposit's front position;
at a dam 120 m down the zone, the probability that the avalanche reaches it, its arrival time, and
the probability that the peak dynamic pressure there exceeds 30 kPa (a common design threshold),
with its Monte Carlo band: from an ensemble of 10^6 similarity solutions with uncertain friction,
Voellmy drag and flow height.

    python examples/python/runout_probability.py                          # all cores of this machine
    python examples/python/runout_probability.py --dask tcp://HOST:8786   # a dask.distributed cluster
    python examples/python/runout_probability.py --out python/docs/runout_probability.png  # the README's picture

The track: the avalanche arrives at the top of its run-out zone, a plane inclined at 18 degrees,
at 25 m/s, as an elliptic pile 60 m long and 40 m wide (semi-axes 30 m and 20 m). Distances are
measured down the plane from where its centre enters. Drawn per member:

- flow height H at the centre: log-normal, median 2 m, sigma of ln H 0.3;
- bed friction at the rear: normal, mean 23 deg, sd 1.2 deg; at the front: the rear's plus a
  uniform 0..4 deg (friction grows toward the front);
- internal friction: uniform 30..36 deg;
- Voellmy xi: log-normal, median 1000 m/s^2, sigma of ln xi 0.5.

The dam is a probe on the track's axis 120 m from where the centre enters (90 m beyond the front's
start); its values come from simulate_many's station outputs (dam.arrival_time_s,
dam.peak_pressure_pa: located on each member's dense output, as the CLI's probe does), dynamic
pressure rho |u|^2 with dense snow's 300 kg/m^3. A member that never reaches the dam has no
arrival (NaN; it counts as not reaching, not as a failure). The bands are Wilson score intervals
(95 %).

Each member runs to 300 s at rtol 1e-6. A member that has not stopped by then (its mean bed friction is below
the slope: it never stops on this plane) counts as passing every distance; a member the core
refuses or that fails is reported and left out. The run-out is the front's position when the pile
is deposited; the front does not move back before that in these members, which the script checks
on a sample of dense single runs. The model's validity is reported, not enforced (docs/model.md
section 7): these piles contract while they brake, and their rear moves up-slope before they stop.
"""

import argparse
import sys
import time
import warnings
from pathlib import Path

import numpy as np

import avalanche_simsol as av

TRACK = av.Scenario.physical(
    semi_length_m=30.0,
    semi_width_m=20.0,
    height_m=2.0,
    internal_deg=33.0,
    bed_front_deg=24.0,
    bed_rear_deg=22.0,
    voellmy_xi_m_per_s2=1000.0,
    angle_deg=18.0,
    initial_speed_m_per_s=25.0,
    t_end_s=300.0,
    output_dt_s=1.0,
    density_kg_per_m3=300.0,
    probes=[{"name": "dam", "x_m": 120.0, "y_m": 0.0}],
)
# The design threshold of the dam's peak dynamic pressure [Pa].
THRESHOLD_PA = 30e3
OUTPUTS = ["runout_m", "front_m", "mode", "dam.arrival_time_s", "dam.peak_pressure_pa"]


# The members' fronts move by ~1e-5 m between rtol 1e-8 and 1e-6: far below the ensemble's spread.
RTOL = 1e-6


def members(n, seed):
    rng = np.random.default_rng(seed)
    rear = rng.normal(23.0, 1.2, n)
    return {
        "height_m": rng.lognormal(np.log(2.0), 0.3, n),
        "bed_rear_deg": rear,
        "bed_front_deg": rear + rng.uniform(0.0, 4.0, n),
        "internal_deg": rng.uniform(30.0, 36.0, n),
        "voellmy_xi_m_per_s2": rng.lognormal(np.log(1000.0), 0.5, n),
    }


def wilson(k, n, z=1.96):
    """The Wilson score interval (95 %) of a probability seen k times in n trials."""
    k, n = np.asarray(k, dtype=float), max(n, 1)
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * np.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return centre - half, centre + half


def front_never_retreats(params, sample=200):
    """The front's farthest reach is its deposit position, checked on dense runs of a sample."""
    worst = 0.0
    for i in range(min(sample, len(params["height_m"]))):
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", av.ValidityWarning)  # reported in the docstring
                front = av.simulate(TRACK.replace(output_dt_s=0.05, **{k: float(v[i]) for k, v in params.items()}))["front_m"]
        except ValueError:
            continue
        worst = max(worst, float(front.max() - front[-1]))
    return worst


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--members", type=int, default=1_000_000, metavar="N", help="members of the ensemble (default: %(default)s)")
    ap.add_argument("--seed", type=int, default=2026, help="seed of the members' random draws (default: %(default)s)")
    ap.add_argument("--dask", metavar="SCHEDULER", help="address of a dask.distributed scheduler (tcp://host:8786); default: this machine's cores")
    ap.add_argument("--out", type=Path, default=Path("runout_probability.png"), metavar="PNG", help="the picture to write (default: %(default)s in the current directory)")
    args = ap.parse_args()

    params = members(args.members, args.seed)
    start = time.perf_counter()
    if args.dask:
        from distributed import Client

        with Client(args.dask) as client:
            batch = av.simulate_many(TRACK, params, outputs=OUTPUTS, rtol=RTOL, client=client, progress=True)
    else:
        batch = av.simulate_many(TRACK, params, outputs=OUTPUTS, rtol=RTOL, progress=True)
    seconds = time.perf_counter() - start

    ok = batch.ok
    # runout_m is the deposit's front, NaN for a member still moving at the end.
    stopped = ok & np.isfinite(batch["runout_m"])
    moving = ok & ~stopped
    assert np.array_equal(stopped, ok & (batch["mode"] == "deposited"))
    front = batch["runout_m"][stopped]
    n = int(ok.sum())
    retreat = front_never_retreats(params)
    print(f"{args.members} members in {seconds:.1f} s ({args.members / seconds:,.0f} members/s)")
    print(f"  failed or refused: {args.members - n}" + (f" (first: {batch.errors[min(batch.errors)]})" if batch.errors else ""))
    print(f"  still moving at {TRACK['t_end_s']:g} s (count as passing every distance): {int(moving.sum())}")
    print(f"  largest retreat of the front before deposit in {min(200, args.members)} dense runs: {retreat:.3g} m")

    distances = np.linspace(0.0, np.quantile(front, 0.9999) * 1.05 if len(front) else 1.0, 400)
    beyond = len(front) - np.searchsorted(np.sort(front), distances, side="left")  # deposits at or past x
    passed = (beyond + int(moving.sum())) / max(n, 1)
    se = np.sqrt(passed * (1 - passed) / n)
    for p in (0.5, 0.1, 0.01, 0.001):
        reach = distances[np.argmax(passed < p)] if (passed < p).any() else float("nan")
        print(f"  the front passes {reach:7.1f} m with probability {p:g}")

    # The dam: reached (an arrival time), and its peak pressure above the threshold.
    dam_x = TRACK.probes[0]["x_m"]
    arrival = batch["dam.arrival_time_s"][ok]
    pressure = batch["dam.peak_pressure_pa"][ok]
    reached = np.isfinite(arrival)
    k_reach, k_over = int(reached.sum()), int((pressure > THRESHOLD_PA).sum())
    (r_lo, r_hi), (o_lo, o_hi) = wilson(k_reach, n), wilson(k_over, n)
    print(f"  the dam at {dam_x:g} m: reached with probability {k_reach / max(n, 1):.4f} (95 % band {r_lo:.4f}..{r_hi:.4f})")
    if k_reach:
        q = np.quantile(arrival[reached], [0.05, 0.5, 0.95])
        print(f"  arrival at the dam (members that reach it): median {q[1]:.2f} s, 5 %..95 % {q[0]:.2f}..{q[2]:.2f} s")
    print(f"  peak pressure at the dam above {THRESHOLD_PA / 1e3:g} kPa with probability {k_over / max(n, 1):.4f} (95 % band {o_lo:.4f}..{o_hi:.4f})")

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ((a, b), (c, d)) = plt.subplots(2, 2, figsize=(11, 8.4), constrained_layout=True)
    a.semilogy(distances, passed, color="C3", label="P(front passes x)")
    a.fill_between(distances, np.maximum(passed - 1.96 * se, 1e-7), passed + 1.96 * se, color="C3", alpha=0.25, label="95 % Monte Carlo band")
    a.set(xlabel="distance down the run-out zone x [m]", ylabel="probability", ylim=(max(0.5 / n, 1e-7), 1.5), title="Probability that the front passes x")
    a.axvline(dam_x, color="k", lw=1, ls="--", label=f"dam ({dam_x:g} m)")
    a.grid(True, which="both", alpha=0.3)
    a.legend()
    b.hist(front, bins=120, density=True, color="C0")
    b.set(xlabel="front position of the deposit [m]", ylabel="probability density", title="Where the deposit's front lies")
    b.grid(True, alpha=0.3)
    if k_reach:
        c.hist(arrival[reached], bins=100, density=True, color="C2")
    c.set(xlabel="arrival time at the dam [s]", ylabel="probability density",
          title=f"When it reaches the dam (P(reach) = {k_reach / max(n, 1):.3f}, 95 % {r_lo:.3f}..{r_hi:.3f})")
    c.grid(True, alpha=0.3)
    # P(peak pressure at the dam > p), with its Wilson band; members that never reach it have none.
    hit = np.sort(pressure[reached])
    levels = np.geomspace(1e3, max(hit[-1] * 1.1, 2 * THRESHOLD_PA) if k_reach else 1e6, 300)
    over = len(hit) - np.searchsorted(hit, levels, side="right")
    lo, hi = wilson(over, n)
    d.semilogy(levels / 1e3, over / max(n, 1), color="C1", label="P(peak pressure at the dam > p)")
    d.fill_between(levels / 1e3, np.maximum(lo, 1e-7), hi, color="C1", alpha=0.25, label="95 % Wilson band")
    d.axvline(THRESHOLD_PA / 1e3, color="k", lw=1, ls="--", label=f"{THRESHOLD_PA / 1e3:g} kPa: P = {k_over / max(n, 1):.3f} ({o_lo:.3f}..{o_hi:.3f})")
    d.set(xlabel="peak dynamic pressure p [kPa]", ylabel="probability", xscale="log", ylim=(max(0.5 / n, 1e-7), 1.5),
          title="Peak pressure at the dam")
    d.grid(True, which="both", alpha=0.3)
    d.legend(fontsize=8)
    fig.suptitle(
        f"{n:,} members (18° run-out zone, entry at 25 m/s; uncertain H, friction, ξ)"
        + (f", {int(moving.sum())} never stop" if moving.any() else ""),
        fontsize=10,
    )
    args.out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
