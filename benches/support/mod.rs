//! What the benchmarks share: the machine they ran on and the timing of a call.

pub mod machine;

use std::time::Instant;

/// Median, minimum and maximum seconds per call of `f` over `batches` batches of about 20 ms
/// each (at least one call each), after a calibration batch.
pub fn per_call(batches: usize, mut f: impl FnMut()) -> (f64, f64, f64) {
    let t0 = Instant::now();
    let mut n = 0u32;
    while n == 0 || t0.elapsed().as_secs_f64() < 0.02 {
        f();
        n += 1;
    }
    let mut samples: Vec<f64> = (0..batches.max(1))
        .map(|_| {
            let t = Instant::now();
            for _ in 0..n {
                f();
            }
            t.elapsed().as_secs_f64() / n as f64
        })
        .collect();
    samples.sort_by(f64::total_cmp);
    (samples[samples.len() / 2], samples[0], samples[samples.len() - 1])
}
