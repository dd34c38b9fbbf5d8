//! A cross-section `x = x_s` of the slope: the volume flux through it,
//! `Q(t) = ∫ h u dy = (4/3) H0 f (1 − ν_s²)^{3/2} u(ν_s)` (docs/model.md §10; unit `H L_y sqrt(g L_x)`),
//! the volume passed so far `∫ Q dt` (unit `H L_x L_y`), and the first and last time material
//! crosses it.
//!
//! Material spans the section exactly while the point `(x_s, 0)` is covered, so the crossing times
//! are that point's arrival and passage end ([`super::history`]).
//!
//! The volume passed is the volume now downstream of the section less the volume downstream at
//! the start: the field conserves mass, and the volume downstream of `ν_s`, the cap of the
//! paraboloid `∫_{ν_s}^1 (4/3)(1 − ν²)^{3/2} dν = acos(ν_s)/2 − ν_s (5 − 2ν_s²) sqrt(1 − ν_s²)/6`,
//! changes at the rate `Q` (with `ẋ_c = u_c`, `ġ = g'`). So the volume passed at any time costs
//! one state, is exact to rounding for that state, and is the whole pile π/2 once it has passed.

use super::Snapshot;
use super::history::{PointHistory, Scan, Timeline, Work};

impl Snapshot {
    /// The flux `Q` through the section `x = x_s` (dimensionless): `(4/3) H0 f (1 − ν²)^{3/2} u(ν)`
    /// with `H0 f = 1/g`, 0 when the section misses the footprint.
    #[inline]
    pub fn section_flux(&self, xs: f64) -> f64 {
        let nu = (xs - self.xc) * self.inv_g;
        let w = 1.0 - nu * nu;
        if w > 0.0 { 4.0 / 3.0 * self.inv_g * w * w.sqrt() * (self.uc + self.gd * nu) } else { 0.0 }
    }

    /// The volume of the pile downstream of the section `x = x_s` (dimensionless):
    /// `acos(ν)/2 − ν (5 − 2ν²) sqrt(1 − ν²)/6`, from π/2 (the section behind the pile) to 0 (ahead
    /// of it).
    #[inline]
    pub fn volume_downstream(&self, xs: f64) -> f64 {
        let nu = (xs - self.xc) * self.inv_g;
        if nu >= 1.0 {
            0.0
        } else if nu <= -1.0 {
            std::f64::consts::FRAC_PI_2
        } else {
            0.5 * nu.acos() - nu * (5.0 - 2.0 * nu * nu) * (1.0 - nu * nu).sqrt() / 6.0
        }
    }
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
    /// The volume downstream of the section at the start of the run.
    downstream_at_start: f64,
}

impl SectionHistory {
    /// The history of the section `x = xs` (dimensionless) over the scanned run.
    pub fn new(scan: &Scan, xs: f64, work: &mut Work) -> Self {
        Self::of_axis_point(scan, xs, &scan.crossings(xs, 0.0, work))
    }

    /// The same from `point`, the history of `(xs, 0)` on the track's axis over `scan` (as a
    /// probe there has it, peaks or none): the section's material arrives and leaves with it.
    pub fn of_axis_point(scan: &Scan, xs: f64, point: &PointHistory) -> Self {
        let tl = scan.timeline();
        let (t0, t1) = tl.span();
        let downstream_at_start = tl.snapshot(t0).volume_downstream(xs);
        SectionHistory {
            x: xs,
            first: point.arrival,
            last: point.passage_end,
            covered_at_end: point.covered_at_end,
            total: tl.snapshot(t1).volume_downstream(xs) - downstream_at_start,
            downstream_at_start,
        }
    }

    /// The flux at `t` (dimensionless).
    pub fn flux(&self, timeline: &Timeline, t: f64) -> f64 {
        timeline.snapshot(t).section_flux(self.x)
    }

    /// The volume passed from the start to `t` (dimensionless).
    pub fn volume(&self, timeline: &Timeline, t: f64) -> f64 {
        timeline.snapshot(t).volume_downstream(self.x) - self.downstream_at_start
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::State;

    #[test]
    fn the_downstream_volume_is_the_whole_pile_behind_it_none_ahead_and_changes_at_the_flux() {
        let y = State::from_column_slice(&[0.5, 0.3, 2.0, 0.1, 1.5, 0.05]);
        let s = Snapshot::new(&y);
        assert_eq!(s.volume_downstream(-1.5), std::f64::consts::FRAC_PI_2);
        assert_eq!(s.volume_downstream(2.5), 0.0);
        assert!((s.volume_downstream(0.5) - std::f64::consts::FRAC_PI_4).abs() < 1e-15);
        // d/dt at fixed x_s with ẋ_c = u_c, ġ = g' (central differences of the state's motion).
        let d = 1e-6;
        let moved =
            |e: f64| Snapshot::new(&State::from_column_slice(&[0.5 + 0.3 * e, 0.3, 2.0 + 0.1 * e, 0.1, 1.5, 0.05]));
        for xs in [-1.2, 0.0, 0.9, 2.3] {
            let rate = (moved(d).volume_downstream(xs) - moved(-d).volume_downstream(xs)) / (2.0 * d);
            assert!((rate - s.section_flux(xs)).abs() < 1e-9, "x_s = {xs}: {rate} vs {}", s.section_flux(xs));
        }
    }
}
