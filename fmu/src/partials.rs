//! Partial derivatives for Model Exchange (fmi2GetDirectionalDerivative,
//! fmi3GetDirectionalDerivative, fmi3GetAdjointDerivative): of the Real outputs and the state
//! derivatives (the unknowns of `<ModelStructure>`) with respect to the continuous states and the
//! Real inputs (the knowns), at the importer's time and states, in the regime and mode now.
//!
//! - derivatives by states: the core's analytic Jacobian ([`Continuous::jacobian`]: zero at rest,
//!   deposited and on the early-time series, whose rates depend on time alone), per second;
//! - derivatives by inputs: the derivatives' change when the input changes, as a set of the input
//!   changes them (a Richardson-extrapolated central difference, one-sided at a bound of the
//!   input's range: error of order 1e-10 relative);
//! - outputs by states: the same difference of the output (a state output by its own state: 1);
//! - outputs by inputs: 0 (no output depends on an input at the same instant).
//!
//! What `<ModelStructure>` declares independent comes out exactly 0 (tested against it).

use crate::instance::Instance;
use crate::state_machine::Access;
use crate::variables::{Causality, Role, Setting, Settings};
use avalanche_simsol::continuous::{Continuous, STATES};
use avalanche_simsol::field::stations::Stations;
use avalanche_simsol::outputs::Record;

/// An unknown: the derivative of `STATES[k]`, or an output (`state`: its position in `STATES`
/// if it is a continuous state).
#[derive(Clone, Copy)]
enum Unknown {
    Derivative(usize),
    Output(&'static avalanche_simsol::outputs::Output, Option<usize>),
}

/// A known: the continuous state `STATES[k]`, or an input.
#[derive(Clone, Copy)]
enum Known {
    State(usize),
    Input(Setting),
}

/// The central difference of `f` at `x` with step `h`, extrapolated (Richardson) from h and h/2;
/// one-sided (second order, extrapolated) where `f` is not defined on one side.
fn difference(f: &dyn Fn(f64) -> Option<Vec<f64>>, x: f64, h: f64) -> Option<Vec<f64>> {
    let combine = |a: &[f64], b: &[f64], ka: f64, kb: f64, d: f64| -> Vec<f64> {
        a.iter().zip(b).map(|(a, b)| (ka * a + kb * b) / d).collect()
    };
    let central = |h: f64| Some(combine(&f(x + h)?, &f(x - h)?, 1.0, -1.0, 2.0 * h));
    let one_sided = |h: f64| {
        let (f0, f1, f2) = (f(x)?, f(x + h)?, f(x + 2.0 * h)?);
        Some((0..f0.len()).map(|i| (-3.0 * f0[i] + 4.0 * f1[i] - f2[i]) / (2.0 * h)).collect::<Vec<f64>>())
    };
    let (coarse, fine) = match (central(h), central(h / 2.0)) {
        (Some(c), Some(f)) => (c, f),
        _ => match (one_sided(h), one_sided(h / 2.0)) {
            (Some(c), Some(f)) => (c, f),
            _ => (one_sided(-h)?, one_sided(-h / 2.0)?),
        },
    };
    Some(combine(&fine, &coarse, 4.0, -1.0, 3.0))
}

/// The step of a difference at `x`.
fn step(x: f64) -> f64 {
    1e-3 * x.abs().max(1e-2)
}

impl Instance {
    fn unknown(&self, vr: u32) -> Result<Unknown, String> {
        let var = self.variable(vr, Access::Float64)?;
        match var.role {
            Role::Derivative(k) => Ok(Unknown::Derivative(k)),
            Role::Output { output, state } if var.causality == Causality::Output => Ok(Unknown::Output(output, state)),
            _ => Err(format!(
                "`{}` is not an unknown of <ModelStructure>: partial derivatives are of the Real outputs and the state derivatives",
                var.name
            )),
        }
    }

    fn known(&self, vr: u32) -> Result<Known, String> {
        let var = self.variable(vr, Access::Float64)?;
        match var.role {
            Role::Output { state: Some(k), .. } => Ok(Known::State(k)),
            Role::Setting(spec) if var.causality == Causality::Input => Ok(Known::Input(spec)),
            _ => Err(format!(
                "`{}` is neither a continuous state nor an input: partial derivatives are with respect to those",
                var.name
            )),
        }
    }

    /// The matrix of ∂ `unknowns[i]` / ∂ `knowns[j]` now, row by row.
    pub fn partials(&self, unknowns: &[u32], knowns: &[u32]) -> Result<Vec<f64>, String> {
        if !self.model.interface.model_exchange() {
            return Err(
                "Co-Simulation provides no partial derivatives (providesDirectionalDerivative(s) = false); Model Exchange does"
                    .into(),
            );
        }
        let unknowns = unknowns.iter().map(|&vr| self.unknown(vr)).collect::<Result<Vec<_>, _>>()?;
        let knowns = knowns.iter().map(|&vr| self.known(vr)).collect::<Result<Vec<_>, _>>()?;
        let settings = self.model.settings;
        let j = self.with_continuous(|c, st| partials(c, st, &settings, &unknowns, &knowns))??;
        if let Some(k) = j.iter().position(|v| !v.is_finite()) {
            return Err(format!(
                "the partial derivative {} by {} at time {} s is not finite ({}): the model is not differentiable at these \
                 states (a pile starting from rest, u_c = 0, or an input at the edge of its range)",
                k / knowns.len().max(1),
                k % knowns.len().max(1),
                self.model.time,
                j[k]
            ));
        }
        Ok(j)
    }
}

/// The values of every unknown at `c` (outputs from the record with the stations).
fn values(c: &Continuous, st: &Stations, unknowns: &[Unknown]) -> Vec<f64> {
    let ts = c.params().scales.time();
    let d = c.derivatives();
    let r = Record::of_continuous(c).with_stations(st);
    unknowns
        .iter()
        .map(|u| match u {
            Unknown::Derivative(k) => d[STATES[*k].index] / ts,
            Unknown::Output(o, _) => o.value(&r).number(),
        })
        .collect()
}

fn partials(
    c: &Continuous,
    st: &Stations,
    settings: &Settings,
    unknowns: &[Unknown],
    knowns: &[Known],
) -> Result<Vec<f64>, String> {
    let ts = c.params().scales.time();
    let jac = c.jacobian();
    let mut out = vec![0.0; unknowns.len() * knowns.len()];
    for (j, known) in knowns.iter().enumerate() {
        let column: Option<Vec<f64>> = match *known {
            Known::State(s) => {
                let i = STATES[s].index;
                let x = c.state()[i];
                let at = |v: f64| {
                    let mut c = *c;
                    let mut y = *c.state();
                    y[i] = v;
                    c.set_state(y).ok()?;
                    Some(values(&c, st, unknowns))
                };
                // Only the outputs that are not states need the difference.
                let needs = unknowns.iter().any(|u| matches!(u, Unknown::Output(_, None)));
                let diff = if needs { difference(&at, x, step(x)) } else { Some(vec![0.0; unknowns.len()]) };
                diff.map(|d| {
                    unknowns
                        .iter()
                        .zip(d)
                        .map(|(u, d)| match *u {
                            Unknown::Derivative(k) => jac[(STATES[k].index, i)] / ts,
                            Unknown::Output(_, Some(k)) => f64::from(k == s),
                            Unknown::Output(_, None) => d,
                        })
                        .collect()
                })
            }
            Known::Input(spec) => {
                let x = settings.get(spec.id());
                if !x.is_finite() {
                    // ξ = INF (no drag): the drag π/(Ξ V) is flat there.
                    Some(vec![0.0; unknowns.len()])
                } else {
                    let at = |v: f64| {
                        spec.check(v).ok()?;
                        let mut s = *settings;
                        s.set(spec.id(), v);
                        let mut c = *c;
                        c.set_tunables_with(s.tunables(c.params())).ok()?;
                        Some(values(&c, st, unknowns))
                    };
                    difference(&at, x, step(x)).map(|d| {
                        unknowns
                            .iter()
                            .zip(d)
                            .map(|(u, d)| if matches!(u, Unknown::Derivative(_)) { d } else { 0.0 })
                            .collect()
                    })
                }
            }
        };
        let column = column.ok_or_else(|| {
            "a partial derivative cannot be formed: the states or inputs around the present ones are outside the model's \
             range"
                .to_string()
        })?;
        for (i, v) in column.into_iter().enumerate() {
            out[i * knowns.len() + j] = v;
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::instance::Run;
    use crate::log::{Callback, Flags, Logger};
    use crate::model_description::model_description;
    use crate::state_machine::{Interface, MachineState, Version};
    use crate::variables::{SettingId, by_name, variables};
    use avalanche_simsol::model::ParamId;
    use avalanche_simsol::{Mode, Simulation};
    use std::ffi::CString;

    fn instance(interface: Interface, settings: &[(SettingId, f64)]) -> Instance {
        let logger = Logger {
            callback: Callback::Fmi2(None),
            env: std::ptr::null_mut(),
            instance_name: CString::new("partials").unwrap(),
            flags: Flags::all(false),
        };
        let mut i = Instance::new(logger, false, interface);
        for (id, v) in settings {
            i.model.settings.set(*id, *v);
        }
        i
    }

    /// An ME instance of `settings` at dimensionless time `t`: the simulation's state there as
    /// the importer's (a probe in use at (150 m, 10 m)), or the release on its series at t = 0.
    fn at(settings: &[(SettingId, f64)], t: f64) -> (Instance, Mode) {
        let mut s = vec![(SettingId::ProbeCount, 1.0), (SettingId::ProbeX(0), 150.0), (SettingId::ProbeY(0), 10.0)];
        s.extend_from_slice(settings);
        let mut i = instance(Interface::Fmi2Me, &s);
        i.enter_initialization_mode().unwrap();
        i.exit_initialization_mode().unwrap();
        if t > 0.0 {
            let Run::Me(c, st) = i.model.run else { panic!() };
            let mut sim = Simulation::new(*c.params(), *c.options()).unwrap();
            sim.advance_to(t).unwrap();
            i.model.run = Run::Me(Continuous::from_simulation(&sim), st);
            i.model.time = t * c.params().scales.time();
        }
        i.model.state = MachineState::ContinuousTimeMode;
        let Run::Me(c, _) = i.model.run else { panic!() };
        (i, c.mode())
    }

    /// The cases: every deformation mode, the series, at rest and deposited.
    fn cases() -> Vec<(&'static str, Instance, Mode)> {
        let deg = |d: f64| d.to_radians();
        let early_switch = [
            (ParamId::Height, 3.476638911526655),
            (ParamId::SemiWidth, 1.0),
            (ParamId::VoellmyXi, f64::INFINITY),
            (ParamId::Slope, deg(28.94980065278213)),
            (ParamId::InternalFriction, deg(24.663817913591963)),
            (ParamId::BedFront, deg(14.496775401034615)),
            (ParamId::BedRear, deg(10.481922076034321)),
        ];
        let deposit = [(ParamId::Slope, deg(25.0)), (ParamId::InitialSpeed, 15.0), (ParamId::VoellmyXi, 500.0)];
        let mut out = Vec::new();
        for (name, settings, t) in [
            ("series", &[][..], 0.0),
            ("extend", &[][..], 1.0),
            ("stick", &[][..], 15.0),
            ("contract", &early_switch[..], 4.5),
            ("deposited", &deposit[..], 9.0),
            ("rest", &[(ParamId::Slope, deg(20.0))][..], 1.0),
        ] {
            let settings: Vec<(SettingId, f64)> = settings.iter().map(|&(id, v)| (id.into(), v)).collect();
            let (i, mode) = at(&settings, t);
            out.push((name, i, mode));
        }
        out
    }

    fn reals(i: &Instance, vrs: &[u32]) -> Vec<f64> {
        let mut v = vec![f64::NAN; vrs.len()];
        i.get(Access::Float64, vrs, &mut |k, x| v[k] = x).unwrap();
        v
    }

    /// The unknowns (Real outputs, derivatives) and knowns (states, inputs) of `<ModelStructure>`.
    fn unknowns_and_knowns() -> (Vec<u32>, Vec<u32>) {
        let unknowns = variables()
            .iter()
            .filter(|v| {
                v.ty == crate::variables::VarType::Real
                    && (v.causality == Causality::Output || matches!(v.role, Role::Derivative(_)))
            })
            .map(|v| v.vr)
            .collect();
        let knowns = variables()
            .iter()
            .filter(|v| v.state().is_some() || v.causality == Causality::Input)
            .map(|v| v.vr)
            .collect();
        (unknowns, knowns)
    }

    /// The dependencies `<ModelStructure>` of the FMI 3.0 description declares, by value reference.
    fn declared() -> std::collections::HashMap<u32, Vec<u32>> {
        let md = model_description(Version::Fmi3);
        let mut deps = std::collections::HashMap::new();
        for tag in ["<Output ", "<ContinuousStateDerivative "] {
            for line in md.lines().filter(|l| l.trim_start().starts_with(tag)) {
                let attr = |a: &str| line.split(&format!("{a}=\"")).nth(1).and_then(|r| r.split('"').next()).unwrap();
                let vr: u32 = attr("valueReference").parse().unwrap();
                deps.insert(vr, attr("dependencies").split_whitespace().map(|d| d.parse().unwrap()).collect());
            }
        }
        deps
    }

    /// Every partial derivative against a central difference of what the instance computes
    /// (states set, inputs set, through its own setters and getters), in every mode; and each
    /// one that is not zero declared in `<ModelStructure>`, each one that is not declared
    /// exactly zero.
    #[test]
    fn partial_derivatives_are_central_differences_in_every_mode_and_follow_the_model_structure() {
        let (unknowns, knowns) = unknowns_and_knowns();
        let deps = declared();
        for (name, mut i, mode) in cases() {
            let expected_mode = match name {
                "series" | "extend" => Mode::Extend,
                "stick" => Mode::Stick,
                "contract" => Mode::Contract,
                "deposited" => Mode::Deposited,
                _ => Mode::Rest,
            };
            assert_eq!(mode, expected_mode, "{name}");
            let j = i.partials(&unknowns, &knowns).unwrap_or_else(|e| panic!("{name}: {e}"));
            let base = reals(&i, &unknowns);
            for (c, &kvr) in knowns.iter().enumerate() {
                let var = crate::variables::by_vr(kvr).unwrap();
                let fd: Vec<f64> = if let Some(s) = var.state() {
                    let mut x = [0.0; 6];
                    i.get_continuous_states(&mut x).unwrap();
                    let h = 1e-6 * x[s].abs().max(1.0);
                    let mut side = |d: f64| {
                        let mut y = x;
                        y[s] += d;
                        i.set_continuous_states(&y).unwrap();
                        let v = reals(&i, &unknowns);
                        i.set_continuous_states(&x).unwrap();
                        v
                    };
                    let (p, m) = (side(h), side(-h));
                    p.iter().zip(&m).map(|(p, m)| (p - m) / (2.0 * h)).collect()
                } else {
                    let x = i.model.settings.get(var.spec().unwrap().id());
                    if !x.is_finite() {
                        vec![0.0; unknowns.len()]
                    } else {
                        let h = 1e-6 * x.abs().max(1.0);
                        let mut side = |d: f64| {
                            i.set(Access::Float64, &[kvr], &|_| x + d).unwrap();
                            let v = reals(&i, &unknowns);
                            i.set(Access::Float64, &[kvr], &|_| x).unwrap();
                            v
                        };
                        let (p, m) = (side(h), side(-h));
                        p.iter().zip(&m).map(|(p, m)| (p - m) / (2.0 * h)).collect()
                    }
                };
                for (r, &uvr) in unknowns.iter().enumerate() {
                    let (got, want) = (j[r * knowns.len() + c], fd[r]);
                    let scale = 1.0 + base[r].abs() + want.abs();
                    let what = format!("{name}: d {} / d {}", by_vr(uvr).unwrap().name, var.name);
                    assert!((got - want).abs() <= 1e-5 * scale, "{what}: {got} vs central difference {want}");
                    let listed = deps.get(&uvr).is_some_and(|d| d.contains(&kvr));
                    if !listed {
                        assert_eq!(got, 0.0, "{what} is not declared but {got}");
                        assert!(want.abs() <= 1e-9 * scale, "{what} is not declared but changes: {want}");
                    }
                }
            }
        }
    }

    use crate::variables::by_vr;

    /// Through the exported functions: directional = J seed, adjoint = seedᵀ J; Co-Simulation,
    /// a discrete unknown and a parameter as a known are refused.
    #[test]
    fn directional_and_adjoint_derivatives_through_the_exports() {
        use crate::ffi3::{fmi3GetAdjointDerivative, fmi3GetDirectionalDerivative};
        use crate::fmi3::{fmi3Error, fmi3OK};
        let (mut i, _) = at(&[], 1.0);
        i.model.interface = Interface::Fmi3Me;
        let vr = |n: &str| by_name(n).unwrap().vr;
        let unknowns = [vr("der(u_c_dimless)"), vr("der(f_dot)"), vr("front")];
        let knowns = [vr("u_c_dimless"), vr("g"), vr("f_dot"), vr("slope.angle")];
        let j = i.partials(&unknowns, &knowns).unwrap();
        let c = Box::into_raw(Box::new(i)) as *mut std::ffi::c_void;
        let seed = [0.3, -1.1, 2.0, 0.7];
        let mut out = [f64::NAN; 3];
        let mut adj = [f64::NAN; 4];
        let useed = [1.5, -0.5, 2.5];
        // SAFETY: a live instance; the arrays have the lengths given.
        unsafe {
            let s = fmi3GetDirectionalDerivative(
                c,
                unknowns.as_ptr(),
                3,
                knowns.as_ptr(),
                4,
                seed.as_ptr(),
                4,
                out.as_mut_ptr(),
                3,
            );
            assert_eq!(s, fmi3OK);
            let s = fmi3GetAdjointDerivative(
                c,
                unknowns.as_ptr(),
                3,
                knowns.as_ptr(),
                4,
                useed.as_ptr(),
                3,
                adj.as_mut_ptr(),
                4,
            );
            assert_eq!(s, fmi3OK);
            assert_eq!(
                fmi3GetDirectionalDerivative(
                    c,
                    unknowns.as_ptr(),
                    3,
                    knowns.as_ptr(),
                    4,
                    seed.as_ptr(),
                    3,
                    out.as_mut_ptr(),
                    3
                ),
                fmi3Error
            );
            crate::ffi3::fmi3FreeInstance(c);
        }
        for r in 0..3 {
            let want: f64 = (0..4).map(|k| j[r * 4 + k] * seed[k]).sum();
            assert!((out[r] - want).abs() <= 1e-15 * (1.0 + want.abs()), "{r}");
        }
        for k in 0..4 {
            let want: f64 = (0..3).map(|r| useed[r] * j[r * 4 + k]).sum();
            assert!((adj[k] - want).abs() <= 1e-15 * (1.0 + want.abs()), "{k}");
        }
        let cs = instance(Interface::Fmi2Cs, &[]);
        assert!(cs.partials(&unknowns, &knowns).unwrap_err().contains("Co-Simulation provides no partial derivatives"));
        let (me, _) = at(&[], 1.0);
        assert!(
            me.partials(&[vr("front")], &[vr("pile.gravity")])
                .unwrap_err()
                .contains("neither a continuous state nor an input")
        );
        assert!(
            me.partials(&[vr("indicator_x")], &[vr("g")]).unwrap_err().contains("not an unknown of <ModelStructure>")
        );
        assert!(me.partials(&[vr("mode")], &[vr("g")]).unwrap_err().contains("of type Enumeration"));
    }
}
