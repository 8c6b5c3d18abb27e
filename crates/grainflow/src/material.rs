//! Materials: density and elastic constants, and the effective pair constants built from them.

use serde::{Deserialize, Serialize};

/// A material of spheres or walls.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Material {
    /// Name used by particle sets, walls and interactions.
    pub name: String,
    /// Solid density ρ_s.
    pub density: f64,
    /// Young's modulus E (needed by the Hertz and Mindlin models).
    #[serde(default)]
    pub youngs_modulus: Option<f64>,
    /// Poisson ratio ν, in [0, 0.5).
    #[serde(default)]
    pub poisson_ratio: Option<f64>,
}

impl Material {
    /// The plane-strain modulus E/(1 − ν²) when both constants are known.
    pub fn plane_strain_modulus(&self) -> Option<f64> {
        let e = self.youngs_modulus?;
        let nu = self.poisson_ratio.unwrap_or(0.0);
        Some(e / (1.0 - nu * nu))
    }

    /// The shear modulus G = E / (2 (1 + ν)) when both constants are known.
    pub fn shear_modulus(&self) -> Option<f64> {
        let e = self.youngs_modulus?;
        let nu = self.poisson_ratio.unwrap_or(0.0);
        Some(e / (2.0 * (1.0 + nu)))
    }
}

/// Effective modulus of a pair, 1/E* = (1−ν_a²)/E_a + (1−ν_b²)/E_b (docs/conventions.md §1).
pub fn effective_modulus(a: &Material, b: &Material) -> Option<f64> {
    Some(1.0 / (1.0 / a.plane_strain_modulus()? + 1.0 / b.plane_strain_modulus()?))
}

/// Effective shear modulus of a pair, 1/G* = (2−ν_a)/G_a + (2−ν_b)/G_b (Johnson, §7.2).
pub fn effective_shear_modulus(a: &Material, b: &Material) -> Option<f64> {
    let term = |m: &Material| -> Option<f64> {
        Some((2.0 - m.poisson_ratio.unwrap_or(0.0)) / m.shear_modulus()?)
    };
    Some(1.0 / (term(a)? + term(b)?))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identical_materials_halve_the_plane_strain_modulus() {
        let glass = Material {
            name: "glass".into(),
            density: 2500.0,
            youngs_modulus: Some(6.3e10),
            poisson_ratio: Some(0.23),
        };
        let e_star = effective_modulus(&glass, &glass).unwrap();
        assert!((e_star - 0.5 * 6.3e10 / (1.0 - 0.23f64.powi(2))).abs() < 1.0);
    }
}
