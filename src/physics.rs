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

/// Particle inertia (`[dynamics] inertia = true`): the spheres then move by
///
/// ```text
/// m dv/dt = F - R v,   R = M^-1
/// ```
///
/// (or the cheaper relaxation form, [`DragForm`]), so that m -> 0 is
/// exactly the overdamped model v = M F; with Stokes drag alone it is
/// m dv/dt = F - 6 pi mu a v, LAMMPS's `fix viscous`. F includes a normal
/// dashpot on each contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inertia {
    /// The density of the moving mass (kg/m^3): rho_p, plus rho_f / 2 with
    /// added mass, or the one a Stokes number sets.
    pub mass_density: f64,
    /// Whether the fluid drags the spheres; without it m dv/dt = F.
    pub drag: bool,
    /// Normal dashpot per unit effective mass (1/s), LAMMPS `gran/hooke`'s
    /// gamma_n: the force -m_eff gamma_n (v_ij . n) n, m_eff = m_i m_j /
    /// (m_i + m_j), while the spheres overlap.
    pub gamma_n: f64,
    /// Whether the slope's contact has the dashpot too (m_eff = m_i).
    pub slope_dashpot: bool,
    /// How the fluid's force on moving spheres is written.
    pub form: DragForm,
}

/// The fluid's force on spheres moving at v under forces F, each form with
/// the overdamped model as its limit m -> 0.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum DragForm {
    /// -R v, R = M^-1 (the mobility inverted by conjugate gradients at
    /// each evaluation): m dv/dt = F - R v.
    #[serde(rename = "resistance")]
    Resistance,
    /// Each velocity relaxed toward M F at the sphere's own drag rate,
    /// m dv/dt = 6 pi mu a (M F - v): one mobility product, exact for
    /// `stokes-drag`, but a cluster moving together relaxes at its spheres'
    /// rate, not its own (slower) one, and is pushed at first by more
    /// than its weight (tests/inertia.rs measures by how much).
    #[serde(rename = "relaxation")]
    Relaxation,
}

impl Inertia {
    /// Mass of a sphere of radius `a`.
    pub fn mass(&self, a: f64) -> f64 {
        4.0 / 3.0 * PI * a.powi(3) * self.mass_density
    }

    /// A step an explicit inertial method is safe at for a sphere of
    /// radius `a`: a fiftieth of its contact period 2 pi sqrt(m / k) on the
    /// springs of `physics`, or half its drag time m / (6 pi mu a).
    pub fn safe_step(&self, physics: &Physics, a: f64) -> f64 {
        let m = self.mass(a);
        let period = 2.0 * PI * (m / physics.stiffness).sqrt();
        let drag_time = if self.drag { m / physics.drag(a) } else { f64::INFINITY };
        (0.02 * period).min(0.5 * drag_time)
    }
}

impl Physics {
    /// The Stokes number tau_p U0 / a of a sphere of radius `a` whose
    /// moving mass has density `mass_density`: its relaxation time
    /// m / (6 pi mu a) in flow times a / U0 of the plane.
    pub fn stokes_number(&self, plane: Plane, a: f64, mass_density: f64) -> f64 {
        let m = 4.0 / 3.0 * PI * a.powi(3) * mass_density;
        m / self.drag(a) * self.stokes_speed(plane, a) / a
    }

    /// The mass density that gives spheres of radius `a` Stokes number `st`.
    pub fn density_for_stokes(&self, plane: Plane, a: f64, st: f64) -> f64 {
        st / self.stokes_number(plane, a, 1.0)
    }
}

/// The dashpot per unit effective mass (1/s) that gives a head-on pair of
/// effective mass `m_eff` on springs of stiffness `k` the restitution `e`
/// in (0, 1]: gamma_n = 2 ln(1/e) sqrt(k / m_eff) / sqrt(pi^2 + ln(e)^2).
pub fn gamma_n_for(e: f64, k: f64, m_eff: f64) -> f64 {
    let l = (1.0 / e).ln();
    2.0 * l * (k / m_eff).sqrt() / (PI * PI + l * l).sqrt()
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

    /// St from INERTIA.md's formula 4 rho_p (rho_p - rho_f) g a^3 / (81
    /// mu^2): 550 for the paper's 1 mm sphere in the side view; and e = 0.5
    /// gives LAMMPS's gamma_n of the inertia-collision deck.
    #[test]
    fn stokes_number_and_dashpot_from_their_formulas() {
        let p = Physics::default();
        let a: f64 = 1e-3;
        let formula = 4.0 * 20.0 * (20.0 - 1.2) * 9.81 * a.powi(3) / (81.0 * 1.82e-5f64.powi(2));
        let st = p.stokes_number(Plane::Side, a, 20.0);
        assert!((st / formula - 1.0).abs() < 1e-12, "{st} against {formula}");
        assert!((st - 550.0).abs() < 1.0, "{st}");
        let rho = p.density_for_stokes(Plane::Side, a, 0.1);
        assert!((p.stokes_number(Plane::Side, a, rho) - 0.1).abs() < 1e-14);
        let m = 4.0 / 3.0 * PI * a.powi(3) * 20.0;
        let g = gamma_n_for(0.5, 10.0, m / 2.0);
        assert!((g - 6657.938398112497).abs() < 1e-6, "{g}");
    }
}
