//! Which mobility, and how its pair sum is evaluated: the names scene
//! files and the command line use, and the far field new mobilities take.

use super::kernels;
use crate::error::{Error, Result};

/// Which hydrodynamic interaction to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MobilityKind {
    /// Self term only: no hydrodynamic interaction.
    StokesDrag,
    /// The paper's far-field Rotne-Prager tensor at every distance.
    RpPaper,
    /// Rotne-Prager-Yamakawa with the overlap branches (default).
    Rpy,
    /// `rpy` above the no-slip slope z = 0: the image terms of Swan & Brady
    /// for unequal spheres, with the wall-overlap damping of Usabiaga et al.
    /// (see [`Mobility`]). Needs a scene with a slope (side or 3d).
    RpyWall,
}

impl MobilityKind {
    pub const ALL: [MobilityKind; 4] = [
        MobilityKind::Rpy,
        MobilityKind::RpyWall,
        MobilityKind::RpPaper,
        MobilityKind::StokesDrag,
    ];

    pub fn name(self) -> &'static str {
        match self {
            MobilityKind::StokesDrag => "stokes-drag",
            MobilityKind::RpPaper => "rp-paper",
            MobilityKind::Rpy => "rpy",
            MobilityKind::RpyWall => "rpy-wall",
        }
    }

    /// Whether the last packed coordinate must be the height above a wall.
    pub fn needs_wall(self) -> bool {
        self == MobilityKind::RpyWall
    }

    pub fn from_name(name: &str) -> Result<Self> {
        Self::ALL
            .into_iter()
            .find(|k| k.name() == name)
            .ok_or_else(|| Error::Unknown {
                what: "mobility",
                name: name.to_string(),
                valid: Self::ALL.map(|k| k.name()).join(", "),
            })
    }

    /// Pair coefficients (A, B) of M_ij = A I + B r r, in units of 1/mu;
    /// `None` for a mobility without pair terms. For `rpy-wall` the
    /// free-space part (its image terms are [`wall`]'s).
    #[inline(always)]
    pub fn pair(self, ai: f64, aj: f64, r2: f64) -> Option<(f64, f64)> {
        match self {
            MobilityKind::StokesDrag => None,
            MobilityKind::RpPaper => Some(kernels::rp_paper(ai, aj, r2)),
            MobilityKind::Rpy | MobilityKind::RpyWall => Some(kernels::rpy(ai, aj, r2)),
        }
    }
}

/// How the pair sum is evaluated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FarField {
    /// Every pair, O(N^2): bitwise reproducible against the plain sum.
    Direct,
    /// The fast multipole method ([`fmm`]), O(N), with the pair sum's
    /// relative 2-norm error below `accuracy`.
    Fmm { accuracy: f64 },
}

impl FarField {
    /// The accuracy `fmm` takes when a scene names none.
    pub const DEFAULT_ACCURACY: f64 = 1e-3;

    pub fn name(self) -> &'static str {
        match self {
            FarField::Direct => "direct",
            FarField::Fmm { .. } => "fmm",
        }
    }
}

/// The far field every new [`Mobility`] with a pair sum takes (all but
/// `stokes-drag`); `direct` unless a
/// [`DefaultFarField`] is alive. `nadare validate --far-field fmm` runs its
/// whole suite so.
pub(super) static DEFAULT_FAR_FIELD: std::sync::Mutex<FarField> = std::sync::Mutex::new(FarField::Direct);

/// Sets the default far field while it lives; dropping it restores the
/// one before.
pub struct DefaultFarField(FarField);

impl DefaultFarField {
    pub fn set(far_field: FarField) -> DefaultFarField {
        let mut current = DEFAULT_FAR_FIELD.lock().unwrap_or_else(|e| e.into_inner());
        DefaultFarField(std::mem::replace(&mut *current, far_field))
    }

    /// The accuracy new `rpy` mobilities are held to: `None` while the
    /// default is `direct` (exact to rounding).
    pub fn accuracy() -> Option<f64> {
        match *DEFAULT_FAR_FIELD.lock().unwrap_or_else(|e| e.into_inner()) {
            FarField::Fmm { accuracy } => Some(accuracy),
            FarField::Direct => None,
        }
    }
}

impl Drop for DefaultFarField {
    fn drop(&mut self) {
        *DEFAULT_FAR_FIELD.lock().unwrap_or_else(|e| e.into_inner()) = self.0;
    }
}

/// By name, as scene files and the command line write it.
impl serde::Serialize for MobilityKind {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

impl<'de> serde::Deserialize<'de> for MobilityKind {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        let name = String::deserialize(d)?;
        MobilityKind::from_name(&name).map_err(serde::de::Error::custom)
    }
}

impl std::str::FromStr for MobilityKind {
    type Err = Error;
    fn from_str(name: &str) -> Result<Self> {
        MobilityKind::from_name(name)
    }
}
