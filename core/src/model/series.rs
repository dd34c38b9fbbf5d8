//! The early-time series of a start from rest (docs/model.md §5): (4.16)/(4.17) as corrected,
//! continued by the Taylor recurrences of (4.14), and its hand-over time to the integrator. It
//! starts in the mode the switching rules ([`super::switching`]) choose for the release.

use super::equations::{Axis, Coefficients, Deformation, F, FD, G, GD, State, UC, XC};
use super::switching;
use serde::{Deserialize, Serialize};

/// The highest order of the early-time Taylor series ([`Series::order_for`] picks the order of
/// a run by its tolerance). On the paper's Fig. 4 case the series converges to t ≈ 1.3; at order
/// 24 it holds rtol 1e-8 to t ≈ 0.49 (order 16: 0.27).
pub const SERIES_ORDER: usize = 24;

/// The orders a series is built to: the recurrences and the evaluation are compiled for each,
/// with their loop bounds known.
const LOW: usize = 12;
const MID: usize = 16;
pub const ORDERS: [usize; 3] = [LOW, MID, SERIES_ORDER];

/// The early-time series of a pile starting from rest at (x0, g0, f0) with all rates zero:
/// (4.16)/(4.17) with the corrections of docs/model.md §5 (g3 = 0, ΔC in g2), continued to one
/// of the [`ORDERS`] by the Taylor recurrences of (4.14). The singular term C f'/u_c is the ratio
/// of two series that both vanish at t = 0, divided as power series, so every coefficient is
/// exact; the higher order lets the integrator take over later, where the start's singularity no
/// longer limits its steps.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Series {
    /// (4.17) as corrected: u1 = A − C, u3 = −2πu1²/(ΞV) (g0 f0), g2, f2; g3 = 0.
    pub u1: f64,
    pub u3: f64,
    pub g2: f64,
    pub f2: f64,
    pub mode: Deformation,
    /// The order: the last coefficient that is not 0 by construction.
    order: u8,
    /// Taylor coefficients: `coef[k][i]` multiplies t^k in component i (0 above the order).
    coef: [[f64; 6]; SERIES_ORDER + 1],
}

impl Series {
    /// The order of the series of a run at relative tolerance `rtol`. Whatever the order, the
    /// series hands over where its truncation error is a hundredth of the tolerance; a higher
    /// order holds that longer and saves the integrator steps, for recurrences whose work grows
    /// with the square of the order. The instructions of whole runs (start, series and
    /// integration to t = 10; callgrind) chose the bounds:
    /// - Fig. 4-like ensemble members: at rtol 1e-3 … 1e-5 order 12 is the least (32.3 k against
    ///   39.2 k at order 24 for 1e-3, 48.3 k against 54.0 k for 1e-5), at 1e-6 and 1e-7 order 16
    ///   (64.9 k against 69.8 k, 90.2 k against 94.2 k);
    /// - the Fig. 4 solve at 1e-8 takes 141.8 k at order 24 and 145.2 k at order 16, a pile that
    ///   sticks on its series at 1e-8 (a series that converges to t ≈ 0.03 only) 217.4 k and
    ///   214.6 k, strong drag 206.5 k and 205.1 k: order 24 from 1e-8 down, where the orders differ
    ///   by about 2 % either way.
    pub fn order_for(rtol: f64) -> usize {
        if rtol >= 1e-5 {
            LOW
        } else if rtol > 1e-8 {
            MID
        } else {
            SERIES_ORDER
        }
    }

    /// The series of order `order` (one of [`ORDERS`]) for a start from rest; `None` when the
    /// pile cannot start (u1 ≤ 0).
    pub fn new(c: &Coefficients, x0: f64, g0: f64, f0: f64, order: usize) -> Option<Self> {
        assert!(ORDERS.contains(&order), "no series of order {order}");
        if !switching::starts(c) {
            return None;
        }
        let u1 = c.u1();
        let (a, p) = switching::x_accel(c, g0, f0);
        let x = switching::decide(a, p);
        // f2 (1 + C/u1) = 4DV/(π g f²) > 0 always: the pile extends sideways from rest.
        let mode = Deformation { x, y: Axis::Extend };
        let g2 = match x {
            Axis::Extend => a,
            Axis::Contract => p,
            Axis::Stick => 0.0,
        };
        let f2 = c.fdd_at_rest(x, mode.y, g0, f0) / (1.0 + c.c / u1);
        let u3 = -2.0 * c.drag * f0 * g0 * u1 * u1;
        let coef = match order {
            LOW => taylor::<LOW>(c, mode, x0, g0, f0),
            MID => taylor::<MID>(c, mode, x0, g0, f0),
            _ => taylor::<SERIES_ORDER>(c, mode, x0, g0, f0),
        };
        Some(Series { u1, u3, g2, f2, mode, order: order as u8, coef })
    }

    /// The order of the series.
    pub fn order(&self) -> usize {
        usize::from(self.order)
    }

    /// The Taylor coefficient of t^k of component i (k ≤ [`SERIES_ORDER`]; 0 above the order).
    pub fn coefficient(&self, k: usize, i: usize) -> f64 {
        self.coef[k][i]
    }

    /// The state at time `t` after the start: Horner in t² over each component's coefficients of
    /// its parity (x_c, g, f even; u_c, g', f' odd, times t), half the chain of Horner in t.
    pub fn eval(&self, t: f64) -> State {
        match self.order() {
            LOW => self.horner::<{ LOW / 2 }>(t),
            MID => self.horner::<{ MID / 2 }>(t),
            _ => self.horner::<{ SERIES_ORDER / 2 }>(t),
        }
    }

    /// [`Series::eval`] of the series of order 2N.
    fn horner<const N: usize>(&self, t: f64) -> State {
        let (s, n) = (t * t, N);
        let mut y = [0.0; 6];
        // The order's power t^(2n) has the even components alone (the odd ones end at t^(2n−1)).
        for i in [XC, G, F] {
            y[i] = self.coef[2 * n][i];
        }
        for k in (0..n).rev() {
            for (i, yi) in y.iter_mut().enumerate() {
                *yi = *yi * s + self.coef[2 * k + i % 2][i];
            }
        }
        for i in [UC, GD, FD] {
            y[i] *= t;
        }
        State::from(y)
    }

    /// The time derivative of the series at time `t` after the start.
    pub fn rate(&self, t: f64) -> State {
        State::from_fn(|i, _| (1..=self.order()).rev().fold(0.0, |d, k| d * t + k as f64 * self.coef[k][i]))
    }

    /// Estimated truncation error of each component at time `t`: the last two terms.
    pub fn truncation(&self, t: f64) -> State {
        let n = self.order();
        let tn1 = pow_by_squaring(t, n - 1);
        let tn = tn1 * t;
        State::from_fn(|i, _| (self.coef[n - 1][i] * tn1).abs() + (self.coef[n][i] * tn).abs())
    }

    /// The time after its start at which this series from rest moves at speed `u` > 0, when a pile
    /// moving at `u` with both rates 0 (at the series' start position and semi-axes) is the series
    /// there to within the tolerances — every component within `0.01 (atol + rtol |y|)` of it, as
    /// at the hand-over — or is slower than `slowest` (too slow for an integrator to resolve its
    /// start): a pile barely moving behaves like one at rest, and starts as one. None otherwise.
    pub fn at_speed(&self, u: f64, rtol: f64, atol: f64, slowest: f64) -> Option<f64> {
        let t = u / self.u1;
        if !(t.is_finite() && t > 0.0) {
            return None;
        }
        let y = self.eval(t);
        let given = State::new(self.coef[0][XC], u, self.coef[0][G], 0.0, self.coef[0][F], 0.0);
        let close = (0..6).all(|i| (y[i] - given[i]).abs() <= 0.01 * (atol + rtol * given[i].abs()));
        (close || u <= slowest).then_some(t)
    }

    /// The hand-over time: the largest `t ≤ t_max` (to within 2 %) at which every component's
    /// truncation error is below `0.01 (atol + rtol |y|)`. The truncation grows like t^(N−1) while
    /// the tolerance hardly changes, so a failing t is scaled by 0.98 r^(−1/(N−1)), r being the
    /// worst ratio of truncation to allowance: usually one or two trials.
    pub fn handover_time(&self, rtol: f64, atol: f64, t_max: f64) -> f64 {
        let mut t = t_max;
        for _ in 0..200 {
            let y = self.eval(t);
            let e = self.truncation(t);
            let r = (0..6).map(|i| e[i] / (0.01 * (atol + rtol * y[i].abs()))).fold(0.0, f64::max);
            if r <= 1.0 {
                return t;
            }
            t *= (0.98 * r.powf(-1.0 / (self.order() - 1) as f64)).min(0.98);
        }
        t
    }
}

/// t^n by squaring, in plain multiplications: `powi`'s rounding differs between optimised and
/// debug builds, and the hand-over time must not depend on the build.
fn pow_by_squaring(t: f64, mut n: usize) -> f64 {
    let (mut base, mut p) = (t, 1.0);
    while n > 0 {
        if n & 1 == 1 {
            p *= base;
        }
        base *= base;
        n >>= 1;
    }
    p
}

/// Taylor coefficients of (4.14) from rest at (x0, g0, f0), in the given mode, by the recurrences
/// of power-series arithmetic: products by Cauchy sums, quotients by series division, and the
/// singular C f'/u_c as (f'/t)/(u_c/t), both regular with u_c/t → u1 > 0.
///
/// From rest the solution has a parity: x_c, g, f are even in t and u_c, g', f' odd (the
/// system is unchanged under t → −t with the rates reversed, and u_c|u_c| = u_c² in the series).
/// So every other coefficient of every series here is exactly 0, and the sums run over the
/// others only: a quarter of the work of the full recurrences.
fn taylor<const ORDER: usize>(
    c: &Coefficients,
    m: Deformation,
    x0: f64,
    g0: f64,
    f0: f64,
) -> [[f64; 6]; SERIES_ORDER + 1] {
    const N: usize = SERIES_ORDER;
    const EVEN: usize = 0;
    const ODD: usize = 1;
    // Σ a_j b_{k−j} over j ≥ lo with j of parity `pa` (a's other coefficients are 0).
    let cauchy_from = |a: &[f64; N + 1], pa: usize, b: &[f64; N + 1], k: usize, lo: usize| {
        let mut s = 0.0;
        let mut j = lo + (lo + pa) % 2;
        while j <= k {
            s += a[j] * b[k - j];
            j += 2;
        }
        s
    };
    let cauchy = |a: &[f64; N + 1], pa: usize, b: &[f64; N + 1], k: usize| cauchy_from(a, pa, b, k, 0);
    let (mut x, mut u, mut g, mut gd, mut f, mut fd) =
        ([0.0; N + 1], [0.0; N + 1], [0.0; N + 1], [0.0; N + 1], [0.0; N + 1], [0.0; N + 1]);
    x[0] = x0;
    g[0] = g0;
    f[0] = f0;
    // Products and quotients as series, filled one order at a time: f g, f g u, g² f, g f²,
    // 1/(g² f), 1/(g f²) and w = (f'/t)/(u_c/t).
    let (mut fg, mut fgu, mut ggf, mut gff) = ([0.0; N + 1], [0.0; N + 1], [0.0; N + 1], [0.0; N + 1]);
    let (mut r1, mut r2, mut w) = ([0.0; N + 1], [0.0; N + 1], [0.0; N + 1]);
    let px = c.pressure_x[m.x.passive() as usize];
    let py = c.pressure_y[m.x.passive() as usize][m.y.passive() as usize];
    let u1 = c.u1();
    // The divisors, inverted once: the recurrences are a chain from one order to the next, and a
    // multiplication is a third of a division's latency on it.
    const INV_KP: [f64; N] = {
        let mut inv = [0.0; N];
        let mut k = 0;
        while k < N {
            inv[k] = 1.0 / (k + 1) as f64;
            k += 1;
        }
        inv
    };
    let mut inv_fd = [0.0; N];
    for (k, inv) in inv_fd.iter_mut().enumerate().take(ORDER) {
        *inv = 1.0 / ((k + 1) as f64 + c.c / u1);
    }
    let inv_u1 = 1.0 / u1;
    for k in 0..ORDER {
        let inv_k = INV_KP[k];
        if k % 2 == 0 {
            // Even products; the odd rates' next coefficients.
            fg[k] = cauchy(&f, EVEN, &g, k);
            ggf[k] = cauchy(&fg, EVEN, &g, k);
            gff[k] = cauchy(&fg, EVEN, &f, k);
            // r1 = 1/(g² f), r2 = 1/(g f²): r_0 = 1/p_0, r_k = −r_0 Σ_{j≥1} p_j r_(k−j).
            r1[k] = if k == 0 { 1.0 / ggf[0] } else { -cauchy_from(&ggf, EVEN, &r1, k, 1) * r1[0] };
            r2[k] = if k == 0 { 1.0 / gff[0] } else { -cauchy_from(&gff, EVEN, &r2, k, 1) * r2[0] };
            let delta = if k == 0 { 1.0 } else { 0.0 };
            u[k + 1] = (u1 * delta - c.drag * cauchy(&fgu, ODD, &u, k)) * inv_k;
            if m.x != Axis::Stick {
                gd[k + 1] = (px * r1[k] - 0.5 * c.dc * delta - 2.0 * c.drag * cauchy(&fgu, ODD, &gd, k)) * inv_k;
            }
            // fd' = py/(g f²) − C (f'/u) − κ u f', with (f'/u)_k = w_k and
            // w_k = (fd_{k+1} − Σ_{j=1..k} u_{j+1} w_{k−j}) / u1: linear in fd_{k+1}.
            let tail = cauchy_from(&u, ODD, &w, k + 1, 2);
            let rest = py * r2[k] - c.drag * cauchy(&fgu, ODD, &fd, k);
            fd[k + 1] = (rest + c.c * inv_u1 * tail) * inv_fd[k];
            w[k] = (fd[k + 1] - tail) * inv_u1;
        } else {
            // The odd product; the even positions' next coefficients.
            fgu[k] = cauchy(&fg, EVEN, &u, k);
            x[k + 1] = u[k] * inv_k;
            g[k + 1] = gd[k] * inv_k;
            f[k + 1] = fd[k] * inv_k;
        }
    }
    let mut out = [[0.0; 6]; N + 1];
    for k in 0..=N {
        out[k] = [x[k], u[k], g[k], gd[k], f[k], fd[k]];
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::equations::tests::coef;
    use crate::model::equations::{F, G, XC, rhs};
    use crate::model::params::{DimensionlessInputs, Parameters};

    #[test]
    fn taylor_coefficients_agree_with_the_printed_series_and_hand_derived_fourth_order_terms() {
        for c in [coef(35.0, 25.0, 10.0), coef(30.0, 30.0, f64::INFINITY), coef(35.0, 25.0, 0.01)] {
            let s = Series::new(&c, 0.0, 1.0, 1.0, SERIES_ORDER).unwrap();
            let k = |n: usize, i: usize| s.coefficient(n, i);
            // (4.16)/(4.17) as corrected: u = u1 t + u3 t³/6, x = u1 t²/2 + u3 t⁴/24,
            // g = 1 + g2 t²/2 (g3 = 0), f = 1 + f2 t²/2.
            let close = |a: f64, b: f64| (a - b).abs() <= 1e-14 * b.abs().max(1.0);
            assert!(close(k(1, UC), s.u1) && close(k(3, UC), s.u3 / 6.0) && close(k(2, XC), s.u1 / 2.0));
            assert!(close(k(4, XC), s.u3 / 24.0) && close(k(2, G), s.g2 / 2.0) && close(k(3, G), 0.0));
            assert!(close(k(2, F), s.f2 / 2.0) && close(k(1, FD), s.f2) && close(k(3, F), 0.0));
            assert_eq!(k(2, UC), 0.0);
            // Fourth-order terms derived by hand from (4.14):
            // g⁗(0) = G0 (−2 g2 − f2) − 4 κ0 u1 g2, with G0 = 4BV/π;
            // f⁗(0) (1/2 + C/(6 u1)) = −F0 (g2/2 + f2) + C f2 u3/(6 u1²) − κ0 u1 f2;
            // u⁽⁵⁾(0) = −(8 κ0 u1 u3 + 12 κ0 (g2 + f2) u1²).
            let (u1, u3, g2, f2) = (s.u1, s.u3, s.g2, s.f2);
            let k0 = c.drag;
            let g0 = g2 + 0.5 * c.dc;
            let f0 = c.fdd_at_rest(s.mode.x, s.mode.y, 1.0, 1.0);
            let g4 = g0 * (-2.0 * g2 - f2) - 4.0 * k0 * u1 * g2;
            let f4 =
                (-f0 * (0.5 * g2 + f2) + c.c * f2 * u3 / (6.0 * u1 * u1) - k0 * u1 * f2) / (0.5 + c.c / (6.0 * u1));
            let u5 = -(8.0 * k0 * u1 * u3 + 12.0 * k0 * (g2 + f2) * u1 * u1);
            assert!(close(k(4, G) * 24.0, g4), "{} vs {g4}", k(4, G) * 24.0);
            assert!(close(k(4, F) * 24.0, f4), "{} vs {f4}", k(4, F) * 24.0);
            assert!(close(k(5, UC) * 120.0, u5), "{} vs {u5}", k(5, UC) * 120.0);
        }
    }

    #[test]
    fn series_satisfies_the_equations() {
        // The residual of the series' derivative against the right-hand side is O(t^N).
        let c = coef(35.0, 25.0, 10.0);
        let s = Series::new(&c, 0.0, 1.0, 1.0, SERIES_ORDER).unwrap();
        for t in [0.01, 0.05, 0.1] {
            let f = rhs(&c, s.mode, &s.eval(t));
            let d = State::from_fn(|i, _| {
                (1..=SERIES_ORDER).map(|k| k as f64 * s.coefficient(k, i) * t.powi(k as i32 - 1)).sum()
            });
            let res = (f - d).amax();
            assert!(res < 1e-12, "t {t}: residual {res:e}");
        }
        assert_eq!(s.mode.y, Axis::Extend);
    }

    #[test]
    fn hand_over_is_within_a_few_percent_of_the_latest_time_the_series_holds_the_tolerance() {
        let holds = |s: &Series, t: f64, rtol: f64| {
            let (y, e) = (s.eval(t), s.truncation(t));
            (0..6).all(|i| e[i] <= 0.01 * (rtol * 1e-2 + rtol * y[i].abs()))
        };
        for c in [coef(35.0, 25.0, 10.0), coef(30.0, 30.0, f64::INFINITY), coef(35.0, 25.0, 0.01)] {
            let s = Series::new(&c, 0.0, 1.0, 1.0, SERIES_ORDER).unwrap();
            for rtol in [1e-4, 1e-6, 1e-8, 1e-10, 1e-12] {
                let t = s.handover_time(rtol, rtol * 1e-2, 0.5);
                assert!(holds(&s, t, rtol), "rtol {rtol:e}: fails at its own hand-over {t}");
                assert!(t == 0.5 || !holds(&s, t / 0.98 / 0.98, rtol), "rtol {rtol:e}: {t} is more than 4 % early");
            }
        }
    }

    #[test]
    fn each_order_has_the_coefficients_of_the_highest_up_to_it_and_zeros_above() {
        for c in [coef(35.0, 25.0, 10.0), coef(30.0, 30.0, f64::INFINITY), coef(35.0, 25.0, 0.01)] {
            let full = Series::new(&c, 0.2, 1.3, 0.7, SERIES_ORDER).unwrap();
            for order in ORDERS {
                let s = Series::new(&c, 0.2, 1.3, 0.7, order).unwrap();
                assert_eq!(
                    (s.order(), s.mode, s.u1, s.u3, s.g2, s.f2),
                    (order, full.mode, full.u1, full.u3, full.g2, full.f2)
                );
                for k in 0..=SERIES_ORDER {
                    for i in 0..6 {
                        let expect = if k <= order { full.coefficient(k, i) } else { 0.0 };
                        assert_eq!(s.coefficient(k, i), expect, "order {order}: t^{k} of component {i}");
                    }
                }
                // Its value and rate are its own coefficients' sums (Horner by parity, in t).
                for t in [0.0f64, 0.1, 0.4] {
                    let sum = |d: usize| {
                        State::from_fn(|i, _| {
                            (d..=order)
                                .map(|k| {
                                    (k - d + 1..=k).product::<usize>() as f64
                                        * s.coefficient(k, i)
                                        * t.powi((k - d) as i32)
                                })
                                .sum()
                        })
                    };
                    assert!((s.eval(t) - sum(0)).amax() <= 1e-15 * sum(0).amax(), "order {order} at {t}");
                    assert!((s.rate(t) - sum(1)).amax() <= 1e-14 * sum(1).amax().max(1.0), "order {order} at {t}");
                }
            }
        }
    }

    #[test]
    fn the_order_falls_with_the_tolerance_from_twelve_to_twenty_four() {
        let orders: Vec<usize> = [1e-2, 1e-5, 9.9e-6, 1e-7, 1.1e-8, 1e-8, 1e-12].map(Series::order_for).into();
        assert_eq!(orders, [12, 12, 16, 16, 16, 24, 24]);
        assert!(orders.iter().all(|o| ORDERS.contains(o)));
    }

    #[test]
    fn a_pile_on_a_slope_gentler_than_its_friction_has_no_series() {
        let d = DimensionlessInputs { eps_x: 0.3, eps_xy: 0.7, ..DimensionlessInputs::FIG4 };
        let mut p = Parameters::from_dimensionless(&d.with_degrees(20.0, 35.0, 25.0, 25.0)).unwrap();
        assert!(Series::new(&Coefficients::new(&p), 0.0, 1.0, 1.0, SERIES_ORDER).is_none());
        p.tunables.zeta = 25f64.to_radians(); // tan ζ = tan δ̄: u1 = 0, still at rest
        assert!(Series::new(&Coefficients::new(&p), 0.0, 1.0, 1.0, SERIES_ORDER).is_none());
    }
}
