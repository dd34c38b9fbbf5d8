//! The cost of co-simulation: a native loop of `fmi2DoStep` with h = 0.01 s over the Fig. 4
//! scenario (eps_x = 0.5, eps_xy = 1, Xi = 10, zeta = 40°, phi = 35°, delta_front = 35°,
//! delta_rear = 25°, t_end = 10 dimensionless; physically L_x = L_y = 100 m, H = 50 m, g = 9.81,
//! xi = Xi g / eps_x) against the same simulation advanced directly in Rust to the same points,
//! in the same run. Also the loop with an `fmi2GetReal` of every Real output after each step, as
//! a master that records everything does.
//!
//! `cargo bench -p avalanche-fmu --bench overhead` (prints the figures; target: under 20 %).

use avalanche_fmu::ffi::*;
use avalanche_fmu::fmi2::*;
use avalanche_fmu::variables::{VarType, by_name, variables};
use avalanche_simsol::model::params::PhysicalInputs;
use avalanche_simsol::outputs::{Kind, OUTPUTS, Record};
use avalanche_simsol::{Parameters, Simulation};
use std::ffi::CString;
use std::hint::black_box;
use std::ptr;
use std::time::{Duration, Instant};

const H: f64 = 0.01;

fn fig4() -> PhysicalInputs {
    PhysicalInputs {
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
    }
}

fn t_end() -> f64 {
    10.0 * (100.0f64 / 9.81).sqrt()
}

/// The simulation advanced directly to the communication points; `read_all` computes every Real
/// output from the core's table after each step.
fn native(read_all: bool) -> f64 {
    let params = Parameters::from_physical(&fig4()).expect("valid");
    let mut sim = Simulation::new(params, Default::default()).expect("valid");
    let ts = params.scales.time();
    let end = t_end();
    let mut t = 0.0;
    while t + H <= end {
        sim.advance_to((t + H) / ts).expect("advances");
        if read_all {
            let r = Record::of(&sim);
            for o in OUTPUTS.iter().filter(|o| o.kind == Kind::Real && o.name != "time") {
                black_box((o.value)(&r).number());
            }
        }
        t += H;
    }
    sim.state()[0]
}

/// The same through the exported FMI functions; `read_all` reads every Real output per step.
fn fmu(read_all: bool) -> f64 {
    let name = CString::new("bench").expect("name");
    let guid = CString::new(avalanche_fmu::guid()).expect("guid");
    let cb = fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: ptr::null_mut(),
    };
    let p = fig4();
    let vrs = [by_name("release_height").expect("var").vr, by_name("voellmy_xi").expect("var").vr];
    let vals = [p.height_m, p.voellmy_xi_m_per_s2];
    let outs: Vec<u32> = variables()
        .iter()
        .filter(|v| v.ty == VarType::Real && matches!(v.role, avalanche_fmu::variables::Role::Output { .. }))
        .map(|v| v.vr)
        .collect();
    let mut buf = vec![0.0; outs.len()];
    let x_vr = by_name("x_c_dimless").expect("var").vr;
    let mut x = 0.0;
    // SAFETY: valid arguments throughout; the instance is freed once at the end.
    unsafe {
        let c = fmi2Instantiate(name.as_ptr(), fmi2CoSimulation, guid.as_ptr(), ptr::null(), &cb, fmi2False, fmi2False);
        assert!(!c.is_null());
        assert_eq!(fmi2SetReal(c, vrs.as_ptr(), 2, vals.as_ptr()), fmi2OK);
        assert_eq!(fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0), fmi2OK);
        assert_eq!(fmi2EnterInitializationMode(c), fmi2OK);
        assert_eq!(fmi2ExitInitializationMode(c), fmi2OK);
        let end = t_end();
        let mut t = 0.0;
        while t + H <= end {
            assert_eq!(fmi2DoStep(c, t, H, fmi2True), fmi2OK);
            if read_all {
                assert_eq!(fmi2GetReal(c, outs.as_ptr(), outs.len(), buf.as_mut_ptr()), fmi2OK);
                black_box(&buf);
            }
            t += H;
        }
        assert_eq!(fmi2GetReal(c, &x_vr, 1, &mut x), fmi2OK);
        fmi2FreeInstance(c);
    }
    x
}

fn median(mut v: Vec<Duration>) -> Duration {
    v.sort();
    v[v.len() / 2]
}

fn main() {
    // Warm up and check that all three compute the same.
    let (a, b, c) = (native(false), fmu(false), fmu(true));
    assert_eq!(a, b);
    assert_eq!(a, c);
    assert_eq!(a, native(true));
    let reps = 31;
    let (mut tn, mut tno, mut tf, mut tr) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for _ in 0..reps {
        // Interleaved, so that drift of the machine affects all alike.
        let s = Instant::now();
        black_box(native(false));
        tn.push(s.elapsed());
        let s = Instant::now();
        black_box(native(true));
        tno.push(s.elapsed());
        let s = Instant::now();
        black_box(fmu(false));
        tf.push(s.elapsed());
        let s = Instant::now();
        black_box(fmu(true));
        tr.push(s.elapsed());
    }
    let steps = (t_end() / H) as u64;
    let (n, no, f, r) = (median(tn), median(tno), median(tf), median(tr));
    println!("Fig. 4 scenario, h = {H} s, {steps} communication steps, median of {reps} runs");
    println!("native Simulation::advance_to : {:>9.3} ms", n.as_secs_f64() * 1e3);
    println!(
        "fmi2DoStep loop               : {:>9.3} ms  ratio {:.3}",
        f.as_secs_f64() * 1e3,
        f.as_secs_f64() / n.as_secs_f64()
    );
    println!("native + every Real output    : {:>9.3} ms", no.as_secs_f64() * 1e3);
    println!(
        "fmi2DoStep + fmi2GetReal (all): {:>9.3} ms  ratio {:.3} (to native + outputs)",
        r.as_secs_f64() * 1e3,
        r.as_secs_f64() / no.as_secs_f64()
    );
}
