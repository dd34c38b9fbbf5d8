//! What a person reads of a run: its modes, its events (switches, a stop, the rear moving
//! up-slope) and their counts, and its validity (the model's assumptions, the accuracy promise).

use super::Model;
use crate::conditioning::Conditioning;
use crate::model::{Axis, Deformation};
use serde::{Deserialize, Serialize};
use std::fmt;

/// The mode a user sees.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Mode {
    /// Released but not moving: the slope is too gentle to start it (tan ζ ≤ tan δ̄).
    Rest,
    /// Moving and extending down-slope (active pressure).
    Extend,
    /// Moving and contracting down-slope (passive pressure).
    Contract,
    /// Moving, rigid down-slope (g' held at 0).
    Stick,
    /// Stopped after moving; static friction holds it.
    Deposited,
}

impl Mode {
    pub const ALL: [Mode; 5] = [Mode::Rest, Mode::Extend, Mode::Contract, Mode::Stick, Mode::Deposited];
    pub fn name(self) -> &'static str {
        match self {
            Mode::Rest => "rest",
            Mode::Extend => "extend",
            Mode::Contract => "contract",
            Mode::Stick => "stick",
            Mode::Deposited => "deposited",
        }
    }
    /// 1-based code (the FMU's Enumeration value).
    pub fn code(self) -> i32 {
        Mode::ALL.iter().position(|m| *m == self).unwrap_or(0) as i32 + 1
    }
    /// The modes a user sees, down-slope and cross-slope: the axes' while a spreading pile
    /// moves; stick for the rigid pile while it moves; rest or deposited otherwise.
    pub fn of(motion: Motion, deform: Deformation, model: Model) -> (Mode, Mode) {
        match (motion, model) {
            (Motion::Rest, _) => (Mode::Rest, Mode::Rest),
            (Motion::Deposited, _) => (Mode::Deposited, Mode::Deposited),
            (Motion::Moving, Model::Rigid) => (Mode::Stick, Mode::Stick),
            (Motion::Moving, Model::Spreading) => (Mode::from_axis(deform.x), Mode::from_axis(deform.y)),
        }
    }

    /// The mode of a moving axis.
    pub fn from_axis(a: Axis) -> Mode {
        match a {
            Axis::Extend => Mode::Extend,
            Axis::Contract => Mode::Contract,
            Axis::Stick => Mode::Stick,
        }
    }
}

/// Whether the pile moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Motion {
    Rest,
    Moving,
    Deposited,
}

/// What happened at an event.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum EventKind {
    /// The pile started from rest (series start).
    Start,
    /// The early-time series handed over to the integrator.
    Handover,
    /// The down-slope deformation mode changed.
    XSwitch { from: Axis, to: Axis },
    /// The cross-slope deformation mode changed.
    YSwitch { from: Axis, to: Axis },
    /// The pile stopped and was deposited.
    Deposit,
    /// The rear of the pile began to move up-slope (validity lost, docs/model.md §7).
    RearUpslope,
}

impl EventKind {
    /// The event's name as every output writes it: `start`, `handover`, `x_switch`, `y_switch`,
    /// `deposit`, `rear_upslope`.
    pub fn name(self) -> &'static str {
        match self {
            EventKind::Start => "start",
            EventKind::Handover => "handover",
            EventKind::XSwitch { .. } => "x_switch",
            EventKind::YSwitch { .. } => "y_switch",
            EventKind::Deposit => "deposit",
            EventKind::RearUpslope => "rear_upslope",
        }
    }

    /// The modes a switch goes from and to; None for the other events.
    pub fn modes(self) -> Option<(Axis, Axis)> {
        match self {
            EventKind::XSwitch { from, to } | EventKind::YSwitch { from, to } => Some((from, to)),
            _ => None,
        }
    }

    /// The event's detail as the event files and Python write it: `"{from}->{to}"` for a switch
    /// (`compression->expansion`), empty for the other events.
    pub fn detail(self) -> String {
        self.modes().map_or_else(String::new, |(from, to)| format!("{}->{}", from.name(), to.name()))
    }
}

/// One event with its (dimensionless) time.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Event {
    pub t: f64,
    pub kind: EventKind,
}

impl fmt::Display for Event {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.describe(&super::clock::Clock::DIMENSIONLESS))
    }
}

/// Event counters.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct EventCounts {
    pub x_switches: u64,
    pub y_switches: u64,
    pub deposits: u64,
    pub starts: u64,
}

impl EventCounts {
    /// Counts an event.
    pub fn count(&mut self, e: &Event) {
        match e.kind {
            EventKind::XSwitch { .. } => self.x_switches += 1,
            EventKind::YSwitch { .. } => self.y_switches += 1,
            EventKind::Deposit => self.deposits += 1,
            EventKind::Start => self.starts += 1,
            EventKind::Handover | EventKind::RearUpslope => {}
        }
    }

    pub fn total(&self) -> u64 {
        self.x_switches + self.y_switches + self.deposits + self.starts
    }

    /// Counts `e` and passes it on: how the simulation and the continuous view report an event.
    pub fn report(&mut self, e: Event, on_event: &mut dyn FnMut(&Event)) {
        self.count(&e);
        on_event(&e);
    }

    /// Reports the switches from the modes `old` to `new` at `t`: down-slope first.
    pub fn report_switches(&mut self, t: f64, old: Deformation, new: Deformation, on_event: &mut dyn FnMut(&Event)) {
        if old.x != new.x {
            self.report(Event { t, kind: EventKind::XSwitch { from: old.x, to: new.x } }, on_event);
        }
        if old.y != new.y {
            self.report(Event { t, kind: EventKind::YSwitch { from: old.y, to: new.y } }, on_event);
        }
    }
}

/// Validity diagnostics (docs/model.md §7): reported, never refused.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Validity {
    /// Condition (5.1)/(5.2) at the start: ε_x ≤ (tan ζ − tan δ̄)/(2 k_x,act).
    pub initial_condition: bool,
    /// The right-hand side of (5.2), for reference.
    pub eps_x_limit: f64,
    /// ε_xy ≤ 1.
    pub aspect: bool,
    /// First time the rear moved up-slope (u_c − g' < 0), if ever.
    pub rear_upslope_since: Option<f64>,
    /// Whether the rear moves up-slope now.
    pub rear_upslope_now: bool,
    /// How much the run's switches amplify errors of the state: where the accuracy promise holds.
    pub conditioning: Conditioning,
}

impl Validity {
    /// The rear began to move up-slope at `t`: its event, the first time only.
    pub fn rear_upslope_at(&mut self, t: f64) -> Option<Event> {
        if self.rear_upslope_since.is_some() {
            return None;
        }
        self.rear_upslope_since = Some(t);
        Some(Event { t, kind: EventKind::RearUpslope })
    }

    /// Reports that the rear began to move up-slope at `t`, the first time only.
    pub fn report_rear(&mut self, t: f64, on_event: &mut dyn FnMut(&Event)) {
        if let Some(e) = self.rear_upslope_at(t) {
            on_event(&e);
        }
    }

    /// Everything holds now.
    pub fn valid(&self) -> bool {
        self.aspect && !self.rear_upslope_now
    }

    /// Human-readable warnings (times dimensionless; [`Validity::warnings_in`] shows them in
    /// seconds).
    pub fn warnings(&self) -> Vec<String> {
        self.warnings_in(&super::clock::Clock::DIMENSIONLESS)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn modes_have_distinct_names_and_one_based_codes_in_order() {
        for (i, m) in Mode::ALL.into_iter().enumerate() {
            assert_eq!(m.code(), i as i32 + 1);
            assert_eq!(Mode::ALL.iter().filter(|n| n.name() == m.name()).count(), 1, "{}", m.name());
        }
    }

    #[test]
    fn a_moving_spreading_pile_shows_its_axes_a_rigid_one_sticks_and_a_still_one_rests() {
        let d = Deformation { x: Axis::Contract, y: Axis::Extend };
        assert_eq!(Mode::of(Motion::Moving, d, Model::Spreading), (Mode::Contract, Mode::Extend));
        assert_eq!(Mode::of(Motion::Moving, d, Model::Rigid), (Mode::Stick, Mode::Stick));
        for model in [Model::Spreading, Model::Rigid] {
            assert_eq!(Mode::of(Motion::Rest, d, model), (Mode::Rest, Mode::Rest));
            assert_eq!(Mode::of(Motion::Deposited, d, model), (Mode::Deposited, Mode::Deposited));
        }
    }

    #[test]
    fn events_are_counted_by_kind_and_the_rear_is_reported_once() {
        let mut c = EventCounts::default();
        let switch = EventKind::XSwitch { from: Axis::Extend, to: Axis::Stick };
        for kind in [EventKind::Start, switch, switch, EventKind::Handover, EventKind::Deposit, EventKind::RearUpslope]
        {
            c.count(&Event { t: 1.0, kind });
        }
        assert_eq!((c.starts, c.x_switches, c.y_switches, c.deposits, c.total()), (1, 2, 0, 1, 4));
        let mut v = Validity {
            initial_condition: true,
            eps_x_limit: 1.0,
            aspect: true,
            rear_upslope_since: None,
            rear_upslope_now: false,
            conditioning: Conditioning::default(),
        };
        assert_eq!(v.rear_upslope_at(2.5), Some(Event { t: 2.5, kind: EventKind::RearUpslope }));
        assert_eq!(v.rear_upslope_at(3.0), None);
        assert_eq!(v.rear_upslope_since, Some(2.5));
    }
}
