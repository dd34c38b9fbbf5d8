//! The cost of Model Exchange: one `fmi2SetContinuousStates` + `fmi2GetDerivatives` round trip
//! through the exported functions, against a bare call of the core's right-hand side at the same
//! state, in the same run (target: the round trip within 100 ns).
//!
//! `cargo bench -p avalanche-fmu --bench me`

#[path = "../tests/common/mod.rs"]
mod common;

use avalanche_fmu::ffi::*;
use avalanche_fmu::fmi2::*;
use avalanche_simsol::continuous::Continuous;
use avalanche_simsol::model::{Coefficients, rhs};
use common::{Fmu, median};
use std::hint::black_box;
use std::time::{Duration, Instant};

const N: u32 = 200_000;

fn main() {
    // The default scenario 2 s after the release: moving, past the series' hand-over.
    let settings = avalanche_fmu::variables::Settings::default();
    let (params, opts) = settings.parameters(None).expect("valid");
    let ts = params.scales.time();
    let cont = Continuous::new_with(params, opts, 2.0 / ts, &mut |_| {}).expect("valid");
    let y = *cont.state();
    let coef = Coefficients::new(&params);
    let m = cont.mode();
    assert_eq!(m, avalanche_simsol::Mode::Extend);
    let deform = avalanche_simsol::model::Deformation {
        x: avalanche_simsol::model::Axis::Extend,
        y: avalanche_simsol::model::Axis::Extend,
    };
    let x: Vec<f64> = y.iter().copied().collect();
    let mut dx = [0.0; 6];
    let f = Fmu::new("bench", fmi2ModelExchange);
    f.init(2.0);
    let c = f.0;
    // SAFETY: valid arguments throughout; `f` frees the instance.
    unsafe {
        let mut info = std::mem::zeroed::<fmi2EventInfo>();
        assert_eq!(fmi2NewDiscreteStates(c, &mut info), fmi2OK);
        assert_eq!(fmi2EnterContinuousTimeMode(c), fmi2OK);
        assert_eq!(fmi2SetTime(c, 2.0), fmi2OK);
        // Both compute the same.
        assert_eq!(fmi2SetContinuousStates(c, x.as_ptr(), 6), fmi2OK);
        assert_eq!(fmi2GetDerivatives(c, dx.as_mut_ptr(), 6), fmi2OK);
        let d = rhs(&coef, deform, &y);
        for i in 0..6 {
            assert_eq!(dx[i], d[i] / ts, "component {i}");
        }
        let (mut bare, mut trip) = (Vec::new(), Vec::new());
        for _ in 0..21 {
            let s = Instant::now();
            for _ in 0..N {
                black_box(rhs(black_box(&coef), deform, black_box(&y)));
            }
            bare.push(s.elapsed());
            let s = Instant::now();
            for _ in 0..N {
                fmi2SetContinuousStates(c, black_box(x.as_ptr()), 6);
                fmi2GetDerivatives(c, black_box(dx.as_mut_ptr()), 6);
            }
            trip.push(s.elapsed());
        }
        let per = |d: Duration| d.as_secs_f64() * 1e9 / N as f64;
        let (b, t) = (per(median(bare)), per(median(trip)));
        println!("Model Exchange round trip at the default scenario, t = 2 s, median of 21 runs of {N}");
        println!("bare rhs(&coef, mode, &y)                       : {b:>8.1} ns");
        println!("fmi2SetContinuousStates + fmi2GetDerivatives    : {t:>8.1} ns  ratio {:.2}", t / b);
    }
}
