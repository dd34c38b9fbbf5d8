//! How a dimensionless time is shown to a person: in seconds for a physical scenario (the time
//! scale `T = sqrt(L_x/g)` applied), as the number itself for a dimensionless one. The messages
//! that name a time (events, validity warnings, the bounds a run stops at) are written here once
//! and shown with either clock.

use crate::simulation::{Event, EventKind, Limit, SimError, Validity};
use crate::solver::SolverError;

impl SolverError {
    /// The (dimensionless) time the integrator failed at.
    pub fn time(&self) -> Option<f64> {
        match *self {
            SolverError::StepSizeTooSmall { t, .. }
            | SolverError::NonFinite { t }
            | SolverError::OutOfDomain { t, .. }
            | SolverError::SingularMatrix { t }
            | SolverError::Unstable { t, .. }
            | SolverError::Inaccurate { t, .. } => Some(t),
        }
    }
}

/// The unit times are shown in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clock {
    /// Seconds per dimensionless time unit; `None`: times are shown dimensionless.
    seconds_per_unit: Option<f64>,
}

impl Clock {
    /// Times as they are (a dimensionless scenario).
    pub const DIMENSIONLESS: Clock = Clock { seconds_per_unit: None };

    /// Times in seconds, `T` seconds per dimensionless unit (a physical scenario).
    pub fn seconds(time_scale: f64) -> Clock {
        Clock { seconds_per_unit: Some(time_scale) }
    }

    /// Whether times are shown in seconds.
    pub fn physical(&self) -> bool {
        self.seconds_per_unit.is_some()
    }

    /// `t` with `decimals` decimals, and its unit: `4.500000 s`, or `1.409441`.
    pub fn show_with(&self, t: f64, decimals: usize) -> String {
        match self.seconds_per_unit {
            Some(ts) => format!("{:.decimals$} s", t * ts),
            None => format!("{t:.decimals$}"),
        }
    }

    /// `t` with six decimals and its unit.
    pub fn show(&self, t: f64) -> String {
        self.show_with(t, 6)
    }
}

impl EventKind {
    /// What happened, in words: `down-slope extend -> stick`.
    pub fn what(self) -> String {
        match self {
            EventKind::Start => "start from rest".into(),
            EventKind::Handover => "early-time series handed over to the integrator".into(),
            EventKind::XSwitch { from, to } => format!("down-slope {} -> {}", from.name(), to.name()),
            EventKind::YSwitch { from, to } => format!("cross-slope {} -> {}", from.name(), to.name()),
            EventKind::Deposit => "stopped, deposited".into(),
            EventKind::RearUpslope => "rear moves up-slope (similarity assumption u >= 0 broken)".into(),
        }
    }
}

impl Event {
    /// `t = …: what happened`, the time shown by `clock` (to the nanosecond in seconds, to
    /// 1e-12 dimensionless).
    pub fn describe(&self, clock: &Clock) -> String {
        let decimals = if clock.physical() { 9 } else { 12 };
        format!("t = {}: {}", clock.show_with(self.t, decimals), self.kind.what())
    }
}

impl Validity {
    /// The warnings, times shown by `clock`.
    pub fn warnings_in(&self, clock: &Clock) -> Vec<String> {
        let mut w = Vec::new();
        if !self.initial_condition {
            w.push(format!(
                "condition (5.2) fails: eps_x exceeds (tan zeta - tan delta)/(2 k_x,act) = {:.4}; the rear may move up-slope at the start",
                self.eps_x_limit
            ));
        }
        if !self.aspect {
            w.push("eps_xy > 1: the model assumes L_y <= L_x".into());
        }
        if let Some(t) = self.rear_upslope_since {
            w.push(format!(
                "the rear moved up-slope (u_c - g' < 0) from t = {}: the similarity solution assumes u >= 0",
                clock.show(t)
            ));
        }
        w.extend(self.conditioning.warning(&|t| clock.show(t)));
        w
    }
}

impl SimError {
    /// The message, times shown by `clock`. An error of the integrator names its time
    /// dimensionless and, for a physical scenario, adds it in seconds.
    pub fn describe(&self, clock: &Clock) -> String {
        match self {
            SimError::Parameter(e) => e.to_string(),
            SimError::Solver(e) => match (clock.physical(), e.time()) {
                (true, Some(t)) => format!("{e} [t = {}]", clock.show(t)),
                _ => e.to_string(),
            },
            SimError::Stalled { error, why } => match (clock.physical(), error.time()) {
                (true, Some(t)) => format!("{error}: {why} [t = {}]", clock.show(t)),
                _ => format!("{error}: {why}"),
            },
            SimError::WorkLimit { limit: Limit::Steps(n), t } => format!(
                "stopped after {n} integrator steps at t = {} without reaching the requested time: the run needs \
                 more work than its step limit allows (raise max_steps, or shorten t_end)",
                clock.show(*t)
            ),
            SimError::WorkLimit { limit: Limit::Deadline, t } => format!(
                "stopped at t = {}: the wall-clock time limit was reached before the requested time (raise the \
                 time limit, or shorten t_end)",
                clock.show(*t)
            ),
            SimError::Cancelled { t } => format!("cancelled at t = {}", clock.show(*t)),
            SimError::BadTime { now, requested } => match clock.seconds_per_unit {
                Some(ts) => format!(
                    "cannot advance to t = {} s: the simulation is at t = {} s and only moves forward to finite times",
                    requested * ts,
                    now * ts
                ),
                None => format!(
                    "cannot advance to t = {requested}: the simulation is at t = {now} and only moves forward to finite times"
                ),
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Axis;

    #[test]
    fn a_physical_clock_shows_seconds_and_a_dimensionless_one_the_number() {
        let s = Clock::seconds(2.0);
        let e = Event { t: 1.5, kind: EventKind::XSwitch { from: Axis::Extend, to: Axis::Stick } };
        assert_eq!(e.describe(&s), "t = 3.000000000 s: down-slope extend -> stick");
        assert_eq!(e.describe(&Clock::DIMENSIONLESS), "t = 1.500000000000: down-slope extend -> stick");
        assert_eq!(e.to_string(), e.describe(&Clock::DIMENSIONLESS));
        let w = SimError::WorkLimit { limit: Limit::Steps(10), t: 1.409441 };
        assert!(w.describe(&s).starts_with("stopped after 10 integrator steps at t = 2.818882 s without"));
        assert_eq!(w.to_string(), w.describe(&Clock::DIMENSIONLESS));
        assert!(w.to_string().contains("at t = 1.409441 without"));
        let b = SimError::BadTime { now: 1.0, requested: 0.5 };
        assert!(b.describe(&s).starts_with("cannot advance to t = 1 s: the simulation is at t = 2 s"));
        let v = Validity {
            initial_condition: true,
            eps_x_limit: 0.1,
            aspect: true,
            rear_upslope_since: Some(0.25),
            rear_upslope_now: false,
            conditioning: Default::default(),
        };
        assert_eq!(
            v.warnings_in(&s),
            ["the rear moved up-slope (u_c - g' < 0) from t = 0.500000 s: the similarity solution assumes u >= 0"]
        );
        assert_eq!(v.warnings(), v.warnings_in(&Clock::DIMENSIONLESS));
    }
}
