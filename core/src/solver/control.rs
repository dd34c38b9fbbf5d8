//! Step-size control: Hairer's PI controller (DOPRI5/DOP853 form) and rodas.f's predictive
//! controller (RODAS4), with their powers taken from small tables instead of `ln` and `exp`.
//!
//! Why tables: in an explicit Runge–Kutta step everything waits for the next step size, and the
//! step size waits for the error estimate. `err^(−α)` by `exp(−α ln err)` puts two libm calls
//! (about 60 cycles of latency) on that path once per step, a fifth of a DOPRI5 step on
//! the Fig. 4 problem. A power from the exponent bits and three table entries takes about 20
//! cycles and is within 0.2 % of the exact one, far inside the controller's safety factor.

use serde::{Deserialize, Serialize};
use std::sync::OnceLock;

/// `x^p` for finite `x` in [2^−128, 2^128), to within `|p|/64` relative (0.16 % for |p| = 0.1).
/// With `x = 2^E (1 + f)`, `E` is clamped to [−128, 127] and split as 16a + b, so
/// `x^p = 2^(16pa) · 2^(pb) · (1 + f)^p`, the last factor taken at the midpoint of the 1/32-wide
/// bin of f that holds it. Monotone in x (for p < 0 non-increasing), as a controller needs.
/// Below the range (0 and subnormals included) the value is that at 2^−128 within a factor
/// 2^|p|: a step-size factor there is at its cap anyway.
#[derive(Debug)]
struct PowTable {
    hi: [f64; 16],
    lo: [f64; 16],
    mantissa: [f64; 32],
}

impl PowTable {
    fn new(p: f64) -> Self {
        PowTable {
            hi: std::array::from_fn(|a| 2f64.powf(p * (16.0 * a as f64 - 128.0))),
            lo: std::array::from_fn(|b| 2f64.powf(p * b as f64)),
            mantissa: std::array::from_fn(|j| (1.0 + (j as f64 + 0.5) / 32.0).powf(p)),
        }
    }

    #[inline]
    fn pow(&self, x: f64) -> f64 {
        let bits = x.to_bits();
        let e = (((bits >> 52) & 0x7ff) as i64 - 1023).clamp(-128, 127) + 128;
        let f = ((bits >> 47) & 31) as usize;
        self.hi[(e >> 4) as usize] * self.lo[(e & 15) as usize] * self.mantissa[f]
    }
}

/// β of the PI controller (Hairer's default for DOPRI5 and DOP853).
const BETA: f64 = 0.04;
const SAFE: f64 = 0.9;
/// Shrink at most 5× (fac1 = 0.2), grow at most 10× (fac2 = 10).
const FAC_MIN: f64 = 0.2;
const FAC_MAX: f64 = 10.0;
/// The largest order of the error estimate with tables.
const MAX_ORDER: usize = 8;

/// The powers of err² one controller needs: err^(−expo0), err^(−expo1) and err^β, and the
/// predictive factor's err^(−2 expo0) and err_acc^expo0.
#[derive(Debug)]
struct Powers {
    /// The factor of the first step: it aims at the error the PI rule settles at.
    first_safe: f64,
    first: PowTable,
    pi: PowTable,
    memory: PowTable,
    predictive: PowTable,
    accepted: PowTable,
}

fn powers(error_order: u32) -> &'static Powers {
    static TABLES: [OnceLock<Powers>; MAX_ORDER + 1] = [const { OnceLock::new() }; MAX_ORDER + 1];
    TABLES[error_order as usize].get_or_init(|| {
        let expo0 = 1.0 / (error_order as f64 + 1.0);
        let expo1 = expo0 - 0.75 * BETA;
        // In steady state the PI rule holds err at SAFE^(1/(expo1 − β)); the first step's
        // elementary rule h (err_ss / err)^expo0 goes there.
        let first_safe = SAFE.powf(expo0 / (expo1 - BETA));
        Powers {
            first_safe,
            first: PowTable::new(-0.5 * expo0),
            pi: PowTable::new(-0.5 * expo1),
            memory: PowTable::new(0.5 * BETA),
            predictive: PowTable::new(-expo0),
            accepted: PowTable::new(0.5 * expo0),
        }
    })
}

/// Hairer's PI step-size controller, plain data:
/// h_new = h · SAFE · fac_old^β / err^expo1, clamped to [h/5, 10h] and h_max, with
/// expo1 = 1/(q+1) − 0.75β and fac_old = max(err of the last accepted step, 1e-4).
///
/// Where the accepted steps have shrunk twice in a row, Gustafsson's predictive factor (as
/// rodas.f takes it, here with the exponent 1/(q+1)) caps the step:
/// h_new ≤ h r SAFE (err_acc / err²)^(1/(q+1)), with err_acc = max(err, 1e-2) of the step
/// accepted before and r = h / h_acc the last shrink, taken as at most the square of the shrink
/// before it (a step halved by a rejection after steady steps is no trend). The PI rule assumes
/// that the error constant stays as it was; where it grows step after step (a pile decelerating
/// to a stop: the steps shrink with the time left), each PI step comes out too long and the steps
/// alternate rejected and accepted. The factor foresees the growth from the last two steps. Steps
/// that grow or hold, or shrink once (the error estimates of a step near its stability limit go
/// up and down), keep the PI rule alone.
///
/// The first step after a (re)start has no accepted step before it for the PI term to look at,
/// so it is controlled by the elementary rule h (err_ss / err)^(1/(q+1)) (Hairer, Nørsett &
/// Wanner I, II.4), aimed at err_ss = SAFE^(1/(expo1 − β)), the error the PI rule holds in steady
/// state (0.45 for DOPRI5, 0.15 for DOP853): it goes at once to the step size the run will keep,
/// and no further. Hairer's codes instead start the PI term from fac_old = 1e-4, which makes the
/// step grow over several steps.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PiController {
    /// q, the order of the error estimate (1..=8).
    error_order: u32,
    /// fac_old^β.
    memory: f64,
    /// No step accepted since the last reset.
    fresh: bool,
    /// The last attempt was rejected (the next step may not grow).
    pub last_rejected: bool,
    /// The last accepted step since the last reset (0: none yet) …
    h_acc: f64,
    /// … its ratio to the one accepted before it (∞: none) …
    shrink: f32,
    /// … and its err², floored at 1e-4. The two ratios are kept in single precision (enough for
    /// a step-size factor), so that the controller takes 16 bytes more, not 24: a simulation of
    /// 3,520 bytes ran Fig. 4-like members 15-20 % slower than one of 3,512 on this machine's
    /// memory copies (the same instructions).
    err_acc_sq: f32,
}

impl PiController {
    /// For an error estimate of order `error_order` (4 for DOPRI5, 7 for DOP853).
    pub fn new(error_order: u32) -> Self {
        assert!((1..=MAX_ORDER as u32).contains(&error_order), "no controller tables for order {error_order}");
        PiController {
            error_order,
            memory: 1.0,
            fresh: true,
            last_rejected: false,
            h_acc: 0.0,
            shrink: f32::INFINITY,
            err_acc_sq: 1.0,
        }
    }

    /// Given the square of the error norm of a step of size h (a method need not take the
    /// root), whether to accept the step and the next step size.
    pub fn control_sq(&mut self, err_sq: f64, h: f64, h_max: f64) -> (bool, f64) {
        let p = powers(self.error_order);
        // Everything but the power of err² is formed first: the power, one multiply and the
        // clamp are all that stand between the error estimate and the next step.
        let (k, table) = if self.fresh { (p.first_safe, &p.first) } else { (SAFE * self.memory, &p.pi) };
        let lo = FAC_MIN * h;
        if err_sq <= 1.0 {
            let mut hi = (FAC_MAX * h).min(h_max);
            if self.last_rejected {
                hi = hi.min(h);
            }
            let mut hnew = ((h * k) * table.pow(err_sq)).max(lo).min(hi);
            // The last shrink, taken as at most the square of the one before: a step halved once
            // by a rejection after steady steps is no trend.
            let (last, before) = (h / self.h_acc, f64::from(self.shrink));
            if last < 1.0 && before < 1.0 {
                let trend = last.max(before * before);
                let acc = p.accepted.pow(f64::from(self.err_acc_sq));
                let predicted = h * trend * SAFE * acc * p.predictive.pow(err_sq);
                hnew = hnew.min(predicted.max(lo));
            }
            (self.h_acc, self.shrink, self.err_acc_sq) = (h, last as f32, err_sq.max(1e-4) as f32);
            self.memory = p.memory.pow(err_sq.max(1e-8));
            self.fresh = false;
            self.last_rejected = false;
            (true, hnew)
        } else {
            // Rejected: no memory term (Hairer: h / min(1/fac1, err^expo1 / SAFE)).
            self.last_rejected = true;
            (false, ((h * SAFE) * table.pow(err_sq)).max(lo))
        }
    }

    /// Forgets the step history (after a discontinuity).
    pub fn reset(&mut self) {
        self.fresh = true;
        self.last_rejected = false;
        (self.h_acc, self.shrink) = (0.0, f32::INFINITY);
    }
}

/// rodas.f's powers of err²: err^(−1/4), err^(−1/2) and err^(1/4).
#[derive(Debug)]
struct RodasPowers {
    inv_root4: PowTable,
    inv_root2: PowTable,
    root4: PowTable,
}

fn rodas_powers() -> &'static RodasPowers {
    static TABLES: OnceLock<RodasPowers> = OnceLock::new();
    TABLES.get_or_init(|| RodasPowers {
        inv_root4: PowTable::new(-0.125),
        inv_root2: PowTable::new(-0.25),
        root4: PowTable::new(0.125),
    })
}

/// The step-size control of rodas.f (Hairer & Wanner) for RODAS4, plain data:
/// h_new = h / fac with fac = err^(1/4) / SAFE clamped to [1/6, 5] (grow at most 6×, shrink at
/// most 5×), and from the second accepted step on Gustafsson's predictive factor
/// (h_acc / h) (err² / err_acc)^(1/4) / SAFE (err_acc = max(err of the last accepted step,
/// 1e-2)) where it is the larger. Powers from tables as in [`PiController`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PredictiveController {
    /// Accepted steps since the last reset.
    n_accepted: u64,
    /// The last accepted step and err_acc^(1/4).
    h_acc: f64,
    err_acc_root4: f64,
    /// The last attempt was rejected (the next step may not grow).
    pub last_rejected: bool,
}

impl Default for PredictiveController {
    fn default() -> Self {
        PredictiveController { n_accepted: 0, h_acc: 0.0, err_acc_root4: 1.0, last_rejected: false }
    }
}

impl PredictiveController {
    /// h / fac from err² alone, clamped: the step after a rejection, and the first candidate
    /// after an acceptance.
    fn basic(err_sq: f64, h: f64, p: &RodasPowers) -> f64 {
        (h * SAFE * p.inv_root4.pow(err_sq)).clamp(h / RODAS_FAC1, h / RODAS_FAC2)
    }

    /// The step to retry with after an attempt of size h with err² > 1.
    pub fn rejected(&mut self, err_sq: f64, h: f64) -> f64 {
        self.last_rejected = true;
        Self::basic(err_sq, h, rodas_powers())
    }

    /// The next step after an accepted one of size h with error err² ≤ 1.
    pub fn accepted(&mut self, err_sq: f64, h: f64, h_max: f64) -> f64 {
        let p = rodas_powers();
        let mut h_new = Self::basic(err_sq, h, p);
        self.n_accepted += 1;
        if self.n_accepted > 1 {
            // h / facgus = h (h / h_acc) SAFE err^(−1/2) err_acc^(1/4), in the same clamp.
            let gus = (h * (h / self.h_acc) * SAFE * self.err_acc_root4 * p.inv_root2.pow(err_sq))
                .clamp(h / RODAS_FAC1, h / RODAS_FAC2);
            h_new = h_new.min(gus);
        }
        self.h_acc = h;
        self.err_acc_root4 = p.root4.pow(err_sq.max(1e-4));
        h_new = h_new.min(h_max);
        if self.last_rejected {
            h_new = h_new.min(h);
        }
        self.last_rejected = false;
        h_new
    }

    /// Forgets the step history (after a discontinuity).
    pub fn reset(&mut self) {
        *self = PredictiveController::default();
    }
}

/// rodas.f's defaults: shrink at most 5× (FAC1 = 1/WORK(3)), grow at most 6× (FAC2 = 1/WORK(4)).
const RODAS_FAC1: f64 = 5.0;
const RODAS_FAC2: f64 = 1.0 / 6.0;

#[cfg(test)]
mod tests {
    use super::*;

    trait ByNorm {
        fn control(&mut self, err: f64, h: f64, h_max: f64) -> (bool, f64);
    }
    impl ByNorm for PiController {
        fn control(&mut self, err: f64, h: f64, h_max: f64) -> (bool, f64) {
            self.control_sq(err * err, h, h_max)
        }
    }

    #[test]
    fn table_powers_are_within_their_bound_of_the_exact_ones() {
        for p in [-0.1, -0.085, -0.0625, -0.0475, 0.02] {
            let t = PowTable::new(p);
            let bound = p.abs() / 64.0;
            let mut worst = 0.0f64;
            let mut x = 2f64.powi(-127);
            while x < 2f64.powi(127) {
                let rel = (t.pow(x) / x.powf(p) - 1.0).abs();
                worst = worst.max(rel);
                x *= 1.0137;
            }
            assert!(worst <= bound, "p {p}: worst relative error {worst:e} above {bound:e}");
        }
    }

    #[test]
    fn table_powers_clamp_outside_the_exponent_range_and_at_zero() {
        let t = PowTable::new(-0.1);
        let at_min = t.pow(2f64.powi(-128));
        assert_eq!(t.pow(0.0), at_min);
        let r = t.pow(f64::MIN_POSITIVE / 4.0) / at_min;
        assert!((2f64.powf(-0.1)..=1.0).contains(&r), "subnormal: {r}");
        assert!((at_min / 2f64.powf(12.8) - 1.0).abs() < 2e-3);
        let r = t.pow(1e300) / t.pow(2f64.powi(127));
        assert!((2f64.powf(-0.1)..=1.0).contains(&r), "above the range: {r}");
    }

    #[test]
    fn step_factor_follows_hairers_formula_to_the_table_accuracy() {
        // Hairer's DOPRI5 (q = 4): fac = err^expo1 / facold^β, h_new = h / clamp(fac / SAFE).
        let expo1 = 0.2 - 0.75 * BETA;
        let mut c = PiController::new(4);
        let (ok, h1) = c.control(0.3, 0.1, f64::INFINITY);
        // First step: the elementary rule h (err_ss / err)^(1/5) with err_ss = SAFE^(1/(expo1 − β)).
        let err_ss = SAFE.powf(1.0 / (expo1 - BETA));
        assert!(ok && (h1 / (0.1 * (err_ss / 0.3f64).powf(0.2)) - 1.0).abs() < 2e-3);
        for (err, err_old) in [(0.5f64, 0.3f64), (1e-3, 0.5), (0.9, 1e-3), (1e-9, 0.9), (0.7, 1e-9)] {
            let (ok, h) = c.control(err, 0.1, f64::INFINITY);
            let fac = (err.powf(expo1) / err_old.max(1e-4).powf(BETA) / SAFE).clamp(1.0 / FAC_MAX, 1.0 / FAC_MIN);
            assert!(ok && (h / (0.1 / fac) - 1.0).abs() < 2e-3, "err {err}: {h} vs {}", 0.1 / fac);
        }
    }

    #[test]
    fn rodas_control_follows_rodas_f_to_the_table_accuracy() {
        // rodas.f: fac = clamp(err^(1/4)/SAFE, 1/6, 5); from the second step
        // facgus = clamp((h_acc/h) (err²/err_acc)^(1/4)/SAFE, 1/6, 5), fac = max(fac, facgus).
        let rodas = |err: f64, h: f64, prev: Option<(f64, f64)>| {
            let mut fac = (err.powf(0.25) / SAFE).clamp(1.0 / 6.0, 5.0);
            if let Some((h_acc, err_acc)) = prev {
                let facgus: f64 = ((h_acc / h) * (err * err / err_acc).powf(0.25) / SAFE).clamp(1.0 / 6.0, 5.0);
                fac = fac.max(facgus);
            }
            h / fac
        };
        let mut c = PredictiveController::default();
        let mut prev: Option<(f64, f64)> = None;
        let mut h = 0.01;
        for err in [0.3f64, 1e-3, 0.8, 1e-9, 0.5, 0.05] {
            let ours = c.accepted(err * err, h, f64::INFINITY);
            let theirs = rodas(err, h, prev);
            assert!((ours / theirs - 1.0).abs() < 3e-3, "err {err}: {ours} vs {theirs}");
            prev = Some((h, err.max(1e-2)));
            h = ours;
        }
        let h_rej = c.rejected(9.0, h);
        assert!((h_rej / (h / (3f64.powf(0.25) / SAFE)) - 1.0).abs() < 3e-3);
        assert!(c.accepted(1e-12, h_rej, f64::INFINITY) <= h_rej, "no growth right after a rejection");
        assert_eq!(c.rejected(1e12, 1.0), 0.2, "at most 5× smaller");
    }

    /// Toward a stop at t = 1 a step's error grows with the step over the time left,
    /// err = 0.5 (h / 0.2τ)^(q+1) with τ = 1 − t at the step's start, so the steps must shrink
    /// with τ. With the predictive factor 2 of 33 attempts are rejected for q = 4 and 1 of 34 for
    /// q = 7; the PI rule alone has 28 of 59 and 28 of 61 rejected, about every other step.
    #[test]
    fn steps_shrinking_toward_a_stop_are_not_rejected_every_other_step() {
        for q in [4u32, 7] {
            let mut c = PiController::new(q);
            let (mut t, mut h) = (0.0f64, 0.02f64);
            let (mut accepted, mut rejected) = (0u32, 0u32);
            while 1.0 - t > 1e-3 {
                let tau = 1.0 - t;
                let err = 0.5 * (h / (0.2 * tau)).powi(q as i32 + 1);
                let (ok, h_new) = c.control(err.min(1e10), h, f64::INFINITY);
                if ok {
                    t += h;
                    accepted += 1;
                } else {
                    rejected += 1;
                }
                h = h_new;
            }
            assert!(accepted > 20, "q {q}: {accepted} steps");
            assert!(rejected <= 3, "q {q}: {rejected} of {} attempts rejected", accepted + rejected);
        }
    }

    #[test]
    fn a_rejected_step_shrinks_and_the_next_may_not_grow() {
        let mut c = PiController::new(4);
        c.control(0.5, 0.1, f64::INFINITY);
        let (ok, h) = c.control(100.0, 0.1, f64::INFINITY);
        assert!(
            !ok && (0.02..0.1).contains(&h)
                && (h / (0.1 * SAFE * 100f64.powf(-(0.2 - 0.75 * BETA))) - 1.0).abs() < 2e-3
        );
        let (ok, h2) = c.control(1e-6, h, f64::INFINITY);
        assert!(ok && h2 == h, "after a rejection the step may not grow: {h2} vs {h}");
        assert_eq!(c.control(1e-12, 0.1, 0.15).1, 0.15, "h_max caps the step");
        assert_eq!(c.control(1e6, 0.1, f64::INFINITY).1, 0.1 * FAC_MIN, "at most 5× smaller");
    }
}
