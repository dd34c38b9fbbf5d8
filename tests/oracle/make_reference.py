#!/usr/bin/env python3
"""Independent high-accuracy oracle for avalanche-simsol.

Written from docs/model.md alone (not from the Rust sources), so that the Rust
implementation can be checked against data it did not produce.

How to run (CI never runs this; its output is checked in under tests/data/reference/):

    python3 -m venv /tmp/oracle-venv
    /tmp/oracle-venv/bin/pip install -r tests/oracle/requirements.txt
    /tmp/oracle-venv/bin/python tests/oracle/make_reference.py            # from the repo root

Versions used to produce the checked-in data: Python 3.11.7, numpy 2.4.6, scipy 1.17.1.

What it does
------------
* Coefficients of docs/model.md §2-3: A = sin ζ, C = cos ζ tan δ̄, ΔC = cos ζ (tan δf - tan δr),
  B = ε_x cos ζ k_x, D = (ε_y/ε_xy) cos ζ k_y with ε_y = ε_x/ε_xy, tan δ̄ the mean of the
  tangents, k_x act/pass from δ̄ and φ, k_y built from the currently selected k_x.
* The 6-state system (4.14) with the -ΔC/2 term in the g-equation and Voellmy drag with Ξ
  (Ξ = inf: drag terms vanish).
* Start from rest: early-time series of §5 (g3 = 0, ΔC in g2) up to a hand-over time t_s
  (1e-5, smaller when the drag time scale is short), then scipy's solve_ivp with
  rtol = 1e-13, atol = 1e-14 (DOP853, or Radau where stated per scenario).
* Events, each located on the integrator's dense output and followed by a restart in the new
  mode: g' = 0 (rule of §6: a = g'' at g' = 0 with k_x,act, p = with k_x,pass; a > 0 extend,
  p < 0 contract, else stick, left when a rises through 0 or p falls through 0), the same for f'
  with k_y, and u_c falling to 1e-9 with A <= C (deposited: u_c, g', f' set to 0, state frozen).
* The integration is stopped (not interpolated) at every output time, so every CSV row is a
  step end of the integrator; only event locations use the dense output.
* "rigid" model: only x_c, u_c evolve (g = f = 1, rates 0). Its CSV mode column says "stick"
  while moving (the pile is rigid down-slope, as in the stick mode), "rest"/"deposited" otherwise.

Mode column of <name>.csv: the x-axis mode in force on the interval that starts at that row's
time (so the row at t = 0 of a pile starting from rest says "extend" when it starts extending).

Self-checks (the script exits non-zero if one fails): closed-form stop of stop_nodrag, closed-form
u_c, x_c of steep and of rigid_drag, DOP853 vs Radau on two scenarios, series/integrator
continuity at the hand-over and insensitivity to the hand-over time.
"""

import json
import math
import os
import sys
from dataclasses import dataclass, asdict

import numpy as np
import scipy
from scipy.integrate import solve_ivp

RTOL = 1e-13
ATOL = 1e-14
U_STOP = 1e-9
V = math.pi / 2.0
HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.normpath(os.path.join(HERE, "..", "data", "reference"))


# ----------------------------------------------------------------------------------------------
# parameters and coefficients
# ----------------------------------------------------------------------------------------------
@dataclass
class Scenario:
    name: str
    eps_x: float
    eps_xy: float
    xi: object  # float or "inf"
    zeta_deg: float
    phi_deg: float
    delta_front_deg: float
    delta_rear_deg: float
    u0: float
    model: str
    t_end: float
    output_dt: float = 0.1


class Model:
    def __init__(self, sc: Scenario):
        self.sc = sc
        z = math.radians(sc.zeta_deg)
        phi = math.radians(sc.phi_deg)
        tf = math.tan(math.radians(sc.delta_front_deg))
        tr = math.tan(math.radians(sc.delta_rear_deg))
        self.tand = 0.5 * (tf + tr)
        dbar = math.atan(self.tand)
        if dbar > phi + 1e-15:
            raise ValueError(f"{sc.name}: mean bed friction angle exceeds phi")
        self.A = math.sin(z)
        self.C = math.cos(z) * self.tand
        self.dC = math.cos(z) * (tf - tr)
        self.eps_x = sc.eps_x
        self.eps_xy = sc.eps_xy
        self.eps_y = sc.eps_x / sc.eps_xy
        self.cz = math.cos(z)
        c2 = math.cos(phi) ** 2
        rad = 1.0 - (1.0 + self.tand ** 2) * c2
        if rad < 0.0:
            rad = 0.0  # delta = phi up to rounding
        r = math.sqrt(rad)
        self.kx_act = 2.0 / c2 * (1.0 - r) - 1.0
        self.kx_pass = 2.0 / c2 * (1.0 + r) - 1.0
        # 1/Xi; 0 means no drag
        self.inv_xi = 0.0 if sc.xi == "inf" else 1.0 / float(sc.xi)

    # earth pressure selection
    def kx(self, xmode):
        return self.kx_pass if xmode == "contract" else self.kx_act

    def ky(self, kx, ymode):
        s = math.sqrt((kx - 1.0) ** 2 + 4.0 * self.tand ** 2)
        if ymode == "contract":
            return 0.5 * (kx + 1.0 + s)
        return 0.5 * (kx + 1.0 - s)

    def B(self, kx):
        return self.eps_x * self.cz * kx

    def D(self, ky):
        return self.eps_y / self.eps_xy * self.cz * ky

    # g'' at g' = 0 (drag term vanishes) and f'' at f' = 0
    def gdd0(self, y, kx):
        g, f = y[2], y[4]
        return 4.0 * self.B(kx) * V / (math.pi * g * g * f) - 0.5 * self.dC

    def fdd0(self, y, ky):
        g, f = y[2], y[4]
        return 4.0 * self.D(ky) * V / (math.pi * g * f * f)

    def rhs(self, t, y, xmode, ymode):
        x, u, g, gd, f, fd = y
        au = abs(u)
        sgn = 1.0 if u > 0 else (-1.0 if u < 0 else 0.0)
        drag = au * math.pi * f * g / V * self.inv_xi  # |u| pi f g / (Xi V)
        du = self.A - self.C * sgn - u * drag
        kx = self.kx(xmode)
        if xmode == "stick":
            dg, dgd = 0.0, 0.0
        else:
            dg = gd
            dgd = 4.0 * self.B(kx) * V / (math.pi * g * g * f) - 2.0 * drag * gd - 0.5 * self.dC
        if ymode == "stick":
            df_, dfd = 0.0, 0.0
        else:
            ky = self.ky(kx, ymode)
            df_ = fd
            dfd = 4.0 * self.D(ky) * V / (math.pi * g * f * f) - (self.C / au + drag) * fd
        return np.array([u, du, dg, dgd, df_, dfd])

    def rhs_rigid(self, t, y):
        x, u = y
        sgn = 1.0 if u > 0 else (-1.0 if u < 0 else 0.0)
        drag = abs(u) * math.pi / V * self.inv_xi
        return np.array([u, self.A - self.C * sgn - u * drag])


def R(v):
    """repr of a float: shortest round-trip form (at most 17 significant digits)."""
    return repr(float(v))


def decide(a, p):
    """Rule of docs/model.md §6 at a zero of the rate."""
    if a > 0.0:
        return "extend"
    if p < 0.0:
        return "contract"
    return "stick"


# ----------------------------------------------------------------------------------------------
# early-time series (§5)
# ----------------------------------------------------------------------------------------------
class Series:
    def __init__(self, m: Model, xmode, ymode):
        self.u1 = m.A - m.C
        self.u3 = -2.0 * math.pi * self.u1 ** 2 * m.inv_xi / V
        kx = m.kx(xmode)
        self.g2 = 0.0 if xmode == "stick" else 4.0 * m.B(kx) * V / math.pi - 0.5 * m.dC
        ky = m.ky(kx, ymode)
        self.f2 = 4.0 * m.D(ky) * V / (math.pi * (1.0 + m.C / self.u1))

    def __call__(self, t):
        u1, u3, g2, f2 = self.u1, self.u3, self.g2, self.f2
        return np.array([u1 * t * t / 2 + u3 * t ** 4 / 24, u1 * t + u3 * t ** 3 / 6,
                         1.0 + g2 * t * t / 2, g2 * t, 1.0 + f2 * t * t / 2, f2 * t])


def handover_time(m: Model):
    t_s = 1e-5
    s = Series(m, "extend", "extend")
    if s.u3 != 0.0:
        tau = math.sqrt(abs(s.u1 / s.u3))  # time scale on which drag bends u_c
        t_s = min(t_s, 1e-4 * tau)
    return t_s


# ----------------------------------------------------------------------------------------------
# the event-driven integration
# ----------------------------------------------------------------------------------------------
def make_event(fun, direction, tag):
    def ev(t, y):
        return fun(y)
    ev.terminal = True
    ev.direction = direction
    ev.tag = tag
    return ev


def first_event(sol, evs):
    """The earliest terminal event of a solve_ivp result stopped by one: its time, its tag and a
    copy of the state there."""
    hit = [(te[0], i) for i, te in enumerate(sol.t_events) if len(te)]
    t_ev, i_ev = min(hit)
    return t_ev, evs[i_ev].tag, sol.y_events[i_ev][0].copy()


def apply_switch(m, tag, y, xmode, ymode):
    """The rule of docs/model.md section 6 at a located x or y switch `tag`: sets the rate to 0 in `y`
    when it reached 0, and returns the new (xmode, ymode) and the accelerations (a, p) with
    active and passive pressure that decided it."""
    if tag.startswith("x"):
        a, p = m.gdd0(y, m.kx_act), m.gdd0(y, m.kx_pass)
        if tag == "x_zero":
            y[3] = 0.0
            xmode = decide(a, p)
        else:
            xmode = "extend" if tag == "x_stick_a" else "contract"
    else:
        kx = m.kx(xmode)
        a, p = m.fdd0(y, m.ky(kx, "extend")), m.fdd0(y, m.ky(kx, "contract"))
        if tag == "y_zero":
            y[5] = 0.0
            ymode = decide(a, p)
        else:
            ymode = "extend" if tag == "y_stick_a" else "contract"
    return xmode, ymode, a, p


def event_list(m, xmode, ymode):
    """The switching functions for the current modes (terminal, directed)."""
    evs = []
    if m.A <= m.C:
        evs.append(make_event(lambda yy: yy[1] - U_STOP, -1, "deposit"))
    kx = m.kx(xmode)
    if xmode == "extend":
        evs.append(make_event(lambda yy: yy[3], -1, "x_zero"))
    elif xmode == "contract":
        evs.append(make_event(lambda yy: yy[3], +1, "x_zero"))
    else:
        evs.append(make_event(lambda yy: m.gdd0(yy, m.kx_act), +1, "x_stick_a"))
        evs.append(make_event(lambda yy: m.gdd0(yy, m.kx_pass), -1, "x_stick_p"))
    if ymode == "extend":
        evs.append(make_event(lambda yy: yy[5], -1, "y_zero"))
    elif ymode == "contract":
        evs.append(make_event(lambda yy: yy[5], +1, "y_zero"))
    else:
        evs.append(make_event(lambda yy: m.fdd0(yy, m.ky(kx, "extend")), +1, "y_stick_a"))
        evs.append(make_event(lambda yy: m.fdd0(yy, m.ky(kx, "contract")), -1, "y_stick_p"))
    return evs


def run_spreading(sc: Scenario, method="DOP853", t_s=None, max_events=2000):
    m = Model(sc)
    dt = sc.output_dt
    n_out = int(round(sc.t_end / dt))
    times = [k * dt for k in range(n_out + 1)]
    rows, events = [], []
    nfev = 0

    y = np.array([0.0, float(sc.u0), 1.0, 0.0, 1.0, 0.0])
    if sc.u0 == 0.0 and m.A <= m.C:
        for t in times:
            rows.append((t, *y, "rest"))
        return dict(rows=rows, events=events, model=m, method="none (rest)", nfev=0, t_s=None)

    # initial modes (ties to active: at g' = 0 evaluate the rule of §6)
    kxa = m.kx_act
    xmode = decide(m.gdd0(y, m.kx_act), m.gdd0(y, m.kx_pass))
    kx0 = m.kx(xmode)
    ymode = decide(m.fdd0(y, m.ky(kx0, "extend")), m.fdd0(y, m.ky(kx0, "contract")))

    t = 0.0
    k0 = 0
    series = None
    if sc.u0 == 0.0:
        if t_s is None:
            t_s = handover_time(m)
        series = Series(m, xmode, ymode)
        # output rows inside the series range (only t = 0 in practice)
        while k0 <= n_out and times[k0] <= t_s:
            rows.append((times[k0], *series(times[k0]), xmode))
            k0 += 1
        y = series(t_s)
        t = t_s
        events.append((t_s, "handover",
                       f"series->{method};xmode={xmode};ymode={ymode};"
                       f"g2={R(series.g2)};f2={R(series.f2)}"))
    deposited = False


    for k in range(k0, n_out + 1):
        t_target = times[k]
        while not deposited and t < t_target:
            evs = event_list(m, xmode, ymode)
            xm, ym = xmode, ymode
            # From a tiny speed the Coulomb rate C/u_c falls by orders of magnitude within the
            # integrator's first guess of a step: start with a step over which u_c changes little.
            kw = {}
            du = m.rhs(t, y, xm, ym)[1]
            if t == 0.0 and 0.0 < y[1] < 1e-3 and m.C > 0.0 and du != 0.0:
                kw["first_step"] = min(1e-3 * y[1] / abs(du), t_target - t)
            sol = solve_ivp(lambda tt, yy: m.rhs(tt, yy, xm, ym), (t, t_target), y,
                            method=method, rtol=RTOL, atol=ATOL, events=evs, **kw)
            nfev += sol.nfev
            if sol.status == -1:
                raise RuntimeError(f"{sc.name}: integration failed at t={t}: {sol.message}")
            if sol.status == 0:
                t, y = t_target, sol.y[:, -1].copy()
                break
            t, tag, y = first_event(sol, evs)
            if len(events) > max_events:
                raise RuntimeError(f"{sc.name}: too many events (chattering?)")
            if tag == "deposit":
                events.append((t, "deposit", f"{xmode}->deposited;x_c={R(y[0])};g={R(y[2])};"
                                             f"f={R(y[4])};u_c={R(y[1])};g_dot={R(y[3])};"
                                             f"f_dot={R(y[5])} (rates then set to 0)"))
                y[1] = 0.0
                y[3] = 0.0
                y[5] = 0.0
                deposited = True
                xmode = "deposited"
                break
            old = xmode if tag.startswith("x") else ymode
            xmode, ymode, a, p = apply_switch(m, tag, y, xmode, ymode)
            kind, new = ("x_switch", xmode) if tag.startswith("x") else ("y_switch", ymode)
            events.append((t, kind, f"{old}->{new};a={R(a)};p={R(p)};g={R(y[2])};f={R(y[4])}"))
        rows.append((t_target, *y, xmode))
    return dict(rows=rows, events=events, model=m, method=method, nfev=nfev, t_s=t_s,
                series=series)


def run_rigid(sc: Scenario, method="DOP853"):
    m = Model(sc)
    dt = sc.output_dt
    n_out = int(round(sc.t_end / dt))
    times = [k * dt for k in range(n_out + 1)]
    rows, events = [], []
    y = np.array([0.0, float(sc.u0)])
    if sc.u0 == 0.0 and m.A <= m.C:
        for t in times:
            rows.append((t, 0.0, 0.0, 1.0, 0.0, 1.0, 0.0, "rest"))
        return dict(rows=rows, events=events, model=m, method="none (rest)", nfev=0, t_s=None)
    t = 0.0
    nfev = 0
    deposited = False
    # From rest with A > C the centre starts at once: sgn(u_c) = +1 from t = 0+, no series
    # needed (there is no C/|u_c| term in the rigid model). u_c' = A - C at u_c = 0.
    def rhs(tt, yy):
        r = m.rhs_rigid(tt, yy)
        if yy[1] == 0.0:
            r[1] = m.A - m.C
        return r
    for k in range(n_out + 1):
        t_target = times[k]
        while not deposited and t < t_target:
            evs = []
            if m.A <= m.C:
                evs.append(make_event(lambda yy: yy[1] - U_STOP, -1, "deposit"))
            sol = solve_ivp(rhs, (t, t_target), y, method=method, rtol=RTOL, atol=ATOL,
                            events=evs or None)
            nfev += sol.nfev
            if sol.status == -1:
                raise RuntimeError(sol.message)
            if sol.status == 0:
                t, y = t_target, sol.y[:, -1].copy()
                break
            t = sol.t_events[0][0]
            y = sol.y_events[0][0].copy()
            y[1] = 0.0
            deposited = True
            events.append((t, "deposit", f"rigid->deposited;x_c={R(y[0])}"))
        mode = "deposited" if deposited else "stick"
        rows.append((t_target, y[0], y[1], 1.0, 0.0, 1.0, 0.0, mode))
    return dict(rows=rows, events=events, model=m, method=method, nfev=nfev, t_s=None)


def run(sc, method="DOP853", **kw):
    if sc.model == "rigid":
        return run_rigid(sc, method)
    return run_spreading(sc, method, **kw)


# ----------------------------------------------------------------------------------------------
# scenarios
# ----------------------------------------------------------------------------------------------
INF = "inf"
SCENARIOS = [
    Scenario("fig4_stick", 0.5, 1.0, 10.0, 40.0, 35.0, 35.0, 25.0, 0.0, "spreading", 10.0),
    Scenario("gentle", 0.2, 1.0, 1000.0, 30.0, 35.0, 22.0, 22.0, 0.0, "spreading", 10.0),
    Scenario("steep", 0.2, 1.0, INF, 60.0, 35.0, 25.0, 25.0, 0.0, "spreading", 5.0),
    Scenario("delta_eq_phi", 0.2, 1.0, 100.0, 45.0, 30.0, 30.0, 30.0, 0.0, "spreading", 5.0),
    Scenario("eps_xy_half", 0.5, 0.5, 10.0, 40.0, 35.0, 35.0, 25.0, 0.0, "spreading", 10.0),
    Scenario("strong_drag", 0.2, 1.0, 1e-5, 40.0, 35.0, 30.0, 30.0, 0.0, "spreading", 10.0),
    Scenario("stop_nodrag", 0.2, 1.0, INF, 20.0, 35.0, 25.0, 25.0, 1.0, "spreading", 15.0),
    Scenario("stop_drag", 0.2, 1.0, 50.0, 20.0, 35.0, 25.0, 25.0, 1.0, "spreading", 15.0),
    Scenario("rest", 0.2, 1.0, 100.0, 20.0, 35.0, 25.0, 25.0, 0.0, "spreading", 5.0),
    Scenario("rigid_drag", 0.2, 1.0, 10.0, 40.0, 35.0, 30.0, 30.0, 0.0, "rigid", 10.0),
    # found by search_contract() (Xi = 100, phi = 35): extends, sticks at t ~ 4.52 when the
    # -dC/2 term overtakes the active earth pressure, then f grows until even the passive
    # pressure cannot hold the pile and it contracts down-slope at t ~ 6.47.
    Scenario("contract", 0.2, 0.5, 100.0, 40.0, 35.0, 40.0, 20.0, 0.0, "spreading", 10.0),
    # extra: g2 < 0 with k_x,act but > 0 with k_x,pass, so stick from the start (the
    # Completion of docs/model.md §5), later contract.
    Scenario("stick_start", 0.1, 0.5, 100.0, 40.0, 35.0, 40.0, 15.0, 0.0, "spreading", 10.0),
    # extra: Fig. 10's parameters with Xi = 100: g' falls to 0 where even k_x,pass cannot
    # hold the pile (p < 0), so it goes straight from extend to contract (t ~ 9.07).
    Scenario("direct_contract", 0.5, 1.0, 100.0, 40.0, 35.0, 35.0, 25.0, 0.0, "spreading", 10.0),
    # Reliability at the edges (found by the project's seeded sweep or reported against it):
    # the slope a hair (1e-6 deg) above the mean bed friction: A - C ~ 2e-8, the Coulomb term
    # C f'/u_c stiff for the whole run.
    Scenario("threshold", 0.5, 1.0, 10.0, 40.000001, 89.0, 40.0, 40.0, 0.0, "spreading", 10.0),
    # a start from a tiny speed (u0 = 1e-9) on a steep slope: C/u_c ~ 1e9 at the start.
    Scenario("tiny_u0", 0.011877574139958491, 1.003136118182373, 0.04169626763289713,
             66.33570173637426, 60.44931399176368, 18.84596471395335, 22.672687290735144, 1e-9,
             "spreading", 5.0),
    # moderate Voellmy drag, where DOP853's dense output used to miss loose tolerances.
    Scenario("moderate_drag", 0.3, 1.0, 0.05, 45.0, 35.0, 30.0, 30.0, 0.0, "spreading", 10.0),
    # a contract -> stick -> contract pair 0.26 apart (t ~ 24.88 and 25.14): inside one step
    # of a high-order method.
    Scenario("switch_pair", 0.32187, 0.44083, INF, 67.98295, 71.17579, 75.69868, 35.13542,
             1.70353, "spreading", 32.8),
    # eps_xy = 0.01: the pile sticks down-slope at t ~ 0.0238, before a long early-time series
    # would hand over.
    Scenario("early_switch", 0.03476638911526655, 0.01, INF, 28.94980065278213,
             24.663817913591963, 14.496775401034615, 10.481922076034321, 0.0, "spreading", 5.0),
]
METHOD = {"strong_drag": "Radau", "threshold": "Radau", "tiny_u0": "Radau", "moderate_drag": "Radau"}
# Stiff edges, checked against an independent second integrator (BDF) in the self-checks.
CROSS_CHECKED = ["threshold", "tiny_u0", "moderate_drag", "switch_pair", "early_switch"]


def fmt(v):
    if isinstance(v, str):
        return v
    return repr(float(v))


def write_outputs(sc, res):
    with open(os.path.join(OUT, f"{sc.name}.csv"), "w") as fh:
        fh.write("t,x_c,u_c,g,g_dot,f,f_dot,mode\n")
        for r in res["rows"]:
            fh.write(",".join(fmt(v) for v in r) + "\n")
    with open(os.path.join(OUT, f"{sc.name}_events.csv"), "w") as fh:
        fh.write("t,kind,detail\n")
        for t, kind, detail in res["events"]:
            fh.write(f"{R(t)},{kind},{detail}\n")


def max_diff(r1, r2):
    a = np.array([r[1:7] for r in r1], dtype=float)
    b = np.array([r[1:7] for r in r2], dtype=float)
    return float(np.max(np.abs(a - b)))


class Checks:
    def __init__(self):
        self.failed = []

    def check(self, label, value, tol):
        ok = value <= tol
        print(f"  [{'ok' if ok else 'FAIL'}] {label}: {value:.3e} (tolerance {tol:.0e})")
        if not ok:
            self.failed.append(label)


def search_contract(verbose=True):
    """Small search for a run that sticks and later contracts (reported, not needed for the
    data)."""
    found = []
    for eps_xy in (1.0, 0.5):
        for eps_x in (0.05, 0.1, 0.2):
            for (df, dr) in ((35.0, 25.0), (40.0, 20.0), (40.0, 15.0), (45.0, 15.0)):
                for zeta in (40.0, 50.0):
                    sc = Scenario("search", eps_x, eps_xy, 100.0, zeta, 35.0, df, dr, 0.0,
                                  "spreading", 10.0, 0.5)
                    try:
                        res = run_spreading(sc)
                    except (ValueError, RuntimeError) as e:
                        continue
                    kinds = [d.split(";")[0] for (_, k, d) in res["events"] if k == "x_switch"]
                    if any(s.endswith("->contract") for s in kinds):
                        found.append((sc, res["events"]))
                        if verbose:
                            print(f"  contract found: eps_x={eps_x} eps_xy={eps_xy} "
                                  f"df={df} dr={dr} zeta={zeta}: "
                                  + "; ".join(f"{t:.4f} {d.split(';')[0]}"
                                              for (t, k, d) in res["events"] if k != "handover"))
    return found


def main():
    os.makedirs(OUT, exist_ok=True)
    print(f"oracle: python {sys.version.split()[0]}, numpy {np.__version__}, "
          f"scipy {scipy.__version__}; rtol={RTOL}, atol={ATOL}")
    chk = Checks()
    results = {}
    for sc in SCENARIOS:
        method = METHOD.get(sc.name, "DOP853")
        res = run(sc, method)
        results[sc.name] = res
        write_outputs(sc, res)
        m = res["model"]
        last = res["rows"][-1]
        print(f"{sc.name}: method={res['method']} nfev={res['nfev']} t_s={res['t_s']} "
              f"A={m.A:.6f} C={m.C:.6f} dC={m.dC:.6f} kx_act={m.kx_act:.6f} "
              f"kx_pass={m.kx_pass:.6f}")
        print(f"  final: t={last[0]:.3f} x_c={last[1]:.12g} u_c={last[2]:.12g} g={last[3]:.12g} "
              f"g'={last[4]:.12g} f={last[5]:.12g} f'={last[6]:.12g} mode={last[7]}")
        for (t, kind, detail) in res["events"]:
            print(f"  event t={t:.15g} {kind} {detail.split(';')[0]}")
        if sc.model == "spreading":
            rear = min(r[2] - r[4] for r in res["rows"])
            eps_max = (math.tan(math.radians(sc.zeta_deg)) - m.tand) / (2 * m.kx_act)
            cond = ("n/a (A <= C)" if m.A <= m.C else
                    f"eps_x <= {eps_max:.4g}: {'yes' if sc.eps_x <= eps_max else 'NO'}")
            print(f"  validity: min(u_c - g') over rows = {rear:.4g}; (5.2) {cond}")

    with open(os.path.join(OUT, "scenarios.json"), "w") as fh:
        json.dump([{"name": s.name, "eps_x": s.eps_x, "eps_xy": s.eps_xy,
                    "xi": s.xi if s.xi == INF else float(s.xi),
                    "zeta_deg": s.zeta_deg, "phi_deg": s.phi_deg,
                    "delta_front_deg": s.delta_front_deg, "delta_rear_deg": s.delta_rear_deg,
                    "u0": s.u0, "model": s.model, "t_end": s.t_end, "output_dt": s.output_dt,
                    "oracle_method": results[s.name]["method"]}
                   for s in SCENARIOS], fh, indent=2)
        fh.write("\n")

    print("self-checks:")
    # stop_nodrag: u_c = u0 - (C-A) t, deposit when u_c = U_STOP
    res = results["stop_nodrag"]
    m = res["model"]
    sc = next(s for s in SCENARIOS if s.name == "stop_nodrag")
    dep = [e for e in res["events"] if e[1] == "deposit"]
    assert dep, "stop_nodrag did not deposit"
    t_dep = dep[0][0]
    cma = m.C - m.A
    t_ideal = sc.u0 / cma
    x_ideal = sc.u0 ** 2 / (2 * cma)
    t_thr = (sc.u0 - U_STOP) / cma
    print(f"  stop_nodrag: t_stop={R(t_dep)} (u0/(C-A)={R(t_ideal)}), x_c={R(res['rows'][-1][1])} "
          f"(u0^2/(2(C-A))={R(x_ideal)})")
    chk.check("stop_nodrag stop time vs (u0-1e-9)/(C-A)", abs(t_dep - t_thr), 1e-10)
    chk.check("stop_nodrag stop time vs u0/(C-A)", abs(t_dep - t_ideal), 2e-8)
    chk.check("stop_nodrag final x_c vs u0^2/(2(C-A))", abs(res["rows"][-1][1] - x_ideal), 1e-11)
    # steep: u_c = (A-C) t, x_c = (A-C) t^2/2
    res = results["steep"]
    m = res["model"]
    e = max(max(abs(r[2] - (m.A - m.C) * r[0]), abs(r[1] - (m.A - m.C) * r[0] ** 2 / 2))
            for r in res["rows"])
    chk.check("steep max |u_c-(A-C)t|, |x_c-(A-C)t^2/2|", e, 1e-11)
    # rigid_drag closed form: u = sqrt(a/k) tanh(sqrt(a k) t), x = ln cosh(sqrt(a k) t)/k
    res = results["rigid_drag"]
    m = res["model"]
    a, kk = m.A - m.C, math.pi / V * m.inv_xi
    w = math.sqrt(a * kk)
    e = max(max(abs(r[2] - math.sqrt(a / kk) * math.tanh(w * r[0])),
                abs(r[1] - math.log(math.cosh(w * r[0])) / kk)) for r in res["rows"])
    chk.check("rigid_drag vs closed form tanh / log cosh", e, 1e-11)
    # DOP853 vs Radau
    for name in ("gentle", "strong_drag", "fig4_stick", "contract", "direct_contract"):
        sc = next(s for s in SCENARIOS if s.name == name)
        other = "DOP853" if METHOD.get(name, "DOP853") == "Radau" else "Radau"
        r2 = run(sc, other)
        d = max_diff(results[name]["rows"], r2["rows"])
        ev1 = [t for (t, k, _) in results[name]["events"] if k != "handover"]
        ev2 = [t for (t, k, _) in r2["events"] if k != "handover"]
        de = max([abs(p - q) for p, q in zip(ev1, ev2)] or [0.0])
        print(f"  {name}: {results[name]['method']} (nfev {results[name]['nfev']}) vs {other} "
              f"(nfev {r2['nfev']}): max state diff {d:.3e}, event time diff {de:.3e}")
        chk.check(f"{name} {results[name]['method']} vs {other} max state difference", d, 1e-10)
        chk.check(f"{name} event times agree", de, 1e-9)
    # the edges against BDF, an independent (multistep) integrator
    for name in CROSS_CHECKED:
        sc = next(s for s in SCENARIOS if s.name == name)
        r2 = run(sc, "BDF")
        d = max_diff(results[name]["rows"], r2["rows"])
        ev1 = [t for (t, k, _) in results[name]["events"] if k != "handover"]
        ev2 = [t for (t, k, _) in r2["events"] if k != "handover"]
        de = max([abs(p - q) for p, q in zip(ev1, ev2)] or [0.0])
        print(f"  {name}: {results[name]['method']} vs BDF: max state diff {d:.3e}, event time diff {de:.3e}")
        chk.check(f"{name} {results[name]['method']} vs BDF max state difference", d, 1e-9)
        chk.check(f"{name} same events as BDF", abs(len(ev1) - len(ev2)), 0)
        chk.check(f"{name} event times agree with BDF", de, 1e-8)
    # LSODA on strong_drag as a third opinion
    sc = next(s for s in SCENARIOS if s.name == "strong_drag")
    r3 = run(sc, "LSODA")
    print(f"  strong_drag Radau vs LSODA: {max_diff(results['strong_drag']['rows'], r3['rows']):.3e}"
          " (information only; LSODA is the least accurate of the three)")
    # hand-over: continuity of series and integrator, and sensitivity to t_s
    for name in ("fig4_stick", "gentle", "strong_drag"):
        sc = next(s for s in SCENARIOS if s.name == name)
        res = results[name]
        m, t_s, ser = res["model"], res["t_s"], res["series"]
        method = res["method"]
        xm = res["events"][0][2].split("xmode=")[1].split(";")[0]
        ym = res["events"][0][2].split("ymode=")[1].split(";")[0]
        t2 = 4 * t_s
        sol = solve_ivp(lambda tt, yy: m.rhs(tt, yy, xm, ym), (t_s, t2), ser(t_s), method=method,
                        rtol=RTOL, atol=ATOL)
        d = float(np.max(np.abs(sol.y[:, -1] - ser(t2))))
        chk.check(f"{name} series(4 t_s) vs integrated from t_s (t_s={t_s:.1e})", d, 1e-12)
        for fac in (10.0, 0.1):
            sc2 = Scenario(**{**asdict(sc)})
            r2 = run_spreading(sc2, method, t_s=t_s * fac)
            d = max_diff(res["rows"], r2["rows"])
            chk.check(f"{name} rows with t_s={t_s * fac:.1e} vs t_s={t_s:.1e}", d,
                      1e-10 if fac > 1 else 1e-11)

    print("contract search (eps_x, eps_xy, delta_front, delta_rear, zeta; Xi=100, phi=35):")
    search_contract()

    if chk.failed:
        print("FAILED self-checks: " + ", ".join(chk.failed))
        sys.exit(1)
    print("all self-checks passed")


if __name__ == "__main__":
    main()
