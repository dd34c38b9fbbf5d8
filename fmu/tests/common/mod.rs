//! What the FMU's integration tests and benchmarks share (the benchmarks include this file by
//! `#[path]`): the Fig. 4 scenario, the communication points of a run, and an FMI 2.0 instance
//! made, initialized, stepped and freed through the exported functions.
#![allow(dead_code)] // each test and benchmark uses a part

use avalanche_fmu::ffi::*;
use avalanche_fmu::fmi2::*;
use avalanche_fmu::variables::by_name;
use avalanche_simsol::model::params::PhysicalInputs;
use std::ffi::CString;
use std::ptr;
use std::time::Duration;

/// The Fig. 4 scenario in physical form (eps_x = 0.5, eps_xy = 1, Xi = 10): the FMU's default
/// scenario (L_x = L_y = 100 m, g = 9.81, zeta = 40°, phi = 35°, delta_front = 35°,
/// delta_rear = 25°, from rest) with H = 50 m and xi = Xi g / eps_x.
pub fn fig4() -> PhysicalInputs {
    let default =
        avalanche_simsol::scenario::Scenario::default_physical().inputs.physical().expect("a physical scenario");
    PhysicalInputs { height_m: 50.0, voellmy_xi_m_per_s2: 10.0 * 9.81 / 0.5, ..default }
}

/// The FMU's inputs and parameters that make [`fig4`] of its defaults, with their values.
pub fn fig4_settings() -> ([&'static str; 3], [f64; 3]) {
    let p = fig4();
    (["pile.semi_length", "pile.height", "friction.voellmy_xi"], [p.semi_length_m, p.height_m, p.voellmy_xi_m_per_s2])
}

/// The communication points from 0 in steps of `h` whose step ends by `t_end`, the time summed
/// up step by step as a master does.
pub fn points(h: f64, t_end: f64) -> impl Iterator<Item = f64> {
    std::iter::successors(Some(0.0), move |t| Some(t + h)).take_while(move |t| t + h <= t_end)
}

pub fn median(mut v: Vec<Duration>) -> Duration {
    v.sort();
    v[v.len() / 2]
}

pub fn vr(name: &str) -> u32 {
    by_name(name).unwrap_or_else(|| panic!("no variable {name}")).vr
}

pub fn vrs(names: &[&str]) -> Vec<u32> {
    names.iter().map(|n| vr(n)).collect()
}

/// An FMI 2.0 instance made through the exported functions (no logger), freed when dropped.
pub struct Fmu(pub fmi2Component);

impl Fmu {
    /// A new instance of `fmu_type` (fmi2CoSimulation or fmi2ModelExchange).
    pub fn new(name: &str, fmu_type: fmi2Type) -> Fmu {
        let name = CString::new(name).unwrap();
        let guid = CString::new(avalanche_fmu::guid()).unwrap();
        let cb = fmi2CallbackFunctions {
            logger: None,
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: ptr::null_mut(),
        };
        // SAFETY: valid strings and callbacks.
        let c =
            unsafe { fmi2Instantiate(name.as_ptr(), fmu_type, guid.as_ptr(), ptr::null(), &cb, fmi2False, fmi2False) };
        assert!(!c.is_null());
        Fmu(c)
    }

    pub fn set_real(&self, names: &[&str], values: &[f64]) -> fmi2Status {
        let vrs = vrs(names);
        // SAFETY: matching lengths.
        unsafe { fmi2SetReal(self.0, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    pub fn get_real(&self, names: &[&str]) -> Vec<f64> {
        let vrs = vrs(names);
        let mut out = vec![0.0; vrs.len()];
        // SAFETY: matching lengths.
        assert_eq!(unsafe { fmi2GetReal(self.0, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) }, fmi2OK);
        out
    }

    pub fn set_integer(&self, names: &[&str], values: &[i32]) -> fmi2Status {
        let vrs = vrs(names);
        // SAFETY: matching lengths.
        unsafe { fmi2SetInteger(self.0, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    pub fn get_boolean(&self, names: &[&str]) -> Vec<bool> {
        let vrs = vrs(names);
        let mut out = vec![0; vrs.len()];
        // SAFETY: matching lengths.
        assert_eq!(unsafe { fmi2GetBoolean(self.0, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) }, fmi2OK);
        out.into_iter().map(|b| b != fmi2False).collect()
    }

    /// A copy of the FMU state (fmi2GetFMUstate).
    pub fn get_state(&self) -> fmi2FMUstate {
        let mut s: fmi2FMUstate = ptr::null_mut();
        // SAFETY: a live instance, a null state pointer to fill.
        assert_eq!(unsafe { fmi2GetFMUstate(self.0, &mut s) }, fmi2OK);
        s
    }

    /// The FMU state `s` as bytes (fmi2SerializeFMUstate).
    pub fn serialize(&self, s: fmi2FMUstate) -> Vec<u8> {
        let mut n = 0;
        // SAFETY: a state of this instance; the buffer holds `n` bytes.
        unsafe {
            assert_eq!(fmi2SerializedFMUstateSize(self.0, s, &mut n), fmi2OK);
            let mut b = vec![0u8; n];
            assert_eq!(fmi2SerializeFMUstate(self.0, s, b.as_mut_ptr() as *mut fmi2Byte, n), fmi2OK);
            b
        }
    }

    /// A new FMU state read from `bytes` (fmi2DeSerializeFMUstate).
    pub fn deserialize(&self, bytes: &[u8]) -> fmi2FMUstate {
        let mut s: fmi2FMUstate = ptr::null_mut();
        // SAFETY: `bytes` holds its length; a null state pointer to fill.
        let status = unsafe { fmi2DeSerializeFMUstate(self.0, bytes.as_ptr() as *const fmi2Byte, bytes.len(), &mut s) };
        assert_eq!(status, fmi2OK);
        s
    }

    /// Restores the FMU state `s` (fmi2SetFMUstate).
    pub fn set_state(&self, s: fmi2FMUstate) {
        // SAFETY: a state of this FMU.
        assert_eq!(unsafe { fmi2SetFMUstate(self.0, s) }, fmi2OK);
    }

    /// Frees the FMU state `s`.
    pub fn free_state(&self, mut s: fmi2FMUstate) {
        // SAFETY: a state of this FMU, freed once.
        assert_eq!(unsafe { fmi2FreeFMUstate(self.0, &mut s) }, fmi2OK);
    }

    /// Through initialization, starting at `start`.
    pub fn init(&self, start: f64) {
        // SAFETY: a live instance.
        unsafe {
            assert_eq!(fmi2SetupExperiment(self.0, fmi2False, 0.0, start, fmi2False, 0.0), fmi2OK);
            assert_eq!(fmi2EnterInitializationMode(self.0), fmi2OK);
            assert_eq!(fmi2ExitInitializationMode(self.0), fmi2OK);
        }
    }

    pub fn step(&self, t: f64, h: f64) -> fmi2Status {
        // SAFETY: a live instance.
        unsafe { fmi2DoStep(self.0, t, h, fmi2False) }
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // SAFETY: freed once.
        unsafe { fmi2FreeInstance(self.0) };
    }
}
