//! Parameters in the two forms a user has (physical SI and the paper's dimensionless form),
//! their validation, and the scales that connect them.

use serde::{Deserialize, Serialize};
use std::fmt;

/// A parameter that failed validation: which one, the value it had and the range it must lie in.
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterError {
    pub name: &'static str,
    pub value: f64,
    pub allowed: String,
}

impl fmt::Display for ParameterError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "parameter `{}` = {} is out of range: allowed {}", self.name, self.value, self.allowed)
    }
}

impl std::error::Error for ParameterError {}

fn err(name: &'static str, value: f64, allowed: impl Into<String>) -> ParameterError {
    ParameterError { name, value, allowed: allowed.into() }
}

/// Finite and strictly positive.
fn positive(name: &'static str, v: f64) -> Result<(), ParameterError> {
    if v.is_finite() && v > 0.0 { Ok(()) } else { Err(err(name, v, "a finite number > 0")) }
}

/// An angle in [lo, hi] radians (given in the message in degrees).
fn angle(name: &'static str, v: f64, lo_deg: f64, hi_deg: f64, open_hi: bool) -> Result<(), ParameterError> {
    let (lo, hi) = (lo_deg.to_radians(), hi_deg.to_radians());
    let ok = v.is_finite() && v >= lo && if open_hi { v < hi } else { v <= hi };
    if ok {
        Ok(())
    } else {
        let close = if open_hi { ")" } else { "]" };
        Err(err(name, v, format!("[{lo_deg}°, {hi_deg}°{close} given in radians ([{lo}, {hi}{close})")))
    }
}

/// The friction and slope parameters that a co-simulation master may change while a run goes on.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Tunables {
    /// Slope angle ζ [rad].
    pub zeta: f64,
    /// Bed friction angle at the front, δ_front [rad].
    pub delta_front: f64,
    /// Bed friction angle at the rear, δ_rear [rad].
    pub delta_rear: f64,
    /// Dimensionless Voellmy number Ξ = ε_x ξ / g; `f64::INFINITY` means no drag.
    pub xi: f64,
}

/// The dimensionless parameters of the similarity solution (the paper's form), validated.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Parameters {
    /// ε_x = H / L_x.
    pub eps_x: f64,
    /// ε_xy = L_y / L_x.
    pub eps_xy: f64,
    /// Internal friction angle φ [rad].
    pub phi: f64,
    /// Initial dimensionless centre speed u0 / sqrt(g L_x) (≥ 0).
    pub u0: f64,
    /// Slope, bed friction and drag.
    pub tunables: Tunables,
    /// Physical scales used for the physical outputs.
    pub scales: Scales,
}

/// Physical scales: the release geometry and gravity.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Scales {
    /// Down-slope semi-axis L_x [m].
    pub length_x: f64,
    /// Cross-slope semi-axis L_y [m].
    pub length_y: f64,
    /// Release height H [m].
    pub height: f64,
    /// Gravity g [m/s²].
    pub gravity: f64,
}

impl Scales {
    /// Time scale T = sqrt(L_x / g) [s].
    pub fn time(&self) -> f64 {
        (self.length_x / self.gravity).sqrt()
    }
    /// Down-slope velocity scale sqrt(g L_x) [m/s].
    pub fn velocity_x(&self) -> f64 {
        (self.gravity * self.length_x).sqrt()
    }
    /// Cross-slope rate scale L_y / T [m/s].
    pub fn velocity_y(&self) -> f64 {
        self.length_y / self.time()
    }
}

/// The physical (SI) form of the inputs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PhysicalInputs {
    pub semi_length_m: f64,
    pub semi_width_m: f64,
    pub height_m: f64,
    pub gravity_m_per_s2: f64,
    pub slope_rad: f64,
    pub internal_friction_rad: f64,
    pub bed_front_rad: f64,
    pub bed_rear_rad: f64,
    /// Voellmy coefficient ξ [m/s²]; infinity means no drag.
    pub voellmy_xi_m_per_s2: f64,
    pub u0_m_per_s: f64,
}

/// The dimensionless form of the inputs (the paper's), with a length scale for physical outputs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DimensionlessInputs {
    pub eps_x: f64,
    pub eps_xy: f64,
    /// Ξ; infinity means no drag.
    pub xi: f64,
    pub zeta: f64,
    pub phi: f64,
    pub delta_front: f64,
    pub delta_rear: f64,
    pub u0: f64,
    /// L_x [m] used to report physical outputs (the paper's results do not depend on it).
    pub length_scale_m: f64,
    /// g [m/s²] used to report physical outputs.
    pub gravity_m_per_s2: f64,
}

impl Tunables {
    /// Mean bed friction angle δ̄ with tan δ̄ = (tan δ_front + tan δ_rear)/2.
    pub fn delta_mean(&self) -> f64 {
        (0.5 * (self.delta_front.tan() + self.delta_rear.tan())).atan()
    }

    /// Checks the tunables against the fixed internal friction angle φ.
    pub fn validate(&self, phi: f64) -> Result<(), ParameterError> {
        angle("zeta", self.zeta, 0.0, 90.0, true)?;
        angle("delta_front", self.delta_front, 0.0, 90.0, true)?;
        angle("delta_rear", self.delta_rear, 0.0, 90.0, true)?;
        if self.xi.is_nan() || self.xi <= 0.0 {
            return Err(err("xi", self.xi, "a number > 0, or infinity for no Voellmy drag"));
        }
        let dm = self.delta_mean();
        if dm > phi * (1.0 + 1e-12) {
            return Err(err(
                "delta_mean",
                dm,
                format!(
                    "mean bed friction angle δ̄ ≤ internal friction φ = {:.6} rad ({:.4}°); δ̄ = {:.4}° from tan δ̄ = (tan δ_front + tan δ_rear)/2",
                    phi,
                    phi.to_degrees(),
                    dm.to_degrees()
                ),
            ));
        }
        Ok(())
    }
}

impl Parameters {
    /// Validates every parameter; the error names the first one out of range.
    pub fn validate(&self) -> Result<(), ParameterError> {
        positive("eps_x", self.eps_x)?;
        positive("eps_xy", self.eps_xy)?;
        angle("phi", self.phi, 0.0, 90.0, true)?;
        if self.phi <= 0.0 {
            return Err(err("phi", self.phi, "(0°, 90°) given in radians"));
        }
        if !(self.u0.is_finite() && self.u0 >= 0.0) {
            return Err(err("u0", self.u0, "a finite number ≥ 0 (the pile moves down-slope)"));
        }
        positive("length_x", self.scales.length_x)?;
        positive("length_y", self.scales.length_y)?;
        positive("height", self.scales.height)?;
        positive("gravity", self.scales.gravity)?;
        self.tunables.validate(self.phi)
    }

    /// ε_y = ε_x / ε_xy.
    pub fn eps_y(&self) -> f64 {
        self.eps_x / self.eps_xy
    }

    /// From the dimensionless form; the physical scales follow from `length_scale_m`.
    pub fn from_dimensionless(d: &DimensionlessInputs) -> Result<Self, ParameterError> {
        positive("length_scale_m", d.length_scale_m)?;
        positive("gravity_m_per_s2", d.gravity_m_per_s2)?;
        let p = Parameters {
            eps_x: d.eps_x,
            eps_xy: d.eps_xy,
            phi: d.phi,
            u0: d.u0,
            tunables: Tunables { zeta: d.zeta, delta_front: d.delta_front, delta_rear: d.delta_rear, xi: d.xi },
            scales: Scales {
                length_x: d.length_scale_m,
                length_y: d.length_scale_m * d.eps_xy,
                height: d.length_scale_m * d.eps_x,
                gravity: d.gravity_m_per_s2,
            },
        };
        p.validate()?;
        Ok(p)
    }

    /// From the physical form.
    pub fn from_physical(p: &PhysicalInputs) -> Result<Self, ParameterError> {
        positive("semi_length_m", p.semi_length_m)?;
        positive("semi_width_m", p.semi_width_m)?;
        positive("height_m", p.height_m)?;
        positive("gravity_m_per_s2", p.gravity_m_per_s2)?;
        if p.voellmy_xi_m_per_s2.is_nan() || p.voellmy_xi_m_per_s2 <= 0.0 {
            return Err(err("voellmy_xi_m_per_s2", p.voellmy_xi_m_per_s2, "a number > 0, or infinity for no drag"));
        }
        if !(p.u0_m_per_s.is_finite() && p.u0_m_per_s >= 0.0) {
            return Err(err("u0_m_per_s", p.u0_m_per_s, "a finite number ≥ 0"));
        }
        let scales = Scales {
            length_x: p.semi_length_m,
            length_y: p.semi_width_m,
            height: p.height_m,
            gravity: p.gravity_m_per_s2,
        };
        let eps_x = p.height_m / p.semi_length_m;
        let out = Parameters {
            eps_x,
            eps_xy: p.semi_width_m / p.semi_length_m,
            phi: p.internal_friction_rad,
            u0: p.u0_m_per_s / scales.velocity_x(),
            tunables: Tunables {
                zeta: p.slope_rad,
                delta_front: p.bed_front_rad,
                delta_rear: p.bed_rear_rad,
                xi: xi_from_physical(p.voellmy_xi_m_per_s2, eps_x, p.gravity_m_per_s2),
            },
            scales,
        };
        out.validate()?;
        Ok(out)
    }
}

/// Ξ = ε_x ξ / g (infinity stays infinity).
pub fn xi_from_physical(xi_m_per_s2: f64, eps_x: f64, gravity: f64) -> f64 {
    if xi_m_per_s2.is_infinite() { f64::INFINITY } else { eps_x * xi_m_per_s2 / gravity }
}

/// ξ = Ξ g / ε_x (infinity stays infinity).
pub fn xi_to_physical(xi: f64, eps_x: f64, gravity: f64) -> f64 {
    if xi.is_infinite() { f64::INFINITY } else { xi * gravity / eps_x }
}
