//! The cost of co-simulation: a native loop of `fmi2DoStep` with h = 0.01 s over the Fig. 4
//! scenario (eps_x = 0.5, eps_xy = 1, Xi = 10, zeta = 40°, phi = 35°, delta_front = 35°,
//! delta_rear = 25°, t_end = 10 dimensionless; physically L_x = L_y = 100 m, H = 50 m, g = 9.81,
//! xi = Xi g / eps_x) against the same simulation advanced directly in Rust to the same points,
//! in the same run. Also the loop with an `fmi2GetReal` of every Real output after each step, as
//! a master that records everything does.
//!
//! `cargo bench -p avalanche-fmu --bench overhead` (prints the figures; target: under 20 %).

#[path = "../tests/common/mod.rs"]
mod common;

use avalanche_fmu::ffi::*;
use avalanche_fmu::fmi2::*;
use avalanche_fmu::variables::{Role, VarType, variables};
use avalanche_simsol::outputs::{Kind, OUTPUTS, Record};
use avalanche_simsol::{Parameters, Simulation};
use common::{Fmu, fig4, fig4_settings, median, points, vr};
use std::hint::black_box;
use std::time::Instant;

const H: f64 = 0.01;

fn t_end() -> f64 {
    10.0 * (100.0f64 / 9.81).sqrt()
}

/// The simulation advanced directly to the communication points; `read_all` computes every Real
/// output from the core's table after each step.
fn native(read_all: bool) -> f64 {
    let params = Parameters::from_physical(&fig4()).expect("valid");
    let mut sim = Simulation::new(params, Default::default()).expect("valid");
    let ts = params.scales.time();
    for t in points(H, t_end()) {
        sim.advance_to((t + H) / ts).expect("advances");
        if read_all {
            let r = Record::of(&sim);
            for o in OUTPUTS.iter().filter(|o| o.kind == Kind::Real && o.name != "time") {
                black_box(o.value(&r).number());
            }
        }
    }
    sim.state()[0]
}

/// The same through the exported FMI functions; `read_all` reads every Real output per step.
fn fmu(read_all: bool) -> f64 {
    let outs: Vec<u32> = variables()
        .iter()
        .filter(|v| v.ty == VarType::Real && matches!(v.role, Role::Output { .. }))
        .map(|v| v.vr)
        .collect();
    let mut buf = vec![0.0; outs.len()];
    let (x_vr, mut x) = (vr("x_c_dimless"), 0.0);
    let f = Fmu::new("bench", fmi2CoSimulation);
    let (names, values) = fig4_settings();
    assert_eq!(f.set_real(&names, &values), fmi2OK);
    f.init(0.0);
    // SAFETY: valid arguments throughout; `f` frees the instance.
    unsafe {
        for t in points(H, t_end()) {
            assert_eq!(fmi2DoStep(f.0, t, H, fmi2True), fmi2OK);
            if read_all {
                assert_eq!(fmi2GetReal(f.0, outs.as_ptr(), outs.len(), buf.as_mut_ptr()), fmi2OK);
                black_box(&buf);
            }
        }
        assert_eq!(fmi2GetReal(f.0, &x_vr, 1, &mut x), fmi2OK);
    }
    x
}

fn main() {
    // Warm up and check that all three compute the same.
    let (a, b, c) = (native(false), fmu(false), fmu(true));
    assert_eq!(a, b);
    assert_eq!(a, c);
    assert_eq!(a, native(true));
    let reps = 31;
    let runs: [fn() -> f64; 4] = [|| native(false), || native(true), || fmu(false), || fmu(true)];
    let mut times = [(); 4].map(|_| Vec::new());
    for _ in 0..reps {
        // Interleaved, so that drift of the machine affects all alike.
        for (run, time) in runs.iter().zip(&mut times) {
            let s = Instant::now();
            black_box(run());
            time.push(s.elapsed());
        }
    }
    let steps = (t_end() / H) as u64;
    let [n, no, f, r] = times.map(median);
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
