//! Exceedance maps of an ensemble: per cell and threshold, how many members' peak depth, speed or
//! pressure at the cell centre exceeds the threshold (the peaks as [`crate::field::history`] locates
//! them), accumulated member by member into counts whose memory does not depend on the number of
//! members.
//!
//! A member's map does not cost a point history per cell. Along a raster row `y` the set of
//! points whose peak exceeds a threshold is the union over time of the set that exceeds it at
//! that time, and at one time that set is at most two intervals of `x` with closed-form ends:
//! - depth: `h > θ` where `ν² < 1 − μ² − θ g f`, one interval around `x_c`;
//! - speed (and pressure, `ρ |u|²`): `u² + (ε_xy v)² > σ` with `v = f' μ` fixed along the row,
//!   so `|u| > s = sqrt(σ − (ε_xy f' μ)²)`, and `u = u_c + g' ν` is linear in `ν`: the part
//!   moving down-slope faster than `s` and the part moving up-slope faster than `s`, each an
//!   interval of the footprint's chord (a minimum depth shortens the chord).
//!
//! Each of these intervals moves continuously in time while it exists, so the union over a
//! stretch of time in which it exists is one interval, from the least left end to the greatest
//! right end. Those extremes are taken over the samples of the run ([`Scan`]) and refined on the
//! dense output (Brent's method, as the peaks are), the stretch's own ends located as roots of the
//! interval's margin (positive exactly while it exists); a brief existence between two samples is
//! found as a touch is for a point (a sample maximum of the margin that the neighbouring samples'
//! change could lift above 0 is maximised on the dense output). A row costs a pass over the
//! samples and a few refinements; the cells of the row then take their counts from the intervals'
//! ends (a difference array per row, summed once at the end).

use crate::field::history::{Scan, Timeline, maximize};
use crate::field::map::{Extent, Frame, Grid, MAX_CELLS, Projection, Thickness};
use crate::field::{FieldError, Snapshot, Units};
use crate::model::Parameters;
use std::fmt;

/// What a map counts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// Peak depth [m], in the frame's thickness (normal to the bed or vertical).
    Depth,
    /// Peak speed [m/s].
    Speed,
    /// Peak dynamic pressure `ρ |u|²` [Pa].
    Pressure,
}

impl Quantity {
    pub const ALL: [Quantity; 3] = [Quantity::Depth, Quantity::Speed, Quantity::Pressure];

    pub fn name(self) -> &'static str {
        match self {
            Quantity::Depth => "depth",
            Quantity::Speed => "speed",
            Quantity::Pressure => "pressure",
        }
    }

    /// The unit of its thresholds.
    pub fn unit(self) -> &'static str {
        match self {
            Quantity::Depth => "m",
            Quantity::Speed => "m/s",
            Quantity::Pressure => "Pa",
        }
    }

    /// The quantity called `name`.
    pub fn parse(name: &str) -> Option<Quantity> {
        Quantity::ALL.into_iter().find(|q| q.name() == name)
    }
}

impl fmt::Display for Quantity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Most thresholds of one map.
pub const MAX_THRESHOLDS: usize = 64;

/// What an exceedance map is of: the quantity and its thresholds, the minimum depth below which
/// a cell counts as bare, the raster and its frame (the frame's slope is each member's own).
#[derive(Debug, Clone, PartialEq)]
pub struct Spec {
    pub quantity: Quantity,
    /// In the quantity's unit ([`Quantity::unit`]; a depth in the frame's thickness), finite,
    /// positive and increasing.
    pub thresholds: Vec<f64>,
    /// [m] in the frame's thickness, ≥ 0: peaks are taken only where the depth exceeds it.
    pub min_depth: f64,
    pub grid: Grid,
    /// The release centre in the raster frame [m].
    pub x0: f64,
    pub y0: f64,
    pub projection: Projection,
    pub thickness: Thickness,
}

impl Spec {
    /// The spec if every value is in range, else the error naming it.
    pub fn check(&self) -> Result<(), FieldError> {
        let t = &self.thresholds;
        let unit = self.quantity.unit();
        if t.is_empty() || t.len() > MAX_THRESHOLDS {
            return Err(FieldError::Bad(format!(
                "{} thresholds given: give 1 to {MAX_THRESHOLDS} thresholds of the {} [{unit}]",
                t.len(),
                self.quantity
            )));
        }
        if let Some(v) = t.iter().find(|v| !(v.is_finite() && **v > 0.0)) {
            return Err(FieldError::Bad(format!(
                "the threshold {v} {unit} is not a positive {}: give finite thresholds > 0",
                self.quantity
            )));
        }
        if let Some(w) = t.windows(2).find(|w| !(w[0] < w[1])) {
            return Err(FieldError::Bad(format!(
                "the thresholds {} {unit} and {} {unit} are not increasing: give them from the smallest up, each once",
                w[0], w[1]
            )));
        }
        if !(self.min_depth.is_finite() && self.min_depth >= 0.0) {
            return Err(FieldError::Bad(format!("the minimum depth {} m is not a depth >= 0", self.min_depth)));
        }
        let cells = self.grid.len() as f64 * t.len() as f64;
        if cells > MAX_CELLS as f64 {
            return Err(FieldError::Bad(format!(
                "{} thresholds on {} cells are {} counts, more than {MAX_CELLS}: give fewer thresholds or a coarser \
                 raster",
                t.len(),
                self.grid.len(),
                cells
            )));
        }
        Ok(())
    }

    /// The raster frame of a member on a slope of `slope` [rad].
    pub fn frame(&self, slope: f64) -> Frame {
        Frame::new(self.x0, self.y0, self.projection, self.thickness, slope)
    }
}

/// A sample of a member's run as the rows need it.
#[derive(Debug, Clone, Copy, Default)]
struct Sample {
    xc: f64,
    g: f64,
    inv_f: f64,
    /// `g f`.
    gf: f64,
    uc: f64,
    gd: f64,
    /// `ε_xy f'`.
    efd: f64,
}

impl Sample {
    #[inline]
    fn of(s: &Snapshot, eps_xy: f64) -> Sample {
        Sample { xc: s.xc, g: 1.0 / s.inv_g, inv_f: s.inv_f, gf: 1.0 / s.h0, uc: s.uc, gd: s.gd, efd: eps_xy * s.fd }
    }
}

/// One of the at most two intervals of a row that exceed a threshold at one time.
#[derive(Debug, Clone, Copy)]
enum Piece {
    /// `h > θ` (dimensionless θ, at least the minimum depth).
    Depth { theta: f64 },
    /// `h > floor` and `u > s` (`up` false), or `u < −s` (`up`), with `s² = σ − (ε_xy f' μ)²`.
    Speed { sigma: f64, floor: f64, up: bool },
}

/// The chord of row `y` at sample `p` where the depth exceeds `floor`: `μ`, and
/// `1 − μ² − floor · g f` (positive where the row has such depth; `ν²` less than it there).
#[inline(always)]
fn chord(p: &Sample, y: f64, floor: f64) -> (f64, f64) {
    let mu = y * p.inv_f;
    (mu, 1.0 - mu * mu - floor * p.gf)
}

/// The half-width in `ν` of a chord `c` (0 where the row has no such depth).
#[inline(always)]
fn half_width(c: f64) -> f64 {
    c.max(0.0).sqrt()
}

/// The speed `s` that `|u|` must exceed at `μ` for the squared speed to exceed `sigma`:
/// `sqrt(σ − (ε_xy f' μ)²)`, 0 where the cross-slope part alone exceeds it.
#[inline(always)]
fn cut_speed(p: &Sample, mu: f64, sigma: f64) -> f64 {
    let v = p.efd * mu;
    (sigma - v * v).max(0.0).sqrt()
}

/// A speed piece's margin at sample `p`, chord `c` of half-width `w`, cut speed `sl`: the least of
/// the chord and how far the largest `u` (or `−u`, `up`) of the chord exceeds `sl`; positive
/// exactly while the piece exists, and continuous in the state.
#[inline(always)]
fn speed_margin(p: &Sample, c: f64, w: f64, sl: f64, up: bool) -> f64 {
    let reach = if up { p.gd.abs() * w - p.uc - sl } else { p.uc + p.gd.abs() * w - sl };
    c.min(reach)
}

impl Piece {
    /// The margin at sample `p` of row `y`: positive exactly while the piece exists (the row
    /// pass of [`Counts::add`] computes the same numbers, sharing the chord among pieces).
    #[inline(always)]
    fn margin(&self, p: &Sample, y: f64) -> f64 {
        match *self {
            Piece::Depth { theta } => chord(p, y, theta).1,
            Piece::Speed { sigma, floor, up } => {
                let (mu, c) = chord(p, y, floor);
                speed_margin(p, c, half_width(c), cut_speed(p, mu, sigma), up)
            }
        }
    }

    /// The piece's ends `x` (dimensionless) at sample `p` of row `y`, where its margin is
    /// positive.
    #[inline]
    fn ends(&self, p: &Sample, y: f64) -> (f64, f64) {
        match *self {
            Piece::Depth { theta } => {
                let half = p.g * chord(p, y, theta).1.sqrt();
                (p.xc - half, p.xc + half)
            }
            Piece::Speed { sigma, floor, up } => {
                let (mu, c) = chord(p, y, floor);
                speed_ends(p, half_width(c), cut_speed(p, mu, sigma), up)
            }
        }
    }
}

/// A speed piece's ends `x` at sample `p`, its chord of half-width `w` and cut speed `sl`: where
/// `u = u_c + g' ν` crosses `±s`, `ν = (±s − u_c)/g'`, within the chord.
#[inline(always)]
fn speed_ends(p: &Sample, w: f64, sl: f64, up: bool) -> (f64, f64) {
    let cut = if up { (-sl - p.uc) / p.gd } else { (sl - p.uc) / p.gd };
    let (lo, hi) = if p.gd == 0.0 {
        (-w, w)
    } else if (p.gd > 0.0) != up {
        (cut.max(-w), w)
    } else {
        (-w, cut.min(w))
    };
    (p.xc + p.g * lo, p.xc + p.g * hi)
}

/// Buffers of one member's rows.
#[derive(Debug, Clone, Default)]
pub struct RowWork {
    samples: Vec<Sample>,
    /// Each piece's margin at each sample of the row, piece by piece.
    m: Vec<f64>,
    /// The row's chord half-width at each sample, and each threshold's cut speed (speed pieces).
    w: Vec<f64>,
    sl: Vec<f64>,
    /// The row's `μ` and chord at each sample (speed pieces).
    mu: Vec<f64>,
    c: Vec<f64>,
    /// A stretch's nodes `(t, x)` of its left ends and of (minus) its right ends.
    lefts: Vec<(f64, f64)>,
    rights: Vec<(f64, f64)>,
    /// The row's intervals of each threshold, dimensionless `x`.
    intervals: Vec<Vec<(f64, f64)>>,
}

/// The counts of an ensemble: for each threshold and cell, how many members exceed it there;
/// kept as a difference array along each row until read.
#[derive(Debug, Clone, PartialEq)]
pub struct Counts {
    spec: Spec,
    /// `[threshold][row][column]`, `ncols + 1` entries a row.
    diff: Vec<i32>,
    members: u64,
    /// Members whose footprint reaches beyond the raster at some time.
    outside: u64,
}

/// Most members one map counts.
pub const MAX_MEMBERS: u64 = i32::MAX as u64;

impl Counts {
    /// No member yet.
    pub fn new(spec: Spec) -> Result<Counts, FieldError> {
        spec.check()?;
        let n = spec.thresholds.len() * spec.grid.nrows * (spec.grid.ncols + 1);
        Ok(Counts { spec, diff: vec![0; n], members: 0, outside: 0 })
    }

    pub fn spec(&self) -> &Spec {
        &self.spec
    }

    /// The members counted.
    pub fn members(&self) -> u64 {
        self.members
    }

    /// The members counted whose footprint reaches beyond the raster: the map misses what they
    /// exceed outside it.
    pub fn outside(&self) -> u64 {
        self.outside
    }

    /// Adds `other`'s members (the same spec).
    ///
    /// # Panics
    /// When the specs differ, or the members would be more than [`MAX_MEMBERS`].
    pub fn merge(&mut self, other: &Counts) {
        assert_eq!(self.spec, other.spec, "counts of one map");
        assert!(self.members + other.members <= MAX_MEMBERS, "at most {MAX_MEMBERS} members");
        for (a, b) in self.diff.iter_mut().zip(&other.diff) {
            *a += b;
        }
        self.members += other.members;
        self.outside += other.outside;
    }

    /// The count of each threshold and cell, `[threshold][row][column]` (row 0 the top).
    pub fn counts(&self) -> Vec<u32> {
        let g = &self.spec.grid;
        let mut out = Vec::with_capacity(self.spec.thresholds.len() * g.len());
        for row in self.diff.chunks(g.ncols + 1) {
            let mut c = 0i64;
            out.extend(row[..g.ncols].iter().map(|d| {
                c += *d as i64;
                c as u32
            }));
        }
        out
    }

    /// Adds one member: its scanned run (a minimum depth of 0), its parameters and its flow
    /// density [kg/m³].
    ///
    /// # Panics
    /// When the members would be more than [`MAX_MEMBERS`].
    pub fn add(&mut self, scan: &Scan, params: &Parameters, density: f64, work: &mut RowWork) {
        assert!(self.members < MAX_MEMBERS, "at most {MAX_MEMBERS} members");
        let units = Units::new(params.scales, density);
        let frame = self.spec.frame(params.tunables.zeta);
        let grid = self.spec.grid;
        let pieces = self.pieces(&units, &frame);
        let floor = frame.normal_depth(self.spec.min_depth) / units.depth_m(1.0);
        work.intervals.resize_with(self.spec.thresholds.len(), Vec::new);
        work.samples.clear();
        work.samples.extend(scan.snapshots().iter().map(|s| Sample::of(s, units.eps_xy())));
        // Rows the pile cannot cover (beyond every sample's reach plus its slack) are skipped.
        let snaps = scan.snapshots();
        let reach = snaps.iter().zip(scan.slack()).map(|(s, sl)| (1.0 + sl).sqrt() / s.inv_f).fold(0.0, f64::max);
        let (mut xmin, mut xmax, mut ymax) = (f64::INFINITY, f64::NEG_INFINITY, 0.0f64);
        for s in snaps {
            let g = 1.0 / s.inv_g;
            (xmin, xmax, ymax) = (xmin.min(s.xc - g), xmax.max(s.xc + g), ymax.max(1.0 / s.inv_f));
        }
        let (xa, xb) = (frame.x_raster(units.x_m(xmin)), frame.x_raster(units.x_m(xmax)));
        let (ya, yb) = (frame.y0 - units.y_m(ymax), frame.y0 + units.y_m(ymax));
        let within = |a: f64, b: f64, lo: f64, n: usize| a >= lo && b <= lo + n as f64 * grid.cell;
        if !(within(xa, xb, grid.xll, grid.ncols) && within(ya, yb, grid.yll, grid.nrows)) {
            self.outside += 1;
        }
        let per_threshold = grid.nrows * (grid.ncols + 1);
        for r in 0..grid.nrows {
            let y = units.y_of_m(grid.y_centre(r) - frame.y0);
            if !(y.abs() < reach) {
                continue;
            }
            for iv in &mut work.intervals {
                iv.clear();
            }
            // Every piece's margin at every sample in one pass, the chord shared by all pieces and
            // the cut speed by the two directions of a threshold.
            let n = work.samples.len();
            work.m.resize(pieces.len() * n, 0.0);
            let m = &mut work.m;
            match self.spec.quantity {
                Quantity::Depth => {
                    for (q, (_, piece)) in pieces.iter().enumerate() {
                        let Piece::Depth { theta } = *piece else { unreachable!("depth pieces") };
                        for (mk, p) in m[q * n..(q + 1) * n].iter_mut().zip(&work.samples) {
                            *mk = chord(p, y, theta).1;
                        }
                    }
                }
                Quantity::Speed | Quantity::Pressure => {
                    let (mus, cs, ws) = (&mut work.mu, &mut work.c, &mut work.w);
                    mus.clear();
                    cs.clear();
                    ws.clear();
                    for p in &work.samples {
                        let (mu, c) = chord(p, y, floor);
                        mus.push(mu);
                        cs.push(c);
                        ws.push(half_width(c));
                    }
                    work.sl.resize(pieces.len() / 2 * n, 0.0);
                    for (q, pair) in pieces.chunks_exact(2).enumerate() {
                        let Piece::Speed { sigma, .. } = pair[0].1 else { unreachable!("speed pieces") };
                        let sl = &mut work.sl[q * n..(q + 1) * n];
                        let (dn, up) = m[2 * q * n..(2 * q + 2) * n].split_at_mut(n);
                        for k in 0..n {
                            let p = &work.samples[k];
                            let s = cut_speed(p, mus[k], sigma);
                            sl[k] = s;
                            dn[k] = speed_margin(p, cs[k], ws[k], s, false);
                            up[k] = speed_margin(p, cs[k], ws[k], s, true);
                        }
                    }
                }
            }
            for (q, (j, piece)) in pieces.iter().enumerate() {
                let m = &work.m[q * n..(q + 1) * n];
                // The piece's ends at a sample where it exists, from the pass's chord and cut.
                let (samples, w, sl) = (&work.samples, &work.w, &work.sl);
                let ends = |k: usize| -> (f64, f64) {
                    let p = &samples[k];
                    match *piece {
                        Piece::Depth { .. } => {
                            let half = p.g * m[k].sqrt();
                            (p.xc - half, p.xc + half)
                        }
                        Piece::Speed { up, .. } => speed_ends(p, w[k], sl[q / 2 * n + k], up),
                    }
                };
                let nodes = (&mut work.lefts, &mut work.rights);
                piece_union(scan, piece, y, m, &ends, nodes, &mut work.intervals[*j]);
            }
            for (j, iv) in work.intervals.iter_mut().enumerate() {
                iv.sort_by(|a, b| a.0.total_cmp(&b.0));
                let row = &mut self.diff[j * per_threshold + r * (grid.ncols + 1)..][..grid.ncols + 1];
                let mut k = 0;
                while k < iv.len() {
                    let (a, mut b) = iv[k];
                    k += 1;
                    while k < iv.len() && iv[k].0 <= b {
                        b = b.max(iv[k].1);
                        k += 1;
                    }
                    // The cells whose centres lie strictly inside (a, b).
                    let (xa, xb) = (frame.x_raster(units.x_m(a)), frame.x_raster(units.x_m(b)));
                    let lo = ((xa - grid.xll) / grid.cell - 0.5).floor() + 1.0;
                    let hi = ((xb - grid.xll) / grid.cell - 0.5).ceil() - 1.0;
                    let (lo, hi) = (lo.max(0.0), hi.min(grid.ncols as f64 - 1.0));
                    if lo <= hi {
                        row[lo as usize] += 1;
                        row[hi as usize + 1] -= 1;
                    }
                }
            }
        }
        self.members += 1;
    }

    /// The pieces of each threshold, dimensionless, for a member of `units` in `frame`.
    fn pieces(&self, units: &Units, frame: &Frame) -> Vec<(usize, Piece)> {
        let h = units.depth_m(1.0);
        let floor = frame.normal_depth(self.spec.min_depth) / h;
        let v2 = units.u_m_per_s(1.0).powi(2);
        let mut out = Vec::with_capacity(2 * self.spec.thresholds.len());
        for (j, &t) in self.spec.thresholds.iter().enumerate() {
            let sigma = match self.spec.quantity {
                Quantity::Depth => {
                    out.push((j, Piece::Depth { theta: (frame.normal_depth(t) / h).max(floor) }));
                    continue;
                }
                Quantity::Speed => t * t / v2,
                Quantity::Pressure => t / (units.density * v2),
            };
            for up in [false, true] {
                out.push((j, Piece::Speed { sigma, floor, up }));
            }
        }
        out
    }
}

/// A stretch's nodes `(t, value)`.
type Nodes = Vec<(f64, f64)>;

/// The union over the run of `piece` along row `y`, as intervals of `x` into `out`, from the
/// piece's margin `m` at each of the run's `samples`.
fn piece_union(
    scan: &Scan,
    piece: &Piece,
    y: f64,
    m: &[f64],
    ends: &dyn Fn(usize) -> (f64, f64),
    (lefts, rights): (&mut Nodes, &mut Nodes),
    out: &mut Vec<(f64, f64)>,
) {
    let t = scan.times();
    let n = t.len();
    let eps_xy = scan.eps_xy();
    let tl = scan.timeline();
    let at = |tt: f64| {
        let p = Sample::of(&tl.snapshot(tt), eps_xy);
        let mm = piece.margin(&p, y);
        if mm > 0.0 {
            let (lo, hi) = piece.ends(&p, y);
            (mm, lo, hi)
        } else {
            (mm, 0.0, 0.0)
        }
    };
    // The time in (bare, covered) where the margin rises through 0 (derivative-free, the
    // Illinois variant of regula falsi, to 1e-13 of the run's time).
    let margin_root = |bare: f64, covered: f64| -> f64 {
        let tol = 1e-13 * (1.0 + t[n - 1].abs());
        let (mut a, mut fa, mut b, mut fb) = (bare, at(bare).0, covered, at(covered).0);
        let mut side = 0;
        for _ in 0..100 {
            if (b - a).abs() <= tol {
                break;
            }
            let c = if fb != fa { b - fb * (b - a) / (fb - fa) } else { 0.5 * (a + b) };
            let c = if c.is_finite() && (c - a) * (c - b) < 0.0 { c } else { 0.5 * (a + b) };
            let fc = at(c).0;
            if fc > 0.0 {
                (b, fb) = (c, fc);
                if side == 1 {
                    fa *= 0.5;
                }
                side = 1;
            } else {
                (a, fa) = (c, fc);
                if side == -1 {
                    fb *= 0.5;
                }
                side = -1;
            }
        }
        b
    };
    // The least of `f` (a piece's left end, or minus its right end) over [a, b], where the piece
    // exists, found from a sample's value `v0`.
    let least = |f: &dyn Fn(f64) -> f64, a: f64, b: f64, v0: f64| -> f64 {
        if !(b > a) {
            return v0;
        }
        let (_, v) = maximize(|tt| -f(tt), a, b);
        v0.min(-v)
    };
    let left = |tt: f64| {
        let (mm, lo, _) = at(tt);
        if mm > 0.0 { lo } else { f64::INFINITY }
    };
    let right = |tt: f64| {
        let (mm, _, hi) = at(tt);
        if mm > 0.0 { -hi } else { f64::INFINITY }
    };
    // The least of `f` (a piece's left end, or minus its right end) over a stretch, from its
    // nodes in time order (the stretch's own ends where they lie between samples, then its
    // samples; `(t, value)` each): every node that is a local minimum within the change to its
    // neighbours of the least node is refined between its neighbours. An end node is refined
    // only at the run's start, where a start from rest makes every rate 0 (a stretch's end
    // between samples is where the piece is a point: a dip beyond it would take two extrema
    // in one gap between samples).
    let extreme = |nodes: &[(f64, f64)], f: &dyn Fn(f64) -> f64| -> f64 {
        let best = nodes.iter().map(|n| n.1).fold(f64::INFINITY, f64::min);
        let mut out = best;
        let last = nodes.len() - 1;
        for (i, &(ti, vi)) in nodes.iter().enumerate() {
            let (prev, next) = ((i > 0).then(|| nodes[i - 1]), (i < last).then(|| nodes[i + 1]));
            if prev.is_some_and(|p| p.1 < vi) || next.is_some_and(|q| q.1 < vi) {
                continue;
            }
            let spread = prev.map_or(0.0, |p| (p.1 - vi).abs()).max(next.map_or(0.0, |q| (q.1 - vi).abs()));
            if vi - spread > best {
                continue;
            }
            match (prev, next) {
                (Some(p), Some(q)) => out = out.min(least(f, p.0, q.0, vi)),
                (None, Some(q)) if ti == t[0] => out = out.min(least(f, ti, q.0, vi)),
                _ => {}
            }
        }
        out
    };
    // Most rows of a piece have no sample that exists or could exist between samples (by the
    // rule of the touches below): one pass over the margins tells.
    let lift = |k: usize| {
        let before = if k > 0 { (m[k] - m[k - 1]).abs() } else { 0.0 };
        let after = if k + 1 < n { (m[k + 1] - m[k]).abs() } else { 0.0 };
        m[k] + before.max(after)
    };
    let top = m.iter().fold(f64::NEG_INFINITY, |a, &b| if b > a { b } else { a });
    let step = m.windows(2).fold(0.0f64, |a, w| {
        let d = (w[1] - w[0]).abs();
        if d > a { d } else { a }
    });
    if !(top + step > 0.0) || !(0..n).any(|k| lift(k) > 0.0) {
        return;
    }
    let mut k = 0;
    while k < n {
        if m[k] > 0.0 {
            let k1 = k;
            while k + 1 < n && m[k + 1] > 0.0 {
                k += 1;
            }
            let k2 = k;
            // The stretch's ends where they lie between samples, located, with the piece there.
            let te = (k1 > 0).then(|| margin_root(t[k1 - 1], t[k1]));
            let tv = (k2 + 1 < n).then(|| margin_root(t[k2 + 1], t[k2]));
            let node = |tt: f64| at(tt).0.gt(&0.0).then(|| (tt, at(tt)));
            let (first, last) = (te.and_then(node), tv.and_then(node));
            lefts.clear();
            rights.clear();
            if let Some((tt, (_, lo, hi))) = first {
                lefts.push((tt, lo));
                rights.push((tt, -hi));
            }
            for (i, &ti) in t.iter().enumerate().take(k2 + 1).skip(k1) {
                let (lo, hi) = ends(i);
                lefts.push((ti, lo));
                rights.push((ti, -hi));
            }
            if let Some((tt, (_, lo, hi))) = last {
                lefts.push((tt, lo));
                rights.push((tt, -hi));
            }
            out.push((extreme(lefts, &left), -extreme(rights, &right)));
        } else if n > 1 {
            // A sample maximum of the margin that its neighbours' change could lift above 0: the
            // piece may exist briefly between the samples.
            let top = (k == 0 || m[k] >= m[k - 1]) && (k + 1 == n || m[k] >= m[k + 1]);
            if top && lift(k) > 0.0 {
                let (a, b) = (t[k.saturating_sub(1)], t[(k + 1).min(n - 1)]);
                let (tm, mm) = maximize(|tt| at(tt).0, a, b);
                if mm > 0.0 {
                    let (te, tv) = (margin_root(a, tm), margin_root(b, tm));
                    let (_, lm, rm) = at(tm);
                    out.push((least(&left, te, tv, lm), -least(&right, te, tv, -rm)));
                }
            }
        }
        k += 1;
    }
}

/// The extent of a member's footprint over the run in `frame` [m], padded as
/// [`crate::field::map::footprint_extent`] pads it: what an automatic extent of an ensemble is the union
/// of.
pub fn member_extent(scan: &Scan, units: &Units, frame: &Frame) -> Extent {
    crate::field::map::footprint_extent(scan, units, frame)
}

/// The union of two extents.
pub fn union(a: &Extent, b: &Extent) -> Extent {
    Extent { xmin: a.xmin.min(b.xmin), xmax: a.xmax.max(b.xmax), ymin: a.ymin.min(b.ymin), ymax: a.ymax.max(b.ymax) }
}

/// A member's run, as the scenario's builder gives it.
pub type Member = crate::scenario::Plan;

/// How an ensemble's members run: on how many threads, each within how many steps (its own
/// `max_steps`) and how long, stopped by `cancel`, counting into `done`.
#[derive(Debug, Clone, Copy)]
pub struct Drive<'a> {
    pub threads: usize,
    /// Wall-clock seconds one member may take.
    pub time_limit: Option<std::time::Duration>,
    pub cancel: Option<&'a std::sync::atomic::AtomicBool>,
    /// Members finished so far (for progress).
    pub done: Option<&'a std::sync::atomic::AtomicUsize>,
}

/// What an ensemble gave: each thread's result, and the members that failed (index, why).
pub struct Driven<S> {
    pub parts: Vec<S>,
    pub failed: Vec<(usize, String)>,
    /// Whether `cancel` stopped it before every member had run.
    pub cancelled: bool,
}

/// Runs members `0..n` on `drive.threads` threads: each thread takes the next members in turn
/// (so the load balances), builds member `i` by `member(i)`, records its run and hands the
/// scanned run to `each` with the thread's state (made by `init`). A member that cannot be
/// built, fails or cannot be scanned is listed in `failed` and counts nowhere. The result does
/// not depend on the order the members ran in as long as `each` only adds up.
pub fn drive<S: Send>(
    n: usize,
    drive: Drive,
    init: impl Fn() -> S + Sync,
    member: impl Fn(usize) -> Result<Member, String> + Sync,
    each: impl Fn(&mut S, &Member, &Scan) + Sync,
) -> Driven<S> {
    use crate::simulation::Budget;
    use std::sync::atomic::{AtomicUsize, Ordering};
    let next = AtomicUsize::new(0);
    let failed = std::sync::Mutex::new(Vec::new());
    let cancelled = |d: &Drive| d.cancel.is_some_and(|c| c.load(Ordering::Relaxed));
    let threads = drive.threads.clamp(1, n.max(1));
    // Members a thread takes at once: few enough to balance, enough to make the counter cheap.
    let chunk = (n / (threads * 16)).clamp(1, 64);
    let parts = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..threads)
            .map(|_| {
                scope.spawn(|| {
                    let mut state = init();
                    loop {
                        let start = next.fetch_add(chunk, Ordering::Relaxed);
                        if start >= n || cancelled(&drive) {
                            break;
                        }
                        for i in start..(start + chunk).min(n) {
                            if cancelled(&drive) {
                                break;
                            }
                            let run = member(i).and_then(|run| {
                                let field = crate::scenario::FieldSetup::default();
                                let follow = crate::runner::Follow::Pile;
                                let mut sim = crate::runner::start(&run, &field, follow, run.t_end, &mut |_| {})
                                    .map_err(|e| e.to_string())?
                                    .sim;
                                let budget = Budget {
                                    max_steps: run.options.max_steps,
                                    deadline: drive.time_limit.map(|d| std::time::Instant::now() + d),
                                    cancel: drive.cancel,
                                };
                                let tl = Timeline::record(&mut sim, run.t_end, &budget).map_err(|e| e.to_string())?;
                                Ok((run, tl))
                            });
                            let result = run.and_then(|(run, tl)| {
                                let eps_xy = run.params.eps_xy;
                                let scan = Scan::new(&tl, eps_xy).map_err(|e| e.to_string())?;
                                each(&mut state, &run, &scan);
                                Ok(())
                            });
                            if let Err(e) = result
                                && !cancelled(&drive)
                            {
                                failed.lock().unwrap_or_else(|p| p.into_inner()).push((i, e));
                            }
                            if let Some(d) = drive.done {
                                d.fetch_add(1, Ordering::Relaxed);
                            }
                        }
                    }
                    state
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap_or_else(|p| std::panic::resume_unwind(p))).collect()
    });
    let mut failed = failed.into_inner().unwrap_or_else(|p| p.into_inner());
    failed.sort_by_key(|f| f.0);
    Driven { parts, failed, cancelled: cancelled(&drive) }
}

/// The exceedance counts of members `0..n` (see [`drive`]).
pub fn exceedance(
    spec: &Spec,
    n: usize,
    d: Drive,
    member: impl Fn(usize) -> Result<Member, String> + Sync,
) -> Result<(Counts, Driven<()>), FieldError> {
    let empty = Counts::new(spec.clone())?;
    let driven = drive(
        n,
        d,
        || (empty.clone(), RowWork::default()),
        member,
        |(counts, work), run, scan| counts.add(scan, &run.params, run.density, work),
    );
    let mut total = empty;
    for (part, _) in &driven.parts {
        total.merge(part);
    }
    Ok((total, Driven { parts: Vec::new(), failed: driven.failed, cancelled: driven.cancelled }))
}

/// The extent every member's footprint covers over its run, in the frame of `spec` (its grid
/// unused), for an automatic raster extent; None when no member ran.
pub fn ensemble_extent(
    spec: &Spec,
    n: usize,
    d: Drive,
    member: impl Fn(usize) -> Result<Member, String> + Sync,
) -> (Option<Extent>, Driven<()>) {
    let driven = drive(
        n,
        d,
        || None::<Extent>,
        member,
        |ext, run, scan| {
            let units = Units::new(run.params.scales, run.density);
            let e = member_extent(scan, &units, &spec.frame(run.params.tunables.zeta));
            *ext = Some(ext.map_or(e, |a| union(&a, &e)));
        },
    );
    let ext = driven.parts.iter().flatten().copied().reduce(|a, b| union(&a, &b));
    (ext, Driven { parts: Vec::new(), failed: driven.failed, cancelled: driven.cancelled })
}
