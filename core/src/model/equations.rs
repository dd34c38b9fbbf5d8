//! The equations of the similarity solution, all in one place (docs/model.md §2–§5):
//! earth-pressure coefficients, the coefficients A..D, the right-hand side (4.14) with the
//! `-ΔC/2` term and its analytic Jacobian (the early-time series is in [`super::series`], the
//! switching rules in [`super::switching`]).

use super::params::Parameters;
use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// The state `[x_c, u_c, g, g', f, f']` (dimensionless).
pub type State = SVector<f64, 6>;
/// A 6×6 Jacobian.
pub type Jacobian = SMatrix<f64, 6, 6>;

/// Indices into [`State`].
pub const XC: usize = 0;
pub const UC: usize = 1;
pub const G: usize = 2;
pub const GD: usize = 3;
pub const F: usize = 4;
pub const FD: usize = 5;

/// The components positive by definition: the semi-axes g and f.
pub const POSITIVE: [bool; 6] = [false, false, true, false, true, false];

/// Whether both semi-axes are positive: the invariant of every state of a run.
#[inline]
pub fn semi_axes_positive(y: &State) -> bool {
    y[G] > 0.0 && y[F] > 0.0
}

/// Dimensionless volume V = π/2 (H0(0) = g = f = 1).
pub const VOLUME: f64 = PI / 2.0;

/// How one axis of the pile deforms.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Axis {
    /// Rate > 0 (or starting at 0 with a positive acceleration): active earth pressure.
    Extend,
    /// Rate < 0: passive earth pressure.
    Contract,
    /// Rate held at 0: no earth pressure between active and passive makes the pile yield.
    Stick,
}

impl Axis {
    pub fn name(self) -> &'static str {
        match self {
            Axis::Extend => "extend",
            Axis::Contract => "contract",
            Axis::Stick => "stick",
        }
    }
    pub(super) fn passive(self) -> bool {
        self == Axis::Contract
    }
}

/// Earth-pressure coefficients (2.14), (2.15) with `k_y` built from the selected `k_x`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EarthPressure {
    pub kx_act: f64,
    pub kx_pass: f64,
    /// `ky[x_passive][y_passive]`.
    pub ky: [[f64; 2]; 2],
}

impl EarthPressure {
    /// With δ the mean bed friction angle and φ the internal one (δ ≤ φ, checked by validation).
    pub fn new(phi: f64, delta: f64) -> Self {
        let c2 = phi.cos().powi(2);
        let t2 = delta.tan().powi(2);
        let r = (1.0 - (1.0 + t2) * c2).max(0.0).sqrt();
        let kx_act = 2.0 / c2 * (1.0 - r) - 1.0;
        let kx_pass = 2.0 / c2 * (1.0 + r) - 1.0;
        let ky_of = |kx: f64, sign: f64| 0.5 * (kx + 1.0 + sign * ((kx - 1.0).powi(2) + 4.0 * t2).sqrt());
        EarthPressure {
            kx_act,
            kx_pass,
            ky: [[ky_of(kx_act, -1.0), ky_of(kx_act, 1.0)], [ky_of(kx_pass, -1.0), ky_of(kx_pass, 1.0)]],
        }
    }

    pub fn kx(&self, x: Axis) -> f64 {
        if x.passive() { self.kx_pass } else { self.kx_act }
    }

    pub fn ky(&self, x: Axis, y: Axis) -> f64 {
        self.ky[x.passive() as usize][y.passive() as usize]
    }
}

/// The coefficients of (4.14) for one set of parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Coefficients {
    /// A = sin ζ.
    pub a: f64,
    /// C = cos ζ tan δ̄.
    pub c: f64,
    /// ΔC = cos ζ (tan δ_front − tan δ_rear).
    pub dc: f64,
    /// ε_x cos ζ.
    pub b_scale: f64,
    /// (ε_y/ε_xy) cos ζ.
    pub d_scale: f64,
    /// π/(Ξ V); 0 without drag.
    pub drag: f64,
    pub earth: EarthPressure,
    /// 4BV/π for [active, passive] k_x (precomputed for the right-hand side).
    pub(super) pressure_x: [f64; 2],
    /// 4DV/π for `[x passive][y passive]`.
    pub(super) pressure_y: [[f64; 2]; 2],
}

impl Coefficients {
    pub fn new(p: &Parameters) -> Self {
        let t = &p.tunables;
        let (s, cz) = t.zeta.sin_cos();
        let drag = if t.xi.is_infinite() { 0.0 } else { PI / (t.xi * VOLUME) };
        let earth = EarthPressure::new(p.phi, t.delta_mean());
        let (b_scale, d_scale) = (p.eps_x * cz, p.eps_y() / p.eps_xy * cz);
        let k = 4.0 * VOLUME / PI;
        Coefficients {
            a: s,
            c: cz * 0.5 * (t.delta_front.tan() + t.delta_rear.tan()),
            dc: cz * (t.delta_front.tan() - t.delta_rear.tan()),
            b_scale,
            d_scale,
            drag,
            earth,
            pressure_x: [k * b_scale * earth.kx_act, k * b_scale * earth.kx_pass],
            pressure_y: [
                [k * d_scale * earth.ky[0][0], k * d_scale * earth.ky[0][1]],
                [k * d_scale * earth.ky[1][0], k * d_scale * earth.ky[1][1]],
            ],
        }
    }

    /// B for the given x-mode.
    pub fn b(&self, x: Axis) -> f64 {
        self.b_scale * self.earth.kx(x)
    }

    /// D for the given modes.
    pub fn d(&self, x: Axis, y: Axis) -> f64 {
        self.d_scale * self.earth.ky(x, y)
    }

    /// The centre's acceleration A − C without drag: > 0 means a pile at rest starts to move.
    pub fn u1(&self) -> f64 {
        self.a - self.c
    }

    /// How fast the Voellmy drag relaxes the centre's speed: 2κu, the drag's part of
    /// [`stiffness`], with κ = drag f g at the release shape (f = g = 1) and u the larger of the
    /// release speed `u0` and the terminal speed of a rigid pile √((A − C)/κ) (when A > C);
    /// 0 without drag. Per unit of dimensionless time.
    pub fn drag_rate(&self, u0: f64) -> f64 {
        if self.drag > 0.0 {
            let terminal = (self.u1().max(0.0) / self.drag).sqrt();
            2.0 * self.drag * u0.max(terminal)
        } else {
            0.0
        }
    }

    /// Earth-pressure acceleration of g: 4BV/(π g² f) − ΔC/2 (g'' at g' = 0).
    pub fn gdd_at_rest(&self, x: Axis, g: f64, f: f64) -> f64 {
        self.pressure_x[x.passive() as usize] / (g * g * f) - 0.5 * self.dc
    }

    /// Earth-pressure acceleration of f: 4DV/(π g f²) (f'' at f' = 0).
    pub fn fdd_at_rest(&self, x: Axis, y: Axis, g: f64, f: f64) -> f64 {
        self.pressure_y[x.passive() as usize][y.passive() as usize] / (g * f * f)
    }
}

/// The discrete state that selects the right-hand side while the pile moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Deformation {
    pub x: Axis,
    pub y: Axis,
}

/// The right-hand side (4.14) in the given deformation mode while the pile moves down-slope
/// (u_c > 0; a stuck axis has zero rate and acceleration).
#[inline]
pub fn rhs(c: &Coefficients, m: Deformation, y: &State) -> State {
    let (u, g, gd, f, fd) = (y[UC], y[G], y[GD], y[F], y[FD]);
    let au = u.abs();
    let kappa = c.drag * f * g;
    // While the pile moves, u_c > 0 and sgn(u_c) = 1. The friction keeps that direction in the
    // integrator's stages too: flipping it where a stage overshoots below 0 would hold u_c
    // near 0 (a sliding mode) and hide the stop's sign change from the event location.
    let ud = c.a - c.c - kappa * u * au;
    let gdd = match m.x {
        Axis::Stick => 0.0,
        x => c.gdd_at_rest(x, g, f) - 2.0 * kappa * au * gd,
    };
    let fdd = match m.y {
        Axis::Stick => 0.0,
        ym => c.fdd_at_rest(m.x, ym, g, f) - (c.c / au + kappa * au) * fd,
    };
    State::new(u, ud, gd, gdd, fd, fdd)
}

/// The largest rate of (4.14) at `y`, the |λ| that bounds an explicit method's stable step, from
/// the system's structure: the damping of f' (C/|u_c| + κ|u_c|, unbounded as u_c → 0), of u_c
/// and g' (2κ|u_c|), and the earth-pressure oscillations of g and f, whose frequencies are
/// sqrt(2·4BV/(π g³ f)) and sqrt(2·4DV/(π g f³)) (the linearised restoring terms). A stuck axis
/// contributes nothing.
pub fn stiffness(c: &Coefficients, m: Deformation, y: &State) -> f64 {
    let (au, g, f) = (y[UC].abs(), y[G], y[F]);
    let kappa = c.drag * f * g;
    let mut rho = 2.0 * kappa * au;
    if m.x != Axis::Stick {
        rho = rho.max((2.0 * (c.gdd_at_rest(m.x, g, f) + 0.5 * c.dc).abs() / g).sqrt());
    }
    if m.y != Axis::Stick {
        rho = rho.max(c.c / au + kappa * au).max((2.0 * c.fdd_at_rest(m.x, m.y, g, f).abs() / f).sqrt());
    }
    rho
}

/// The analytic Jacobian of [`rhs`].
pub fn jacobian(c: &Coefficients, m: Deformation, y: &State) -> Jacobian {
    let (u, g, gd, f, fd) = (y[UC], y[G], y[GD], y[F], y[FD]);
    let au = u.abs();
    let su = sgn(u);
    let kappa = c.drag * f * g;
    let (kg, kf) = (c.drag * f, c.drag * g);
    let mut j = Jacobian::zeros();
    j[(XC, UC)] = 1.0;
    j[(UC, UC)] = -2.0 * kappa * au;
    j[(UC, G)] = -kg * u * au;
    j[(UC, F)] = -kf * u * au;
    j[(G, GD)] = 1.0;
    if m.x != Axis::Stick {
        let gg = c.gdd_at_rest(m.x, g, f) + 0.5 * c.dc; // 4BV/(π g² f)
        j[(GD, UC)] = -2.0 * kappa * su * gd;
        j[(GD, G)] = -2.0 * gg / g - 2.0 * kg * au * gd;
        j[(GD, GD)] = -2.0 * kappa * au;
        j[(GD, F)] = -gg / f - 2.0 * kf * au * gd;
    }
    j[(F, FD)] = 1.0;
    if m.y != Axis::Stick {
        let ff = c.fdd_at_rest(m.x, m.y, g, f);
        j[(FD, UC)] = (c.c * su / (u * u) - kappa * su) * fd;
        j[(FD, G)] = -ff / g - kg * au * fd;
        j[(FD, F)] = -2.0 * ff / f - kf * au * fd;
        j[(FD, FD)] = -(c.c / au + kappa * au);
    }
    j
}

#[inline]
fn sgn(u: f64) -> f64 {
    if u > 0.0 {
        1.0
    } else if u < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// Closed form of the rigid centre u' = a − k u|u| (a = A − C, k ≥ 0) from (x0, u0 ≥ 0) over a
/// time τ ≥ 0, valid while u stays > 0; returns (x, u). Used for Ξ = ∞ and for the rigid pile.
pub fn centre_closed_form(a: f64, k: f64, x0: f64, u0: f64, tau: f64) -> (f64, f64) {
    if k == 0.0 {
        return (x0 + u0 * tau + 0.5 * a * tau * tau, u0 + a * tau);
    }
    if a == 0.0 {
        let d = 1.0 + k * u0 * tau;
        return (x0 + d.ln() / k, u0 / d);
    }
    if a > 0.0 {
        let s = (a / k).sqrt();
        let r = (a * k).sqrt();
        if u0 == s {
            return (x0 + s * tau, s);
        }
        if u0 < s {
            // u = s tanh(rτ + c), x = ln(cosh(rτ+c)/cosh c)/k
            let c0 = (u0 / s).atanh();
            let z = r * tau + c0;
            let lnratio = (z - c0) + ((1.0 + (-2.0 * z).exp()) / (1.0 + (-2.0 * c0).exp())).ln();
            (x0 + lnratio / k, s * z.tanh())
        } else {
            // u = s coth(rτ + c), x = ln(sinh(rτ+c)/sinh c)/k
            let c0 = (s / u0).atanh();
            let z = r * tau + c0;
            let lnratio = (z - c0) + ((-(-2.0 * z).exp()).ln_1p() - (-(-2.0 * c0).exp()).ln_1p());
            (x0 + lnratio / k, s / z.tanh())
        }
    } else {
        // u = s tan(c − rτ), x = ln(cos(c − rτ)/cos c)/k, valid until rτ = c
        let s = (-a / k).sqrt();
        let r = (-a * k).sqrt();
        let c0 = (u0 / s).atan();
        let z = c0 - r * tau;
        (x0 + (z.cos() / c0.cos()).ln() / k, s * z.tan())
    }
}

/// The time at which the rigid centre of [`centre_closed_form`] comes to rest (∞ if never).
pub fn centre_stop_time(a: f64, k: f64, u0: f64) -> f64 {
    if a >= 0.0 || u0 <= 0.0 {
        return if u0 <= 0.0 && a <= 0.0 { 0.0 } else { f64::INFINITY };
    }
    if k == 0.0 {
        u0 / (-a)
    } else {
        let s = (-a / k).sqrt();
        let r = (-a * k).sqrt();
        (u0 / s).atan() / r
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::model::params::{DimensionlessInputs, Parameters};

    /// The coefficients of a Fig. 4-like pile (ε_x 0.3, ε_xy 0.7, ζ 40°, φ 35°) with the given
    /// bed friction angles (degrees) and Ξ.
    pub(crate) fn coef(front: f64, rear: f64, xi: f64) -> Coefficients {
        let d = DimensionlessInputs { eps_x: 0.3, eps_xy: 0.7, xi, ..DimensionlessInputs::FIG4 };
        Coefficients::new(&Parameters::from_dimensionless(&d.with_degrees(40.0, 35.0, front, rear)).unwrap())
    }

    #[test]
    fn earth_pressure_reduces_to_rankine_without_bed_friction_and_merges_at_delta_equal_phi() {
        let phi = 35f64.to_radians();
        let e = EarthPressure::new(phi, 0.0);
        let rankine = (1.0 - phi.sin()) / (1.0 + phi.sin());
        assert!((e.kx_act - rankine).abs() < 1e-15);
        assert!((e.kx_pass - 1.0 / rankine).abs() < 1e-13);
        // With δ = 0, k_y solves λ² − (k_x+1)λ + k_x = 0: λ ∈ {1, k_x}.
        assert!((e.ky[0][0] - rankine).abs() < 1e-15 && (e.ky[0][1] - 1.0).abs() < 1e-15);
        // δ = φ: the radicand is 0 up to rounding, whose square root is ~1e-8.
        let e = EarthPressure::new(phi, phi);
        assert!((e.kx_act - e.kx_pass).abs() < 1e-7);
        assert!((e.kx_act - (2.0 / phi.cos().powi(2) - 1.0)).abs() < 1e-7);
    }

    #[test]
    fn precomputed_pressures_equal_the_papers_b_and_d() {
        let c = coef(35.0, 25.0, 10.0);
        for x in [Axis::Extend, Axis::Contract] {
            let g = 4.0 * c.b(x) * VOLUME / (PI * 1.3 * 1.3 * 0.8) - 0.5 * c.dc;
            assert!((c.gdd_at_rest(x, 1.3, 0.8) - g).abs() < 1e-14);
            for y in [Axis::Extend, Axis::Contract] {
                let f = 4.0 * c.d(x, y) * VOLUME / (PI * 1.3 * 0.8 * 0.8);
                assert!((c.fdd_at_rest(x, y, 1.3, 0.8) - f).abs() < 1e-14);
            }
        }
        assert!((c.b(Axis::Extend) - 0.3 * 40f64.to_radians().cos() * c.earth.kx_act).abs() < 1e-15);
    }

    #[test]
    fn jacobian_matches_central_differences_in_every_mode() {
        let y = State::new(0.7, 0.45, 1.6, 0.3, 1.2, -0.05);
        for c in [coef(35.0, 25.0, 10.0), coef(30.0, 30.0, f64::INFINITY)] {
            for x in [Axis::Extend, Axis::Contract, Axis::Stick] {
                for ym in [Axis::Extend, Axis::Contract, Axis::Stick] {
                    let m = Deformation { x, y: ym };
                    let j = jacobian(&c, m, &y);
                    for k in 0..6 {
                        let h = 1e-6 * y[k].abs().max(1.0);
                        let (mut yp, mut ym_) = (y, y);
                        yp[k] += h;
                        ym_[k] -= h;
                        let col = (rhs(&c, m, &yp) - rhs(&c, m, &ym_)) / (2.0 * h);
                        for i in 0..6 {
                            assert!(
                                (j[(i, k)] - col[i]).abs() < 1e-7 * col[i].abs().max(1.0),
                                "{m:?} d{i}/d{k}: {} vs {}",
                                j[(i, k)],
                                col[i]
                            );
                        }
                    }
                }
            }
        }
    }
}
