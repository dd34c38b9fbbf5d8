//! The continuous-time view of the model, for an importer whose own integrator advances the six
//! states (a Model Exchange FMU, an ODE solver in Python): the states and their time
//! derivatives, the event indicators, what happens at an event (the switches of docs/model.md §6,
//! the deposit, a start from rest, an input changed), and the start from rest itself. It knows no
//! FMI type; times and rates are dimensionless.
//!
//! **The start from rest.** At u_c = 0 the term C f'/u_c is 0/0, and just after it the
//! f'-equation is stiff with rate C/u_c. While the early-time series of docs/model.md §5 runs, the
//! derivatives are the series' own, a function of time alone (exact, and neither singular nor
//! stiff), and the series' hand-over time is a time event at which the states are set to the
//! series there. Whatever the importer's integrator made of the series before, it goes on from the
//! series' value at the hand-over, exactly as the simulation does. An importer that steps past the
//! time event gets the right-hand side at its own state from the hand-over time on.
//!
//! **Events.** The indicators are the switching functions of [`crate::model::switching`], which
//! fall through 0 when their switch fires, and the rear's speed u_c − g' (docs/model.md §7, for the
//! `valid` output). [`Continuous::update`] applies, at the importer's state, every switch whose
//! function is ≤ 0 there: each at most once per event, so a rate set to 0 that turns back (the
//! same mode again) does not fire twice. During the early-time series the indicators are idle: a
//! switch located on the release's series ends it, as in the simulation, and is applied at its
//! time event. (A restart from rest or a deposit hands over at its tolerances' time: the core's
//! location of a switch on a series is private to the simulation.)

use crate::model::switching::{self, After, Switch};
use crate::model::{
    Coefficients, Deformation, F, FD, G, GD, Jacobian, ORDERS, Parameters, Series, State, Tunables, UC, XC, jacobian,
    rhs, semi_axes_positive,
};
use crate::simulation::{
    Event, EventCounts, EventKind, Mode, Model, Motion, Options, SimError, Simulation, Validity, check_settings,
    series_end, series_of_start,
};
use serde::{Deserialize, Serialize};

/// One continuous state: its position in [`State`] and the output of the output table
/// (`avalanche_simsol::outputs::OUTPUTS`) that shows it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StateSpec {
    pub index: usize,
    pub output: &'static str,
    /// What its time derivative is.
    pub derivative: &'static str,
}

/// The six continuous states, in the order of [`State`].
pub const STATES: [StateSpec; 6] = [
    StateSpec { index: XC, output: "x_c_dimless", derivative: "rate of the dimensionless centre position" },
    StateSpec { index: UC, output: "u_c_dimless", derivative: "rate of the dimensionless centre speed" },
    StateSpec { index: G, output: "g", derivative: "rate of g" },
    StateSpec { index: GD, output: "g_dot", derivative: "rate of g_dot" },
    StateSpec { index: F, output: "f", derivative: "rate of f" },
    StateSpec { index: FD, output: "f_dot", derivative: "rate of f_dot" },
];

/// One event indicator.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct IndicatorSpec {
    pub name: &'static str,
    pub description: &'static str,
}

/// The event indicators, in the order of [`Continuous::indicators`].
pub const INDICATORS: [IndicatorSpec; 4] = [
    IndicatorSpec {
        name: "indicator_x",
        description: "down-slope switch: g_dot (extend), -g_dot (contract), min(-a, p) (stick); 1 when not watched",
    },
    IndicatorSpec {
        name: "indicator_y",
        description: "cross-slope switch: f_dot (extend), -f_dot (contract), min(-a, p) (stick); 1 when not watched",
    },
    IndicatorSpec {
        name: "indicator_motion",
        description: "moving: u_c - 1e-9 where static friction can hold the pile (the stop), else 1; \
                      at rest or deposited: -(A - C), the start",
    },
    IndicatorSpec {
        name: "indicator_rear",
        description: "moving: the rear's speed u_c - g_dot (docs/model.md section 7); else 1",
    },
];

/// The value of an indicator whose switch cannot fire: positive, finite.
const IDLE: f64 = 1.0;

/// How near (relative) the importer's time must come to the hand-over time for the time event.
const TIME_EVENT_SLACK: f64 = 1e-12;

/// The early-time series of a start from rest at `t0`, handed over at `t0 + t_handover`: at its
/// hand-over for the tolerances, or earlier, at a switch located on the series (`ends_in_switch`),
/// which is applied there.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
struct Start {
    series: Series,
    t0: f64,
    t_handover: f64,
    ends_in_switch: bool,
}

/// How the derivatives are formed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[expect(clippy::large_enum_variant, reason = "plain Copy data: the series is held inline, not boxed")]
enum Regime {
    /// At rest or deposited: nothing moves.
    Still,
    /// The early-time series runs.
    Series(Start),
    /// Moving: the right-hand side at the importer's state.
    Moving,
}

/// The model as an importer's integrator sees it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Continuous {
    params: Parameters,
    coef: Coefficients,
    opts: Options,
    t: f64,
    y: State,
    motion: Motion,
    deform: Deformation,
    phase: Regime,
    /// The slope, friction and drag at the last event: when they differ at the next one, the
    /// modes are decided afresh there.
    event_tunables: Tunables,
    counts: EventCounts,
    validity: Validity,
}

/// The time derivatives of a moving pile at `y` in mode `m`: the right-hand side, or, at the
/// instant of a start from rest (u_c = f' = 0, where C f'/u_c is 0/0), its limit: the first
/// coefficients of the series that starts there (of the lowest order: only they are read).
fn moving_rates(c: &Coefficients, m: Deformation, y: &State) -> State {
    if y[UC] == 0.0
        && y[FD] == 0.0
        && let Some(s) = Series::new(c, y[XC], y[G], y[F], ORDERS[0])
    {
        return State::from_fn(|i, _| s.coefficient(1, i));
    }
    rhs(c, m, y)
}

/// The start's indicator: its switching function, positive where that is exactly 0 (a pile at
/// the threshold stays at rest, [`switching::starts`]).
fn start_indicator(c: &Coefficients) -> f64 {
    let v = switching::start_value(c);
    if v == 0.0 { f64::MIN_POSITIVE } else { v }
}

impl Continuous {
    /// The run from release (t = 0) at dimensionless time `t_start` ≥ 0: the state the simulation
    /// reaches there, and from then on the importer's. Reports the events on the way.
    pub fn new_with(
        params: Parameters,
        opts: Options,
        t_start: f64,
        on_event: &mut dyn FnMut(&Event),
    ) -> Result<Self, SimError> {
        let opts = Options { model: crate::simulation::Model::Spreading, ..opts };
        let mut sim = Simulation::new_with(params, opts, on_event)?;
        sim.advance_to_with(t_start, on_event)?;
        let mut c = Self::from_simulation(&sim);
        if let Some((series, t0, t_handover, ends_in_switch)) = sim.series() {
            // The simulation's series: the release's from rest (or a hair before the start for a
            // pile released barely moving), ending where the simulation's does, earlier than its
            // tolerances' hand-over when a switch falls on it.
            c.phase = Regime::Series(Start { series, t0, t_handover, ends_in_switch });
            c.series_rear(&series, t0.max(0.0), on_event);
        }
        Ok(c)
    }

    /// The continuous view of a simulation at its time. A simulation in an early-time series
    /// shows the right-hand side at its state (the series' start is its own).
    pub fn from_simulation(sim: &Simulation) -> Self {
        let motion = match sim.mode() {
            Mode::Rest => Motion::Rest,
            Mode::Deposited => Motion::Deposited,
            _ => Motion::Moving,
        };
        Continuous {
            params: *sim.params(),
            coef: *sim.coefficients(),
            opts: *sim.options(),
            t: sim.t(),
            y: *sim.state(),
            motion,
            deform: sim.deformation(),
            phase: if motion == Motion::Moving { Regime::Moving } else { Regime::Still },
            event_tunables: sim.params().tunables,
            counts: *sim.event_counts(),
            validity: *sim.validity(),
        }
    }

    pub fn t(&self) -> f64 {
        self.t
    }
    pub fn state(&self) -> &State {
        &self.y
    }
    pub fn params(&self) -> &Parameters {
        &self.params
    }
    pub fn options(&self) -> &Options {
        &self.opts
    }
    pub fn coefficients(&self) -> &Coefficients {
        &self.coef
    }
    pub fn validity(&self) -> &Validity {
        &self.validity
    }
    pub fn event_counts(&self) -> &EventCounts {
        &self.counts
    }

    /// The importer's time.
    pub fn set_time(&mut self, t: f64) {
        self.t = t;
    }

    /// The importer's states. The semi-axes g and f are positive by definition (the invariant
    /// every integrator of the core keeps): a state with one at or below 0 is refused, and the
    /// view keeps the one it had (the importer's step went too far: a shorter one does not).
    pub fn set_state(&mut self, y: State) -> Result<(), String> {
        if !semi_axes_positive(&y) {
            return Err(format!(
                "the semi-axes g = {} and f = {} must be > 0 (they are by definition): the integrator's step went \
                 past where the pile turns; take a shorter step",
                y[G], y[F]
            ));
        }
        self.y = y;
        Ok(())
    }

    /// The mode a user sees (down-slope while moving).
    pub fn mode(&self) -> Mode {
        Mode::of(self.motion, self.deform, Model::Spreading).0
    }

    /// The cross-slope mode while moving.
    pub fn mode_y(&self) -> Mode {
        Mode::of(self.motion, self.deform, Model::Spreading).1
    }

    /// The time derivatives of the states (dimensionless).
    pub fn derivatives(&self) -> State {
        match self.phase {
            Regime::Still => State::zeros(),
            Regime::Series(s) if self.t - s.t0 < s.t_handover => s.series.rate(self.t - s.t0),
            Regime::Series(_) | Regime::Moving => moving_rates(&self.coef, self.deform, &self.y),
        }
    }

    /// The Jacobian of [`Continuous::derivatives`] with respect to the state (dimensionless), in
    /// the regime now: zero at rest, deposited and while the early-time series runs (its rates
    /// are a function of time alone), else the analytic Jacobian of the right-hand side in the
    /// current deformation mode.
    pub fn jacobian(&self) -> Jacobian {
        match self.phase {
            Regime::Still => Jacobian::zeros(),
            Regime::Series(s) if self.t - s.t0 < s.t_handover => Jacobian::zeros(),
            Regime::Series(_) | Regime::Moving => jacobian(&self.coef, self.deform, &self.y),
        }
    }

    /// The event indicators of [`INDICATORS`].
    pub fn indicators(&self) -> [f64; 4] {
        match self.phase {
            Regime::Still => [IDLE, IDLE, start_indicator(&self.coef), IDLE],
            Regime::Series(_) => [IDLE; 4],
            Regime::Moving => {
                let [x, y, stop] = switching::indicators(&self.coef, self.deform, &self.y);
                [x, y, if stop.is_finite() { stop } else { IDLE }, switching::rear_speed(&self.y)]
            }
        }
    }

    /// The time of the next time event: the series' hand-over, while it runs.
    pub fn next_time_event(&self) -> Option<f64> {
        match self.phase {
            Regime::Series(s) => Some(s.t0 + s.t_handover),
            _ => None,
        }
    }

    /// Changes the slope, bed friction or drag from now on: the derivatives of a moving pile
    /// change at once; the modes are decided afresh at the next event (the indicators show when
    /// one is due). An early-time series keeps the coefficients of its start until its hand-over
    /// or the next event, where it ends at its state then, or, at the very instant of its start,
    /// starts again with the new coefficients (or not at all).
    pub fn set_tunables_with(&mut self, tunables: Tunables) -> Result<(), SimError> {
        tunables.validate(self.params.phi)?;
        if tunables != self.params.tunables {
            self.params.tunables = tunables;
            self.coef = Coefficients::new(&self.params);
        }
        Ok(())
    }

    /// Event Mode at the importer's time and state: the series' hand-over at its time event,
    /// a start from rest, every switch whose function is ≤ 0, the modes of axes at rate 0 decided
    /// afresh when an input differs from the last event's, the rear's direction. Returns whether
    /// the states changed.
    pub fn update(&mut self, on_event: &mut dyn FnMut(&Event)) -> bool {
        let before = self.y;
        let inputs_changed = self.params.tunables != self.event_tunables;
        if let Regime::Series(s) = self.phase {
            let t_end = s.t0 + s.t_handover;
            if self.t >= t_end - TIME_EVENT_SLACK * t_end.abs() {
                if self.t <= t_end + TIME_EVENT_SLACK * t_end.abs() {
                    self.y = s.series.eval(s.t_handover);
                }
                self.phase = Regime::Moving;
                self.counts.report(Event { t: t_end, kind: EventKind::Handover }, on_event);
                if s.ends_in_switch {
                    self.apply_located_switch(on_event);
                }
            } else if inputs_changed && self.t > s.t0 {
                // The series belongs to the old coefficients: it ends at its state now.
                self.y = s.series.eval(self.t - s.t0);
                self.phase = Regime::Moving;
            } else if inputs_changed {
                // At the very instant of the start: it starts again with the new coefficients.
                self.motion = Motion::Rest;
                self.phase = Regime::Still;
            }
        }
        match self.phase {
            Regime::Still => {
                if switching::starts(&self.coef) {
                    self.start(on_event);
                }
            }
            Regime::Series(_) => {}
            Regime::Moving => {
                self.apply_switches(on_event);
                if self.motion == Motion::Moving && inputs_changed && self.y[UC] > 0.0 {
                    let old = self.deform;
                    self.deform = switching::modes(&self.coef, &self.y);
                    self.counts.report_switches(self.t, old, self.deform, on_event);
                }
            }
        }
        self.event_tunables = self.params.tunables;
        self.track_rear(on_event);
        self.y != before
    }

    /// Applies every switch whose function is ≤ 0 at the state, once each: the stop first (it
    /// sets every rate to 0), then the down-slope and the cross-slope axes.
    fn apply_switches(&mut self, on_event: &mut dyn FnMut(&Event)) {
        if switching::armed(&self.coef, Switch::Stop)
            && switching::value(&self.coef, self.deform, Switch::Stop, &self.y) <= 0.0
        {
            switching::apply(&self.coef, self.deform, Switch::Stop, &mut self.y);
            self.motion = Motion::Deposited;
            self.phase = Regime::Still;
            self.counts.report(Event { t: self.t, kind: EventKind::Deposit }, on_event);
            return;
        }
        for sw in [Switch::X, Switch::Y] {
            if switching::value(&self.coef, self.deform, sw, &self.y) <= 0.0 {
                let old = self.deform;
                if let After::Moving(to) = switching::apply(&self.coef, old, sw, &mut self.y) {
                    self.deform = to;
                    self.counts.report_switches(self.t, old, self.deform, on_event);
                }
            }
        }
    }

    /// Applies the switch located at the end of a series, whose function is at its root there (on
    /// either side of 0 by rounding): the armed one nearest to 0.
    fn apply_located_switch(&mut self, on_event: &mut dyn FnMut(&Event)) {
        let (c, m, y) = (self.coef, self.deform, self.y);
        let nearest = Switch::ALL
            .into_iter()
            .filter(|&sw| switching::armed(&c, sw))
            .min_by(|&a, &b| switching::value(&c, m, a, &y).abs().total_cmp(&switching::value(&c, m, b, &y).abs()));
        let Some(sw) = nearest else { return };
        match switching::apply(&c, m, sw, &mut self.y) {
            After::Deposit => {
                self.motion = Motion::Deposited;
                self.phase = Regime::Still;
                self.counts.report(Event { t: self.t, kind: EventKind::Deposit }, on_event);
            }
            After::Moving(to) => {
                self.deform = to;
                self.counts.report_switches(self.t, m, self.deform, on_event);
            }
        }
    }

    /// Starts the early-time series at the current position and semi-axes, if the slope lets the
    /// pile move; otherwise the pile stays where it is.
    fn start(&mut self, on_event: &mut dyn FnMut(&Event)) {
        let y = self.y;
        match Series::new(&self.coef, y[XC], y[G], y[F], self.opts.series_order()) {
            Some(series) => {
                let (t_handover, then) = series_end(&self.coef, &series, self.opts.tol);
                self.y = series.eval(0.0);
                self.motion = Motion::Moving;
                self.deform = series.mode;
                let start = Start { series, t0: self.t, t_handover, ends_in_switch: then.is_some() };
                self.phase = Regime::Series(start);
                self.counts.report(Event { t: self.t, kind: EventKind::Start }, on_event);
                self.series_rear(&series, self.t, on_event);
            }
            None => {
                self.y[UC] = 0.0;
                self.y[GD] = 0.0;
                self.y[FD] = 0.0;
            }
        }
    }

    /// The rear's direction while the series that starts at `t0` runs: from rest
    /// u_c − g' = (u1 − g2) t + O(t³), so the rear moves up-slope from the start when g2 > u1,
    /// and the series keeps that direction until its hand-over. Set at the start, the event the
    /// series' interval begins with (`valid` is discrete: it changes at events only), for the
    /// release as for a restart.
    fn series_rear(&mut self, series: &Series, t0: f64, on_event: &mut dyn FnMut(&Event)) {
        self.validity.rear_upslope_now = series.g2 > series.u1;
        if self.validity.rear_upslope_now {
            self.validity.report_rear(t0, on_event);
        }
    }

    /// The rear's direction after an event, once the integrator carries the state.
    fn track_rear(&mut self, on_event: &mut dyn FnMut(&Event)) {
        match self.phase {
            Regime::Moving => {
                self.validity.rear_upslope_now = switching::rear_speed(&self.y) < 0.0;
                if self.validity.rear_upslope_now {
                    self.validity.report_rear(self.t, on_event);
                }
            }
            Regime::Still => self.validity.rear_upslope_now = false,
            Regime::Series(_) => {}
        }
    }

    /// Checks a continuous view that came from outside (a deserialized state) as strictly as a
    /// set of parameters: valid parameters and options, the coefficients they give, a finite
    /// time and state, motion and phase consistent, a series that is the one of its start.
    pub fn check(&self) -> Result<(), String> {
        let fail = |what: &str| Err(format!("inconsistent continuous state: {what}"));
        check_settings(&self.params, &self.opts, &self.coef).or_else(|what| fail(&what))?;
        if !(self.t.is_finite() && self.y.iter().all(|v| v.is_finite())) {
            return fail("its time or state is not finite");
        }
        match (self.phase, self.motion) {
            (Regime::Still, Motion::Rest | Motion::Deposited)
                if self.y[UC] == 0.0 && self.y[GD] == 0.0 && self.y[FD] == 0.0 =>
            {
                Ok(())
            }
            (Regime::Moving, Motion::Moving) => Ok(()),
            (Regime::Series(s), Motion::Moving) => {
                let again = series_of_start(&self.coef, &self.opts, &s.series);
                if again != Some(s.series)
                    || s.series.mode != self.deform
                    || !(s.t0.is_finite() && s.t_handover > 0.0 && s.t_handover <= 0.5)
                {
                    return fail("its early-time series is not the one of its start");
                }
                Ok(())
            }
            _ => fail("its phase and motion do not go together"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Axis;
    use crate::model::params::PhysicalInputs;

    fn fig4() -> Parameters {
        Parameters::from_physical(&PhysicalInputs {
            semi_length_m: 100.0,
            semi_width_m: 100.0,
            height_m: 50.0,
            gravity_m_per_s2: 9.81,
            slope_rad: 40f64.to_radians(),
            internal_friction_rad: 35f64.to_radians(),
            bed_front_rad: 35f64.to_radians(),
            bed_rear_rad: 25f64.to_radians(),
            voellmy_xi_m_per_s2: 10.0 * 9.81 / 0.5,
            u0_m_per_s: 0.0,
        })
        .unwrap()
    }

    /// A classical RK4 over the continuous view, with events located by bisection on the
    /// indicators and the time event honoured: a plain importer in a few lines.
    fn integrate(c: &mut Continuous, t_end: f64, h: f64) -> Vec<(f64, Mode)> {
        let mut modes = vec![(c.t(), c.mode())];
        let mut none = |_: &Event| {};
        c.update(&mut none);
        while c.t() < t_end {
            let t0 = c.t();
            let y0 = *c.state();
            let t1 = (t0 + h).min(t_end).min(c.next_time_event().unwrap_or(f64::INFINITY));
            let z0 = c.indicators();
            let step = |c: &mut Continuous, t1: f64| {
                let dt = t1 - t0;
                let f = |t: f64, y: State, c: &mut Continuous| {
                    c.set_time(t);
                    c.set_state(y).unwrap();
                    c.derivatives()
                };
                let k1 = f(t0, y0, c);
                let k2 = f(t0 + dt / 2.0, y0 + k1 * (dt / 2.0), c);
                let k3 = f(t0 + dt / 2.0, y0 + k2 * (dt / 2.0), c);
                let k4 = f(t1, y0 + k3 * dt, c);
                c.set_time(t1);
                c.set_state(y0 + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0)).unwrap();
            };
            step(c, t1);
            let crossed = |z: [f64; 4]| z0.iter().zip(z).any(|(a, b)| (*a > 0.0) != (b > 0.0));
            let mut t_event = None;
            if crossed(c.indicators()) {
                let (mut lo, mut hi) = (t0, t1);
                for _ in 0..60 {
                    let mid = 0.5 * (lo + hi);
                    step(c, mid);
                    if crossed(c.indicators()) { hi = mid } else { lo = mid }
                }
                step(c, hi);
                t_event = Some(hi);
            }
            if t_event.is_some() || c.next_time_event() == Some(c.t()) {
                c.update(&mut none);
                if modes.last().map(|m| m.1) != Some(c.mode()) {
                    modes.push((c.t(), c.mode()));
                }
            }
        }
        modes
    }

    #[test]
    fn the_series_hands_over_at_its_time_event_with_the_simulations_state() {
        let p = fig4();
        let mut c = Continuous::new_with(p, Options::default(), 0.0, &mut |_| {}).unwrap();
        assert_eq!(c.mode(), Mode::Extend);
        assert_eq!(c.indicators(), [IDLE; 4]);
        // At t = 0 the derivatives are the limit of the singular right-hand side: finite.
        let d0 = c.derivatives();
        assert!(d0.iter().all(|v| v.is_finite()) && d0[UC] > 0.0, "{d0:?}");
        let th = c.next_time_event().expect("a start from rest has a time event");
        // An importer that got the series badly wrong before the hand-over...
        c.set_time(th);
        c.set_state(State::new(9.0, 9.0, 9.0, 9.0, 9.0, 9.0)).unwrap();
        assert!(c.update(&mut |_| {}));
        // ...goes on from exactly the simulation's state there.
        let mut sim = Simulation::new(p, Options::default()).unwrap();
        sim.advance_to(th).unwrap();
        assert_eq!(c.state(), sim.state());
        assert_eq!(c.next_time_event(), None);
        assert_eq!(c.derivatives(), rhs(c.coefficients(), sim.deformation(), sim.state()));
    }

    #[test]
    fn a_state_with_a_semi_axis_at_or_below_zero_is_refused_and_the_view_keeps_its_own() {
        let mut c = Continuous::new_with(fig4(), Options::default(), 1.0, &mut |_| {}).unwrap();
        let before = *c.state();
        for (g, f) in [(0.0, 1.0), (-0.5, 1.0), (1.0, 0.0), (1.0, -1e-300), (f64::NAN, 1.0)] {
            let y = State::new(1.0, 0.5, g, 0.1, f, 0.1);
            let e = c.set_state(y).unwrap_err();
            assert!(e.contains("must be > 0") && e.contains("shorter step"), "{e}");
            assert_eq!(*c.state(), before);
        }
    }

    #[test]
    fn an_rk4_importer_follows_the_simulation_through_its_switches_to_stick() {
        let p = fig4();
        let mut c = Continuous::new_with(p, Options::default(), 0.0, &mut |_| {}).unwrap();
        let modes = integrate(&mut c, 10.0, 1e-3);
        let names: Vec<Mode> = modes.iter().map(|m| m.1).collect();
        assert_eq!(names, [Mode::Extend, Mode::Stick], "{modes:?}");
        let mut sim = Simulation::new(p, Options::default()).unwrap();
        let mut t_stick = None;
        sim.advance_to_with(10.0, &mut |e| {
            if let EventKind::XSwitch { to: Axis::Stick, .. } = e.kind {
                t_stick = Some(e.t);
            }
        })
        .unwrap();
        assert!((modes[1].0 - t_stick.unwrap()).abs() < 1e-6, "{modes:?} vs {t_stick:?}");
        let (a, b) = (c.state(), sim.state());
        assert!((a - b).amax() < 1e-7 * b.amax(), "{a:?} vs {b:?}");
        assert_eq!(c.state()[GD], 0.0, "stick holds g' at 0 by its derivatives");
        assert_eq!(c.event_counts(), sim.event_counts());
    }

    #[test]
    fn a_switch_on_the_series_ends_it_at_its_time_event_in_the_simulations_mode() {
        // The oracle's early_switch: the pile sticks down-slope at t = 0.0238, on the series.
        let d = crate::model::params::DimensionlessInputs {
            eps_x: 0.03476638911526655,
            eps_xy: 0.01,
            xi: f64::INFINITY,
            ..crate::model::params::DimensionlessInputs::FIG4
        };
        let d = d.with_degrees(28.94980065278213, 24.663817913591963, 14.496775401034615, 10.481922076034321);
        let p = Parameters::from_dimensionless(&d).unwrap();
        let mut c = Continuous::new_with(p, Options::default(), 0.0, &mut |_| {}).unwrap();
        let te = c.next_time_event().unwrap();
        assert!((te - 0.02384437048023057).abs() < 1e-6, "{te}");
        c.set_time(te);
        c.update(&mut |_| {});
        assert_eq!(c.mode(), Mode::Stick);
        assert_eq!(c.state()[GD], 0.0);
        let mut sim = Simulation::new(p, Options::default()).unwrap();
        sim.advance_to(te).unwrap();
        assert_eq!((c.state(), c.mode()), (sim.state(), sim.mode()));
    }

    #[test]
    fn a_slope_lowered_deposits_the_pile_and_a_steep_one_starts_it_again() {
        let p = fig4();
        let mut c = Continuous::new_with(p, Options::default(), 2.0, &mut |_| {}).unwrap();
        assert_eq!(c.next_time_event(), None);
        let low = Tunables { zeta: 20f64.to_radians(), ..p.tunables };
        c.set_tunables_with(low).unwrap();
        integrate(&mut c, 30.0, 1e-3);
        assert_eq!(c.mode(), Mode::Deposited);
        assert_eq!(c.derivatives(), State::zeros());
        assert!(c.indicators()[2] > 0.0, "a gentle slope keeps it deposited");
        let x = c.state()[XC];
        c.set_tunables_with(p.tunables).unwrap();
        assert!(c.indicators()[2] < 0.0, "a steep slope is an event");
        c.update(&mut |_| {});
        assert!(matches!(c.mode(), Mode::Extend | Mode::Contract | Mode::Stick), "{:?}", c.mode());
        assert!(c.next_time_event().is_some());
        integrate(&mut c, 32.0, 1e-3);
        assert!(c.state()[XC] > x);
        assert_eq!(c.event_counts().starts, 2);
        assert_eq!(c.event_counts().deposits, 1);
    }

    /// Just above the friction threshold the rear moves up-slope from the release on (g2 > u1):
    /// the continuous view says so from its start, as the simulation does from its first step,
    /// not only at the series' hand-over.
    #[test]
    fn the_rear_moving_up_slope_during_the_release_series_is_known_from_the_start() {
        let mut p = fig4();
        let t = &p.tunables;
        p.tunables.zeta = (0.5 * (t.delta_front.tan() + t.delta_rear.tan())).atan() + 1e-4;
        let c = Continuous::new_with(p, Options::default(), 0.0, &mut |_| {}).unwrap();
        let th = c.next_time_event().expect("a series");
        let mut sim = Simulation::new(p, Options::default()).unwrap();
        for k in 1..=4 {
            sim.advance_to(th * k as f64 / 5.0).unwrap();
            assert!(!sim.validity().valid(), "the simulation at {}", sim.t());
            assert_eq!(c.validity().valid(), sim.validity().valid());
        }
        assert_eq!(c.validity().rear_upslope_since, Some(0.0));
        // A lower pile (ε_x = 0.1), whose rear moves down-slope on the series, and Fig. 4.
        let low = Parameters { eps_x: 0.1, ..fig4() };
        for p in [low, fig4()] {
            let c = Continuous::new_with(p, Options::default(), 0.0, &mut |_| {}).unwrap();
            let mut sim = Simulation::new(p, Options::default()).unwrap();
            sim.advance_to(0.5 * c.next_time_event().unwrap()).unwrap();
            assert_eq!(c.validity().valid(), sim.validity().valid(), "eps_x = {}", p.eps_x);
        }
        let c = Continuous::new_with(low, Options::default(), 0.0, &mut |_| {}).unwrap();
        assert!(c.validity().valid(), "the low pile's rear moves down-slope");
    }

    #[test]
    fn a_pile_on_a_gentle_slope_stays_at_rest_with_zero_derivatives() {
        let mut p = fig4();
        p.tunables.zeta = 20f64.to_radians();
        let c = Continuous::new_with(p, Options::default(), 0.0, &mut |_| {}).unwrap();
        assert_eq!(c.mode(), Mode::Rest);
        assert_eq!(c.derivatives(), State::zeros());
        assert!(c.indicators().iter().all(|z| *z > 0.0));
        c.check().unwrap();
    }

    #[test]
    fn a_tampered_view_is_refused() {
        let mut c = Continuous::new_with(fig4(), Options::default(), 0.0, &mut |_| {}).unwrap();
        c.check().unwrap();
        let mut bad = c;
        bad.y[G] = f64::NAN;
        assert!(bad.check().unwrap_err().contains("not finite"));
        let mut bad = c;
        bad.params.tunables.zeta = 2.0;
        assert!(bad.check().is_err());
        let mut bad = c;
        bad.motion = Motion::Rest;
        assert!(bad.check().unwrap_err().contains("phase and motion"));
        c.update(&mut |_| {});
        c.set_time(c.next_time_event().unwrap());
        c.update(&mut |_| {});
        c.check().unwrap();
    }
}
