//! Parameters in the two forms a user has (physical SI and the paper's dimensionless form),
//! their validation, and the scales that connect them.

use super::table::{ParamId, ParameterError};
use serde::{Deserialize, Serialize};

/// Checks `v` (SI) against the table's range of `id`.
fn check(id: ParamId, v: f64) -> Result<(), ParameterError> {
    id.spec().check(v)
}

/// Checks a dimensionless group formed from physical inputs: out of its range, the error names
/// the inputs it came from.
fn derived(id: ParamId, v: f64, from: &'static [ParamId]) -> Result<(), ParameterError> {
    id.spec().check(v).map_err(|_| ParameterError::Derived { id, value: v, from })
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

impl DimensionlessInputs {
    /// The paper's Fig. 4 case: ε_x = 0.5, ε_xy = 1, Ξ = 10, ζ = 40°, φ = 35°, δ_front = 35°,
    /// δ_rear = 25°, released at rest; L_x = 1 m, g = 9.81 m/s².
    pub const FIG4: DimensionlessInputs = DimensionlessInputs {
        eps_x: 0.5,
        eps_xy: 1.0,
        xi: 10.0,
        zeta: 40f64.to_radians(),
        phi: 35f64.to_radians(),
        delta_front: 35f64.to_radians(),
        delta_rear: 25f64.to_radians(),
        u0: 0.0,
        length_scale_m: 1.0,
        gravity_m_per_s2: 9.81,
    };

    /// These inputs with the slope ζ, the internal friction φ and the bed friction angles given in
    /// degrees.
    pub fn with_degrees(self, zeta: f64, phi: f64, delta_front: f64, delta_rear: f64) -> Self {
        DimensionlessInputs {
            zeta: zeta.to_radians(),
            phi: phi.to_radians(),
            delta_front: delta_front.to_radians(),
            delta_rear: delta_rear.to_radians(),
            ..self
        }
    }
}

impl Tunables {
    /// Mean bed friction angle δ̄ with tan δ̄ = (tan δ_front + tan δ_rear)/2.
    pub fn delta_mean(&self) -> f64 {
        (0.5 * (self.delta_front.tan() + self.delta_rear.tan())).atan()
    }

    /// Checks the tunables against the fixed internal friction angle φ.
    pub fn validate(&self, phi: f64) -> Result<(), ParameterError> {
        check(ParamId::Slope, self.zeta)?;
        check(ParamId::BedFront, self.delta_front)?;
        check(ParamId::BedRear, self.delta_rear)?;
        check(ParamId::Xi, self.xi)?;
        let dm = self.delta_mean();
        if dm > phi * (1.0 + 1e-12) {
            return Err(ParameterError::MeanFriction { delta_mean: dm, phi });
        }
        Ok(())
    }
}

impl Parameters {
    /// Validates every parameter; the error names the first one out of range. The physical
    /// scales were checked when they were formed; here they only need to be finite and > 0.
    pub fn validate(&self) -> Result<(), ParameterError> {
        check(ParamId::EpsX, self.eps_x)?;
        check(ParamId::EpsXy, self.eps_xy)?;
        check(ParamId::InternalFriction, self.phi)?;
        check(ParamId::U0, self.u0)?;
        check(ParamId::Gravity, self.scales.gravity)?;
        for (what, v) in [("L_x", self.scales.length_x), ("L_y", self.scales.length_y), ("H", self.scales.height)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(ParameterError::Inconsistent { what, value: v });
            }
        }
        self.tunables.validate(self.phi)
    }

    /// ε_y = ε_x / ε_xy.
    pub fn eps_y(&self) -> f64 {
        self.eps_x / self.eps_xy
    }

    /// From the dimensionless form; the physical scales follow from `length_scale_m`.
    pub fn from_dimensionless(d: &DimensionlessInputs) -> Result<Self, ParameterError> {
        check(ParamId::LengthScale, d.length_scale_m)?;
        check(ParamId::Gravity, d.gravity_m_per_s2)?;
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

    /// From the physical form: each input against its range, then the dimensionless groups
    /// they form (an error names the inputs of the group).
    pub fn from_physical(p: &PhysicalInputs) -> Result<Self, ParameterError> {
        use ParamId::*;
        check(SemiLength, p.semi_length_m)?;
        check(SemiWidth, p.semi_width_m)?;
        check(Height, p.height_m)?;
        check(Gravity, p.gravity_m_per_s2)?;
        check(InitialSpeed, p.u0_m_per_s)?;
        check(InternalFriction, p.internal_friction_rad)?;
        let scales = Scales {
            length_x: p.semi_length_m,
            length_y: p.semi_width_m,
            height: p.height_m,
            gravity: p.gravity_m_per_s2,
        };
        let eps_x = p.height_m / p.semi_length_m;
        derived(EpsX, eps_x, &[Height, SemiLength])?;
        let eps_xy = p.semi_width_m / p.semi_length_m;
        derived(EpsXy, eps_xy, &[SemiWidth, SemiLength])?;
        let u0 = p.u0_m_per_s / scales.velocity_x();
        derived(U0, u0, &[InitialSpeed, SemiLength, Gravity])?;
        let tunables =
            physical_tunables(p.slope_rad, p.bed_front_rad, p.bed_rear_rad, p.voellmy_xi_m_per_s2, eps_x, &scales)?;
        let out = Parameters { eps_x, eps_xy, phi: p.internal_friction_rad, u0, tunables, scales };
        out.validate()?;
        Ok(out)
    }
}

/// The tunables from their physical values (radians, ξ in m/s²) for a pile of aspect ratio
/// `eps_x` and scales `scales`: each against its range, and Ξ = ε_x ξ / g as a group formed from
/// them (the mean friction against φ is checked with the fixed parameters).
pub fn physical_tunables(
    slope: f64,
    front: f64,
    rear: f64,
    xi_m_per_s2: f64,
    eps_x: f64,
    scales: &Scales,
) -> Result<Tunables, ParameterError> {
    use ParamId::*;
    check(Slope, slope)?;
    check(BedFront, front)?;
    check(BedRear, rear)?;
    check(VoellmyXi, xi_m_per_s2)?;
    let xi = xi_from_physical(xi_m_per_s2, eps_x, scales.gravity);
    derived(Xi, xi, &[VoellmyXi, Height, SemiLength, Gravity])?;
    Ok(Tunables { zeta: slope, delta_front: front, delta_rear: rear, xi })
}

/// Ξ = ε_x ξ / g (infinity stays infinity).
pub fn xi_from_physical(xi_m_per_s2: f64, eps_x: f64, gravity: f64) -> f64 {
    if xi_m_per_s2.is_infinite() { f64::INFINITY } else { eps_x * xi_m_per_s2 / gravity }
}
