//! Physical parameters of a scene (SI units, the paper's values by default)
//! and the scales derived from them.

use crate::state::Plane;
use std::f64::consts::PI;

/// Material and field parameters. Defaults are the paper's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Physics {
    /// Fluid density rho_f (kg/m^3).
    pub fluid_density: f64,
    /// Fluid dynamic viscosity mu (Pa s).
    pub viscosity: f64,
    /// Sphere density rho_p (kg/m^3).
    pub particle_density: f64,
    /// Linear contact spring k (N/m), sphere-sphere and sphere-slope.
    pub stiffness: f64,
    /// Gravitational acceleration g (m/s^2).
    pub g: f64,
    /// Slope angle theta (degrees).
    pub slope_deg: f64,
}

impl Default for Physics {
    fn default() -> Self {
        Physics {
            fluid_density: 1.2,
            viscosity: 1.82e-5,
            particle_density: 20.0,
            stiffness: 10.0,
            g: 9.81,
            slope_deg: 45.0,
        }
    }
}

impl Physics {
    /// Magnitude of the buoyant weight V g (rho_p - rho_f) of a sphere of radius `a`.
    pub fn buoyant_weight(&self, a: f64) -> f64 {
        4.0 / 3.0 * PI * a.powi(3) * self.g * (self.particle_density - self.fluid_density)
    }

    /// Unit gravity direction in the plane's free coordinates (storage order).
    /// `top` keeps only the along-slope part, as in the paper's model I.
    pub fn gravity_direction(&self, plane: Plane) -> [f64; 3] {
        let th = self.slope_deg.to_radians();
        let full = [0.0, -th.sin(), -th.cos()];
        let mut dir = [0.0; 3];
        let axes = match plane {
            // The top view drops the normal component (held by the slope).
            Plane::Top => &[0usize, 1][..],
            other => other.free_axes(),
        };
        for (d, &axis) in axes.iter().enumerate() {
            dir[d] = full[axis];
        }
        dir
    }

    /// Stokes drag coefficient 6 pi mu a.
    pub fn drag(&self, a: f64) -> f64 {
        6.0 * PI * self.viscosity * a
    }

    /// Speed of one isolated sphere under the plane's gravity.
    pub fn stokes_speed(&self, plane: Plane, a: f64) -> f64 {
        let dir = self.gravity_direction(plane);
        let norm = dir.iter().map(|c| c * c).sum::<f64>().sqrt();
        self.buoyant_weight(a) * norm / self.drag(a)
    }

    /// Contact relaxation time 6 pi mu a / k: the stiff scale.
    pub fn contact_time(&self, a: f64) -> f64 {
        self.drag(a) / self.stiffness
    }

    /// The model's single dimensionless group alpha = F_g / (k a).
    pub fn alpha(&self, a: f64) -> f64 {
        self.buoyant_weight(a) / (self.stiffness * a)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The derived scales from the paper's numbers written out: a 1 mm
    /// sphere of 20 kg/m^3 in air of 1.2 kg/m^3 and 1.82e-5 Pa s, k = 10 N/m.
    #[test]
    fn derived_scales_from_the_raw_numbers() {
        let p = Physics::default();
        let a = 1e-3;
        let weight = 4.0 / 3.0 * PI * 1e-9 * 9.81 * (20.0 - 1.2);
        let drag = 6.0 * PI * 1.82e-5 * 1e-3;
        let close = |got: f64, want: f64| (got / want - 1.0).abs() < 1e-12;
        assert!(close(p.buoyant_weight(a), weight));
        assert!(close(p.drag(a), drag));
        assert!(close(p.contact_time(a), drag / 10.0));
        assert!(close(p.alpha(a), weight / (10.0 * 1e-3)));
        // The number the docs quote.
        assert!((p.alpha(a) - 7.7253e-5).abs() < 1e-9, "alpha = {:e}", p.alpha(a));
    }
}
