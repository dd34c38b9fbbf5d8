//! THE run builder, [`start`]: a scenario's plan and field setup made into a simulation at its
//! start with the probes and sections it follows; the CLI, the FMU, the Zenoh node and Python
//! all start their runs here, and no face assembles parameters or options itself. Then the
//! output loop: a run from start to end, handing one output record per output time to a sink
//! (the CLI, the node, Python's `simulate` and the tests share it).

use crate::field::stations::{Stations, StepError};
use crate::field::{FieldError, Units};
use crate::outputs::Record;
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
}
