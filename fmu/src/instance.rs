//! The one instance core behind every interface and version: the state machine applied to every
//! call, the values an importer sets, the run it advances: a [`Simulation`] stepped by
//! Co-Simulation, or a [`Continuous`] view whose states the importer integrates (Model Exchange),
//! each with the [`Stations`] (probes and sections) that the settings ask for.
//! The exported C functions of [`crate::ffi`] (FMI 2.0) and [`crate::ffi3`] (FMI 3.0) only turn
//! pointers into slices and call these methods.

use crate::fmi2::{Status, StatusKind};
use crate::log::{Category, Flags, Logger};
use crate::state_machine::{Access, Call, Interface, MachineState, Version};
use crate::variables::{Causality, N_INDICATORS, Role, Settings, VarType, Variable, by_vr, core_error};
use avalanche_simsol::Simulation;
use avalanche_simsol::continuous::{Continuous, INDICATORS, STATES};
use avalanche_simsol::field::FieldError;
use avalanche_simsol::field::stations::{Stations, StepError};
use avalanche_simsol::model::table::ParamSpec;
use avalanche_simsol::outputs::Record;
use avalanche_simsol::runner::{self, Follow, Start, StartError};
use avalanche_simsol::scenario::Plan;
use avalanche_simsol::simulation::Validity;
use avalanche_simsol::simulation::{Budget, Event, Limit, SimError};
use serde::{Deserialize, Serialize};

/// What the importer said about the experiment (fmi2SetupExperiment, fmi3EnterInitializationMode).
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

/// The run of an initialized instance, with its probes and sections (followed from the release).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[expect(clippy::large_enum_variant, reason = "plain Copy data: an FMU state is a copy of it")]
pub enum Run {
    /// Not initialized yet.
    None,
    /// Co-Simulation: the simulation the FMU advances itself.
    Cs(Simulation, Stations),
    /// Model Exchange: the states the importer integrates.
    Me(Continuous, Stations),
}

/// Everything an FMU state captures: all of an instance but its name and logger.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FmuState {
    pub interface: Interface,
    pub state: MachineState,
    pub settings: Settings,
    pub experiment: Experiment,
    pub run: Run,
    /// The FMU's time [s]: the communication point, or the importer's time.
    pub time: f64,
    /// Whether the validity conditions held at the last communication point or event.
    pub valid: bool,
}

impl FmuState {
    pub fn initial(interface: Interface) -> FmuState {
        FmuState {
            interface,
            state: MachineState::Instantiated,
            settings: Settings::default(),
            experiment: Experiment::default(),
            run: Run::None,
            time: 0.0,
            valid: true,
        }
    }

    /// Checks a model that came from outside (a deserialized FMU state) as strictly as a set of
    /// parameters: every setting in its range, a sane experiment and time, a state machine state
    /// of its interface with the run it needs, the run's own check, the run's fixed parameters
    /// and options those of the settings, and its stations those the settings give.
    pub fn check(&self) -> Result<(), String> {
        self.settings.check()?;
        let e = &self.experiment;
        if !(self.time.is_finite() && e.start.is_finite() && e.start >= 0.0)
            || e.stop.is_some_and(|s| !(s.is_finite() && s >= e.start))
            || e.tolerance.is_some_and(|t| ParamSpec::check(avalanche_simsol::model::ParamId::Rtol.spec(), t).is_err())
        {
            return Err(format!("time {} s or experiment {e:?} is not a valid one", self.time));
        }
        use MachineState::*;
        let me = self.interface.model_exchange();
        let needs_run = match self.state {
            Instantiated | InitializationMode => Some(false),
            EventMode | ContinuousTimeMode if me => Some(true),
            StepComplete | StepInProgress | StepFailed | StepCanceled if !me => Some(true),
            Terminated => Some(true),
            Error if self.interface.version() == Version::Fmi2 => None,
            Fatal => return Err("a state taken in `fatal` cannot exist".into()),
            s => {
                return Err(format!(
                    "state {} is not one of {}",
                    s.name(self.interface.version()),
                    self.interface.name()
                ));
            }
        };
        let (params, opts, tunables, stations) = match &self.run {
            Run::None => {
                if needs_run == Some(true) {
                    return Err(format!("state {} needs a run", self.state.name(self.interface.version())));
                }
                return Ok(());
            }
            Run::Cs(..) if me => return Err("a Co-Simulation run in a Model Exchange instance".into()),
            Run::Me(..) if !me => return Err("a Model Exchange run in a Co-Simulation instance".into()),
            Run::Cs(sim, st) => {
                sim.check()?;
                (*sim.params(), *sim.options(), sim.params().tunables, st)
            }
            Run::Me(c, st) => {
                c.check()?;
                (*c.params(), *c.options(), c.params().tunables, st)
            }
        };
        if needs_run == Some(false) {
            return Err(format!("state {} has no run", self.state.name(self.interface.version())));
        }
        let plan = self.settings.plan(self.experiment.tolerance).map_err(|e| core_error(&e))?;
        if (avalanche_simsol::Parameters { tunables, ..plan.params }) != params || plan.options != opts {
            return Err("the run's parameters or options are not those of its settings".into());
        }
        let release = runner::start(
            &Plan { params, ..plan },
            &self.settings.field()?,
            Follow::Stations,
            f64::INFINITY,
            &mut |_| {},
        )
        .map_err(start_error)?;
        stations.check(&release.stations.expect("the stations are followed"))
    }
}

/// An instance.
#[derive(Debug)]
pub struct Instance {
    pub logger: Logger,
    /// `loggingOn` of the instantiation, for reset.
    logging_on_at_start: bool,
    pub model: FmuState,
    /// Whether the settings may differ from the inputs the Co-Simulation run goes with: inputs
    /// were set, or the model was restored or reset, since the last communication step. The next
    /// step applies them (they act from its communication point on); a step with none set only
    /// advances.
    inputs_pending: bool,
}

/// What an event update found (fmi2NewDiscreteStates, fmi3UpdateDiscreteStates).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EventUpdate {
    pub values_changed: bool,
    /// The next time event [s].
    pub next_event_time: Option<f64>,
}

/// How near a communication point must be to the FMU's time, relative to max(1, |time|).
const TIME_MATCH: f64 = 1e-9;

fn near(a: f64, b: f64) -> bool {
    (a - b).abs() <= TIME_MATCH * a.abs().max(b.abs()).max(1.0)
}

impl Access {
    /// Whether a call of this type family reaches a variable of type `ty` in version `v`.
    fn fits(self, ty: VarType, v: Version) -> bool {
        matches!(
            (self, ty, v),
            (Access::Float64, VarType::Real, _)
                | (Access::Int32, VarType::Integer, _)
                | (Access::Int32, VarType::Enumeration(_), Version::Fmi2)
                | (Access::Int64, VarType::Enumeration(_), Version::Fmi3)
                | (Access::Boolean, VarType::Boolean, _)
        )
    }

    /// The family that reaches `ty` in version `v`.
    fn of(ty: VarType, v: Version) -> Access {
        match (ty, v) {
            (VarType::Real, _) => Access::Float64,
            (VarType::Integer, _) | (VarType::Enumeration(_), Version::Fmi2) => Access::Int32,
            (VarType::Enumeration(_), Version::Fmi3) => Access::Int64,
            (VarType::Boolean, _) => Access::Boolean,
        }
    }
}

/// The instance's run, or the one its settings would start (before initialization, or in an
/// error before the run existed).
#[expect(clippy::large_enum_variant, reason = "plain Copy data, held on the stack for one call")]
enum View {
    Cs(Simulation, Stations),
    Me(Continuous, Stations),
}

/// A run, borrowed.
#[derive(Clone, Copy)]
enum ViewRef<'a> {
    Cs(&'a Simulation, &'a Stations),
    Me(&'a Continuous, &'a Stations),
}

impl View {
    fn as_ref(&self) -> ViewRef<'_> {
        match self {
            View::Cs(sim, st) => ViewRef::Cs(sim, st),
            View::Me(c, st) => ViewRef::Me(c, st),
        }
    }
    fn continuous(&self) -> Continuous {
        match self {
            View::Cs(sim, _) => Continuous::from_simulation(sim),
            View::Me(c, _) => *c,
        }
    }
    fn stations(&self) -> &Stations {
        match self {
            View::Cs(_, st) | View::Me(_, st) => st,
        }
    }
}

/// The FMU's event indicators of a continuous view and its stations: the switches', then the
/// arrivals'.
fn indicators(c: &Continuous, stations: &Stations) -> [f64; N_INDICATORS] {
    let (switches, arrivals) = (c.indicators(), stations.indicators(c.state()));
    std::array::from_fn(|k| if k < INDICATORS.len() { switches[k] } else { arrivals[k - INDICATORS.len()] })
}

impl ViewRef<'_> {
    fn record(self) -> Record {
        match self {
            ViewRef::Cs(sim, st) => Record::of(sim).with_stations(st),
            ViewRef::Me(c, st) => Record::of_continuous(c).with_stations(st),
        }
    }
    fn derivatives(self) -> avalanche_simsol::model::State {
        match self {
            ViewRef::Cs(sim, _) => Continuous::from_simulation(sim).derivatives(),
            ViewRef::Me(c, _) => c.derivatives(),
        }
    }
    fn indicators(self) -> [f64; N_INDICATORS] {
        match self {
            ViewRef::Cs(sim, st) => indicators(&Continuous::from_simulation(sim), st),
            ViewRef::Me(c, st) => indicators(c, st),
        }
    }
}

/// A step's failure in the FMU's words.
fn step_error(e: &SimError, t: f64, t_end: f64, at: f64, max_steps: u64) -> String {
    match e {
        SimError::WorkLimit { limit: Limit::Steps(n), .. } => format!(
            "the step from {t} s to {t_end} s stopped after {n} integrator steps at t = {at} s: the work bound \
             `run.max_steps` = {max_steps} per step is used up; raise `run.max_steps` or take shorter communication steps"
        ),
        SimError::Parameter(p) => core_error(p),
        other => format!("the step from {t} s to {t_end} s failed at t = {at} s: {other}"),
    }
}

fn sim_error(e: &SimError) -> String {
    match e {
        SimError::Parameter(p) => core_error(p),
        other => other.to_string(),
    }
}

/// A run that could not start, in the FMU's words.
fn start_error(e: StartError) -> String {
    match e {
        StartError::Sim(e) => sim_error(&e),
        StartError::Field(e) => stations_field_error(e),
    }
}

fn stations_field_error(e: FieldError) -> String {
    format!("the probes and sections: {e}")
}

fn stations_error(e: &StepError) -> String {
    match e {
        StepError::Sim(e) => sim_error(e),
        other => other.to_string(),
    }
}

fn log_event(logger: &Logger, e: &Event, time_scale: f64) {
    logger.log(Status::Ok, Category::Events, &format!("time {:.9} s, dimensionless {e}", e.t * time_scale));
}

impl Instance {
    pub fn new(logger: Logger, logging_on: bool, interface: Interface) -> Instance {
        Instance { logger, logging_on_at_start: logging_on, model: FmuState::initial(interface), inputs_pending: true }
    }

    pub fn version(&self) -> Version {
        self.model.interface.version()
    }

    pub fn log(&self, status: Status, cat: Category, msg: &str) {
        self.logger.log(status, cat, msg);
    }

    /// Runs `call` under the state machine: an illegal call, or a body that fails, logs the reason
    /// and puts the instance into the version's error state; in `fatal` only fmi2Fatal answers.
    #[inline(always)]
    pub fn call(&mut self, call: Call, body: impl FnOnce(&mut Instance) -> Result<Status, String>) -> Status {
        let state = self.model.state;
        if state == MachineState::Fatal || !call.legal_in(self.model.interface, state) {
            return self.refuse(call);
        }
        match body(self) {
            Ok(s) => s,
            Err(msg) => self.fail(call, &msg),
        }
    }

    /// What [`Instance::call`] answers a call the state machine refuses: in `fatal` only
    /// fmi2Fatal; elsewhere the illegal call is logged and the instance enters the version's
    /// error state.
    #[cold]
    #[inline(never)]
    fn refuse(&mut self, call: Call) -> Status {
        let (state, v) = (self.model.state, self.version());
        if state == MachineState::Fatal {
            self.log(
                Status::Fatal,
                Category::StatusError,
                &format!("{}: the instance is in state fatal after an internal error", call.name(v)),
            );
            return Status::Fatal;
        }
        self.log(
            Status::Error,
            Category::StatusError,
            &format!("{}: illegal call in state {} ({})", call.name(v), state.name(v), self.model.interface.name()),
        );
        self.model.state = self.model.interface.on_error();
        Status::Error
    }

    /// What [`Instance::call`] answers a body that failed with `msg`: logged, and the instance
    /// enters the version's error state.
    #[cold]
    #[inline(never)]
    fn fail(&mut self, call: Call, msg: &str) -> Status {
        self.log(Status::Error, Category::StatusError, &format!("{}: {msg}", call.name(self.version())));
        self.model.state = self.model.interface.on_error();
        Status::Error
    }

    fn initialized(&self) -> bool {
        !matches!(self.model.state, MachineState::Instantiated | MachineState::InitializationMode)
    }

    fn time_scale(&self) -> f64 {
        (self.model.settings.get(avalanche_simsol::model::ParamId::SemiLength)
            / self.model.settings.get(avalanche_simsol::model::ParamId::Gravity))
        .sqrt()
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
            let spec = avalanche_simsol::model::ParamId::Rtol.spec();
            if spec.check(tol).is_err() {
                return Err(format!(
                    "tolerance = {tol} is out of range: allowed {} (a relative tolerance, as the parameter `run.rtol`)",
                    spec.allowed()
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

    /// The run the current settings start, at the start time, with its stations followed from
    /// the release (a probe reached before a later start has its arrival located there).
    fn build(&self, on_event: &mut dyn FnMut(&Event)) -> Result<View, String> {
        let settings = &self.model.settings;
        let plan = settings.plan(self.model.experiment.tolerance).map_err(|e| core_error(&e))?;
        let field = settings.field()?;
        let ts = plan.params.scales.time();
        let t0 = self.model.experiment.start / ts;
        let budget = Budget { max_steps: plan.options.max_steps, ..Budget::default() };
        let to_start = |e: StepError| format!("advancing to startTime: {}", stations_error(&e));
        if self.model.interface.model_exchange() {
            let c = Continuous::new_with(plan.params, plan.options, t0, on_event)
                .map_err(|e| format!("at startTime: {}", sim_error(&e)))?;
            let Start { sim: mut release, stations } =
                runner::start(&plan, &field, Follow::Stations, f64::INFINITY, &mut |_| {}).map_err(start_error)?;
            let mut stations = stations.expect("the stations are followed");
            if stations.waiting() && t0 > 0.0 {
                // The same steps as the view's to its start, for the arrivals before it (its
                // events were reported there).
                stations.advance(&mut release, t0, &mut |_| {}, &budget).map_err(to_start)?;
            }
            return Ok(View::Me(c, stations));
        }
        // No integrator step beyond the experiment's end.
        let horizon = self.model.experiment.stop.map_or(f64::INFINITY, |stop| stop / ts);
        let Start { mut sim, stations } =
            runner::start(&plan, &field, Follow::Stations, horizon, on_event).map_err(start_error)?;
        let mut stations = stations.expect("the stations are followed");
        stations.advance(&mut sim, t0, on_event, &budget).map_err(to_start)?;
        Ok(View::Cs(sim, stations))
    }

    /// The run now, or the provisional one of the settings.
    fn view(&self) -> Result<View, String> {
        match self.model.run {
            Run::Cs(sim, st) => Ok(View::Cs(sim, st)),
            Run::Me(c, st) => Ok(View::Me(c, st)),
            Run::None => self.build(&mut |_| {}).map_err(|e| format!("cannot compute outputs: {e}")),
        }
    }

    /// Logs the validity warnings when the conditions stop holding; remembers the new value.
    #[inline]
    fn track_validity(&mut self, first: bool) {
        let validity = match &self.model.run {
            Run::Cs(sim, _) => sim.validity(),
            Run::Me(c, _) => c.validity(),
            Run::None => return,
        };
        let valid = validity.valid();
        if first || valid != self.model.valid {
            let validity = *validity;
            self.say_validity(first, valid, &validity);
        }
        // Otherwise nothing to say (every step of a run that stays valid, or stays invalid).
    }

    /// What [`Instance::track_validity`] logs where there is something to say.
    #[cold]
    fn say_validity(&mut self, first: bool, valid: bool, validity: &Validity) {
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
        let view = {
            let me = &*self;
            let ts = me.time_scale();
            me.build(&mut |e| log_event(&me.logger, e, ts))?
        };
        self.model.run = match view {
            View::Cs(sim, st) => Run::Cs(sim, st),
            View::Me(c, st) => Run::Me(c, st),
        };
        self.model.time = self.model.experiment.start;
        self.track_validity(true);
        self.model.state = self.model.interface.initialized();
        Ok(Status::Ok)
    }

    pub fn terminate(&mut self) -> Result<Status, String> {
        self.model.state = MachineState::Terminated;
        Ok(Status::Ok)
    }

    /// Puts `model` in place of the instance's (a restored FMU state).
    pub fn restore(&mut self, model: FmuState) {
        self.model = model;
        self.inputs_pending = true;
    }

    pub fn reset(&mut self) -> Result<Status, String> {
        self.restore(FmuState::initial(self.model.interface));
        self.logger.flags = Flags::at_instantiation(self.logging_on_at_start);
        Ok(Status::Ok)
    }

    /// The variable of `vr`, checked to be reachable by `access`.
    pub(crate) fn variable(&self, vr: u32, access: Access) -> Result<&'static Variable, String> {
        let v = self.version();
        let var = by_vr(vr).ok_or_else(|| {
            format!("unknown value reference {vr}: no variable of the FMU has it (see its modelDescription.xml)")
        })?;
        if !access.fits(var.ty, v) {
            let family = Access::of(var.ty, v).name(v);
            let p = if v == Version::Fmi2 { "fmi2" } else { "fmi3" };
            return Err(format!(
                "value reference {vr} is `{}`, of type {}: use {p}Get{family}/{p}Set{family}",
                var.name,
                var.ty.name(v)
            ));
        }
        Ok(var)
    }

    /// Reads variables as numbers (the caller converts them to the C type of `access`). No
    /// computed Real leaves with success unless it is finite.
    pub fn get(&self, access: Access, vrs: &[u32], out: &mut dyn FnMut(usize, f64)) -> Result<Status, String> {
        // The record, derivatives and indicators, each computed once per call when first needed,
        // from the run in place (or a provisional one before it exists).
        let mut provisional = None;
        let mut view: Option<ViewRef> = match &self.model.run {
            Run::Cs(sim, st) => Some(ViewRef::Cs(sim, st)),
            Run::Me(c, st) => Some(ViewRef::Me(c, st)),
            Run::None => None,
        };
        let mut record = None;
        let mut rates = None;
        let mut indicators = None;
        for (k, &vr) in vrs.iter().enumerate() {
            let var = self.variable(vr, access)?;
            if let Role::Setting(spec) = var.role {
                out(k, self.model.settings.get(spec.id()));
                continue;
            }
            if view.is_none() {
                view = Some(provisional.insert(self.view()?).as_ref());
            }
            let Some(v) = view else { continue };
            let value = match var.role {
                Role::Output { output, .. } => output.value(record.get_or_insert_with(|| v.record())).number(),
                Role::Derivative(s) => {
                    let d = rates.get_or_insert_with(|| v.derivatives());
                    d[STATES[s].index] / self.time_scale()
                }
                Role::Indicator(i) => indicators.get_or_insert_with(|| v.indicators())[i],
                Role::Setting(_) => continue,
            };
            if !value.is_finite() {
                return Err(format!(
                    "`{}` = {value} at time {} s is not finite: the state is not one the model can be evaluated at",
                    var.name, self.model.time
                ));
            }
            out(k, value);
        }
        Ok(Status::Ok)
    }

    /// Sets variables: checks every value first and changes nothing unless all are good.
    pub fn set(&mut self, access: Access, vrs: &[u32], value: &dyn Fn(usize) -> f64) -> Result<Status, String> {
        let initialized = self.initialized();
        let v = self.version();
        let state = self.model.state;
        let mut s = self.model.settings;
        let mut states = Vec::new();
        for (k, &vr) in vrs.iter().enumerate() {
            let var = self.variable(vr, access)?;
            let x = value(k);
            match var.role {
                Role::Setting(spec) => {
                    if var.causality == Causality::Parameter && initialized {
                        return Err(format!(
                            "`{}` is a fixed parameter: it can be set before initialization only, not in {}",
                            var.name,
                            state.name(v)
                        ));
                    }
                    spec.check(x).map_err(|e| format!("{e} (the value set: {x:?})"))?;
                    s.set(spec.id(), x);
                }
                Role::Output { state: Some(k), .. }
                    if self.model.interface.model_exchange() && state == MachineState::ContinuousTimeMode =>
                {
                    if !x.is_finite() {
                        return Err(format!("`{}` = {x} is not a finite state", var.name));
                    }
                    states.push((STATES[k].index, x));
                }
                _ => {
                    return Err(format!("`{}` is an {} and cannot be set", var.name, var.causality.name()));
                }
            }
        }
        let model = &mut self.model;
        match &mut model.run {
            // Co-Simulation: the new inputs must suit the fixed parameters now; they act from the
            // next communication point on.
            Run::Cs(sim, _) => s.tunables(sim.params()).validate(sim.params().phi).map_err(|e| core_error(&e))?,
            // Model Exchange: they act at once.
            Run::Me(c, _) => {
                let tunables = s.tunables(c.params());
                c.set_tunables_with(tunables).map_err(|e| sim_error(&e))?;
                let mut y = *c.state();
                for (i, x) in states {
                    y[i] = x;
                }
                c.set_state(y)?;
            }
            Run::None => {}
        }
        model.settings = s;
        self.inputs_pending = true;
        Ok(Status::Ok)
    }

    #[inline(always)]
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<Status, String> {
        if !(h > 0.0 && h < f64::INFINITY) {
            return Err(format!("communicationStepSize = {h} s must be a finite number > 0"));
        }
        // The usual call goes on from exactly the FMU's time.
        if !(t.is_finite() && (t == self.model.time || near(t, self.model.time))) {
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
        let Instance { logger, model, inputs_pending, .. } = self;
        let Run::Cs(sim, stations) = &mut model.run else {
            return Err("no simulation to step".into());
        };
        let ts = sim.params().scales.time();
        let on_event = &mut |e: &Event| log_event(logger, e, ts);
        // The inputs were checked when they were set; they act from this communication point on.
        if *inputs_pending {
            let tunables = model.settings.tunables(sim.params());
            if tunables != sim.params().tunables {
                sim.set_tunables_with(tunables, on_event).map_err(|e| sim_error(&e))?;
            }
            *inputs_pending = false;
        }
        let target = (t_end / ts).max(sim.t());
        let max_steps = sim.options().max_steps;
        // Advanced in place (a copy of the whole simulation per step would cost more than the
        // step itself at small h), the probes' arrivals located on its steps: after a failure
        // the instance is in its error state and its outputs show where the integrator stopped;
        // restoring an FMU state or a reset goes on.
        stations.advance(sim, target, on_event, &Budget { max_steps, ..Budget::default() }).map_err(|e| match e {
            StepError::Sim(e) => step_error(&e, t, t_end, sim.t() * ts, max_steps),
            other => format!("the step from {t} s to {t_end} s: {other}"),
        })?;
        model.time = t_end;
        self.track_validity(false);
        Ok(Status::Ok)
    }

    /// `fmi2Get*Status`: this FMU never returns fmi2Pending or fmi2Discard from fmi2DoStep.
    pub fn status(&self, kind: StatusKind, asked: Access) -> Result<(Status, f64), String> {
        match (kind, asked) {
            (StatusKind::LastSuccessfulTime, Access::Float64) => Ok((Status::Ok, self.model.time)),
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

    // --- Model Exchange ---------------------------------------------------------------------

    fn continuous(&mut self) -> Result<&mut Continuous, String> {
        match &mut self.model.run {
            Run::Me(c, _) => Ok(c),
            _ => Err("no Model Exchange run".into()),
        }
    }

    fn check_len(n: usize, expected: usize, what: &str) -> Result<(), String> {
        if n != expected {
            return Err(format!("{what} has {n} elements, but the FMU has {expected}"));
        }
        Ok(())
    }

    pub fn set_time(&mut self, time: f64) -> Result<Status, String> {
        // Any finite time: an integrator's stages may lie past the stop time (CVode steps beyond
        // its output time and interpolates back).
        if !time.is_finite() {
            return Err(format!("time = {time} s is not a finite time"));
        }
        let ts = self.time_scale();
        self.continuous()?.set_time(time / ts);
        self.model.time = time;
        Ok(Status::Ok)
    }

    pub fn set_continuous_states(&mut self, x: &[f64]) -> Result<Status, String> {
        Self::check_len(x.len(), STATES.len(), "the state vector")?;
        if let Some(k) = x.iter().position(|v| !v.is_finite()) {
            return Err(format!("state {k} (`{}`) = {} is not finite", STATES[k].output, x[k]));
        }
        let c = self.continuous()?;
        let mut y = *c.state();
        for (s, v) in STATES.iter().zip(x) {
            y[s.index] = *v;
        }
        c.set_state(y)?;
        Ok(Status::Ok)
    }

    /// `f` of the continuous view and the stations now: the run's (borrowed: this is the
    /// integrator's inner loop), or the provisional one before it exists.
    pub(crate) fn with_continuous<R>(&self, f: impl FnOnce(&Continuous, &Stations) -> R) -> Result<R, String> {
        match &self.model.run {
            Run::Me(c, st) => Ok(f(c, st)),
            _ => {
                let view = self.view()?;
                Ok(f(&view.continuous(), view.stations()))
            }
        }
    }

    pub fn get_continuous_states(&self, out: &mut [f64]) -> Result<Status, String> {
        Self::check_len(out.len(), STATES.len(), "the state vector")?;
        self.with_continuous(|c, _| {
            for (o, s) in out.iter_mut().zip(STATES) {
                *o = c.state()[s.index];
            }
        })?;
        Ok(Status::Ok)
    }

    pub fn get_derivatives(&self, out: &mut [f64]) -> Result<Status, String> {
        Self::check_len(out.len(), STATES.len(), "the derivative vector")?;
        let finite = self.with_continuous(|c, _| {
            let d = c.derivatives();
            let ts = c.params().scales.time();
            for (o, s) in out.iter_mut().zip(STATES) {
                *o = d[s.index] / ts;
            }
            out.iter().all(|v| v.is_finite()).then_some(()).ok_or(*c.state())
        })?;
        if let Err(y) = finite {
            return Err(format!(
                "the derivatives at time {} s and the states set, {:?}, are not finite: the importer's integrator \
                 left the states the model is defined at (reduce its step size or tolerance)",
                self.model.time,
                y.as_slice()
            ));
        }
        Ok(Status::Ok)
    }

    pub fn get_event_indicators(&self, out: &mut [f64]) -> Result<Status, String> {
        Self::check_len(out.len(), N_INDICATORS, "the event indicator vector")?;
        let z = self.with_continuous(indicators)?;
        out.copy_from_slice(&z);
        if z.iter().any(|v| !v.is_finite()) {
            return Err(format!("the event indicators at time {} s are not finite: {z:?}", self.model.time));
        }
        Ok(Status::Ok)
    }

    pub fn get_nominals(&self, out: &mut [f64]) -> Result<Status, String> {
        Self::check_len(out.len(), STATES.len(), "the nominal vector")?;
        // The dimensionless states are of order 1.
        out.fill(1.0);
        Ok(Status::Ok)
    }

    pub fn enter_event_mode(&mut self) -> Result<Status, String> {
        self.model.state = MachineState::EventMode;
        Ok(Status::Ok)
    }

    pub fn enter_continuous_time_mode(&mut self) -> Result<Status, String> {
        self.model.state = MachineState::ContinuousTimeMode;
        Ok(Status::Ok)
    }

    /// The event update at the importer's time and states: the switches, then the arrivals at
    /// the probes the pile covers now.
    pub fn update_discrete_states(&mut self) -> Result<EventUpdate, String> {
        let ts = self.time_scale();
        let Instance { logger, model, .. } = self;
        let Run::Me(c, stations) = &mut model.run else { return Err("no Model Exchange run".into()) };
        let values_changed = c.update(&mut |e| log_event(logger, e, ts));
        stations.arrive(c.t(), c.state());
        let next_event_time = c.next_time_event().map(|t| t * ts);
        self.track_validity(false);
        Ok(EventUpdate { values_changed, next_event_time })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::log::Callback;
    use crate::variables::variables;
    use avalanche_simsol::model::ParamId;
    use std::ffi::CString;

    fn instance(i: Interface) -> Instance {
        let logger = Logger {
            callback: Callback::Fmi2(None),
            env: std::ptr::null_mut(),
            instance_name: CString::new("t").unwrap(),
            flags: Flags::all(true),
        };
        Instance::new(logger, true, i)
    }

    fn initialized(i: Interface) -> Instance {
        let mut inst = instance(i);
        assert_eq!(inst.call(Call::EnterInitializationMode, Instance::enter_initialization_mode), Status::Ok);
        assert_eq!(inst.call(Call::ExitInitializationMode, Instance::exit_initialization_mode), Status::Ok);
        inst
    }

    fn vr(name: &str) -> u32 {
        crate::variables::by_name(name).unwrap().vr
    }

    /// An input set between steps acts from the next step on, and only then; a state restored
    /// brings its own inputs, which act from its next step, whatever was set before.
    #[test]
    fn inputs_act_from_the_next_step_and_a_restored_state_brings_its_own() {
        let mut i = initialized(Interface::Fmi2Cs);
        let slope = |i: &Instance| {
            let Run::Cs(sim, _) = &i.model.run else { panic!() };
            sim.params().tunables.zeta
        };
        let step = |i: &mut Instance, t: f64| assert_eq!(i.call(Call::DoStep, |inst| inst.do_step(t, 1.0)), Status::Ok);
        let set = |i: &mut Instance, deg: f64| {
            let x = deg.to_radians();
            assert_eq!(
                i.call(Call::Set(Access::Float64), |inst| inst.set(Access::Float64, &[vr("slope.angle")], &|_| x)),
                Status::Ok
            );
        };
        step(&mut i, 0.0);
        let (before, saved) = (slope(&i), i.model);
        set(&mut i, 39.0);
        assert_eq!(slope(&i), before, "an input acts from the next communication point, not when it is set");
        step(&mut i, 1.0);
        assert_eq!(slope(&i), 39f64.to_radians());
        step(&mut i, 2.0);
        assert_eq!(slope(&i), 39f64.to_radians(), "a step with no input set keeps the inputs");
        // The state saved before the input was set: its slope acts again from its next step.
        set(&mut i, 38.0);
        i.restore(saved);
        step(&mut i, 1.0);
        assert_eq!(slope(&i), before);
        // A state whose settings were set after its run last took them (saved between a set and
        // the next step) applies them at its next step.
        set(&mut i, 37.0);
        let pending = i.model;
        step(&mut i, 2.0);
        i.restore(pending);
        step(&mut i, 2.0);
        assert_eq!(slope(&i), 37f64.to_radians());
    }

    /// A solver failure inside a step is fmi2Error naming the step, and the instance is in `error`.
    #[test]
    fn a_failed_step_is_an_error_and_leaves_the_instance_in_error() {
        let mut i = initialized(Interface::Fmi2Cs);
        let Run::Cs(sim, st) = i.model.run else { panic!() };
        let mut opts = *sim.options();
        // A step-size limit below the time axis' resolution: the integrator fails at its first step.
        opts.tol.h_max = 1e-20;
        i.model.run = Run::Cs(Simulation::new(*sim.params(), opts).unwrap(), st);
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
    fn a_long_step_with_a_small_max_steps_is_an_error_that_names_the_bound() {
        let mut i = instance(Interface::Fmi2Cs);
        assert_eq!(i.set(Access::Int32, &[vr("run.max_steps")], &|_| 5.0), Ok(Status::Ok));
        i.call(Call::EnterInitializationMode, Instance::enter_initialization_mode);
        i.call(Call::ExitInitializationMode, Instance::exit_initialization_mode);
        let mut msg = String::new();
        let s = i.call(Call::DoStep, |inst| inst.do_step(0.0, 60.0).inspect_err(|e| msg = e.clone()));
        assert_eq!(s, Status::Error);
        assert!(msg.contains("stopped after 5 integrator steps") && msg.contains("raise `run.max_steps`"), "{msg}");
    }

    #[test]
    fn every_variable_reads_in_initialization_mode_from_a_provisional_run() {
        for interface in Interface::ALL {
            let mut i = instance(interface);
            i.call(Call::EnterInitializationMode, Instance::enter_initialization_mode);
            let vrs: Vec<u32> = variables().iter().filter(|v| v.ty == VarType::Real).map(|v| v.vr).collect();
            let mut got = vec![f64::NAN; vrs.len()];
            assert_eq!(i.get(Access::Float64, &vrs, &mut |k, v| got[k] = v), Ok(Status::Ok));
            let xi = vrs.iter().position(|v| *v == vr("friction.voellmy_xi")).unwrap();
            assert!(got.iter().enumerate().all(|(k, v)| v.is_finite() || k == xi), "{got:?}");
            assert!(matches!(i.model.run, Run::None));
        }
    }

    #[test]
    fn declared_bounds_are_accepted_and_a_tiny_gravity_is_refused_at_set_time() {
        let mut i = instance(Interface::Fmi2Cs);
        for name in ["slope.angle", "pile.height", "pile.gravity", "run.max_steps"] {
            let var = crate::variables::by_name(name).unwrap();
            let r = var.range.unwrap();
            let a = if var.ty == VarType::Integer { Access::Int32 } else { Access::Float64 };
            assert_eq!(i.set(a, &[var.vr], &|_| r.max), Ok(Status::Ok), "{name} max");
            assert_eq!(i.set(a, &[var.vr], &|_| r.min), Ok(Status::Ok), "{name} min");
        }
        let e = i.set(Access::Float64, &[vr("pile.gravity")], &|_| 1e-308).unwrap_err();
        assert!(e.contains("`pile.gravity`") && e.contains("out of range") && e.contains("1e-308"), "{e}");
        assert_eq!(i.model.settings.get(ParamId::Gravity), 0.001);
    }

    #[test]
    fn a_state_output_is_settable_in_continuous_time_mode_only() {
        let mut i = initialized(Interface::Fmi2Me);
        let e = i.set(Access::Float64, &[vr("g")], &|_| 1.5).unwrap_err();
        assert!(e.contains("`g` is an output"), "{e}");
        i.model.state = MachineState::ContinuousTimeMode;
        assert_eq!(i.set(Access::Float64, &[vr("g")], &|_| 1.5), Ok(Status::Ok));
        let Run::Me(c, _) = i.model.run else { panic!() };
        assert_eq!(c.state()[avalanche_simsol::model::G], 1.5);
        assert!(i.set(Access::Float64, &[vr("g")], &|_| f64::NAN).unwrap_err().contains("not a finite state"));
        let mut cs = initialized(Interface::Fmi2Cs);
        assert!(cs.set(Access::Float64, &[vr("g")], &|_| 1.5).unwrap_err().contains("`g` is an output"));
    }

    /// Model Exchange: the arrival indicator of the probe in use is the coverage there (the
    /// others 1), and an event update at states past the arrival records it at the importer's
    /// time.
    #[test]
    fn model_exchange_watches_each_probe_and_records_its_arrival_at_an_event() {
        let mut i = instance(Interface::Fmi2Me);
        assert_eq!(i.set(Access::Int32, &[vr("probe_count")], &|_| 1.0), Ok(Status::Ok));
        assert_eq!(i.set(Access::Float64, &[vr("probe[0].x")], &|_| 300.0), Ok(Status::Ok));
        assert!(i.set(Access::Int32, &[vr("probe_count")], &|_| 5.0).unwrap_err().contains("out of range"));
        i.call(Call::EnterInitializationMode, Instance::enter_initialization_mode);
        i.call(Call::ExitInitializationMode, Instance::exit_initialization_mode);
        let n = INDICATORS.len();
        let mut z = [0.0; N_INDICATORS];
        i.get_event_indicators(&mut z).unwrap();
        assert!(z[n] < 0.0 && z[n + 1..].iter().all(|v| *v == 1.0), "{z:?}");
        assert!(i.get_event_indicators(&mut [0.0; 4]).unwrap_err().contains("has 4 elements, but the FMU has 8"));
        let reals = |i: &Instance, names: &[&str]| {
            let mut v = vec![f64::NAN; names.len()];
            let vrs: Vec<u32> = names.iter().map(|n| vr(n)).collect();
            i.get(Access::Float64, &vrs, &mut |k, x| v[k] = x).unwrap();
            v
        };
        assert_eq!(reals(&i, &["probe[0].arrival_time"]), [-1.0]);
        // The importer's states at 20 s, the pile over the probe: the simulation's there.
        let Run::Me(c, _) = i.model.run else { panic!() };
        let mut sim = Simulation::new(*c.params(), *c.options()).unwrap();
        sim.advance_to(20.0 / c.params().scales.time()).unwrap();
        i.model.state = MachineState::ContinuousTimeMode;
        i.set_time(20.0).unwrap();
        let y: Vec<f64> = STATES.iter().map(|s| sim.state()[s.index]).collect();
        i.set_continuous_states(&y).unwrap();
        i.get_event_indicators(&mut z).unwrap();
        assert!(z[n] > 0.0, "{z:?}");
        assert_eq!(reals(&i, &["probe[0].arrival_time"]), [-1.0], "nothing discrete changes outside Event Mode");
        i.enter_event_mode().unwrap();
        i.update_discrete_states().unwrap();
        let [t] = reals(&i, &["probe[0].arrival_time"])[..] else { panic!() };
        assert!((t - 20.0).abs() < 1e-12, "{t}");
        i.get_event_indicators(&mut z).unwrap();
        assert_eq!(z[n], 1.0, "held once arrived");
    }

    /// A value reference of another type is refused in the version's own type names.
    #[test]
    fn a_wrong_type_is_named_as_each_version_names_it() {
        for (interface, message) in [
            (Interface::Fmi2Cs, "`run.max_steps`, of type Integer: use fmi2GetInteger/fmi2SetInteger"),
            (Interface::Fmi3Cs, "`run.max_steps`, of type Int32: use fmi3GetInt32/fmi3SetInt32"),
            (Interface::Fmi3Me, "`x_c`, of type Float64: use fmi3GetFloat64/fmi3SetFloat64"),
        ] {
            let i = instance(interface);
            let name = if message.contains("x_c") { "x_c" } else { "run.max_steps" };
            let access = if name == "x_c" { Access::Int32 } else { Access::Float64 };
            let e = i.get(access, &[vr(name)], &mut |_, _| {}).unwrap_err();
            assert!(e.contains(message), "{e}");
        }
    }

    #[test]
    fn a_state_restored_from_another_interface_is_refused() {
        let mut m = initialized(Interface::Fmi2Cs).model;
        m.interface = Interface::Fmi2Me;
        assert!(m.check().unwrap_err().contains("is not one of FMI 2.0 Model Exchange"));
        m.state = MachineState::Terminated;
        assert!(m.check().unwrap_err().contains("Co-Simulation run in a Model Exchange"));
        let mut m = initialized(Interface::Fmi2Me).model;
        m.check().unwrap();
        m.settings.set(ParamId::Height, 20.0);
        assert!(m.check().unwrap_err().contains("not those of its settings"));
    }
}
