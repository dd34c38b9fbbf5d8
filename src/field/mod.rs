//! The flow field of docs/model.md §10: depth and velocity at any point of the plane from the six
//! numbers, and what a hazard study derives from it (probes, sections, rasters, peak maps).
//!
//! Coordinates on the plane: `x` down-slope from the release centre (unit `L_x`), `y` across
//! (unit `L_y`), both measured on the inclined plane. With `ν = (x − x_c)/g`, `μ = y/f`, inside
//! the footprint (`ν² + μ² < 1`) the depth is `h = (1 − ν² − μ²)/(g f)`, the velocity
//! `u = u_c + g' ν`, `v = f' μ`. Outside the footprint (and on its margin) there is no material:
//! the depth is 0 and the velocity is reported as 0, so that speed and pressure are 0 where
//! nothing flows.
//!
//! Every face (the CLI, the FMU, the node, Python) evaluates the field through [`Snapshot`], and
//! the time-dependent quantities through [`history`], [`section`] and [`map`]. Nothing here knows a
//! file format.

pub mod compare;
pub mod history;
pub mod map;
pub mod section;
pub mod stations;

use crate::model::{F, FD, G, GD, Scales, State, UC, XC};
use std::fmt;

/// The flow at one point: depth `h` (normal to the bed) and velocity `u` (down-slope), `v`
/// (across), dimensionless (units `H`, `sqrt(g L_x)`, `L_y/T`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Flow {
    pub h: f64,
    pub u: f64,
    pub v: f64,
}

/// The field at one time: the state with its reciprocals taken once, so that a point costs a
/// handful of multiplications.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Snapshot {
    // The crate's ensemble maps (`crate::hazard`) read the numbers directly in their inner loops.
    pub(crate) xc: f64,
    pub(crate) inv_g: f64,
    pub(crate) inv_f: f64,
    /// Centre depth `H0 = 1/(g f)` (the volume is π/2).
    pub(crate) h0: f64,
    pub(crate) uc: f64,
    pub(crate) gd: f64,
    pub(crate) fd: f64,
}

impl Snapshot {
    /// The field of state `y = [x_c, u_c, g, g', f, f']`.
    #[inline]
    pub fn new(y: &State) -> Self {
        let (inv_g, inv_f) = (1.0 / y[G], 1.0 / y[F]);
        Snapshot { xc: y[XC], inv_g, inv_f, h0: inv_g * inv_f, uc: y[UC], gd: y[GD], fd: y[FD] }
    }

    /// `1 − ν² − μ²`: positive inside the footprint, 0 on its margin, negative outside. Smooth in
    /// `x`, `y` and the state, so it is what arrival and exit times are roots of. A point is
    /// covered exactly when this value, computed as here, is positive: the field's values, the
    /// point histories' scan and the stations decide by it alone.
    #[inline(always)]
    pub fn coverage(&self, x: f64, y: f64) -> f64 {
        let nu = (x - self.xc) * self.inv_g;
        let mu = y * self.inv_f;
        1.0 - nu * nu - mu * mu
    }

    /// The flow at `(x, y)`: inside the footprint (`ν² + μ² < 1`) docs/model.md §10's paraboloid and
    /// linear velocity, elsewhere no material (all zero).
    #[inline(always)]
    pub fn at(&self, x: f64, y: f64) -> Flow {
        let s = self.coverage(x, y);
        if s > 0.0 {
            let (u, v) = self.velocity_extended(x, y);
            Flow { h: self.h0 * s, u, v }
        } else {
            Flow::default()
        }
    }

    /// The flow at many points `(x[i], y[i])` into `h`, `u`, `v` (the same rule as [`Snapshot::at`],
    /// written branch-free so that it vectorises).
    ///
    /// # Panics
    /// When the five slices differ in length.
    pub fn eval_many(&self, x: &[f64], y: &[f64], h: &mut [f64], u: &mut [f64], v: &mut [f64]) {
        let n = x.len();
        assert!(
            y.len() == n && h.len() == n && u.len() == n && v.len() == n,
            "eval_many: x, y, h, u, v must have one length"
        );
        for i in 0..n {
            let s = self.coverage(x[i], y[i]);
            let (ui, vi) = self.velocity_extended(x[i], y[i]);
            let inside = s > 0.0;
            h[i] = if inside { self.h0 * s } else { 0.0 };
            u[i] = if inside { ui } else { 0.0 };
            v[i] = if inside { vi } else { 0.0 };
        }
    }

    /// The extended depth `(1 − ν² − μ²)/(g f)`: the depth inside the footprint, continued
    /// smoothly (negative) outside. Its maximum over time, when positive, is the peak depth.
    #[inline(always)]
    pub fn depth_extended(&self, x: f64, y: f64) -> f64 {
        self.h0 * self.coverage(x, y)
    }

    /// The velocity `(u_c + g' ν, f' μ)` continued from inside the footprint to any point.
    #[inline(always)]
    pub fn velocity_extended(&self, x: f64, y: f64) -> (f64, f64) {
        let nu = (x - self.xc) * self.inv_g;
        let mu = y * self.inv_f;
        (self.uc + self.gd * nu, self.fd * mu)
    }

    /// The squared speed `u² + (ε_xy v)²` of the velocity continued from inside the footprint
    /// (unit `g L_x`); `eps_xy` turns the cross-slope rate into the down-slope velocity unit.
    #[inline(always)]
    pub fn speed_sq_extended(&self, x: f64, y: f64, eps_xy: f64) -> f64 {
        let (u, v) = self.velocity_extended(x, y);
        u * u + (eps_xy * v) * (eps_xy * v)
    }

    /// The rate of [`Snapshot::coverage`] at `(x, y)`: `2ν(u_c + g'ν)/g + 2μ² f'/f` (the state
    /// carries its own rates).
    #[inline(always)]
    pub fn coverage_rate(&self, x: f64, y: f64) -> f64 {
        let nu = (x - self.xc) * self.inv_g;
        let mu = y * self.inv_f;
        2.0 * nu * (self.uc + self.gd * nu) * self.inv_g + 2.0 * mu * mu * self.fd * self.inv_f
    }

    /// The rate `g' f + g f'` of `g f` (the footprint's area over π): the rate of
    /// `min_depth · g f`, which the coverage must exceed where a minimum depth is asked for.
    #[inline(always)]
    pub fn area_rate(&self) -> f64 {
        self.gd * self.f() + self.g() * self.fd
    }

    /// A bound on `|d(coverage)/dt|` near the margin (`|ν|, |μ| ≤ 1.1`).
    pub fn margin_rate_bound(&self) -> f64 {
        2.2 * ((self.uc.abs() + 1.1 * self.gd.abs()) * self.inv_g + 1.1 * self.fd.abs() * self.inv_f)
    }

    /// Centre position `x_c`.
    pub fn xc(&self) -> f64 {
        self.xc
    }
    /// Down-slope semi-axis `g`.
    pub fn g(&self) -> f64 {
        1.0 / self.inv_g
    }
    /// Cross-slope semi-axis `f`.
    pub fn f(&self) -> f64 {
        1.0 / self.inv_f
    }
    /// Centre depth `1/(g f)`.
    pub fn h0(&self) -> f64 {
        self.h0
    }
}

/// The physical units of the field: lengths `L_x`, `L_y`, depth `H`, velocities `sqrt(g L_x)`
/// down-slope and `L_y/T = ε_xy sqrt(g L_x)` across (docs/model.md §10, from (2.12)), and the flow
/// density `ρ` for the dynamic pressure `ρ (u² + v²)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Units {
    scales: Scales,
    /// Flow density ρ [kg/m³].
    pub density: f64,
    /// `ε_xy` and the scales' `sqrt(g L_x)`, `L_y/T` and `T`, each taken once.
    eps_xy: f64,
    velocity_x: f64,
    velocity_y: f64,
    time: f64,
}

impl Units {
    pub fn new(scales: Scales, density: f64) -> Self {
        let eps_xy = scales.length_y / scales.length_x;
        let (velocity_x, velocity_y, time) = (scales.velocity_x(), scales.velocity_y(), scales.time());
        Units { scales, density, eps_xy, velocity_x, velocity_y, time }
    }
    /// `ε_xy = L_y/L_x`.
    pub fn eps_xy(&self) -> f64 {
        self.eps_xy
    }
    /// Down-slope position [m] of dimensionless `x`.
    pub fn x_m(&self, x: f64) -> f64 {
        x * self.scales.length_x
    }
    /// Cross-slope position [m] of dimensionless `y`.
    pub fn y_m(&self, y: f64) -> f64 {
        y * self.scales.length_y
    }
    /// Dimensionless `x` of a down-slope position [m].
    pub fn x_of_m(&self, x_m: f64) -> f64 {
        x_m / self.scales.length_x
    }
    /// Dimensionless `y` of a cross-slope position [m].
    pub fn y_of_m(&self, y_m: f64) -> f64 {
        y_m / self.scales.length_y
    }
    /// Depth [m].
    pub fn depth_m(&self, h: f64) -> f64 {
        h * self.scales.height
    }
    /// Down-slope velocity [m/s].
    pub fn u_m_per_s(&self, u: f64) -> f64 {
        u * self.velocity_x
    }
    /// Cross-slope velocity [m/s].
    pub fn v_m_per_s(&self, v: f64) -> f64 {
        v * self.velocity_y
    }
    /// Speed [m/s] from the dimensionless squared speed `u² + (ε_xy v)²`.
    pub fn speed_m_per_s(&self, speed_sq: f64) -> f64 {
        speed_sq.sqrt() * self.velocity_x
    }
    /// Dynamic pressure `ρ |u|²` [Pa] from the dimensionless squared speed.
    pub fn pressure_pa(&self, speed_sq: f64) -> f64 {
        self.density * speed_sq * self.velocity_x.powi(2)
    }
    /// Time [s] of dimensionless `t`.
    pub fn time_s(&self, t: f64) -> f64 {
        t * self.time
    }
    /// Flux through a section [m³/s] from the dimensionless flux (unit `H L_y sqrt(g L_x)`).
    pub fn flux_m3_per_s(&self, q: f64) -> f64 {
        q * self.scales.height * self.scales.length_y * self.velocity_x
    }
    /// Volume [m³] from the dimensionless volume (unit `H L_x L_y`).
    pub fn volume_m3(&self, v: f64) -> f64 {
        v * self.scales.height * self.scales.length_x * self.scales.length_y
    }
}

/// Why a field product could not be made.
#[derive(Debug, Clone, PartialEq)]
pub enum FieldError {
    /// The run moves so far (relative to the pile's size) that resolving it needs more samples
    /// than [`history::MAX_SAMPLES`].
    TooLong { samples: f64 },
    /// A raster of more than [`map::MAX_CELLS`] cells.
    TooManyCells { ncols: f64, nrows: f64, cell_that_fits: f64 },
    /// A point, a cell size or an extent that is not finite or not in order.
    Bad(String),
    /// More probes or sections than the slots a stepping run follows
    /// ([`stations::PROBES`], [`stations::SECTIONS`]).
    TooManyStations { what: &'static str, given: usize, slots: usize },
}

impl fmt::Display for FieldError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use crate::model::table::short;
        match self {
            FieldError::TooLong { samples } => write!(
                f,
                "the run travels too far for located peaks and arrival times: resolving it needs {} samples, \
                 more than {} (shorten t_end)",
                short(*samples),
                short(history::MAX_SAMPLES as f64)
            ),
            FieldError::TooManyCells { ncols, nrows, cell_that_fits } => write!(
                f,
                "the raster would have {} x {} = {} cells, more than {}: choose a cell size of at least {} m",
                short(*ncols),
                short(*nrows),
                short(ncols * nrows),
                map::MAX_CELLS,
                short(*cell_that_fits)
            ),
            FieldError::Bad(m) => f.write_str(m),
            FieldError::TooManyStations { what, given, slots } => write!(
                f,
                "{given} {what}s given, but a stepping run (the FMU, the node) follows at most {slots}: keep at most \
                 {slots} (the CLI's `probe` takes any number)"
            ),
        }
    }
}

impl std::error::Error for FieldError {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_margin_has_no_material_and_the_centre_has_the_centre_depth() {
        let y = State::from_column_slice(&[0.5, 0.3, 2.0, 0.1, 1.5, 0.05]);
        let s = Snapshot::new(&y);
        assert_eq!(s.at(2.5, 0.0), Flow::default(), "the front margin x_c + g");
        assert_eq!(s.at(0.5, 1.5), Flow::default(), "the lateral margin f");
        assert_eq!(s.at(9.0, 9.0), Flow::default());
        let c = s.at(0.5, 0.0);
        assert_eq!(c, Flow { h: 1.0 / 3.0, u: 0.3, v: 0.0 });
        let (x, yy) = ([0.5, 2.4, -1.0, 2.5], [0.0, 0.1, 0.3, 0.0]);
        let (mut h, mut u, mut v) = ([0.0; 4], [0.0; 4], [0.0; 4]);
        s.eval_many(&x, &yy, &mut h, &mut u, &mut v);
        for i in 0..4 {
            assert_eq!(Flow { h: h[i], u: u[i], v: v[i] }, s.at(x[i], yy[i]), "point {i}");
        }
    }
}
