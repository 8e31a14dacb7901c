//! The built-in scenes (`nadare run --preset NAME`) and how the paper's
//! runs read its sizes.

/// The embedded default: a few hundred spheres sliding in the top view.
pub const DEMO: &str = include_str!("demo.toml");
/// What errors and headers call the embedded default.
pub const DEMO_NAME: &str = "<embedded demo scene>";

/// How a preset reads the paper's size "(1 +- 0.05) s x 1e-3 m".
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reading {
    /// As the diameter (radius 0.5 s mm): the only reading in which the
    /// paper's band (2000 spheres, 10 particles thick, without contact) is
    /// possible (area fraction 0.45).
    Diameter,
    /// As the radius, as the paper writes it: its band would need area
    /// fraction 0.9, so the band is twice as thick.
    Radius,
}

impl Reading {
    pub fn name(self) -> &'static str {
        match self {
            Reading::Diameter => "diameter",
            Reading::Radius => "radius",
        }
    }
}

/// A built-in scene: `nadare run --preset NAME`.
#[derive(Debug, Clone, Copy)]
pub struct Preset {
    pub name: &'static str,
    /// For the paper's runs, how the paper's size is read.
    pub reading: Option<Reading>,
    pub summary: &'static str,
    pub text: &'static str,
}

macro_rules! paper {
    ($name:literal, $reading:ident, $summary:literal) => {
        Preset {
            name: $name,
            reading: Some(Reading::$reading),
            summary: $summary,
            text: include_str!(concat!($name, ".toml")),
        }
    };
}

/// Built-in scenes, by name. The paper's runs come under both readings of
/// its sizes: `circle-small` reads them as diameters, `circle-small-radius`
/// as radii (see [`Reading`]).
pub const PRESETS: &[Preset] = &[
    Preset {
        name: "demo",
        reading: None,
        summary: "300 spheres sliding in the top view (the default of `nadare run`)",
        text: DEMO,
    },
    Preset {
        name: "bench-circle-small",
        reading: None,
        summary: "the benchmark: the paper's small circular starter, 2000 spheres of 1 mm, 1 ms",
        text: include_str!("bench-circle-small.toml"),
    },
    Preset {
        name: "bench-side",
        reading: None,
        summary: "the side-view benchmark: a pressed pile, 500 spheres of 1 mm in a triangle of 90 radii, 6 flow times",
        text: include_str!("bench-side.toml"),
    },
    paper!("circle-small", Diameter, "paper, circular starter, small spheres"),
    paper!("circle-medium", Diameter, "paper, circular starter, medium spheres"),
    paper!("circle-large", Diameter, "paper, circular starter, large spheres"),
    paper!("line-small", Diameter, "paper, linear starter, small spheres"),
    paper!("line-medium", Diameter, "paper, linear starter, medium spheres"),
    paper!("line-large", Diameter, "paper, linear starter, large spheres"),
    paper!("side-small", Diameter, "paper, side view, small spheres"),
    paper!("side-medium", Diameter, "paper, side view, medium spheres"),
    paper!("side-large", Diameter, "paper, side view, large spheres"),
    paper!("circle-small-radius", Radius, "paper, circular starter, small spheres"),
    paper!(
        "circle-medium-radius",
        Radius,
        "paper, circular starter, medium spheres"
    ),
    paper!("circle-large-radius", Radius, "paper, circular starter, large spheres"),
    paper!("line-small-radius", Radius, "paper, linear starter, small spheres"),
    paper!("line-medium-radius", Radius, "paper, linear starter, medium spheres"),
    paper!("line-large-radius", Radius, "paper, linear starter, large spheres"),
    paper!("side-small-radius", Radius, "paper, side view, small spheres"),
    paper!("side-medium-radius", Radius, "paper, side view, medium spheres"),
    paper!("side-large-radius", Radius, "paper, side view, large spheres"),
    paper!(
        "3d-wedge-narrow-small-radius",
        Radius,
        "3D on a no-slip slope (rpy-wall), a ridge of 3333 small spheres 222 a wide"
    ),
    paper!(
        "3d-wedge-narrow-small",
        Diameter,
        "the 3333-sphere ridge with the sizes read as diameters (a = 0.5 mm, alpha a quarter)"
    ),
    paper!(
        "3d-wedge-small-radius",
        Radius,
        "3D on a no-slip slope (rpy-wall), a ridge of 10000 small spheres 667 a wide"
    ),
    paper!(
        "3d-layer-small-radius",
        Radius,
        "3D on a no-slip slope (rpy-wall), the line's band extruded: 10000 small spheres in a layer 6 a high, 40 a along the slope, 667 a across"
    ),
    paper!(
        "3d-wedge-small",
        Diameter,
        "the 10000-sphere ridge with the sizes read as diameters (a = 0.5 mm, alpha a quarter)"
    ),
    paper!(
        "3d-layer-short-small-radius",
        Radius,
        "the same layer's spheres 20 a along the slope and 12 a high"
    ),
    paper!(
        "3d-wedge-3e4-small-radius",
        Radius,
        "the same ridge 2000 a wide: 30000 spheres"
    ),
    paper!(
        "3d-wedge-1e5-small-radius",
        Radius,
        "the same ridge 6670 a wide: 100000 spheres"
    ),
];
