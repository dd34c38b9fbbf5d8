"""How far does the avalanche run? The probability that the front passes each distance down a
run-out zone, and the distribution of the deposit's front position, from an ensemble of 10^6
similarity solutions with uncertain friction, Voellmy drag and flow height.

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
)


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
            batch = av.simulate_many(TRACK, params, outputs=["front_m", "mode"], rtol=RTOL, client=client, progress=True)
    else:
        batch = av.simulate_many(TRACK, params, outputs=["front_m", "mode"], rtol=RTOL, progress=True)
    seconds = time.perf_counter() - start

    ok = batch.ok
    moving = ok & (batch["mode"] != "deposited")
    stopped = ok & ~moving
    front = batch["front_m"][stopped]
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

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2), constrained_layout=True)
    a.semilogy(distances, passed, color="C3", label="P(front passes x)")
    a.fill_between(distances, np.maximum(passed - 1.96 * se, 1e-7), passed + 1.96 * se, color="C3", alpha=0.25, label="95 % Monte Carlo band")
    a.set(xlabel="distance down the run-out zone x [m]", ylabel="probability", ylim=(max(0.5 / n, 1e-7), 1.5), title="Probability that the front passes x")
    a.grid(True, which="both", alpha=0.3)
    a.legend()
    b.hist(front, bins=120, density=True, color="C0")
    b.set(xlabel="front position of the deposit [m]", ylabel="probability density", title="Where the deposit's front lies")
    b.grid(True, alpha=0.3)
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
