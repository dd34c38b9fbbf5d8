//! Runs a scenario from start to end, handing one output record per output time to a sink.
//! The CLI, the Zenoh node and the tests share this loop.

use crate::outputs::Record;
use crate::scenario::Scenario;
use crate::simulation::{Budget, Event, SimError, Simulation};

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
    run_within(scenario, &Budget::default(), sink, on_event)
}

/// As [`run`], with `budget` bounding the integrator steps, the wall-clock time and cancellation
/// of the whole run (not of each output interval).
pub fn run_within<E>(
    scenario: &Scenario,
    budget: &Budget,
    mut sink: impl FnMut(&Record) -> Result<(), E>,
    mut on_event: impl FnMut(&Event),
) -> Result<Summary, RunError<E>> {
    let mut events = Vec::new();
    let mut sim = Simulation::new_with(scenario.params, scenario.options, &mut |e| {
        events.push(*e);
        on_event(e);
    })
    .map_err(RunError::Sim)?;
    sim.set_horizon(scenario.t_end);
    let mut rows = 0;
    for t in output_times(scenario.t_end, scenario.output_dt) {
        let left = Budget { max_steps: budget.max_steps.saturating_sub(sim.stats().steps), ..*budget };
        sim.advance_to_within(
            t,
            &mut |e| {
                events.push(*e);
                on_event(e);
            },
            &left,
        )
        .map_err(|e| RunError::Sim(e.of_whole_run(budget)))?;
        sink(&Record::of(&sim)).map_err(RunError::Sink)?;
        rows += 1;
    }
    Ok(Summary { events, last: Record::of(&sim), sim, rows })
}

/// A run failed in the simulation or in the sink.
#[derive(Debug)]
pub enum RunError<E> {
    Sim(SimError),
    Sink(E),
}

impl<E: std::fmt::Display> std::fmt::Display for RunError<E> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RunError::Sim(e) => write!(f, "simulation failed: {e}"),
            RunError::Sink(e) => write!(f, "writing output failed: {e}"),
        }
    }
}

impl<E: std::fmt::Debug + std::fmt::Display> std::error::Error for RunError<E> {}

#[cfg(test)]
mod tests {
    use super::output_times;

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
