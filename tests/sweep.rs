//! A seeded sweep over the whole valid parameter space, with extra weight at its edges: the
//! friction threshold tan ζ ≈ tan δ̄ (to rounding and just above and below it), δ̄ ≈ φ, and tiny
//! and huge Ξ, ε_x, ε_xy and u0. Every method must finish every case within its work bound, with
//! finite values, and agree with RODAS4 at a tight tolerance (rk4 may instead refuse, saying so).
//!
//! `SWEEP_CASES` sets the number of cases (default 200 per test; `scripts/test.sh` runs 4000 in an optimised build) and
//! `SWEEP_SEED` varies the fixed seed; a failure prints its case as a scenario file.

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
        r.pick(&[1e-9, 1e-4, 50.0, 100.0])
    } else {
        r.log_uniform(0.01, 3.0)
    };
    let t_end = r.pick(&[5.0, 10.0, 30.0]);
    Case { eps_x, eps_xy, xi, zeta, phi, front, rear, u0, t_end, edge }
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

/// The states on the output grid and the switch events.
struct Run {
    rows: Vec<[f64; 6]>,
    events: Vec<Event>,
    steps: u64,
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
        rows.push([y[0], y[1], y[2], y[3], y[4], y[5]]);
    }
    let switches =
        |e: &Event| matches!(e.kind, EventKind::XSwitch { .. } | EventKind::YSwitch { .. } | EventKind::Deposit);
    Ok(Run { rows, events: events.into_iter().filter(switches).collect(), steps: sim.stats().steps })
}

/// The largest difference of `a` from the reference `b` over rows and components, each scaled by
/// the component's largest magnitude over the run, at least 1e-3 (a rate of 1e-7 is at rest for
/// every purpose; the states are O(1) at the start).
fn difference(a: &Run, b: &Run) -> f64 {
    let mut worst = 0.0f64;
    for i in 0..6 {
        let scale = b.rows.iter().map(|r| r[i].abs()).fold(0.0, f64::max).max(1e-3);
        for (ra, rb) in a.rows.iter().zip(&b.rows) {
            worst = worst.max((ra[i] - rb[i]).abs() / scale);
        }
    }
    worst
}

fn cases() -> usize {
    std::env::var("SWEEP_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(200)
}

/// Runs `methods` at `rtol` on the sweep seeded with `seed`; each must agree with RODAS4 at
/// rtol 1e-11 to `allowed` and with its event sequence.
fn sweep(seed: u64, methods: &[Method], rtol: f64, allowed: f64) {
    let salt: u64 = std::env::var("SWEEP_SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(0);
    let mut r = Rng(seed ^ salt);
    let (mut ran, mut by_edge) = (0, std::collections::BTreeMap::<&str, usize>::new());
    let mut most_steps = (0u64, String::new());
    for k in 0..cases() {
        let c = draw(&mut r);
        let Some(s) = c.scenario() else { continue };
        ran += 1;
        *by_edge.entry(c.edge).or_default() += 1;
        let reference = run(&s, Method::Rodas4, 1e-11)
            .unwrap_or_else(|e| panic!("case {k} ({}): rodas4 reference failed: {e}\n{}", c.edge, c.toml()));
        for &m in methods {
            let got = match run(&s, m, rtol) {
                Ok(g) => g,
                Err(SimError::Solver(SolverError::Unstable { .. } | SolverError::Inaccurate { .. }))
                    if m == Method::Rk4 =>
                {
                    continue;
                }
                Err(e) => panic!("case {k} ({}): {m} failed: {e}\n{}", c.edge, c.toml()),
            };
            if got.steps > most_steps.0 {
                most_steps = (got.steps, format!("{m}, case {k} ({})", c.edge));
            }
            let d = difference(&got, &reference);
            if d > allowed {
                // An ill-conditioned case (a grazing switch whose time moves far with a tiny
                // change of the state) may differ more at this tolerance, but must then converge
                // to the reference as the tolerance tightens.
                let tight = run(&s, m, rtol * 1e-2).map(|t| difference(&t, &reference)).unwrap_or(f64::INFINITY);
                assert!(
                    tight <= allowed || tight <= d / 10.0,
                    "case {k} ({}): {m} at rtol {rtol:e} differs by {d:e} > {allowed:e}, at rtol {:e} by {tight:e}\n{}",
                    c.edge,
                    rtol * 1e-2,
                    c.toml()
                );
            }
            let kinds = |r: &Run| r.events.iter().map(|e| format!("{:?}", e.kind)).collect::<Vec<_>>();
            assert_eq!(kinds(&got), kinds(&reference), "case {k} ({}): {m} events\n{}", c.edge, c.toml());
        }
    }
    eprintln!("{ran} valid cases by edge {by_edge:?}; most steps: {} ({})", most_steps.0, most_steps.1);
    assert!(ran > cases() / 2, "only {ran} of {} cases were valid", cases());
}

#[test]
fn every_adaptive_method_finishes_every_case_and_agrees_with_rodas4() {
    sweep(0x5eed_0001, &[Method::Dopri5, Method::Dop853, Method::Auto, Method::Rodas4], 1e-9, 1e-6);
}

#[test]
fn rk4_finishes_or_refuses_and_when_it_finishes_it_agrees() {
    sweep(0x5eed_0002, &[Method::Rk4], 1e-8, 1e-4);
}

#[test]
fn the_sweep_reaches_its_edges() {
    let mut r = Rng(0x5eed_0001);
    let edges: std::collections::BTreeSet<&str> = (0..cases()).map(|_| draw(&mut r).edge).collect();
    for e in ["threshold", "delta = phi", "xi extreme", "eps_x extreme", "eps_xy extreme", "u0 extreme"] {
        assert!(edges.contains(e), "{e} never drawn: {edges:?}");
    }
}
