//! A cross-section `x = x_s` of the slope: the volume flux through it,
//! `Q(t) = ∫ h u dy = (4/3) H0 f (1 − ν_s²)^{3/2} u(ν_s)` (MODEL.md §10; unit `H L_y sqrt(g L_x)`),
//! the volume passed so far `∫ Q dt` (unit `H L_x L_y`), and the first and last time material
//! crosses it.
//!
//! Material spans the section exactly while the point `(x_s, 0)` is covered, so the crossing times
//! are that point's arrival and passage end ([`super::history`]). The volume is integrated over
//! each covered interval, split at the run's samples (every piece boundary among them), by
//! 8-point Gauss–Legendre on the dense output; next to a located root the flux behaves like
//! `(t − t_root)^{3/2}`, and the substitution `t = t_root + (t₁ − t_root) τ²` makes it smooth, so
//! the integral converges to rounding there too.

use super::Snapshot;
use super::history::{Interval, PointHistory, Scan, Timeline, Work};
use std::sync::OnceLock;

impl Snapshot {
    /// The flux `Q` through the section `x = x_s` (dimensionless): `(4/3) H0 f (1 − ν²)^{3/2} u(ν)`
    /// with `H0 f = 1/g`, 0 when the section misses the footprint.
    #[inline]
    pub fn section_flux(&self, xs: f64) -> f64 {
        let nu = (xs - self.xc) * self.inv_g;
        let w = 1.0 - nu * nu;
        if w > 0.0 { 4.0 / 3.0 * self.inv_g * w * w.sqrt() * (self.uc + self.gd * nu) } else { 0.0 }
    }
}

/// One stretch `[l, r]` of time inside one sample interval and one covered interval.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Segment {
    l: f64,
    r: f64,
    /// `l` (or `r`) is a located root of the coverage: the flux vanishes there like a 3/2 power.
    l_root: bool,
    r_root: bool,
    /// The volume passed before `l`.
    before: f64,
    /// The volume passed over the segment.
    volume: f64,
}

/// What passes through one section over a run.
#[derive(Debug, Clone)]
pub struct SectionHistory {
    /// `x_s` (dimensionless).
    pub x: f64,
    /// The first time material crosses (the front reaches the section), if it does.
    pub first: Option<f64>,
    /// The time the last material has crossed (the rear passes), if it has by the end.
    pub last: Option<f64>,
    /// The section still has material on it at the end of the run.
    pub covered_at_end: bool,
    /// The volume passed over the whole run.
    pub total: f64,
    segments: Vec<Segment>,
}

/// Gauss–Legendre nodes per segment: exact to degree 15, far beyond the flux's variation over
/// a segment (the pile moves by at most 2 % of its size over one).
const N: usize = 8;

/// [`N`]-point Gauss–Legendre nodes and weights on [0, 1] (Newton on the Legendre polynomial).
fn gauss() -> &'static [(f64, f64); N] {
    static NODES: OnceLock<[(f64, f64); N]> = OnceLock::new();
    NODES.get_or_init(|| {
        let mut out = [(0.0, 0.0); N];
        for (i, slot) in out.iter_mut().enumerate() {
            let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (N as f64 + 0.5)).cos();
            let mut dp = 1.0;
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0, x);
                for k in 2..=N {
                    let k = k as f64;
                    (p0, p1) = (p1, ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k);
                }
                dp = N as f64 * (x * p1 - p0) / (x * x - 1.0);
                let dx = p1 / dp;
                x -= dx;
                if dx.abs() < 1e-16 {
                    break;
                }
            }
            *slot = (0.5 * (1.0 - x), 1.0 / ((1.0 - x * x) * dp * dp));
        }
        out
    })
}

/// `∫_a^b q dt`, with the 3/2-power root at `a` (`root_at_a`) or at `b` smoothed away.
fn integrate(q: &impl Fn(f64) -> f64, a: f64, b: f64, root_at_a: bool, root_at_b: bool) -> f64 {
    let nodes = gauss();
    let len = b - a;
    if len == 0.0 {
        return 0.0;
    }
    if root_at_a && root_at_b {
        let m = 0.5 * (a + b);
        return integrate(q, a, m, true, false) + integrate(q, m, b, false, true);
    }
    let mut sum = 0.0;
    for &(x, w) in nodes {
        sum += if root_at_a {
            w * 2.0 * x * q(a + len * x * x)
        } else if root_at_b {
            w * 2.0 * x * q(b - len * x * x)
        } else {
            w * q(a + len * x)
        };
    }
    sum * len
}

impl SectionHistory {
    /// The history of the section `x = xs` (dimensionless) over the scanned run.
    pub fn new(scan: &Scan, xs: f64, work: &mut Work) -> Self {
        let point: PointHistory = scan.analyse(xs, 0.0, work);
        let t = scan.times();
        let tl = scan.timeline();
        let q = |time: f64| tl.snapshot(time).section_flux(xs);
        let mut segments = Vec::new();
        let mut passed = 0.0;
        for iv in &work.intervals {
            let Interval { a, b, a_root, b_root, first, last } = *iv;
            let mut cuts = vec![(a, a_root)];
            cuts.extend(t[first..last].iter().filter(|&&ti| ti > a && ti < b).map(|&ti| (ti, false)));
            cuts.push((b, b_root));
            for w in cuts.windows(2) {
                let ((l, l_root), (r, r_root)) = (w[0], w[1]);
                let volume = integrate(&q, l, r, l_root, r_root);
                segments.push(Segment { l, r, l_root, r_root, before: passed, volume });
                passed += volume;
            }
        }
        SectionHistory {
            x: xs,
            first: point.arrival,
            last: point.passage_end,
            covered_at_end: point.covered_at_end,
            total: passed,
            segments,
        }
    }

    /// The flux at `t` (dimensionless).
    pub fn flux(&self, timeline: &Timeline, t: f64) -> f64 {
        timeline.snapshot(t).section_flux(self.x)
    }

    /// The volume passed from the start to `t` (dimensionless).
    pub fn volume(&self, timeline: &Timeline, t: f64) -> f64 {
        let i = self.segments.partition_point(|s| s.r < t);
        let Some(s) = self.segments.get(i) else {
            return self.total;
        };
        if t <= s.l {
            return s.before;
        }
        let q = |time: f64| timeline.snapshot(time).section_flux(self.x);
        if s.r_root {
            s.before + s.volume - integrate(&q, t, s.r, false, true)
        } else {
            s.before + integrate(&q, s.l, t, s.l_root, false)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss_legendre_integrates_polynomials_to_degree_15_and_the_substitution_a_three_halves_power() {
        let p = |t: f64| 3.0 * t.powi(15) - t.powi(7) + 2.0;
        let exact = 3.0 / 16.0 - 1.0 / 8.0 + 2.0;
        assert!((integrate(&p, 0.0, 1.0, false, false) - exact).abs() < 1e-14);
        let s = |t: f64| (t - 1.0).max(0.0).powf(1.5);
        let exact = 2.0 / 5.0 * 2f64.powf(2.5);
        assert!((integrate(&s, 1.0, 3.0, true, false) - exact).abs() < 1e-13);
        let s = |t: f64| (3.0 - t).max(0.0).powf(1.5);
        assert!((integrate(&s, 1.0, 3.0, false, true) - exact).abs() < 1e-13);
    }
}
