//! One FMU instance in safe Rust: the state machine applied to every call, the values a master
//! sets, the simulation it steps. The exported C functions in [`crate::ffi`] only turn pointers
//! into slices and call these methods.

use crate::fmi2::{Status, StatusKind};
use crate::log::{Category, Flags, Logger};
use crate::state_machine::{Call, MachineState};
use crate::variables::{Causality, Role, Settings, VarType, Variable, by_vr, core_error, variables};
use avalanche_simsol::Simulation;
use avalanche_simsol::outputs::Record;
use avalanche_simsol::simulation::Event;
use serde::{Deserialize, Serialize};

/// What `fmi2SetupExperiment` said.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Experiment {
    pub tolerance: Option<f64>,
    pub start: f64,
    pub stop: Option<f64>,
}

impl Default for Experiment {
    fn default() -> Self {
        Experiment { tolerance: None, start: 0.0, stop: None }
    }
}

/// Everything an FMU state captures: all of an instance but its name and logger.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Model {
    pub state: MachineState,
    pub settings: Settings,
    pub experiment: Experiment,
    /// The running simulation, from `fmi2ExitInitializationMode` on.
    pub sim: Option<Simulation>,
    /// The FMU's time [s], as the master's communication points give it.
    pub time: f64,
    /// Whether the validity conditions held at the last communication point.
    pub valid: bool,
}

impl Model {
    pub fn initial() -> Model {
        Model {
            state: MachineState::Instantiated,
            settings: Settings::default(),
            experiment: Experiment::default(),
            sim: None,
            time: 0.0,
            valid: true,
        }
    }

    /// Checks a model that came from outside (a deserialized FMU state).
    pub fn check(&self) -> Result<(), String> {
        for v in variables() {
            let value = match v.role {
                Role::Param(p) => self.settings.param(p),
                Role::Input(i) => self.settings.input(i),
                Role::Output(_) => continue,
            };
            if let Some(r) = v.range
                && !r.contains(value)
            {
                return Err(format!("`{}` = {value} outside {}", v.name, r.describe()));
            }
        }
        if !self.time.is_finite() {
            return Err(format!("time {} is not finite", self.time));
        }
        use MachineState::*;
        let needs_sim = match self.state {
            Instantiated | InitializationMode => Some(false),
            StepComplete | StepInProgress | StepFailed | StepCanceled | Terminated => Some(true),
            Error => None,
            Fatal => return Err("a state taken in `fatal` cannot exist".into()),
        };
        if let Some(need) = needs_sim
            && need != self.sim.is_some()
        {
            return Err(format!("state {} {} a simulation", self.state.name(), if need { "needs" } else { "has no" }));
        }
        if let Some(sim) = &self.sim {
            sim.params().validate().map_err(|e| e.to_string())?;
            sim.options().validate().map_err(|e| e.to_string())?;
        }
        Ok(())
    }
}

/// An instance.
#[derive(Debug)]
pub struct Instance {
    pub logger: Logger,
    /// `loggingOn` of `fmi2Instantiate`, for `fmi2Reset`.
    logging_on_at_start: bool,
    pub model: Model,
}

/// How near a communication point must be to the FMU's time, relative to max(1, |time|).
const TIME_MATCH: f64 = 1e-9;

fn near(a: f64, b: f64) -> bool {
    (a - b).abs() <= TIME_MATCH * a.abs().max(b.abs()).max(1.0)
}

/// A value with its unit for messages, in degrees too for angles.
fn show(v: f64, var: &Variable) -> String {
    match (var.ty, var.unit, var.display_unit) {
        (VarType::Enumeration(_) | VarType::Integer, _, _) => format!("{}", v as i64),
        (_, Some(u), Some("deg")) => format!("{v:?} {u} ({:?}°)", v.to_degrees()),
        (_, Some(u), _) => format!("{v:?} {u}"),
        (_, None, _) => format!("{v:?}"),
    }
}

/// The accepted values of a variable for messages.
fn allowed(r: &crate::variables::Range, var: &Variable) -> String {
    match var.ty {
        VarType::Enumeration(e) => {
            let items: Vec<String> = e.items().iter().map(|(n, v, _)| format!("{v} = {n}")).collect();
            format!("[{}, {}] ({})", r.min as i64, r.max as i64, items.join(", "))
        }
        _ => format!("{}{}", r.describe(), var.unit.map_or(String::new(), |u| format!(" {u}"))),
    }
}

/// The family of types a get/set call reaches.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Access {
    Real,
    Integer,
    Boolean,
    String,
}

impl Access {
    fn fits(self, ty: VarType) -> bool {
        matches!(
            (self, ty),
            (Access::Real, VarType::Real)
                | (Access::Integer, VarType::Integer | VarType::Enumeration(_))
                | (Access::Boolean, VarType::Boolean)
        )
    }
    fn getter(ty: VarType) -> &'static str {
        match ty {
            VarType::Real => "fmi2GetReal/fmi2SetReal",
            VarType::Integer | VarType::Enumeration(_) => "fmi2GetInteger/fmi2SetInteger",
            VarType::Boolean => "fmi2GetBoolean/fmi2SetBoolean",
        }
    }
}

impl Instance {
    pub fn new(logger: Logger, logging_on: bool) -> Instance {
        Instance { logger, logging_on_at_start: logging_on, model: Model::initial() }
    }

    pub fn log(&self, status: Status, cat: Category, msg: &str) {
        self.logger.log(status, cat, msg);
    }

    /// Runs `call` under the state machine: an illegal call, or a body that fails, logs the reason
    /// and puts the instance into `error`; an instance in `fatal` answers nothing but fmi2Fatal.
    pub fn call(&mut self, call: Call, body: impl FnOnce(&mut Instance) -> Result<Status, String>) -> Status {
        let state = self.model.state;
        if state == MachineState::Fatal {
            self.log(
                Status::Fatal,
                Category::StatusError,
                &format!("{}: the instance is in state fatal after an internal error", call.name()),
            );
            return Status::Fatal;
        }
        if !call.legal_in(state) {
            self.log(
                Status::Error,
                Category::StatusError,
                &format!("{}: illegal call in state {}", call.name(), state.name()),
            );
            self.model.state = MachineState::Error;
            return Status::Error;
        }
        match body(self) {
            Ok(s) => s,
            Err(msg) => {
                self.log(Status::Error, Category::StatusError, &format!("{}: {msg}", call.name()));
                self.model.state = MachineState::Error;
                Status::Error
            }
        }
    }

    fn initialized(&self) -> bool {
        !matches!(self.model.state, MachineState::Instantiated | MachineState::InitializationMode)
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<Status, String> {
        if categories.is_empty() {
            self.logger.flags = Flags::all(on);
            return Ok(Status::Ok);
        }
        let mut flags = self.logger.flags;
        for name in categories {
            let c = Category::from_name(name).ok_or_else(|| {
                let known: Vec<&str> = Category::ALL.iter().map(|c| c.name()).collect();
                format!("unknown log category \"{name}\": the categories are {}", known.join(", "))
            })?;
            flags.set(c, on);
        }
        self.logger.flags = flags;
        Ok(Status::Ok)
    }

    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Result<Status, String> {
        if let Some(tol) = tolerance {
            let range = crate::variables::by_name("rtol").and_then(|v| v.range).ok_or("rtol missing from the table")?;
            if !range.contains(tol) {
                return Err(format!(
                    "tolerance = {tol} is out of range: allowed {} (a relative tolerance)",
                    range.describe()
                ));
            }
        }
        if !(start.is_finite() && start >= 0.0) {
            return Err(format!(
                "startTime = {start} s: the pile is released at time 0, so startTime must be a finite time >= 0"
            ));
        }
        if let Some(stop) = stop
            && !(stop.is_finite() && stop >= start)
        {
            return Err(format!("stopTime = {stop} s must be a finite time >= startTime = {start} s"));
        }
        self.model.experiment = Experiment { tolerance, start, stop };
        self.model.time = start;
        Ok(Status::Ok)
    }

    pub fn enter_initialization_mode(&mut self) -> Result<Status, String> {
        self.model.state = MachineState::InitializationMode;
        Ok(Status::Ok)
    }

    /// A simulation from the current settings, advanced to the start time.
    fn build(&self, on_event: &mut dyn FnMut(&Event)) -> Result<Simulation, String> {
        let (params, opts) = self.model.settings.parameters(self.model.experiment.tolerance)?;
        let mut sim = Simulation::new_with(params, opts, on_event).map_err(|e| e.to_string())?;
        let t0 = self.model.experiment.start / params.scales.time();
        if let Some(stop) = self.model.experiment.stop {
            // No integrator step beyond the experiment's end.
            sim.set_horizon(stop / params.scales.time());
        }
        sim.advance_to_with(t0, on_event).map_err(|e| format!("advancing to startTime: {e}"))?;
        Ok(sim)
    }

    /// Logs the validity warnings when the conditions stop holding; remembers the new value.
    fn track_validity(&mut self, first: bool) {
        let Some(validity) = self.model.sim.as_ref().map(|s| *s.validity()) else { return };
        let valid = validity.valid();
        let time = self.model.time;
        if first || (self.model.valid && !valid) {
            for w in validity.warnings() {
                self.log(Status::Warning, Category::Validity, &format!("time {time} s: {w}"));
            }
        } else if !self.model.valid && valid {
            self.log(Status::Ok, Category::Validity, &format!("time {time} s: the similarity assumptions hold again"));
        }
        self.model.valid = valid;
    }

    pub fn exit_initialization_mode(&mut self) -> Result<Status, String> {
        let sim = {
            let me = &*self;
            // T = sqrt(L_x / g), for the event times in seconds (build validates both first).
            let time_scale = (me.model.settings.semi_length / me.model.settings.gravity).sqrt();
            me.build(&mut |e| log_event(&me.logger, e, time_scale))?
        };
        self.model.sim = Some(sim);
        self.model.time = self.model.experiment.start;
        self.track_validity(true);
        self.model.state = MachineState::StepComplete;
        Ok(Status::Ok)
    }

    pub fn terminate(&mut self) -> Result<Status, String> {
        self.model.state = MachineState::Terminated;
        Ok(Status::Ok)
    }

    pub fn reset(&mut self) -> Result<Status, String> {
        self.model = Model::initial();
        self.logger.flags = Flags::at_instantiation(self.logging_on_at_start);
        Ok(Status::Ok)
    }

    /// The variable of `vr`, checked to be reachable by `access`.
    fn variable(&self, vr: u32, access: Access) -> Result<&'static Variable, String> {
        let var = by_vr(vr).ok_or_else(|| {
            format!("unknown value reference {vr} (the FMU's value references are 0 to {})", variables().len() - 1)
        })?;
        if !access.fits(var.ty) {
            return Err(format!(
                "value reference {vr} is `{}`, a {} variable: use {}",
                var.name,
                var.ty.name(),
                Access::getter(var.ty)
            ));
        }
        Ok(var)
    }

    /// The output record now: of the running simulation, or of the one the current settings
    /// would start (initialization mode, or an error before the simulation existed).
    fn record(&self) -> Result<Record, String> {
        match &self.model.sim {
            Some(sim) => Ok(Record::of(sim)),
            None => {
                self.build(&mut |_| {}).map(|sim| Record::of(&sim)).map_err(|e| format!("cannot compute outputs: {e}"))
            }
        }
    }

    /// Reads variables as numbers (the caller converts them to the C type of `access`).
    pub fn get(&self, access: Access, vrs: &[u32], out: &mut dyn FnMut(usize, f64)) -> Result<Status, String> {
        let mut record = None;
        for (k, &vr) in vrs.iter().enumerate() {
            let var = self.variable(vr, access)?;
            let value = match var.role {
                Role::Param(p) => self.model.settings.param(p),
                Role::Input(i) => self.model.settings.input(i),
                Role::Output(o) => {
                    if record.is_none() {
                        record = Some(self.record()?);
                    }
                    record.as_ref().map_or(f64::NAN, |r| (o.value)(r).number())
                }
            };
            out(k, value);
        }
        Ok(Status::Ok)
    }

    /// Sets variables: checks every value first and changes nothing unless all are good.
    pub fn set(&mut self, access: Access, vrs: &[u32], value: &dyn Fn(usize) -> f64) -> Result<Status, String> {
        let initialized = self.initialized();
        let state = self.model.state.name();
        let mut s = self.model.settings;
        for (k, &vr) in vrs.iter().enumerate() {
            let var = self.variable(vr, access)?;
            let v = value(k);
            if !var.settable(initialized) {
                return Err(match var.causality {
                    Causality::Parameter => format!(
                        "`{}` is a fixed parameter: it can be set in instantiated and initializationMode only, not in {state}",
                        var.name
                    ),
                    _ => format!("`{}` is an {} and cannot be set", var.name, var.causality.name()),
                });
            }
            if let Some(r) = var.range
                && !r.contains(v)
            {
                return Err(format!("`{}` = {} is out of range: allowed {}", var.name, show(v, var), allowed(&r, var)));
            }
            s.set(var.role, v);
        }
        if let Some(sim) = &self.model.sim {
            // A running simulation: the new inputs must suit its fixed parameters (mean bed
            // friction at most the internal friction).
            s.tunables(sim.params()).validate(sim.params().phi).map_err(|e| core_error(&e))?;
        }
        self.model.settings = s;
        Ok(Status::Ok)
    }

    pub fn do_step(&mut self, t: f64, h: f64) -> Result<Status, String> {
        if !(h.is_finite() && h > 0.0) {
            return Err(format!("communicationStepSize = {h} s must be a finite number > 0"));
        }
        if !(t.is_finite() && near(t, self.model.time)) {
            return Err(format!(
                "currentCommunicationPoint = {t} s does not match the FMU's time {} s",
                self.model.time
            ));
        }
        let t_end = t + h;
        if let Some(stop) = self.model.experiment.stop
            && t_end > stop
            && !near(t_end, stop)
        {
            return Err(format!("the step from {t} s by {h} s ends at {t_end} s, past stopTime = {stop} s"));
        }
        let Instance { logger, model, .. } = self;
        let Some(sim) = model.sim.as_mut() else {
            return Err("no simulation in state stepComplete".into());
        };
        let ts = sim.params().scales.time();
        let on_event = &mut |e: &Event| log_event(logger, e, ts);
        // The inputs were checked when they were set; they act from this communication point on.
        let tunables = model.settings.tunables(sim.params());
        if tunables != sim.params().tunables {
            sim.set_tunables_with(tunables, on_event).map_err(|e| core_error_of(&e))?;
        }
        let target = (t_end / ts).max(sim.t());
        // Advanced in place (a copy of the whole simulation per step would cost more than the
        // step itself at small h): after a failure the instance is in `error` and its outputs
        // show where the integrator stopped; fmi2SetFMUstate or fmi2Reset go on from there.
        sim.advance_to_with(target, on_event)
            .map_err(|e| format!("the step from {t} s to {t_end} s failed at t = {} s: {e}", sim.t() * ts))?;
        model.time = t_end;
        self.track_validity(false);
        Ok(Status::Ok)
    }

    /// `fmi2Get*Status`: this FMU never returns fmi2Pending or fmi2Discard from fmi2DoStep.
    pub fn status(&self, kind: StatusKind, asked: Access) -> Result<(Status, f64), String> {
        match (kind, asked) {
            (StatusKind::LastSuccessfulTime, Access::Real) => Ok((Status::Ok, self.model.time)),
            (StatusKind::Terminated, Access::Boolean) => Ok((Status::Ok, 0.0)),
            _ => {
                self.log(
                    Status::Discard,
                    Category::StatusWarning,
                    &format!(
                        "status {} is not available: fmi2DoStep completes synchronously and never returns fmi2Pending or fmi2Discard",
                        kind.name()
                    ),
                );
                Ok((Status::Discard, 0.0))
            }
        }
    }
}

fn log_event(logger: &Logger, e: &Event, time_scale: f64) {
    logger.log(Status::Ok, Category::Events, &format!("time {:.9} s, dimensionless {e}", e.t * time_scale));
}

fn core_error_of(e: &avalanche_simsol::simulation::SimError) -> String {
    match e {
        avalanche_simsol::simulation::SimError::Parameter(p) => core_error(p),
        other => other.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::ffi::CString;

    fn instance() -> Instance {
        let logger = Logger {
            callback: None,
            env: std::ptr::null_mut(),
            instance_name: CString::new("t").unwrap(),
            flags: Flags::all(true),
        };
        Instance::new(logger, true)
    }

    fn initialized() -> Instance {
        let mut i = instance();
        assert_eq!(i.call(Call::EnterInitializationMode, Instance::enter_initialization_mode), Status::Ok);
        assert_eq!(i.call(Call::ExitInitializationMode, Instance::exit_initialization_mode), Status::Ok);
        i
    }

    /// A solver failure inside a step (here forced by atol = 0, which the FMU's own range refuses
    /// but the core accepts) is fmi2Error naming the step, and the instance is in `error`.
    #[test]
    fn a_failed_step_is_an_error_and_leaves_the_instance_in_error() {
        let mut i = initialized();
        let sim = i.model.sim.unwrap();
        let mut opts = *sim.options();
        // A step-size limit below the time axis' resolution: the integrator fails at its first step.
        opts.tol.h_max = 1e-20;
        i.model.sim = Some(Simulation::new(*sim.params(), opts).unwrap());
        let mut t = 0.0;
        let mut failed = None;
        for _ in 0..60 {
            let mut msg = String::new();
            let s = i.call(Call::DoStep, |inst| inst.do_step(t, 1.0).inspect_err(|e| msg = e.clone()));
            if s != Status::Ok {
                failed = Some((s, msg));
                break;
            }
            t += 1.0;
        }
        let (s, msg) = failed.expect("h_max = 1e-20 fails at the hand-over");
        assert_eq!(s, Status::Error);
        assert!(msg.contains(&format!("the step from {t} s to {} s failed at t =", t + 1.0)), "{msg}");
        assert_eq!(i.model.state, MachineState::Error);
        assert_eq!(i.call(Call::DoStep, |inst| inst.do_step(t, 1.0)), Status::Error);
    }

    #[test]
    fn every_variable_reads_in_initialization_mode_from_a_provisional_run() {
        let mut i = instance();
        i.call(Call::EnterInitializationMode, Instance::enter_initialization_mode);
        let vrs: Vec<u32> = variables().iter().filter(|v| v.ty == VarType::Real).map(|v| v.vr).collect();
        let mut got = vec![f64::NAN; vrs.len()];
        assert_eq!(i.get(Access::Real, &vrs, &mut |k, v| got[k] = v), Ok(Status::Ok));
        assert!(got.iter().all(|v| v.is_finite()), "{got:?}");
        assert!(i.model.sim.is_none());
    }
}
