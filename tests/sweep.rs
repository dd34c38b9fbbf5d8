//! A seeded sweep over the whole valid parameter space, with extra weight at its edges: the
//! friction threshold tan ζ ≈ tan δ̄ (to rounding and just above and below it), δ̄ ≈ φ, and tiny
//! and huge Ξ, ε_x (down to 1e-6), ε_xy (1e-2 and 1e2) and u0 (1e-300 to 100), and long runs that stop slowly or
//! chatter between stick and contract. Every method must finish every case within its work
//! bound, with finite values and positive semi-axes, and keep the accuracy promise against RODAS4
//! at rtol 1e-11 — every output row within 10 × rtol (relative, floor 1) and the same switches —
//! or say that it may not (the run's conditioning warning, from the time it names on); rk4 may
//! instead refuse, saying so.
//!
//! `SWEEP_CASES` sets the number of cases (default 200 per test; `scripts/test.sh` runs 4000 in an
//! optimised build) and `SWEEP_SEED` varies the fixed seed; a failure prints its case as a
//! scenario file.

use avalanche_simsol::conditioning::PROMISE;
use avalanche_simsol::model::Form;
use avalanche_simsol::scenario::{Inputs, Scenario};
use avalanche_simsol::simulation::{Event, EventKind, SimError, Simulation};
use avalanche_simsol::solver::SolverError;
use avalanche_simsol::{Method, Options, Tolerances};

/// splitmix64: a small, well-mixed seeded generator (no dependency for a test).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn pick<T: Copy>(&mut self, xs: &[T]) -> T {
        xs[(self.next() % xs.len() as u64) as usize]
    }
    fn log_uniform(&mut self, lo: f64, hi: f64) -> f64 {
        (lo.ln() + self.unit() * (hi.ln() - lo.ln())).exp()
    }
    fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }
}

/// One case: the dimensionless inputs (degrees) and a label of the edge it sits on.
#[derive(Debug, Clone)]
struct Case {
    eps_x: f64,
    eps_xy: f64,
    xi: f64,
    zeta: f64,
    phi: f64,
    front: f64,
    rear: f64,
    u0: f64,
    t_end: f64,
    edge: &'static str,
}

fn deg(x: f64) -> f64 {
    x.to_degrees()
}

fn draw(r: &mut Rng) -> Case {
    let mut edge = "interior";
    let eps_x = if r.chance(0.15) {
        edge = "eps_x extreme";
        r.pick(&[1e-6, 1e-4, 2.0, 10.0])
    } else {
        r.log_uniform(0.01, 1.0)
    };
    let eps_xy = if r.chance(0.15) {
        edge = "eps_xy extreme";
        r.pick(&[1e-2, 0.05, 20.0, 100.0])
    } else {
        r.log_uniform(0.2, 2.0)
    };
    let xi = if r.chance(0.2) {
        edge = "xi extreme";
        r.pick(&[1e-6, 1e-4, 1e6, 1e9, f64::INFINITY])
    } else if r.chance(0.2) {
        f64::INFINITY
    } else {
        r.log_uniform(0.01, 1000.0)
    };
    let phi = if r.chance(0.1) { r.pick(&[0.0, 1.0, 85.0, 89.0]) } else { 10.0 + r.unit() * 70.0 };
    // Bed friction below φ: front and rear, their mean tangent at most tan φ.
    let (mut front, mut rear) = (r.unit() * phi, r.unit() * phi);
    if r.chance(0.15) {
        edge = "delta = phi";
        front = phi;
        rear = if r.chance(0.5) { phi } else { phi * (1.0 - 1e-9) };
    }
    let tan_mean = 0.5 * (front.to_radians().tan() + rear.to_radians().tan());
    let zeta = if r.chance(0.3) {
        edge = "threshold";
        // tan ζ at tan δ̄ to rounding, or a relative hair above or below it.
        let rel = r.pick(&[0.0, 1e-15, -1e-15, 1e-12, -1e-12, 1e-9, -1e-9, 1e-6, 1e-3, -1e-3]);
        deg((tan_mean * (1.0 + rel)).atan()).min(89.0)
    } else {
        r.unit() * 89.0
    };
    let u0 = if r.chance(0.3) {
        0.0
    } else if r.chance(0.15) {
        edge = "u0 extreme";
        r.pick(&[1e-300, 1e-16, 1e-9, 1e-4, 50.0, 100.0])
    } else {
        r.log_uniform(0.01, 3.0)
    };
    let t_end = r.pick(&[5.0, 10.0, 30.0]);
    Case { eps_x, eps_xy, xi, zeta, phi, front, rear, u0, t_end, edge }
}

/// A long run: a case of [`draw`] run to t = 100…1000, where a pile stops slowly or chatters
/// between stick and contract for hundreds of switches.
fn draw_long(r: &mut Rng) -> Case {
    let c = draw(r);
    Case { t_end: r.log_uniform(100.0, 1000.0), edge: "long run", ..c }
}

impl Case {
    fn scenario(&self) -> Option<Scenario> {
        let mut i = Inputs::new(Form::Dimensionless);
        let values = [
            ("eps_x", self.eps_x),
            ("eps_xy", self.eps_xy),
            ("xi", self.xi),
            ("zeta_deg", self.zeta),
            ("phi_deg", self.phi),
            ("delta_front_deg", self.front),
            ("delta_rear_deg", self.rear),
            ("u0", self.u0),
            ("t_end", self.t_end),
            ("output_dt", self.t_end / 50.0),
        ];
        for (k, v) in values {
            i.set(k, v).ok()?;
        }
        Scenario::new("sweep".into(), None, i, None).ok()
    }

    /// The case as a scenario file, to run it again.
    fn toml(&self) -> String {
        format!(
            "[dimensionless]\neps_x = {:?}\neps_xy = {:?}\nxi = {}\nzeta_deg = {:?}\nphi_deg = {:?}\n\
             delta_front_deg = {:?}\ndelta_rear_deg = {:?}\nu0 = {:?}\n[run]\nt_end = {:?}\noutput_dt = {:?}\n",
            self.eps_x,
            self.eps_xy,
            if self.xi.is_infinite() { "\"inf\"".to_string() } else { format!("{:?}", self.xi) },
            self.zeta,
            self.phi,
            self.front,
            self.rear,
            self.u0,
            self.t_end,
            self.t_end / 50.0
        )
    }
}

/// The states on the output grid, the switch events and what the run says of its accuracy.
struct Run {
    rows: Vec<[f64; 6]>,
    events: Vec<Event>,
    steps: u64,
    /// From when the accuracy promise may not hold, as the run's warning says (None: it holds).
    since: Option<f64>,
    /// From when a switch was within the tolerance of firing, so that the switches may differ.
    undecided: Option<f64>,
}

fn run(s: &Scenario, method: Method, rtol: f64) -> Result<Run, SimError> {
    let opts = Options { method, tol: Tolerances { rtol, atol: rtol * 1e-2, ..Tolerances::default() }, ..s.options };
    let mut events = Vec::new();
    let mut sim = Simulation::new_with(s.params, opts, &mut |e| events.push(*e))?;
    sim.set_horizon(s.t_end);
    let mut rows = Vec::new();
    for t in avalanche_simsol::runner::output_times(s.t_end, s.output_dt) {
        sim.advance_to_with(t, &mut |e| events.push(*e))?;
        let y = sim.state();
        assert!(y.iter().all(|v| v.is_finite()), "{method}: non-finite state {y:?} at t = {t} with success");
        assert!(y[2] > 0.0 && y[4] > 0.0, "{method}: semi-axes g = {}, f = {} at t = {t} with success", y[2], y[4]);
        rows.push([y[0], y[1], y[2], y[3], y[4], y[5]]);
    }
    let switches =
        |e: &Event| matches!(e.kind, EventKind::XSwitch { .. } | EventKind::YSwitch { .. } | EventKind::Deposit);
    let since = sim.validity().conditioning.since();
    let undecided = sim.validity().conditioning.undecided_since();
    assert_eq!(
        since.is_some(),
        sim.validity().warnings().iter().any(|w| w.starts_with("accuracy:")),
        "{method}: the warning and the conditioning disagree"
    );
    Ok(Run { rows, events: events.into_iter().filter(switches).collect(), steps: sim.stats().steps, since, undecided })
}

/// The largest error of `a` against the reference `b` over the rows before `until` and every
/// component, relative with floor 1 (the promise's measure), and the time of its row; rows within
/// `slack` of a deposit of either run are left out (a pile that stops while it still spreads has
/// its rates set to 0 there, a jump that a row between the two deposit times shows in full).
fn error(a: &Run, b: &Run, times: &[f64], until: f64, slack: f64) -> (f64, f64) {
    let deposits: Vec<f64> =
        a.events.iter().chain(&b.events).filter(|e| e.kind == EventKind::Deposit).map(|e| e.t).collect();
    let mut worst = (0.0f64, 0.0);
    for ((ra, rb), &t) in a.rows.iter().zip(&b.rows).zip(times) {
        if t > until {
            break;
        }
        if deposits.iter().any(|&td| (t - td).abs() <= slack) {
            continue;
        }
        for i in 0..6 {
            let e = (ra[i] - rb[i]).abs() / rb[i].abs().max(1.0);
            if e > worst.0 {
                worst = (e, t);
            }
        }
    }
    worst
}

/// Whether `a` and `b` have the same switches (kinds and modes, in order) before `cut`, but for
/// trailing ones within `slack` of it, which a tolerance's error of their times may move past it
/// (`cut` is the end of the run, or where the run's accuracy warning or an undecided switch
/// starts).
fn same_switches(a: &Run, b: &Run, cut: f64, slack: f64) -> bool {
    let before = |r: &Run| -> Vec<(String, f64)> {
        r.events.iter().filter(|e| e.t < cut).map(|e| (format!("{:?}", e.kind), e.t)).collect()
    };
    let (a, b) = (before(a), before(b));
    let common = a.iter().zip(&b).take_while(|(x, y)| x.0 == y.0).count();
    a[common..].iter().chain(&b[common..]).all(|(_, t)| *t >= cut - slack)
}

/// The largest error, in units of rtol, of a row of a run that does not warn (see [`sweep`]).
const HARD: f64 = 100.0;

fn cases() -> usize {
    std::env::var("SWEEP_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(200)
}

/// Runs `methods` at each of `rtols` on the cases of `draw` seeded with `seed` against RODAS4 at
/// rtol 1e-11 (rk4 may refuse). Up to the time a run's accuracy warning names (the whole run if it
/// names none), every row is within 10 × rtol, except in at most 1 in 1000 runs, whose
/// integrator's own error (accumulated over many steps, or a lower-order interpolant between
/// step ends) may reach [`HARD`] × rtol, never more; and the switches are the reference's, up to
/// one the run found within the tolerance of firing. Where a run warns and is off, its rows
/// converge as rtol is tightened.
fn sweep(seed: u64, draw: fn(&mut Rng) -> Case, n: usize, methods: &[Method], rtols: &[f64]) {
    let salt: u64 = std::env::var("SWEEP_SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(0);
    let mut r = Rng(seed ^ salt);
    let (mut ran, mut by_edge) = (0, std::collections::BTreeMap::<&str, usize>::new());
    let (mut runs, mut warned) = (0usize, 0usize);
    let mut over = Vec::new();
    let mut most_steps = (0u64, String::new());
    for k in 0..n {
        let c = draw(&mut r);
        let Some(s) = c.scenario() else { continue };
        ran += 1;
        *by_edge.entry(c.edge).or_default() += 1;
        let reference = run(&s, Method::Rodas4, 1e-11)
            .unwrap_or_else(|e| panic!("case {k} ({}): rodas4 reference failed: {e}\n{}", c.edge, c.toml()));
        for &rtol in rtols {
            for &m in methods {
                let what = format!("case {k} ({}): {m} at rtol {rtol:e}", c.edge);
                let Some(got) = check(&what, &c, &s, &reference, m, rtol, &mut over) else { continue };
                runs += 1;
                warned += got.since.is_some() as usize;
                if got.steps > most_steps.0 {
                    most_steps = (got.steps, format!("{m}, case {k} ({})", c.edge));
                }
            }
        }
    }
    eprintln!(
        "{ran} valid cases by edge {by_edge:?}; {runs} runs, {warned} warned of their accuracy, {} above 10 x rtol \
         where they do not warn {over:?}; most steps: {} ({})",
        over.len(),
        most_steps.0,
        most_steps.1
    );
    assert!(ran > n / 2, "only {ran} of {n} cases were valid");
    assert!(over.len() * 1000 <= runs.max(1000), "{} of {runs} runs above 10 x rtol: {over:?}", over.len());
}

/// One run of case `c` (`s`) with `m` at `rtol` checked against `reference` as [`sweep`] says, a
/// run above 10 × rtol where it does not warn added to `over`; None when rk4 refuses.
fn check(
    what: &str,
    c: &Case,
    s: &Scenario,
    reference: &Run,
    m: Method,
    rtol: f64,
    over: &mut Vec<String>,
) -> Option<Run> {
    let got = match run(s, m, rtol) {
        Ok(g) => g,
        Err(
            SimError::Solver(SolverError::Unstable { .. } | SolverError::Inaccurate { .. })
            | SimError::Stalled { error: SolverError::OutOfDomain { .. }, .. },
        ) if m == Method::Rk4 => return None,
        Err(e) => panic!("{what} failed: {e}\n{}", c.toml()),
    };
    let times: Vec<f64> = avalanche_simsol::runner::output_times(s.t_end, s.output_dt).collect();
    let until = got.since.unwrap_or(f64::INFINITY);
    // An event's time is uncertain by up to this much.
    let slack = PROMISE * rtol * s.t_end.max(1.0);
    let (e, at) = error(&got, reference, &times, until, slack);
    assert!(
        e <= HARD * rtol,
        "{what} is off by {e:.2e} = {:.0} x rtol at t = {at} (its warning starts at {until})\n{}",
        e / rtol,
        c.toml()
    );
    if e > PROMISE * rtol {
        over.push(format!("{what}: {:.1} x rtol at t = {at}", e / rtol));
    }
    // The same switches, up to one the run found within the tolerance of firing.
    let cut = until.min(s.t_end).min(got.undecided.unwrap_or(f64::INFINITY));
    assert!(
        same_switches(&got, reference, cut, 2.0 * slack),
        "{what}: switches {:?} against {:?} (its warning starts at {until})\n{}",
        got.events.iter().map(|e| (e.t, format!("{:?}", e.kind))).collect::<Vec<_>>(),
        reference.events.iter().map(|e| (e.t, format!("{:?}", e.kind))).collect::<Vec<_>>(),
        c.toml()
    );
    let (all, _) = error(&got, reference, &times, f64::INFINITY, slack);
    if all > PROMISE * rtol && rtol >= 1e-8 && reference.since.is_none() {
        // Where the run warned and is off, tightening rtol brings it closer to a reference that
        // keeps its own promise (rk4 may refuse the tighter tolerance: nothing to compare then).
        let tight = run(s, m, rtol * 1e-2).map(|t| error(&t, reference, &times, f64::INFINITY, slack).0);
        let tight = tight.unwrap_or(if m == Method::Rk4 { 0.0 } else { f64::INFINITY });
        assert!(
            tight <= PROMISE * rtol || tight <= all / 3.0,
            "{what} is off by {all:e}, at rtol {:e} by {tight:e}\n{}",
            rtol * 1e-2,
            c.toml()
        );
    }
    Some(got)
}

/// Cases the issues and the sweep found wrong, each checked as the sweep checks its cases, with
/// none of them above 10 × rtol where it does not warn.
fn regressions(cases: &[Case], methods: &[Method], rtols: &[f64]) -> Vec<Run> {
    let mut over = Vec::new();
    let mut runs = Vec::new();
    for c in cases {
        let s = c.scenario().expect("a valid case");
        let reference = run(&s, Method::Rodas4, 1e-11).unwrap();
        for &rtol in rtols {
            for &m in methods {
                runs.extend(check(&format!("{} {m} at rtol {rtol:e}", c.edge), c, &s, &reference, m, rtol, &mut over));
            }
        }
    }
    assert!(over.is_empty(), "{over:?}");
    runs
}

#[test]
fn every_adaptive_method_keeps_the_promise_or_says_so_at_the_default_tolerance() {
    sweep(0x5eed_0001, draw, cases(), &[Method::Dopri5, Method::Dop853, Method::Auto, Method::Rodas4], &[1e-8]);
}

#[test]
fn every_adaptive_method_keeps_the_promise_or_says_so_at_loose_tolerances() {
    let methods = [Method::Dopri5, Method::Dop853, Method::Auto, Method::Rodas4];
    sweep(0x5eed_0003, draw, cases(), &methods, &[1e-3, 1e-4, 1e-5]);
}

#[test]
fn long_runs_keep_the_promise_or_say_so() {
    let methods = [Method::Dopri5, Method::Dop853, Method::Auto, Method::Rodas4];
    sweep(0x5eed_0004, draw_long, cases() / 4, &methods, &[1e-8]);
}

#[test]
fn rk4_finishes_or_refuses_and_when_it_finishes_it_agrees() {
    sweep(0x5eed_0002, draw, cases(), &[Method::Rk4], &[1e-8]);
}

/// Issue 17: with eps_x = 1e-6 the pile contracts until its earth pressure stops it at g ≈ 0.01
/// and it bounces, four times; dopri5 and auto stepped over the first bounce at rtol 1e-5 and
/// 1e-3 and returned g = −31 with success.
#[test]
fn a_contracting_pile_bounces_off_its_earth_pressure_with_every_method_and_never_passes_through_zero() {
    let case = Case {
        eps_x: 1e-6,
        eps_xy: 2.5518096725621264,
        xi: 4425.891391701438,
        zeta: 48.034079916467775,
        phi: 20.66619721804574,
        front: 25.38332512221065,
        rear: 14.766108521847027,
        u0: 1.092255224310652,
        t_end: 22.843654328103316,
        edge: "issue 17: g = -31",
    };
    let methods = [Method::Dopri5, Method::Dop853, Method::Auto, Method::Rodas4];
    for got in regressions(&[case], &methods, &[1e-3, 1e-5, 1e-8]) {
        // Four bounces (contract -> extend) and the turns between them.
        assert_eq!(got.events.len(), 5, "{:?}", got.events);
        assert!(got.rows.iter().all(|r| r[2] > 0.005), "g far below the smallest value of the reference rows, 0.0096");
    }
}

/// Cases of the sweep that were wrong: a whole extend phase inside one dop853 step at rtol 1e-5
/// (147 × rtol, reported at the end of the step); a rate just switched to 0 that rose a hair and
/// fell back inside a long dopri5 step at rtol 1e-3 (a million steps of 2e-15); a bounce at
/// g = 7e-4 that dopri5 at rtol 1e-5 passed 110 × rtol early without a word; rows of a bounce
/// at g = 1.5e-4 off before the switch its warning named.
#[test]
fn cases_the_sweep_found_keep_the_promise_or_say_so() {
    let case = |eps_x, eps_xy, xi, zeta, phi, front, rear, u0, t_end, edge| Case {
        eps_x,
        eps_xy,
        xi,
        zeta,
        phi,
        front,
        rear,
        u0,
        t_end,
        edge,
    };
    let inf = f64::INFINITY;
    let cases = [
        case(
            0.020973095377719797,
            0.5981854906350571,
            inf,
            48.78460820869942,
            13.668251745425355,
            11.625206409879768,
            7.048305934504199,
            0.09285942865008577,
            30.0,
            "a mode inside one step",
        ),
        case(
            0.0517372362961092,
            0.05,
            1e-4,
            34.79455547002061,
            43.56453984920444,
            5.073457198058699,
            3.2105805450015508,
            1.571493472150892,
            10.0,
            "a rate rising a hair",
        ),
        case(
            1e-6,
            0.35680582812152645,
            inf,
            75.09859859320527,
            81.2312540681754,
            48.490107074416386,
            7.628037221552515,
            0.0,
            4.143513172468933,
            "a bounce at g = 7e-4",
        ),
        case(
            1e-6,
            0.7008276665037436,
            1.0319975930326026,
            34.63176853478698,
            53.73724610014207,
            41.443751727264925,
            26.490144729246257,
            0.48013660395494845,
            5.0,
            "a bounce at g = 1.5e-4",
        ),
    ];
    regressions(&cases, &[Method::Dopri5, Method::Dop853, Method::Auto, Method::Rodas4], &[1e-3, 1e-5, 1e-8]);
}

#[test]
fn the_sweep_reaches_its_edges() {
    let mut r = Rng(0x5eed_0001);
    let edges: std::collections::BTreeSet<&str> = (0..cases()).map(|_| draw(&mut r).edge).collect();
    for e in ["threshold", "delta = phi", "xi extreme", "eps_x extreme", "eps_xy extreme", "u0 extreme"] {
        assert!(edges.contains(e), "{e} never drawn: {edges:?}");
    }
    // Both ends of the ranges of eps_x and eps_xy.
    let mut r = Rng(0x5eed_0001);
    let drawn: Vec<Case> = (0..cases()).map(|_| draw(&mut r)).collect();
    for (what, lo, hi, v) in [("eps_x", 1e-6, 10.0, 0usize), ("eps_xy", 1e-2, 1e2, 1)] {
        let value = |c: &Case| if v == 0 { c.eps_x } else { c.eps_xy };
        assert!(drawn.iter().any(|c| value(c) == lo) && drawn.iter().any(|c| value(c) == hi), "{what} ends not drawn");
    }
}
