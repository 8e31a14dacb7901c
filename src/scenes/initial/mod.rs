//! `[initial]`: where the spheres start, typed by its starter. `kind`
//! picks the starter (default `circle`); each takes only its own keys, and
//! a key of another starter is an error naming the starter it belongs to.
//!
//! Adding a random starter: a [`Shape`] variant with its defaults
//! (`DEFAULTS`), its arms in the `Shape` methods (the compiler lists them),
//! its keys in `keys.rs`, and its placement in `starters.rs`.

mod keys;

use super::starters::{self, Mixture};
use crate::state::Plane;
use serde::{Deserialize, Serialize};

/// `[initial]` as parsed, every default filled in.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "keys::Keys", into = "keys::Keys")]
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
/// without contact from `seed` in `shape`; with a mixture (`size_ratio`
/// and `large_fraction`), that number fraction of them `size_ratio` times
/// larger.
#[derive(Debug, Clone, PartialEq)]
pub struct Random {
    pub count: usize,
    pub polydispersity: f64,
    pub seed: u64,
    pub shape: Shape,
    pub mixture: Option<Mixture>,
}

/// The random starters' shapes, sizes in metres (radii in reduced scenes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// `circle`: a disk of radius `disk_radius` (top view).
    Circle { disk_radius: f64 },
    /// `line`: a band of `band_length` across the slope and
    /// `band_thickness` along it (top view).
    Line { band_length: f64, band_thickness: f64 },
    /// `triangle`: a triangle resting on the slope, `triangle_base` along
    /// it and `triangle_height` high (side view). By default a right
    /// triangle, its vertical side upslope; with `front_angle_deg` its
    /// apex moves downslope along its top so that the front face rises at
    /// that angle (up to 90: the vertical side downslope), base, height
    /// and area kept.
    Triangle {
        triangle_base: f64,
        triangle_height: f64,
        front_angle_deg: Option<f64>,
    },
    /// `wedge`: the triangle extruded `wedge_width` across the slope, a
    /// heap resting on it (3D).
    Wedge {
        wedge_base: f64,
        wedge_height: f64,
        wedge_width: f64,
    },
    /// `layer`: the line's band extruded, a box resting on the slope
    /// `layer_length` along it, `layer_height` high and `layer_width`
    /// across it (3D).
    Layer {
        layer_length: f64,
        layer_height: f64,
        layer_width: f64,
    },
}

/// Each shape with its default sizes: the paper's small spheres.
pub const DEFAULTS: [Shape; 5] = [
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
        front_angle_deg: None,
    },
    // 2000 spheres at a volume fraction of 0.31, below random sequential
    // addition's 0.38.
    Shape::Wedge {
        wedge_base: 0.06,
        wedge_height: 0.03,
        wedge_width: 0.03,
    },
    // The wedge's volume and length along the slope, half its height.
    Shape::Layer {
        layer_length: 0.06,
        layer_height: 0.015,
        layer_width: 0.03,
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
            Shape::Wedge { .. } => "wedge",
            Shape::Layer { .. } => "layer",
        }
    }

    /// The plane the shape lies in, and what it fills (for messages).
    pub fn plane(&self) -> (Plane, &'static str) {
        match self {
            Shape::Circle { .. } => (Plane::Top, "a top-view disk"),
            Shape::Line { .. } => (Plane::Top, "a top-view band across the slope"),
            Shape::Triangle { .. } => (Plane::Side, "a side-view pile on the slope"),
            Shape::Wedge { .. } => (Plane::ThreeD, "a 3D heap on the slope"),
            Shape::Layer { .. } => (Plane::ThreeD, "a 3D layer on the slope"),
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
                ..
            } => vec![("triangle_base", triangle_base), ("triangle_height", triangle_height)],
            Shape::Wedge {
                wedge_base,
                wedge_height,
                wedge_width,
            } => vec![
                ("wedge_base", wedge_base),
                ("wedge_height", wedge_height),
                ("wedge_width", wedge_width),
            ],
            Shape::Layer {
                layer_length,
                layer_height,
                layer_width,
            } => vec![
                ("layer_length", layer_length),
                ("layer_height", layer_height),
                ("layer_width", layer_width),
            ],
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
                front_angle_deg,
            } => Shape::Triangle {
                triangle_base: triangle_base * k,
                triangle_height: triangle_height * k,
                front_angle_deg,
            },
            Shape::Wedge {
                wedge_base,
                wedge_height,
                wedge_width,
            } => Shape::Wedge {
                wedge_base: wedge_base * k,
                wedge_height: wedge_height * k,
                wedge_width: wedge_width * k,
            },
            Shape::Layer {
                layer_length,
                layer_height,
                layer_width,
            } => Shape::Layer {
                layer_length: layer_length * k,
                layer_height: layer_height * k,
                layer_width: layer_width * k,
            },
        }
    }

    /// What the spheres fill: their cross-sections in an area (2D shapes)
    /// or their volumes in a volume (3D).
    pub fn solid(&self) -> bool {
        matches!(self, Shape::Wedge { .. } | Shape::Layer { .. })
    }

    /// The share of the shape that spheres of these radii fill (area
    /// fraction, or volume fraction for a solid shape).
    pub fn fraction(&self, radius: &[f64]) -> f64 {
        let pi = std::f64::consts::PI;
        let filled: f64 = if self.solid() {
            radius.iter().map(|r| 4.0 / 3.0 * pi * r.powi(3)).sum()
        } else {
            radius.iter().map(|r| pi * r * r).sum()
        };
        filled / self.area()
    }

    /// Its area, or its volume for a solid shape.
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
                ..
            } => 0.5 * triangle_base * triangle_height,
            Shape::Wedge {
                wedge_base,
                wedge_height,
                wedge_width,
            } => 0.5 * wedge_base * wedge_height * wedge_width,
            Shape::Layer {
                layer_length,
                layer_height,
                layer_width,
            } => layer_length * layer_height * layer_width,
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
                front_angle_deg,
            } => {
                let front = front_angle_deg.map_or(String::new(), |deg| format!(", front at {deg} deg"));
                format!("triangle {triangle_base:.3} m x {triangle_height:.3} m{front}")
            }
            Shape::Wedge {
                wedge_base,
                wedge_height,
                wedge_width,
            } => format!("wedge {wedge_base:.3} m x {wedge_height:.3} m, {wedge_width:.3} m wide"),
            Shape::Layer {
                layer_length,
                layer_height,
                layer_width,
            } => format!("layer {layer_length:.3} m x {layer_height:.4} m, {layer_width:.3} m wide"),
        }
    }

    /// Places `r`'s spheres of mean radius `a` (SI sizes): positions and
    /// radii, or why it could not.
    pub fn place(&self, r: &Random, a: f64) -> Result<(Vec<[f64; 3]>, Vec<f64>), String> {
        let (n, poly, seed, mix) = (r.count, r.polydispersity, r.seed, r.mixture);
        match *self {
            Shape::Circle { disk_radius } => starters::disk(n, a, poly, mix, disk_radius, seed),
            Shape::Line {
                band_length,
                band_thickness,
            } => starters::band(n, a, poly, mix, band_length, band_thickness, seed),
            Shape::Triangle {
                triangle_base,
                triangle_height,
                front_angle_deg,
            } => {
                // The apex's y: above the rear corner (y = 0) by default.
                let apex = front_angle_deg.map_or(0.0, |deg| {
                    (triangle_height / deg.to_radians().tan() - triangle_base).clamp(-triangle_base, 0.0)
                });
                starters::triangle(n, a, poly, mix, [triangle_base, triangle_height, apex], seed)
            }
            Shape::Wedge {
                wedge_base,
                wedge_height,
                wedge_width,
            } => starters::wedge(n, a, poly, mix, [wedge_base, wedge_height, wedge_width], seed),
            Shape::Layer {
                layer_length,
                layer_height,
                layer_width,
            } => starters::layer(n, a, poly, mix, [layer_length, layer_height, layer_width], seed),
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
                mixture: None,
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
        let (polydispersity, seed, mixture) = self
            .random()
            .map_or((POLYDISPERSITY, SEED, None), |r| (r.polydispersity, r.seed, r.mixture));
        self.starter = Starter::Random(Random {
            count,
            polydispersity,
            seed,
            shape,
            mixture,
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

#[cfg(test)]
mod tests;
