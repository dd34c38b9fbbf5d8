//! THE run builder, [`start`]: a scenario's plan and field setup made into a simulation at its
//! start with the probes and sections it follows; the CLI, the FMU, the Zenoh node and Python
//! all start their runs here, and no face assembles parameters or options itself. Then the
//! output loop: a run from start to end, handing one output record per output time to a sink
//! (the CLI, the node, Python's `simulate` and the tests share it).

use crate::field::history::{PointHistory, Scan, Timeline, Work};
use crate::field::section::SectionHistory;
use crate::field::stations::{Stations, StepError};
use crate::field::{FieldError, Units};
use crate::model::{G, XC};
use crate::outputs::{LOCATED, Located, LocatedValue, Record};
use crate::scenario::{FieldSetup, Plan, Scenario};
use crate::simulation::{Budget, Event, SimError, Simulation};

/// A run at its start: the simulation (its horizon set) and, when the run follows them, the
/// scenario's probes and sections.
#[derive(Debug, Clone, Copy)]
pub struct Start {
    pub sim: Simulation,
    pub stations: Option<Stations>,
}

/// Why a run could not start: the simulation refused the plan, or the probes and sections
/// cannot be followed (more than the slots, a position not finite).
#[derive(Debug, Clone, PartialEq)]
pub enum StartError {
    Sim(SimError),
    Field(FieldError),
}

impl std::fmt::Display for StartError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StartError::Sim(e) => e.fmt(f),
            StartError::Field(e) => write!(f, "the probes and sections: {e}"),
        }
    }
}

impl std::error::Error for StartError {}

impl<E> From<StartError> for RunError<E> {
    fn from(e: StartError) -> Self {
        match e {
            StartError::Sim(e) => RunError::Sim(e),
            StartError::Field(e) => RunError::Field(e),
        }
    }
}

/// Builds the run of a plan and its field setup: the simulation of `plan` at its start (events
/// there to `on_event`), its horizon `horizon` (the last time it will be advanced to: the
/// integrator never steps past it), and with `follow` = [`Follow::Stations`] the probes and
/// sections of `field` followed from the start.
pub fn start(
    plan: &Plan,
    field: &FieldSetup,
    follow: Follow,
    horizon: f64,
    on_event: &mut dyn FnMut(&Event),
) -> Result<Start, StartError> {
    let mut sim = Simulation::new_with(plan.params, plan.options, on_event).map_err(StartError::Sim)?;
    sim.set_horizon(horizon);
    let stations = match follow {
        Follow::Pile => None,
        Follow::Stations => Some(stations(plan, field, &sim).map_err(StartError::Field)?),
    };
    Ok(Start { sim, stations })
}

impl Scenario {
    /// The run of this scenario: [`start`] with its plan and field setup.
    pub fn start(&self, follow: Follow, horizon: f64, on_event: &mut dyn FnMut(&Event)) -> Result<Start, StartError> {
        start(&self.plan(), &self.field, follow, horizon, on_event)
    }
}

/// The output times `k·dt` for `k = 0, 1, …` up to `t_end`, plus `t_end` itself when it is not on
/// the grid (computed as `k·dt`, never by accumulation).
pub fn output_times(t_end: f64, dt: f64) -> impl Iterator<Item = f64> {
    let n = (t_end / dt * (1.0 + 1e-12)).floor() as u64;
    let last_on_grid = n as f64 * dt;
    let extra = (t_end - last_on_grid) > 1e-9 * dt;
    (0..=n).map(move |k| (k as f64 * dt).min(t_end)).chain(extra.then_some(t_end))
}

/// What a run did.
#[derive(Debug, Clone)]
pub struct Summary {
    pub events: Vec<Event>,
    pub last: Record,
    pub sim: Simulation,
    pub rows: u64,
}

/// Runs `scenario`, calling `sink` with each output record and `on_event` with each event
/// (events come before the record of the output time that follows them), within the default
/// [`Budget`] for the whole run.
pub fn run<E>(
    scenario: &Scenario,
    sink: impl FnMut(&Record) -> Result<(), E>,
    on_event: impl FnMut(&Event),
) -> Result<Summary, RunError<E>> {
    run_within(scenario, Follow::Pile, &Budget::default(), sink, on_event)
}

/// Whether the records of a run carry the scenario's probes and sections.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Follow {
    /// The pile only (the CLI's `run`, Python's `simulate`: any number of probes in the file).
    Pile,
    /// Every record carries the values of the scenario's probes and sections (at most
    /// [`crate::field::stations::PROBES`] and [`crate::field::stations::SECTIONS`]), each
    /// probe's arrival located on the dense output: the node's states.
    Stations,
}

/// As [`run`], with `budget` bounding the integrator steps, the wall-clock time and cancellation
/// of the whole run (not of each output interval), and `follow` saying what the records carry.
pub fn run_within<E>(
    scenario: &Scenario,
    follow: Follow,
    budget: &Budget,
    sink: impl FnMut(&Record) -> Result<(), E>,
    on_event: impl FnMut(&Event),
) -> Result<Summary, RunError<E>> {
    let times = output_times(scenario.t_end, scenario.output_dt);
    run_over(scenario, times, scenario.t_end, follow, budget, sink, on_event)
}

/// What a run of a plan located at each probe and section of its field (arrival, passage,
/// peaks; first and last material, volume passed): the values of [`LOCATED`], the same the CLI's
/// `probe` reports.
#[derive(Debug, Clone)]
pub struct Findings {
    pub units: Units,
    /// In the order of the field's probes and sections.
    pub probes: Vec<PointHistory>,
    pub sections: Vec<SectionHistory>,
}

impl Findings {
    /// The located value `q` of the `k`-th probe (or section, by `q`'s kind), shown in SI
    /// (`physical`) or in the field's units; `None` when it does not occur in the run.
    pub fn value(&self, q: &Located, k: usize, physical: bool) -> Option<f64> {
        let v = match q.value {
            LocatedValue::Probe(f) => f(self.probes.get(k)?),
            LocatedValue::Section(f) => f(self.sections.get(k)?),
        };
        v.map(|v| q.measure.show(v, &self.units, physical))
    }
}

/// The run-out of a run at its end, `sim`: the front of the deposit, `(x_c + g) L_x` [m]
/// (`physical`) or in `L_x`, when the pile has stopped.
pub fn runout(sim: &Simulation, units: &Units, physical: bool) -> Option<f64> {
    let y = sim.state();
    let front = y[XC] + y[G];
    (sim.mode() == crate::simulation::Mode::Deposited).then(|| if physical { units.x_m(front) } else { front })
}

/// The run-out's name among the values of a run ([`runout`]): `runout_m`, or `runout` in `L_x`
/// (a dimensionless result), named as the located values are.
pub fn runout_name(physical: bool) -> String {
    if physical { format!("runout{}", crate::outputs::unit_suffix("m")) } else { "runout".into() }
}

/// A located value of one station of a field setup, by the name it has in every face.
#[derive(Debug, Clone, Copy)]
pub struct LocatedColumn {
    pub quantity: &'static Located,
    /// The station's position among the field's probes (or sections, by the quantity's kind).
    pub station: usize,
}

/// Every located value of the stations of `field`, with its name (`dam.arrival_time_s`, or
/// `dam.arrival_time` for a dimensionless scenario): each probe's, then each section's, in
/// the order of [`LOCATED`].
pub fn located_columns(field: &FieldSetup, physical: bool) -> Vec<(String, LocatedColumn)> {
    let mut out = Vec::new();
    for (k, p) in field.probes.iter().enumerate() {
        for q in LOCATED.iter().filter(|q| q.of_probe()) {
            out.push((crate::outputs::located_name(&p.name, q, physical), LocatedColumn { quantity: q, station: k }));
        }
    }
    for (k, c) in field.sections.iter().enumerate() {
        for q in LOCATED.iter().filter(|q| !q.of_probe()) {
            out.push((crate::outputs::located_name(&c.name, q, physical), LocatedColumn { quantity: q, station: k }));
        }
    }
    out
}

/// Why a run could not be located: the run failed, or it travels too far to scan.
#[derive(Debug, Clone, PartialEq)]
pub enum LocateError {
    Sim(SimError),
    Field(FieldError),
}

impl std::fmt::Display for LocateError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LocateError::Sim(e) => e.fmt(f),
            LocateError::Field(e) => write!(f, "locating the probes and sections: {e}"),
        }
    }
}

impl std::error::Error for LocateError {}

impl From<StartError> for LocateError {
    fn from(e: StartError) -> Self {
        match e {
            StartError::Sim(e) => LocateError::Sim(e),
            StartError::Field(e) => LocateError::Field(e),
        }
    }
}

/// Runs `sim`, the simulation of `plan` at its start ([`start`]), to the plan's end time within
/// `budget` and locates the values of every probe and section of `field` on its dense output
/// ([`Findings`]). Only the part of the run in which the pile can reach a station is kept and
/// scanned ([`Timeline::record_around`]); should the bound that decides it be found not to hold,
/// the run is made again from the start, kept whole and scanned whole (it is, step for step, the
/// run `sim` made). The simulation stays the caller's: a member of an ensemble runs where it was
/// made, with or without stations.
pub fn locate(plan: &Plan, field: &FieldSetup, budget: &Budget, sim: &mut Simulation) -> Result<Findings, LocateError> {
    let units = Units::new(plan.params.scales, plan.density);
    let xs: Vec<f64> =
        field.probes.iter().map(|p| p.x.x(&units)).chain(field.sections.iter().map(|c| c.x.x(&units))).collect();
    let around = Timeline::record_around(sim, plan.t_end, budget, &xs).map_err(LocateError::Sim)?;
    let whole;
    let scan = match Scan::around_only(&around, units.eps_xy(), &xs).map_err(LocateError::Field)? {
        Some(scan) => scan,
        None => {
            let mut again = start(plan, field, Follow::Pile, plan.t_end, &mut |_| {})?.sim;
            whole = Timeline::record(&mut again, plan.t_end, budget).map_err(LocateError::Sim)?;
            Scan::new(&whole, units.eps_xy()).map_err(LocateError::Field)?
        }
    };
    let mut work = Work::default();
    let at = |p: &crate::scenario::ProbeSpec| (p.x.x(&units), p.y.y(&units));
    let probes: Vec<PointHistory> = field
        .probes
        .iter()
        .map(|p| {
            let (x, y) = at(p);
            scan.analyse(x, y, &mut work)
        })
        .collect();
    // A section through a probe on the track's axis (a dam's line and its probe) has that
    // probe's crossings.
    let sections = field
        .sections
        .iter()
        .map(|c| {
            let xs = c.x.x(&units);
            match field.probes.iter().position(|p| at(p) == (xs, 0.0)) {
                Some(k) => SectionHistory::of_axis_point(&scan, xs, &probes[k]),
                None => SectionHistory::new(&scan, xs, &mut work),
            }
        })
        .collect();
    Ok(Findings { units, probes, sections })
}

/// The probes and sections of `field` followed from the state of `sim`, a run of `plan`.
pub fn stations(plan: &Plan, field: &FieldSetup, sim: &Simulation) -> Result<Stations, FieldError> {
    let units = Units::new(plan.params.scales, plan.density);
    let probes: Vec<(f64, f64)> = field.probes.iter().map(|p| (p.x.x(&units), p.y.y(&units))).collect();
    let sections: Vec<f64> = field.sections.iter().map(|c| c.x.x(&units)).collect();
    Stations::new(sim, &probes, &sections, plan.density)
}

/// As [`run_within`] at the given dimensionless `times` instead of the scenario's output grid:
/// one record per time, in order. Times must be finite and non-decreasing
/// ([`SimError::BadTime`] otherwise); the run ends at the last.
pub fn run_at<E>(
    scenario: &Scenario,
    times: &[f64],
    budget: &Budget,
    sink: impl FnMut(&Record) -> Result<(), E>,
    on_event: impl FnMut(&Event),
) -> Result<Summary, RunError<E>> {
    let horizon = times.last().copied().unwrap_or(0.0);
    run_over(scenario, times.iter().copied(), horizon, Follow::Pile, budget, sink, on_event)
}

fn run_over<E>(
    scenario: &Scenario,
    times: impl Iterator<Item = f64>,
    horizon: f64,
    follow: Follow,
    budget: &Budget,
    mut sink: impl FnMut(&Record) -> Result<(), E>,
    mut on_event: impl FnMut(&Event),
) -> Result<Summary, RunError<E>> {
    let mut events = Vec::new();
    let Start { mut sim, mut stations } = scenario.start(follow, horizon, &mut |e| {
        events.push(*e);
        on_event(e);
    })?;
    let record = |sim: &Simulation, stations: &Option<Stations>| match stations {
        Some(st) => Record::of(sim).with_stations(st),
        None => Record::of(sim),
    };
    let mut rows = 0;
    for t in times {
        let left = Budget { max_steps: budget.max_steps.saturating_sub(sim.stats().steps), ..*budget };
        let mut keep = |e: &Event| {
            events.push(*e);
            on_event(e);
        };
        let step = match &mut stations {
            Some(st) => st.advance(&mut sim, t, &mut keep, &left),
            None => sim.advance_to_within(t, &mut keep, &left).map_err(StepError::Sim),
        };
        step.map_err(|e| match e {
            StepError::Sim(e) => RunError::Sim(e.of_whole_run(budget)),
            StepError::Field(e) => RunError::Field(e),
        })?;
        sink(&record(&sim, &stations)).map_err(RunError::Sink)?;
        rows += 1;
    }
    Ok(Summary { events, last: record(&sim, &stations), sim, rows })
}

/// A run failed in the simulation or in the sink.
#[derive(Debug)]
pub enum RunError<E> {
    Sim(SimError),
    Sink(E),
    /// The probes and sections could not be followed.
    Field(FieldError),
}

impl<E: std::fmt::Display> std::fmt::Display for RunError<E> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RunError::Sim(e) => write!(f, "simulation failed: {e}"),
            RunError::Sink(e) => write!(f, "writing output failed: {e}"),
            RunError::Field(e) => write!(f, "following the probes and sections failed: {e}"),
        }
    }
}

impl<E: std::fmt::Debug + std::fmt::Display> std::error::Error for RunError<E> {}

#[cfg(test)]
mod tests {
    use super::*;
    use std::convert::Infallible;

    fn fig4() -> Scenario {
        Scenario::from_toml(
            "[dimensionless]\neps_x = 0.5\neps_xy = 1.0\nxi = 10.0\nzeta_deg = 40.0\nphi_deg = 35.0\n\
             delta_front_deg = 35.0\ndelta_rear_deg = 25.0\n[run]\nt_end = 3.0\noutput_dt = 0.25\n",
            "fig4",
        )
        .unwrap()
    }

    fn records(r: Result<Summary, RunError<Infallible>>, out: Vec<Record>) -> Result<(Vec<Record>, Summary), SimError> {
        match r {
            Ok(s) => Ok((out, s)),
            Err(RunError::Sim(e)) => Err(e),
            Err(RunError::Sink(never)) => match never {},
            Err(RunError::Field(e)) => panic!("no stations are followed here: {e}"),
        }
    }

    #[test]
    fn a_run_at_the_grid_times_is_the_run_on_the_grid() {
        let s = fig4();
        let (mut a, mut b) = (Vec::new(), Vec::new());
        let grid = run_within(
            &s,
            Follow::Pile,
            &Budget::default(),
            |r| {
                a.push(*r);
                Ok(())
            },
            |_| {},
        );
        let (a, grid) = records(grid, a).unwrap();
        let times: Vec<f64> = output_times(s.t_end, s.output_dt).collect();
        let at = run_at(
            &s,
            &times,
            &Budget::default(),
            |r| {
                b.push(*r);
                Ok(())
            },
            |_| {},
        );
        let (b, at) = records(at, b).unwrap();
        assert_eq!(a.len(), 13);
        assert_eq!((a.len() as u64, at.rows), (grid.rows, grid.rows));
        for (x, y) in a.iter().zip(&b) {
            assert_eq!((x.t, x.y), (y.t, y.y));
        }
        assert_eq!(grid.events, at.events);
    }

    #[test]
    fn a_run_at_times_out_of_order_says_so_and_stops_there() {
        let s = fig4();
        let mut out = Vec::new();
        let r = run_at(
            &s,
            &[0.0, 1.0, 0.5, 2.0],
            &Budget::default(),
            |r| {
                out.push(*r);
                Ok(())
            },
            |_| {},
        );
        match records(r, Vec::new()) {
            Err(SimError::BadTime { now, requested }) => assert_eq!((now, requested), (1.0, 0.5)),
            other => panic!("expected BadTime, got {:?}", other.map(|(_, s)| s.rows)),
        }
        assert_eq!(out.len(), 2);
        let r = run_at(&s, &[0.5, f64::NAN], &Budget::default(), |_| Ok(()), |_| {});
        assert!(matches!(records(r, Vec::new()), Err(SimError::BadTime { .. })));
    }

    #[test]
    fn output_grid_is_exact_and_ends_at_t_end() {
        let t: Vec<f64> = output_times(1.0, 0.1).collect();
        assert_eq!(t.len(), 11);
        assert_eq!(t[3], 3.0 * 0.1);
        assert_eq!(*t.last().unwrap(), 1.0);
        let t: Vec<f64> = output_times(1.05, 0.1).collect();
        assert_eq!(t.len(), 12);
        assert_eq!(*t.last().unwrap(), 1.05);
        let t: Vec<f64> = output_times(0.0, 0.1).collect();
        assert_eq!(t, vec![0.0]);
    }

    /// The faces' code outside their tests, each file up to its test module.
    fn face_sources() -> Vec<(String, String)> {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let mut out = Vec::new();
        let mut dirs: Vec<std::path::PathBuf> =
            ["src/bin/avalanche-simsol", "fmu/src", "node/src", "python/src"].iter().map(|d| root.join(d)).collect();
        while let Some(dir) = dirs.pop() {
            for entry in std::fs::read_dir(&dir).unwrap() {
                let path = entry.unwrap().path();
                if path.is_dir() {
                    dirs.push(path);
                } else if path.extension().is_some_and(|e| e == "rs") {
                    let text = std::fs::read_to_string(&path).unwrap();
                    let code = text.split("#[cfg(test)]\nmod tests").next().unwrap_or_default().to_string();
                    out.push((path.strip_prefix(root).unwrap().display().to_string(), code));
                }
            }
        }
        out
    }

    /// No face assembles a run itself: parameters, options and the simulation come from the one
    /// builder (Inputs::plan, runner::start); the FMU's Model Exchange view is made from the
    /// builder's plan.
    #[test]
    fn every_face_starts_its_runs_with_the_one_builder() {
        let assembly = [
            "Simulation::new(",
            "Simulation::new_with(",
            "Parameters::from_physical(",
            "Parameters::from_dimensionless(",
            "Options {",
            "Method::ALL[",
            "Method::ALL.get(",
            "Tolerances {",
        ];
        let sources = face_sources();
        assert!(sources.len() > 20, "the faces' sources are found");
        for (file, code) in sources {
            for a in assembly {
                // A pattern (`let Options { method, .. } = …`) reads one; it does not make one.
                let word = |i: usize| !code[..i].ends_with(|c: char| c.is_alphanumeric() || c == '_');
                let made = code.match_indices(a).any(|(i, _)| word(i) && !code[..i].ends_with("let "));
                assert!(!made, "{file} assembles a run itself (`{a}`): build it with runner::start");
            }
        }
    }

    #[test]
    fn located_values_are_named_by_station_and_stem_with_the_forms_unit_suffix() {
        let s =
            Scenario::from_file(&std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/physical_dam.toml"))
                .unwrap();
        let names: Vec<String> = located_columns(&s.field, true).into_iter().map(|(n, _)| n).collect();
        let want: Vec<String> = ["dam", "dam_east_60m"]
            .iter()
            .flat_map(|p| {
                [
                    "arrival_time_s",
                    "passage_end_s",
                    "peak_depth_m",
                    "peak_depth_time_s",
                    "peak_speed_m_per_s",
                    "peak_speed_time_s",
                    "peak_pressure_pa",
                    "peak_pressure_time_s",
                ]
                .map(|q| format!("{p}.{q}"))
            })
            .chain(["first_s", "last_s", "volume_passed_m3"].map(|q| format!("dam_line.{q}")))
            .collect();
        assert_eq!(names, want);
        let dimless: Vec<String> = located_columns(&s.field, false).into_iter().map(|(n, _)| n).collect();
        assert_eq!(dimless[0], "dam.arrival_time");
        assert_eq!(dimless.last().unwrap(), "dam_line.volume_passed");
    }

    /// The located values are the probe histories' and the stations' (an independent path:
    /// located step by step on the dense output): arrivals agree, peaks are the largest values
    /// sampled densely, and a probe never reached has none.
    #[test]
    fn located_values_agree_with_the_stations_and_dense_sampling() {
        let mut s =
            Scenario::from_file(&std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/physical_dam.toml"))
                .unwrap();
        s.field.probes.push(crate::scenario::ProbeSpec {
            name: "far".into(),
            x: crate::scenario::Length::Metres(1e6),
            y: crate::scenario::Length::Metres(0.0),
        });
        let begin = || start(&s.plan(), &s.field, Follow::Pile, s.t_end, &mut |_| {}).unwrap().sim;
        let mut sim = begin();
        let found = locate(&s.plan(), &s.field, &Budget::default(), &mut sim).unwrap();
        let timeline = Timeline::record(&mut begin(), s.t_end, &Budget::default()).unwrap();
        let arrival = LOCATED.iter().find(|q| q.stem == "arrival_time").unwrap();
        let peak = LOCATED.iter().find(|q| q.stem == "peak_pressure").unwrap();
        assert_eq!(found.value(arrival, 2, true), None, "never reached");
        assert_eq!(found.value(peak, 2, true), None);
        // The stations of the first two probes, followed to the end step by step.
        let probes = crate::scenario::FieldSetup { probes: s.field.probes[..2].to_vec(), ..s.field.clone() };
        let mut last = None;
        run_within(
            &Scenario { field: probes, ..s.clone() },
            Follow::Stations,
            &Budget::default(),
            |r| {
                last = Some(*r);
                Ok::<(), std::convert::Infallible>(())
            },
            |_| {},
        )
        .unwrap();
        let last = last.unwrap();
        let mut densest = [0.0f64; 2];
        for k in 0..=20_000 {
            let t = s.t_end * k as f64 / 20_000.0;
            let snap = timeline.snapshot(t);
            for (j, p) in s.field.probes[..2].iter().enumerate() {
                let v = crate::field::stations::ProbeValues::at(
                    &snap,
                    p.x.x(&found.units),
                    p.y.y(&found.units),
                    &found.units,
                );
                densest[j] = densest[j].max(v.pressure_pa);
            }
        }
        for (k, &sampled) in densest.iter().enumerate() {
            let a = found.value(arrival, k, true).unwrap();
            assert!((a - last.stations.probes[k].arrival_s).abs() <= 1e-9 * a, "probe {k}: {a} vs the stations'");
            let p = found.value(peak, k, true).unwrap();
            // The peak is at the arrival, between two samples 4 ms apart.
            assert!(p >= sampled && p <= sampled * (1.0 + 1e-4), "probe {k}: peak {p} vs sampled {sampled}");
        }
        let passed = LOCATED.iter().find(|q| q.stem == "volume_passed").unwrap();
        let v = found.value(passed, 0, true).unwrap();
        assert!((v - last.stations.sections[0].volume_m3).abs() <= 1e-9 * v, "{v} vs the station's");
        assert_eq!(*sim.state(), timeline.state(s.t_end), "the run located is the whole run");
        assert_eq!(runout(&sim, &found.units, true), None, "the dam scenario is still moving at its end");
    }
}
