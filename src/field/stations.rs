//! Probes and sections followed while a run steps (the FMU, the Zenoh node): a fixed number of
//! slots ([`PROBES`], [`SECTIONS`]), their values at any state as rows of the one output table
//! ([`crate::outputs::OUTPUTS`]), and each probe's arrival located on the dense output of the
//! steps taken, by the rule of the point histories ([`super::history`]) that the CLI's `probe`
//! and the peak maps use over a whole run.
//!
//! A probe's values: the depth, the velocity, the speed `|u|` (the cross-slope velocity weighed by
//! `ε_xy` into the down-slope unit) and the dynamic pressure `ρ |u|²`, all 0 outside the
//! footprint; whether the margin has reached it, and when. A section's: the flux through it and
//! the volume passed since the start (the volume downstream of it now less at the start, exact
//! for the state: [`super::section`]).

use super::history::{Scan, Timeline, Work};
use super::{FieldError, Snapshot, Units};
use crate::continuous::IndicatorSpec;
use crate::model::{Scales, State};
use crate::simulation::{Budget, Event, SimError, Simulation};
use crate::text::{Part, Text};
use serde::{Deserialize, Serialize};
use std::fmt;

/// Probe slots: the FMU's parameters and outputs and the node's payload have this many. The one
/// constant of the slot count: the station outputs, the FMU's slot settings and indicators and
/// the node's states follow it.
pub const PROBES: usize = 4;
/// Section slots.
pub const SECTIONS: usize = 2;

/// The names and descriptions of the arrival indicators, formed for every probe slot.
static ARRIVAL_WORDS: [(Text<32>, Text<192>); PROBES] = {
    use Part::{Num, Str};
    let mut w = [(Text::EMPTY, Text::EMPTY); PROBES];
    let mut k = 0;
    while k < PROBES {
        w[k] = (
            Text::join(&[Str("indicator_arrival_"), Num(k)]),
            Text::join(&[
                Str("arrival at probe "),
                Num(k),
                Str(": the coverage 1 - nu^2 - mu^2 there, rising through 0 when the margin reaches it; \
                     1 once it has, and for a slot not in use"),
            ]),
        );
        k += 1;
    }
    w
};

/// The event indicators of the arrivals, one per probe slot, in the order of
/// [`Stations::indicators`].
pub static ARRIVAL_INDICATORS: [IndicatorSpec; PROBES] = {
    let mut v = [IndicatorSpec { name: "", description: "" }; PROBES];
    let mut k = 0;
    while k < PROBES {
        v[k] = IndicatorSpec { name: ARRIVAL_WORDS[k].0.as_str(), description: ARRIVAL_WORDS[k].1.as_str() };
        k += 1;
    }
    v
};

/// One probe's values at one time, in SI.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ProbeValues {
    pub depth_m: f64,
    pub u_m_per_s: f64,
    pub v_m_per_s: f64,
    pub speed_m_per_s: f64,
    pub pressure_pa: f64,
    /// The margin has reached the probe (at this time or before).
    pub arrived: bool,
    /// When it did [s]; -1 until then.
    pub arrival_s: f64,
}

impl ProbeValues {
    /// The flow at `(x, y)` (dimensionless) of `snap`, in `units`; not arrived.
    pub fn at(snap: &Snapshot, x: f64, y: f64, units: &Units) -> Self {
        let f = snap.at(x, y);
        let sq = f.u * f.u + (units.eps_xy() * f.v) * (units.eps_xy() * f.v);
        ProbeValues {
            depth_m: units.depth_m(f.h),
            u_m_per_s: units.u_m_per_s(f.u),
            v_m_per_s: units.v_m_per_s(f.v),
            speed_m_per_s: units.speed_m_per_s(sq),
            pressure_pa: units.pressure_pa(sq),
            arrived: false,
            arrival_s: -1.0,
        }
    }
}

/// One section's values at one time, in SI.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct SectionValues {
    pub flux_m3_per_s: f64,
    /// The volume passed since the start of the run.
    pub volume_m3: f64,
}

/// Every slot's values at one time; the slots in no use hold zeros (and `arrival_s = -1`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StationValues {
    pub probes: [ProbeValues; PROBES],
    pub sections: [SectionValues; SECTIONS],
    /// How many probe and section slots are in use (the first ones).
    pub used: (usize, usize),
}

impl Default for StationValues {
    fn default() -> Self {
        StationValues {
            probes: [ProbeValues { arrival_s: -1.0, ..ProbeValues::default() }; PROBES],
            sections: [SectionValues::default(); SECTIONS],
            used: (0, 0),
        }
    }
}

/// The probes and sections of a run and what has been located about them: plain `Copy` data, so
/// that it snapshots with the simulation (the FMU's state).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Stations {
    /// Probe positions `(x, y)` (dimensionless); the first `n_probes` are in use.
    probes: [(f64, f64); PROBES],
    n_probes: usize,
    /// Section positions `x_s` (dimensionless); the first `n_sections` are in use.
    sections: [f64; SECTIONS],
    n_sections: usize,
    /// The volume downstream of each section at the start (dimensionless).
    downstream_at_start: [f64; SECTIONS],
    /// Each probe's arrival (dimensionless time), once located.
    arrival: [Option<f64>; PROBES],
    scales: Scales,
    density: f64,
}

impl Stations {
    /// The probes at `probes` and the sections at `sections` (dimensionless positions from the
    /// release centre, down-slope and across) of `sim` from its current state on; `density`
    /// [kg/m³] weighs the pressure. A probe the pile covers now has arrived now.
    pub fn new(
        sim: &Simulation,
        probes: &[(f64, f64)],
        sections: &[f64],
        density: f64,
    ) -> Result<Stations, FieldError> {
        for (what, given, slots) in [("probe", probes.len(), PROBES), ("section", sections.len(), SECTIONS)] {
            if given > slots {
                return Err(FieldError::TooManyStations { what, given, slots });
            }
        }
        let bad = |what: &str, k: usize, v: f64| FieldError::Bad(format!("{what} {k}: {v} is not a position"));
        for (k, &(x, y)) in probes.iter().enumerate() {
            if let Some(v) = [x, y].into_iter().find(|v| !v.is_finite()) {
                return Err(bad("probe", k, v));
            }
        }
        if let Some((k, &v)) = sections.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(bad("section", k, v));
        }
        let mut st = Stations {
            probes: [(0.0, 0.0); PROBES],
            n_probes: probes.len(),
            sections: [0.0; SECTIONS],
            n_sections: sections.len(),
            downstream_at_start: [0.0; SECTIONS],
            arrival: [None; PROBES],
            scales: sim.params().scales,
            density,
        };
        st.probes[..probes.len()].copy_from_slice(probes);
        st.sections[..sections.len()].copy_from_slice(sections);
        let snap = Snapshot::new(sim.state());
        for k in 0..st.n_sections {
            st.downstream_at_start[k] = snap.volume_downstream(st.sections[k]);
        }
        st.arrive(sim.t(), sim.state());
        Ok(st)
    }

    /// The number of probes and of sections in use.
    pub fn counts(&self) -> (usize, usize) {
        (self.n_probes, self.n_sections)
    }

    fn units(&self) -> Units {
        Units::new(self.scales, self.density)
    }

    /// Whether some probe in use has not been reached yet.
    pub fn waiting(&self) -> bool {
        self.arrival[..self.n_probes].iter().any(Option::is_none)
    }

    /// Advances `sim` to `t` within `budget` as [`Simulation::advance_to_within`] does (the same
    /// steps), locating on the way the arrival of every probe not reached yet: the steps are
    /// kept as a [`Timeline`] and scanned as a whole run's are. Without such a probe it is
    /// `advance_to_within` itself.
    pub fn advance(
        &mut self,
        sim: &mut Simulation,
        t: f64,
        on_event: &mut dyn FnMut(&Event),
        budget: &Budget,
    ) -> Result<(), StepError> {
        if !self.waiting() || !(t > sim.t()) {
            return sim.advance_to_within(t, on_event, budget).map_err(StepError::Sim);
        }
        let tl = Timeline::record_with(sim, t, on_event, budget).map_err(StepError::Sim)?;
        let scan = Scan::new(&tl, self.units().eps_xy()).map_err(StepError::Field)?;
        let mut work = Work::default();
        for k in 0..self.n_probes {
            if self.arrival[k].is_none() {
                let (x, y) = self.probes[k];
                self.arrival[k] = scan.crossings(x, y, &mut work).arrival;
            }
        }
        Ok(())
    }

    /// The coverage `1 − ν² − μ²` at each probe in use and not reached yet (positive inside the
    /// footprint: its rise through 0 is the arrival), 1 for the others: the Model Exchange event
    /// indicators of the arrivals.
    pub fn indicators(&self, y: &State) -> [f64; PROBES] {
        let snap = Snapshot::new(y);
        std::array::from_fn(|k| {
            let (x, yk) = self.probes[k];
            if k < self.n_probes && self.arrival[k].is_none() { snap.coverage(x, yk) } else { 1.0 }
        })
    }

    /// Records as arrived at `t` every probe in use, not reached yet, that the pile covers in
    /// state `y` (its coverage positive, the one rule of [`Snapshot::coverage`]; FMI's event
    /// indicator domain `z > 0` is the same): at the start, and where a Model Exchange importer
    /// has located the rise of its indicator.
    pub fn arrive(&mut self, t: f64, y: &State) {
        let snap = Snapshot::new(y);
        for k in 0..self.n_probes {
            let (x, yk) = self.probes[k];
            if self.arrival[k].is_none() && snap.coverage(x, yk) > 0.0 {
                self.arrival[k] = Some(t);
            }
        }
    }

    /// Checks stations that came from outside (a deserialized state) against `fresh`, those the
    /// run's settings give at its start: the same slots, positions, start volumes, scales and
    /// density, every arrival `fresh` has, and any other arrival a finite time ≥ 0 of a probe
    /// in use.
    pub fn check(&self, fresh: &Stations) -> Result<(), String> {
        if (Stations { arrival: fresh.arrival, ..*self }) != *fresh {
            return Err("its probes and sections are not those of its settings".into());
        }
        for (k, (&now, &then)) in self.arrival.iter().zip(&fresh.arrival).enumerate() {
            let ok = match (then, now) {
                (Some(a), b) => b == Some(a),
                (None, None) => true,
                (None, Some(b)) => k < self.n_probes && b.is_finite() && b >= 0.0,
            };
            if !ok {
                return Err(format!("the arrival {now:?} of probe {k} cannot have been located"));
            }
        }
        Ok(())
    }

    /// Every slot's values in state `y`.
    pub fn values(&self, y: &State) -> StationValues {
        let units = self.units();
        let snap = Snapshot::new(y);
        let mut v = StationValues { used: (self.n_probes, self.n_sections), ..StationValues::default() };
        for k in 0..self.n_probes {
            let (x, yk) = self.probes[k];
            v.probes[k] = ProbeValues::at(&snap, x, yk, &units);
            if let Some(t) = self.arrival[k] {
                (v.probes[k].arrived, v.probes[k].arrival_s) = (true, units.time_s(t));
            }
        }
        for k in 0..self.n_sections {
            let xs = self.sections[k];
            v.sections[k] = SectionValues {
                flux_m3_per_s: units.flux_m3_per_s(snap.section_flux(xs)),
                volume_m3: units.volume_m3(snap.volume_downstream(xs) - self.downstream_at_start[k]),
            };
        }
        v
    }
}

/// A step with stations failed: in the simulation, or the step travels too far to scan.
#[derive(Debug, Clone, PartialEq)]
pub enum StepError {
    Sim(SimError),
    Field(FieldError),
}

impl fmt::Display for StepError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StepError::Sim(e) => e.fmt(f),
            StepError::Field(e) => write!(f, "locating the probes' arrivals: {e}"),
        }
    }
}

impl std::error::Error for StepError {}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::history::Timeline;
    use crate::outputs::{Group, OUTPUTS, Record};
    use crate::scenario::Scenario;

    fn dam() -> Scenario {
        Scenario::from_file(&std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/physical_dam.toml"))
            .unwrap()
    }

    #[test]
    fn the_tables_have_a_row_for_every_slot() {
        for (group, slots, per_slot) in [(Group::Probe, PROBES, 7), (Group::Section, SECTIONS, 2)] {
            for k in 0..slots {
                let rows = OUTPUTS.iter().filter(|o| o.group == group && o.slot == Some(k)).count();
                assert_eq!(rows, per_slot, "{group:?} slot {k}");
            }
            assert!(!OUTPUTS.iter().any(|o| o.group == group && o.slot.is_none_or(|k| k >= slots)));
        }
    }

    #[test]
    fn arrivals_located_step_by_step_are_the_whole_runs_and_values_are_the_fields() {
        let s = dam();
        let units = Units::new(s.params.scales, 200.0);
        let probes = [(0.0, 0.0), (150.0, 0.0), (800.0, 60.0), (5000.0, 0.0)];
        let sections = [400.0, -200.0];
        let mut sim = Simulation::new(s.params, s.options).unwrap();
        sim.set_horizon(s.t_end);
        let probes_d: Vec<(f64, f64)> = probes.iter().map(|&(x, y)| (units.x_of_m(x), units.y_of_m(y))).collect();
        let sections_d: Vec<f64> = sections.iter().map(|&x| units.x_of_m(x)).collect();
        let mut st = Stations::new(&sim, &probes_d, &sections_d, 200.0).unwrap();
        // The whole run, scanned as the CLI's `probe` does.
        let mut whole = Simulation::new(s.params, s.options).unwrap();
        whole.set_horizon(s.t_end);
        let tl = Timeline::record(&mut whole, s.t_end, &Budget::default()).unwrap();
        let scan = Scan::new(&tl, units.eps_xy()).unwrap();
        let mut work = Work::default();
        // Communication steps of 0.37 s (not a divisor of anything).
        let mut t = 0.0;
        while t < s.t_end {
            t = (t + 0.37 / units.time_s(1.0)).min(s.t_end);
            st.advance(&mut sim, t, &mut |_| {}, &Budget::default()).unwrap();
            let r = Record::of(&sim).with_stations(&st);
            assert_eq!(r.y, tl.state(t), "the same steps as the whole run at t = {t}");
            let snap = Snapshot::new(&r.y);
            for (k, &(x, y)) in probes.iter().enumerate() {
                let (xd, yd) = (units.x_of_m(x), units.y_of_m(y));
                let f = snap.at(xd, yd);
                let p = r.stations.probes[k];
                assert_eq!(p.depth_m, f.h * s.params.scales.height);
                let sq = f.u * f.u + (units.eps_xy() * f.v).powi(2);
                assert!((p.pressure_pa - 200.0 * sq * 9.81 * s.params.scales.length_x).abs() <= 1e-9 * p.pressure_pa);
                let a = scan.crossings(xd, yd, &mut work).arrival.filter(|&a| a <= t);
                assert_eq!(p.arrived, a.is_some(), "probe {k} at t = {t}");
                if let Some(a) = a {
                    assert!((p.arrival_s - units.time_s(a)).abs() <= 1e-9, "probe {k}: {} vs {}", p.arrival_s, a);
                } else {
                    assert_eq!(p.arrival_s, -1.0);
                }
            }
        }
        let end = Record::of(&sim).with_stations(&st).stations;
        assert!(end.probes[0].arrived && end.probes[0].arrival_s == 0.0, "under the release: arrived at 0");
        assert!(end.probes[1].arrived && end.probes[2].arrived && !end.probes[3].arrived);
        // The section behind the release has had nothing pass; the one at 400 m the whole pile.
        let pile = units.volume_m3(std::f64::consts::FRAC_PI_2);
        assert!(end.sections[1].volume_m3.abs() < 1e-9 * pile, "{}", end.sections[1].volume_m3);
        assert!((end.sections[0].volume_m3 - pile).abs() < 1e-9 * pile, "{} vs {pile}", end.sections[0].volume_m3);
        assert_eq!(end.probes[3], ProbeValues { arrival_s: -1.0, ..ProbeValues::default() });
    }

    #[test]
    fn model_exchange_indicators_rise_through_zero_at_the_arrival() {
        let s = dam();
        let mut sim = Simulation::new(s.params, s.options).unwrap();
        let mut st = Stations::new(&sim, &[(300.0 / s.params.scales.length_x, 0.0)], &[], 200.0).unwrap();
        let before = st.indicators(sim.state());
        assert!(before[0] < 0.0 && before[1..].iter().all(|&v| v == 1.0), "{before:?}");
        let mut scanned = st;
        scanned.advance(&mut sim.clone(), s.to_dimensionless_time(60.0), &mut |_| {}, &Budget::default()).unwrap();
        let a = scanned.arrival[0].expect("the pile reaches 300 m within 60 s");
        sim.advance_to(a * (1.0 - 1e-9)).unwrap();
        assert!(st.indicators(sim.state())[0] < 0.0);
        sim.advance_to(a * (1.0 + 1e-9)).unwrap();
        assert!(st.indicators(sim.state())[0] > 0.0);
        st.arrive(sim.t(), sim.state());
        assert_eq!(st.indicators(sim.state())[0], 1.0, "held once arrived");
    }

    #[test]
    fn stations_from_outside_are_checked_against_those_of_their_settings() {
        let s = dam();
        let mut sim = Simulation::new(s.params, s.options).unwrap();
        let fresh = Stations::new(&sim, &[(0.0, 0.0), (3.0, 0.0), (9.0, 0.5)], &[2.0], 200.0).unwrap();
        let mut st = fresh;
        st.advance(&mut sim, 20.0, &mut |_| {}, &Budget::default()).unwrap();
        assert!(st.arrival[1].is_some() && st.arrival != fresh.arrival);
        st.check(&fresh).unwrap();
        let refused = |bad: Stations| bad.check(&fresh).unwrap_err();
        assert!(refused(Stations { n_probes: 5, ..st }).contains("not those of its settings"));
        let mut moved = st;
        moved.probes[2].1 = f64::NAN;
        assert!(refused(moved).contains("not those of its settings"));
        assert!(refused(Stations { density: 300.0, ..st }).contains("not those of its settings"));
        let mut a = st;
        a.arrival[2] = Some(f64::NAN);
        assert!(refused(a).contains("probe 2"));
        let mut a = st;
        a.arrival[3] = Some(1.0);
        assert!(refused(a).contains("probe 3"), "a slot not in use has no arrival");
        let mut a = st;
        a.arrival[0] = None;
        assert!(refused(a).contains("probe 0"), "an arrival at the start stays");
    }

    #[test]
    fn there_is_an_arrival_indicator_per_probe_slot_named_by_its_slot() {
        for (k, i) in ARRIVAL_INDICATORS.iter().enumerate() {
            assert_eq!(i.name, format!("indicator_arrival_{k}"));
            assert!(i.description.starts_with(&format!("arrival at probe {k}:")), "{}", i.description);
        }
    }

    #[test]
    fn too_many_or_non_finite_stations_are_refused_with_what_to_do() {
        let s = dam();
        let sim = Simulation::new(s.params, s.options).unwrap();
        let e = Stations::new(&sim, &[(0.0, 0.0); 5], &[], 200.0).unwrap_err();
        assert_eq!(e, FieldError::TooManyStations { what: "probe", given: 5, slots: PROBES });
        assert!(e.to_string().contains("keep at most 4"), "{e}");
        let e = Stations::new(&sim, &[], &[0.0; 3], 200.0).unwrap_err();
        assert!(e.to_string().starts_with("3 sections given"), "{e}");
        let e = Stations::new(&sim, &[(0.0, 0.0), (1.0, f64::NAN)], &[], 200.0).unwrap_err();
        assert_eq!(e.to_string(), "probe 1: NaN is not a position");
        let e = Stations::new(&sim, &[], &[1.0, f64::INFINITY], 200.0).unwrap_err();
        assert_eq!(e.to_string(), "section 1: inf is not a position");
    }
}
