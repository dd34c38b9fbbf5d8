"""Where does an avalanche in its run-out zone exceed 1 kPa and 30 kPa of impact pressure, and
with what probability, when its friction is uncertain? Exceedance maps from an ensemble of 10^4
similarity solutions, drawn as zones (contours of the probability at 1, 10, 50 and 90 %).

    python examples/python/hazard_zones.py                          # all cores of this machine
    python examples/python/hazard_zones.py --dask tcp://HOST:8786   # a dask.distributed cluster
    python examples/python/hazard_zones.py --members 100000 --out zones.png

The track of runout_probability.py: the avalanche arrives at the top of its run-out zone, a plane
inclined at 18 degrees, at 25 m/s, as an elliptic pile 60 m long, 40 m wide and 2 m high, dense
snow of 300 kg/m^3; distances are measured from where its centre enters. Drawn per member:

- bed friction at the rear: normal, mean 23 deg, sd 1.2 deg;
- at the front: the rear's plus a uniform 0..4 deg (friction grows toward the front);
- Voellmy xi: log-normal, median 1000 m/s^2, sigma of ln xi 0.5.

The probability in each cell is the fraction of members whose peak pressure (rho |u|^2, located
on each run's dense output) at the cell centre exceeds the threshold; its Monte Carlo standard
error (sqrt(p (1 - p) / members)) is at most 0.005 with 10^4 members. The map on a Dask cluster is
the local map bit for bit. The model's validity (its assumptions) is reported by each run, not
enforced.
"""

import argparse
import sys
import time
from pathlib import Path

import numpy as np

import avalanche_simsol as av

THRESHOLDS = [1e3, 3e4]


TRACK = av.Scenario.physical(
    semi_length_m=30.0,
    semi_width_m=20.0,
    height_m=2.0,
    internal_deg=35.0,
    bed_front_deg=24.0,
    bed_rear_deg=22.0,
    voellmy_xi_m_per_s2=1000.0,
    angle_deg=18.0,
    initial_speed_m_per_s=25.0,
    density_kg_per_m3=300.0,
    t_end_s=300.0,
    output_dt_s=1.0,
    rtol=1e-6,
)


def members(n, seed):
    rng = np.random.default_rng(seed)
    rear = rng.normal(23.0, 1.2, n)
    return {
        "bed_rear_deg": rear,
        "bed_front_deg": rear + rng.uniform(0.0, 4.0, n),
        "voellmy_xi_m_per_s2": rng.lognormal(np.log(1000.0), 0.5, n),
    }


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--members", type=int, default=10_000, help="members of the ensemble (default 10000)")
    ap.add_argument("--seed", type=int, default=2026, help="seed of the draws (default 2026)")
    ap.add_argument("--cell", type=float, default=2.0, help="cell size [m] (default 2)")
    ap.add_argument("--dask", metavar="ADDRESS", help="a dask.distributed scheduler to run on (default: this machine)")
    ap.add_argument("--out", type=Path, default=Path("hazard_zones.png"), help="the PNG to write (default hazard_zones.png)")
    args = ap.parse_args(argv)
    base = TRACK
    params = members(args.members, args.seed)
    kw = dict(quantity="pressure", thresholds=THRESHOLDS, cell=args.cell, progress=sys.stderr.isatty())
    t0 = time.perf_counter()
    if args.dask:
        from dask.distributed import Client

        import avalanche_simsol.dask as avd

        with Client(args.dask) as client:
            m = avd.exceedance_map(base, params, client=client, **kw)
    else:
        m = av.exceedance_map(base, params, **kw)
    secs = time.perf_counter() - t0
    print(f"{m.members} members in {secs:.1f} s ({m.members / secs:.0f} members/s); {len(m.failed)} failed")
    for t, p, se in zip(m.thresholds, m.probability, m.stderr):
        area = (p >= 0.5).sum() * args.cell**2
        print(f"P(peak pressure > {t / 1e3:g} kPa): area with P >= 0.5 {area / 1e4:.1f} ha, largest standard error {se.max():.4f}")
    m.plot(args.out, title=f"Run-out zone: peak pressure > 1 kPa and > 30 kPa ({m.members} members)")
    print(f"wrote {args.out}")
    return m


if __name__ == "__main__":
    main()
