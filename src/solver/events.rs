//! Event location on the dense output: a sign change of a switching function inside a step is
//! bracketed and its root found by the Illinois variant of regula falsi with a bisection
//! safeguard, to the resolution of the time axis.

/// The root in `[t0, t1]` of `g` given `g(t0) = g0` and `g(t1) = g1` of opposite signs (or `g1 = 0`).
/// Returns the earliest time found at which `g` has reached the sign of `g1`, i.e. the right end
/// of the final bracket, so that the event is never reported before it happened.
pub fn locate<F: FnMut(f64) -> f64>(mut g: F, t0: f64, g0: f64, t1: f64, g1: f64) -> f64 {
    let pre_positive = g0 > 0.0;
    let post = |v: f64| v == 0.0 || (v > 0.0) != pre_positive;
    let (mut a, mut fa, mut b, mut fb) = (t0, g0, t1, g1);
    let tol = 2.0 * f64::EPSILON * t0.abs().max(t1.abs()).max(1.0);
    let mut side = 0i32;
    for _ in 0..200 {
        if b - a <= tol {
            break;
        }
        // Illinois step, falling back to bisection when it leaves the bracket's interior.
        let mut c = (a * fb - b * fa) / (fb - fa);
        if !(c > a && c < b) {
            c = 0.5 * (a + b);
        }
        let fc = g(c);
        if post(fc) {
            b = c;
            fb = fc;
            if side == 1 {
                fa *= 0.5;
            }
            side = 1;
        } else {
            a = c;
            fa = fc;
            if side == -1 {
                fb *= 0.5;
            }
            side = -1;
        }
    }
    b
}

/// Whether a switching function crossed zero downward over a step: from `> 0` at the start to
/// `≤ 0` at the end.
#[inline]
pub fn falls(g0: f64, g1: f64) -> bool {
    g0 > 0.0 && g1 <= 0.0
}

/// Whether a switching function crossed zero upward over a step: from `< 0` to `≥ 0`.
#[inline]
pub fn rises(g0: f64, g1: f64) -> bool {
    g0 < 0.0 && g1 >= 0.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_a_simple_root_to_machine_precision() {
        let r = locate(|t| t * t - 2.0, 1.0, -1.0, 2.0, 2.0);
        assert!((r - 2f64.sqrt()).abs() <= 4.0 * f64::EPSILON, "{r}");
    }

    #[test]
    fn root_is_not_reported_early() {
        let r = locate(|t| 1.0 - t, 0.0, 1.0, 3.0, -2.0);
        assert!(1.0 - r <= 0.0 && r - 1.0 < 1e-15);
    }

    #[test]
    fn finds_the_crossing_when_the_end_is_exactly_zero() {
        // g = (t - 0.5)(t - 1)... sign change at 0.5 and 0 at 1: from (0,+) to (1, 0)
        let r = locate(|t| ((0.5 - t) * (1.0 - t)).min(0.5 - t), 0.0, 0.5, 1.0, 0.0);
        assert!((r - 0.5).abs() < 1e-14, "{r}");
    }
}
