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

/// Interior points at which a switching function is sampled when its ends do not settle
/// whether, and where first, it falls inside a step.
pub const SAMPLES: usize = 16;

/// The cubic Hermite interpolant of a function with values `s0`, `s1` and rates `r0`, `r1` at the
/// ends of a step of length `h`, at the fraction `x` of the step.
#[inline]
pub fn hermite(s0: f64, r0: f64, s1: f64, r1: f64, h: f64, x: f64) -> f64 {
    let (x2, x3) = (x * x, x * x * x);
    (2.0 * x3 - 3.0 * x2 + 1.0) * s0 + (x3 - 2.0 * x2 + x) * h * r0 + (-2.0 * x3 + 3.0 * x2) * s1 + (x3 - x2) * h * r1
}

/// Whether the ends of a step (values and rates of a switching function) leave room for it to
/// turn inside the step where that matters: its cubic Hermite interpolant dips below half the
/// smaller end value when both ends are above 0 (a fall and rise the ends hide), or is not
/// monotone when the function falls through 0 (the zero found might not be the first). Only then
/// does the function need to be sampled.
#[inline]
pub fn may_turn(s0: f64, r0: f64, s1: f64, r1: f64, h: f64) -> bool {
    // A monotone interpolant cannot turn (Fritsch and Carlson's condition: end slopes of the
    // sign of the change, and within three times it): the usual case, settled without sampling.
    let (d, m0, m1) = (s1 - s0, h * r0, h * r1);
    if d != 0.0 && m0 * d >= 0.0 && m1 * d >= 0.0 && m0 * m0 + m1 * m1 <= 9.0 * d * d {
        return false;
    }
    turns_inside(s0, r0, s1, r1, h)
}

/// [`may_turn`] where the interpolant is not monotone.
#[inline(never)]
fn turns_inside(s0: f64, r0: f64, s1: f64, r1: f64, h: f64) -> bool {
    if s1 <= 0.0 {
        return true;
    }
    let lo = s0.min(s1);
    (1..8).any(|k| hermite(s0, r0, s1, r1, h, k as f64 / 8.0) < 0.5 * lo)
}

/// The first time in `(t0, t1]` at which `s` (with `s(t0) = s0 > 0`) falls to `≤ 0`, from
/// [`SAMPLES`] interior samples: the first sample at or below 0 brackets it; when none is, the
/// smallest sample's neighbourhood is searched for a minimum at or below 0 (golden section).
pub fn first_fall<F: FnMut(f64) -> f64>(mut s: F, t0: f64, s0: f64, t1: f64, s1: f64) -> Option<f64> {
    let dt = (t1 - t0) / (SAMPLES + 1) as f64;
    let at = |k: usize| if k == SAMPLES + 1 { t1 } else { t0 + k as f64 * dt };
    let (mut ta, mut sa) = (t0, s0);
    let mut lowest = (f64::INFINITY, 0usize);
    for k in 1..=SAMPLES + 1 {
        let tb = at(k);
        let sb = if k == SAMPLES + 1 { s1 } else { s(tb) };
        if sb <= 0.0 {
            return Some(locate(&mut s, ta, sa, tb, sb));
        }
        if sb < lowest.0 {
            lowest = (sb, k);
        }
        (ta, sa) = (tb, sb);
    }
    // No sample at or below 0: the minimum may still be, between two samples.
    let k = lowest.1;
    let (mut a, mut b) = (at(k - 1), at((k + 1).min(SAMPLES + 1)));
    const INV_PHI: f64 = 0.618_033_988_749_894_9;
    let (mut c, mut d) = (b - INV_PHI * (b - a), a + INV_PHI * (b - a));
    let (mut sc, mut sd) = (s(c), s(d));
    for _ in 0..60 {
        if sc.min(sd) <= 0.0 || b - a <= 4.0 * f64::EPSILON * b.abs().max(1.0) {
            break;
        }
        if sc < sd {
            (b, d, sd) = (d, c, sc);
            c = b - INV_PHI * (b - a);
            sc = s(c);
        } else {
            (a, c, sc) = (c, d, sd);
            d = a + INV_PHI * (b - a);
            sd = s(d);
        }
    }
    let (tm, sm) = if sc <= sd { (c, sc) } else { (d, sd) };
    if sm > 0.0 {
        return None;
    }
    // The sample before the minimum is > 0: the first zero is between them.
    let tl = at(k - 1);
    let sl = if k == 1 { s0 } else { s(tl) };
    Some(locate(&mut s, tl, sl, tm, sm))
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
    fn a_fall_and_rise_inside_a_step_is_found_and_located() {
        // Positive at both ends, below 0 on (0.40, 0.45) only.
        let s = |t: f64| (t - 0.425) * (t - 0.425) - 0.025 * 0.025;
        let r = |t: f64| 2.0 * (t - 0.425);
        let (s0, s1) = (s(0.0), s(1.0));
        assert!(may_turn(s0, r(0.0), s1, r(1.0), 1.0));
        let t = first_fall(s, 0.0, s0, 1.0, s1).expect("found");
        assert!((t - 0.4).abs() < 1e-14, "{t}");
        // A dip that stays above 0 is no event.
        let above = |t: f64| (t - 0.425) * (t - 0.425) + 1e-9;
        assert_eq!(first_fall(above, 0.0, above(0.0), 1.0, above(1.0)), None);
    }

    #[test]
    fn a_dip_between_samples_is_found_by_the_minimum_search() {
        // Below 0 only on a window narrower than the sample spacing, between two samples.
        let w = 1e-3;
        let tc = 1.5 / 17.0;
        let s = |t: f64| (t - tc) * (t - tc) - w * w;
        let t = first_fall(s, 0.0, s(0.0), 1.0, s(1.0)).expect("found");
        assert!((t - (tc - w)).abs() < 1e-12, "{t}");
    }

    #[test]
    fn monotone_ends_and_a_hump_above_zero_need_no_samples() {
        assert!(!may_turn(1.0, -1.0, 0.2, -0.5, 1.0));
        assert!(!may_turn(0.5, 0.1, 0.7, 0.3, 1.0));
        // Rising to a maximum and falling back, above 0 all the way: nothing to find.
        assert!(!may_turn(0.5, 2.0, 0.5, -2.0, 1.0));
        // Falling through 0 after a rise: the first zero must be searched for.
        assert!(may_turn(0.5, 2.0, -0.5, -2.0, 1.0));
    }

    #[test]
    fn finds_the_crossing_when_the_end_is_exactly_zero() {
        // g = (t - 0.5)(t - 1)... sign change at 0.5 and 0 at 1: from (0,+) to (1, 0)
        let r = locate(|t| ((0.5 - t) * (1.0 - t)).min(0.5 - t), 0.0, 0.5, 1.0, 0.0);
        assert!((r - 0.5).abs() < 1e-14, "{r}");
    }
}
