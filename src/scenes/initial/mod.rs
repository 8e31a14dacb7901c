//! `[initial]`: where the spheres start, typed by its starter. `kind`
//! picks the starter (default `circle`); each takes only its own keys, and
//! a key of another starter is an error naming the starter it belongs to.
//!
//! Adding a random starter: a [`Shape`] variant with its keys and defaults
//! (`DEFAULTS`), its arms in the `Shape` methods (the compiler lists them),
//! and its placement in `starters.rs`.

use super::starters;
use crate::state::Plane;
use serde::{Deserialize, Serialize};

/// `[initial]` as parsed, every default filled in.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "Keys", into = "Keys")]
pub struct InitialConfig {
    /// The spheres' radius a (m): the random starters' mean radius, and the
    /// length unit of reduced scenes (a particle file's too).
    pub radius: f64,
    pub starter: Starter,
}

/// Where the spheres come from.
#[derive(Debug, Clone, PartialEq)]
pub enum Starter {
    /// `kind = "file"`: a particle file (`path`, relative to the scene's
    /// folder).
    File { path: String },
    /// A random placement without contact.
    Random(Random),
}

/// `count` spheres of radii uniform in (1 +- polydispersity) radius, placed
/// without contact from `seed` in `shape`.
#[derive(Debug, Clone, PartialEq)]
pub struct Random {
    pub count: usize,
    pub polydispersity: f64,
    pub seed: u64,
    pub shape: Shape,
}

/// The random starters' shapes, sizes in metres (radii in reduced scenes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// `circle`: a disk of radius `disk_radius` (top view).
    Circle { disk_radius: f64 },
    /// `line`: a band of `band_length` across the slope and
    /// `band_thickness` along it (top view).
    Line { band_length: f64, band_thickness: f64 },
    /// `triangle`: a right triangle resting on the slope, legs
    /// `triangle_base` (on the slope) and `triangle_height` (its vertical
    /// upslope side) (side view).
    Triangle { triangle_base: f64, triangle_height: f64 },
}

/// Each shape with its default sizes: the paper's small spheres.
pub const DEFAULTS: [Shape; 3] = [
    Shape::Circle { disk_radius: 0.065 },
    // The paper's "10 particles thick" band cannot hold 2000 spheres
    // without contact (area fraction 0.9): twice that.
    Shape::Line {
        band_length: 0.35,
        band_thickness: 0.04,
    },
    Shape::Triangle {
        triangle_base: 0.18,
        triangle_height: 0.18,
    },
];

const COUNT: usize = 2000;
const RADIUS: f64 = 1e-3;
const POLYDISPERSITY: f64 = 0.05;
const SEED: u64 = 1;

impl Shape {
    pub fn name(&self) -> &'static str {
        match self {
            Shape::Circle { .. } => "circle",
            Shape::Line { .. } => "line",
            Shape::Triangle { .. } => "triangle",
        }
    }

    /// The plane the shape lies in, and what it fills (for messages).
    pub fn plane(&self) -> (Plane, &'static str) {
        match self {
            Shape::Circle { .. } => (Plane::Top, "a top-view disk"),
            Shape::Line { .. } => (Plane::Top, "a top-view band across the slope"),
            Shape::Triangle { .. } => (Plane::Side, "a side-view pile on the slope"),
        }
    }

    /// Its sizes, with their keys.
    pub fn sizes(&self) -> Vec<(&'static str, f64)> {
        match *self {
            Shape::Circle { disk_radius } => vec![("disk_radius", disk_radius)],
            Shape::Line {
                band_length,
                band_thickness,
            } => vec![("band_length", band_length), ("band_thickness", band_thickness)],
            Shape::Triangle {
                triangle_base,
                triangle_height,
            } => vec![("triangle_base", triangle_base), ("triangle_height", triangle_height)],
        }
    }

    /// The same shape with every size times `k` (reduced units to SI).
    pub fn scaled(&self, k: f64) -> Shape {
        match *self {
            Shape::Circle { disk_radius } => Shape::Circle {
                disk_radius: disk_radius * k,
            },
            Shape::Line {
                band_length,
                band_thickness,
            } => Shape::Line {
                band_length: band_length * k,
                band_thickness: band_thickness * k,
            },
            Shape::Triangle {
                triangle_base,
                triangle_height,
            } => Shape::Triangle {
                triangle_base: triangle_base * k,
                triangle_height: triangle_height * k,
            },
        }
    }

    pub fn area(&self) -> f64 {
        match *self {
            Shape::Circle { disk_radius } => std::f64::consts::PI * disk_radius * disk_radius,
            Shape::Line {
                band_length,
                band_thickness,
            } => band_length * band_thickness,
            Shape::Triangle {
                triangle_base,
                triangle_height,
            } => 0.5 * triangle_base * triangle_height,
        }
    }

    /// What the shape is, sizes in SI.
    pub fn describe(&self) -> String {
        match *self {
            Shape::Circle { disk_radius } => format!("disk of radius {disk_radius:.3} m"),
            Shape::Line {
                band_length,
                band_thickness,
            } => format!("band {band_length:.3} m x {band_thickness:.4} m"),
            Shape::Triangle {
                triangle_base,
                triangle_height,
            } => format!("triangle {triangle_base:.3} m x {triangle_height:.3} m"),
        }
    }

    /// Places `r`'s spheres of mean radius `a` (SI sizes): positions and
    /// radii, or why it could not.
    pub fn place(&self, r: &Random, a: f64) -> Result<(Vec<[f64; 3]>, Vec<f64>), String> {
        let (n, poly, seed) = (r.count, r.polydispersity, r.seed);
        match *self {
            Shape::Circle { disk_radius } => starters::disk(n, a, poly, disk_radius, seed),
            Shape::Line {
                band_length,
                band_thickness,
            } => starters::band(n, a, poly, band_length, band_thickness, seed),
            Shape::Triangle {
                triangle_base,
                triangle_height,
            } => starters::triangle(n, a, poly, triangle_base, triangle_height, seed),
        }
    }
}

impl Default for InitialConfig {
    /// The paper's small circular starter.
    fn default() -> Self {
        InitialConfig {
            radius: RADIUS,
            starter: Starter::Random(Random {
                count: COUNT,
                polydispersity: POLYDISPERSITY,
                seed: SEED,
                shape: DEFAULTS[0],
            }),
        }
    }
}

impl InitialConfig {
    /// The random starter, if it is one (to change its count, seed or
    /// sizes).
    pub fn random_mut(&mut self) -> Option<&mut Random> {
        match &mut self.starter {
            Starter::Random(r) => Some(r),
            Starter::File { .. } => None,
        }
    }

    pub fn random(&self) -> Option<&Random> {
        match &self.starter {
            Starter::Random(r) => Some(r),
            Starter::File { .. } => None,
        }
    }

    /// Makes the starter a random one of `count` spheres in `shape`,
    /// keeping its seed and polydispersity (or the defaults).
    pub fn set_random(&mut self, count: usize, shape: Shape) {
        let (polydispersity, seed) = self
            .random()
            .map_or((POLYDISPERSITY, SEED), |r| (r.polydispersity, r.seed));
        self.starter = Starter::Random(Random {
            count,
            polydispersity,
            seed,
            shape,
        });
    }

    /// The starter's `kind`.
    pub fn kind(&self) -> &'static str {
        match &self.starter {
            Starter::File { .. } => "file",
            Starter::Random(r) => r.shape.name(),
        }
    }
}

/// `[initial]` as written: every key optional, so that the starter can be
/// told which keys are its own.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Keys {
    #[serde(skip_serializing_if = "Option::is_none")]
    kind: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    path: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    count: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    radius: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    polydispersity: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    seed: Option<u64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    disk_radius: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    band_length: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    band_thickness: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    triangle_base: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    triangle_height: Option<f64>,
}

impl Keys {
    /// The size keys that were given, with their values.
    fn sizes(&self) -> [(&'static str, Option<f64>); 5] {
        [
            ("disk_radius", self.disk_radius),
            ("band_length", self.band_length),
            ("band_thickness", self.band_thickness),
            ("triangle_base", self.triangle_base),
            ("triangle_height", self.triangle_height),
        ]
    }
}

/// The starter a size key belongs to.
fn owner(key: &str) -> &'static str {
    DEFAULTS
        .iter()
        .find(|s| s.sizes().iter().any(|(k, _)| *k == key))
        .map_or("none", |s| s.name())
}

impl TryFrom<Keys> for InitialConfig {
    type Error = String;

    fn try_from(k: Keys) -> Result<Self, String> {
        let kind = k.kind.clone().unwrap_or_else(|| DEFAULTS[0].name().into());
        let radius = k.radius.unwrap_or(RADIUS);
        let foreign =
            |key: &str, owner: &str| format!("initial.{key} belongs to {owner}, not to initial.kind = \"{kind}\"");
        if kind == "file" {
            for (key, given) in [
                ("count", k.count.is_some()),
                ("polydispersity", k.polydispersity.is_some()),
                ("seed", k.seed.is_some()),
            ] {
                if given {
                    return Err(foreign(key, "the random starters (circle, line, triangle)"));
                }
            }
            if let Some((key, _)) = k.sizes().iter().find(|(_, v)| v.is_some()) {
                return Err(foreign(key, &format!("the {} starter", owner(key))));
            }
            let Some(path) = k.path else {
                return Err("initial.path is required when initial.kind = \"file\"".into());
            };
            return Ok(InitialConfig {
                radius,
                starter: Starter::File { path },
            });
        }
        let Some(default) = DEFAULTS.iter().find(|s| s.name() == kind) else {
            return Err(format!(
                "initial.kind: unknown starter `{kind}`; valid: file, {}",
                DEFAULTS.map(|s| s.name()).join(", ")
            ));
        };
        if k.path.is_some() {
            return Err(foreign("path", "initial.kind = \"file\""));
        }
        let own = default.sizes();
        let size = |key: &str| -> Result<f64, String> {
            let given = k.sizes().into_iter().find(|(k, _)| *k == key).and_then(|(_, v)| v);
            let fallback = own.iter().find(|(k, _)| *k == key).map(|(_, v)| *v);
            Ok(given.or(fallback).expect("a shape's own keys have defaults"))
        };
        if let Some((key, _)) = k
            .sizes()
            .into_iter()
            .find(|(key, v)| v.is_some() && !own.iter().any(|(k, _)| k == key))
        {
            return Err(foreign(key, &format!("the {} starter", owner(key))));
        }
        let shape = match default {
            Shape::Circle { .. } => Shape::Circle {
                disk_radius: size("disk_radius")?,
            },
            Shape::Line { .. } => Shape::Line {
                band_length: size("band_length")?,
                band_thickness: size("band_thickness")?,
            },
            Shape::Triangle { .. } => Shape::Triangle {
                triangle_base: size("triangle_base")?,
                triangle_height: size("triangle_height")?,
            },
        };
        Ok(InitialConfig {
            radius,
            starter: Starter::Random(Random {
                count: k.count.unwrap_or(COUNT),
                polydispersity: k.polydispersity.unwrap_or(POLYDISPERSITY),
                seed: k.seed.unwrap_or(SEED),
                shape,
            }),
        })
    }
}

impl From<InitialConfig> for Keys {
    /// Only the starter's own keys, so a record reads back as it ran.
    fn from(c: InitialConfig) -> Keys {
        let mut k = Keys {
            kind: Some(c.kind().into()),
            radius: Some(c.radius),
            ..Keys::default()
        };
        match c.starter {
            Starter::File { path } => k.path = Some(path),
            Starter::Random(r) => {
                k.count = Some(r.count);
                k.polydispersity = Some(r.polydispersity);
                k.seed = Some(r.seed);
                for (key, v) in r.shape.sizes() {
                    let slot = match key {
                        "disk_radius" => &mut k.disk_radius,
                        "band_length" => &mut k.band_length,
                        "band_thickness" => &mut k.band_thickness,
                        "triangle_base" => &mut k.triangle_base,
                        _ => &mut k.triangle_height,
                    };
                    *slot = Some(v);
                }
            }
        }
        k
    }
}

#[cfg(test)]
mod tests;
