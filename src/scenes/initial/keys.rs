//! `[initial]` as written, and the typed starter it becomes: which keys
//! are whose.

use super::{InitialConfig, Mixture, Random, Starter, COUNT, DEFAULTS, POLYDISPERSITY, RADIUS, SEED};
use crate::scenes::Shape;
use serde::{Deserialize, Serialize};

/// `[initial]` as written: every key optional, so that the starter can be
/// told which keys are its own.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct Keys {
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
    size_ratio: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    large_fraction: Option<f64>,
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
    #[serde(skip_serializing_if = "Option::is_none")]
    front_angle_deg: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    wedge_base: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    wedge_height: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    wedge_width: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    layer_length: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    layer_height: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    layer_width: Option<f64>,
}

impl Keys {
    /// The size keys that were given, with their values.
    fn sizes(&self) -> [(&'static str, Option<f64>); 11] {
        [
            ("disk_radius", self.disk_radius),
            ("band_length", self.band_length),
            ("band_thickness", self.band_thickness),
            ("triangle_base", self.triangle_base),
            ("triangle_height", self.triangle_height),
            ("wedge_base", self.wedge_base),
            ("wedge_height", self.wedge_height),
            ("wedge_width", self.wedge_width),
            ("layer_length", self.layer_length),
            ("layer_height", self.layer_height),
            ("layer_width", self.layer_width),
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
        if k.front_angle_deg.is_some() && kind != "triangle" {
            return Err(foreign("front_angle_deg", "the triangle starter"));
        }
        if kind == "file" {
            for (key, given) in [
                ("count", k.count.is_some()),
                ("polydispersity", k.polydispersity.is_some()),
                ("seed", k.seed.is_some()),
                ("size_ratio", k.size_ratio.is_some()),
                ("large_fraction", k.large_fraction.is_some()),
            ] {
                if given {
                    return Err(foreign(
                        key,
                        "the random starters (circle, line, triangle, wedge, layer)",
                    ));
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
        let size = |key: &str| -> f64 {
            let given = k.sizes().into_iter().find(|(k, _)| *k == key).and_then(|(_, v)| v);
            let fallback = own.iter().find(|(k, _)| *k == key).map(|(_, v)| *v);
            given.or(fallback).expect("a shape's own keys have defaults")
        };
        if let Some((key, _)) = k
            .sizes()
            .into_iter()
            .find(|(key, v)| v.is_some() && !own.iter().any(|(k, _)| k == key))
        {
            return Err(foreign(key, &format!("the {} starter", owner(key))));
        }
        let shape = sized(default, &size, k.front_angle_deg)?;
        let mixture = match (k.size_ratio, k.large_fraction) {
            (None, None) => None,
            (Some(size_ratio), Some(large_fraction)) => Some(Mixture {
                size_ratio,
                large_fraction,
            }),
            (Some(_), None) => return Err("initial.size_ratio needs initial.large_fraction: a mixture has both".into()),
            (None, Some(_)) => return Err("initial.large_fraction needs initial.size_ratio: a mixture has both".into()),
        };
        Ok(InitialConfig {
            radius,
            starter: Starter::Random(Random {
                count: k.count.unwrap_or(COUNT),
                polydispersity: k.polydispersity.unwrap_or(POLYDISPERSITY),
                seed: k.seed.unwrap_or(SEED),
                shape,
                mixture,
            }),
        })
    }
}

/// The starter `default`'s shape with its sizes from `size` (given, or
/// its defaults).
fn sized(default: &Shape, size: &dyn Fn(&str) -> f64, front_angle_deg: Option<f64>) -> Result<Shape, String> {
    Ok(match default {
        Shape::Circle { .. } => Shape::Circle {
            disk_radius: size("disk_radius"),
        },
        Shape::Line { .. } => Shape::Line {
            band_length: size("band_length"),
            band_thickness: size("band_thickness"),
        },
        Shape::Triangle { .. } => {
            let (base, height) = (size("triangle_base"), size("triangle_height"));
            Shape::Triangle {
                triangle_base: base,
                triangle_height: height,
                front_angle_deg: front_angle_deg.map(|deg| front_angle(deg, base, height)).transpose()?,
            }
        }
        Shape::Wedge { .. } => Shape::Wedge {
            wedge_base: size("wedge_base"),
            wedge_height: size("wedge_height"),
            wedge_width: size("wedge_width"),
        },
        Shape::Layer { .. } => Shape::Layer {
            layer_length: size("layer_length"),
            layer_height: size("layer_height"),
            layer_width: size("layer_width"),
        },
    })
}

/// `initial.front_angle_deg`, checked: from the right triangle's front
/// (the apex above the rear corner) to vertical (above the front corner).
fn front_angle(deg: f64, base: f64, height: f64) -> Result<f64, String> {
    let least = height.atan2(base).to_degrees();
    // The bound to round-off: atan2 of equal legs may come out above 45.
    if deg >= least - 1e-9 && deg <= 90.0 {
        Ok(deg)
    } else {
        Err(format!(
            "initial.front_angle_deg = {deg} must lie between {least:.1} (the right triangle's front, its apex above the rear corner) and 90 (a vertical front)"
        ))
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
                k.size_ratio = r.mixture.map(|m| m.size_ratio);
                k.large_fraction = r.mixture.map(|m| m.large_fraction);
                if let Shape::Triangle { front_angle_deg, .. } = r.shape {
                    k.front_angle_deg = front_angle_deg;
                }
                for (key, v) in r.shape.sizes() {
                    let slot = match key {
                        "disk_radius" => &mut k.disk_radius,
                        "band_length" => &mut k.band_length,
                        "band_thickness" => &mut k.band_thickness,
                        "triangle_base" => &mut k.triangle_base,
                        "triangle_height" => &mut k.triangle_height,
                        "wedge_base" => &mut k.wedge_base,
                        "wedge_height" => &mut k.wedge_height,
                        "wedge_width" => &mut k.wedge_width,
                        "layer_length" => &mut k.layer_length,
                        "layer_height" => &mut k.layer_height,
                        _ => &mut k.layer_width,
                    };
                    *slot = Some(v);
                }
            }
        }
        k
    }
}
