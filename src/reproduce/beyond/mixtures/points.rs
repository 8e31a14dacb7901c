//! The mixtures run: each view's base scene, and the points (size ratio,
//! large fraction, reading, mobility) each ensemble is made at.

use crate::error::Result;
use crate::mobility::MobilityKind;
use crate::reproduce::{preset_name, PAPER_PRESETS_ARE_RANDOM};
use crate::scenes::starters::Mixture;
use crate::scenes::{Reading, Scene};

/// Size ratios and large fractions of the scan.
pub const RATIOS: [f64; 4] = [1.25, 1.5, 2.0, 3.0];
pub const FRACTIONS: [f64; 2] = [0.2, 0.5];
/// Where the checks are made: the radius reading, no hydrodynamic
/// interaction, and a run [`LONGER`] times as long, each at this ratio and
/// fraction.
pub const CHECK: (f64, f64) = (2.0, 0.2);
/// How much longer the long check runs than the preset.
pub const LONGER: f64 = 3.0;
/// The side view's pile: a quarter of the paper's, for ten samples a point.
pub const SIDE_COUNT: usize = 500;

/// The three views of the paper, each from its small spheres' preset.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum View {
    Circle,
    Line,
    Side,
}

impl View {
    pub const ALL: [View; 3] = [View::Circle, View::Line, View::Side];

    pub fn name(self) -> &'static str {
        match self {
            View::Circle => "circle",
            View::Line => "line",
            View::Side => "side",
        }
    }

    /// How the text names it.
    pub fn title(self) -> &'static str {
        match self {
            View::Circle => "top view, circular starter",
            View::Line => "top view, linear starter",
            View::Side => "side view",
        }
    }
}

/// One ensemble of the scan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point {
    pub view: View,
    pub ratio: f64,
    pub fraction: f64,
    pub reading: Reading,
    pub mobility: MobilityKind,
    /// The run's length over the preset's.
    pub length: f64,
}

impl Point {
    /// The scan's points of a view: every ratio and fraction in the
    /// diameter reading with `rpy`, then the three checks.
    pub fn all(view: View) -> Vec<Point> {
        let at = |ratio, fraction, reading, mobility, length| Point {
            view,
            ratio,
            fraction,
            reading,
            mobility,
            length,
        };
        let (rpy, diameter) = (MobilityKind::Rpy, Reading::Diameter);
        let mut v = vec![];
        for fraction in FRACTIONS {
            for ratio in RATIOS {
                v.push(at(ratio, fraction, diameter, rpy, 1.0));
            }
        }
        v.push(at(CHECK.0, CHECK.1, Reading::Radius, rpy, 1.0));
        v.push(at(CHECK.0, CHECK.1, diameter, MobilityKind::StokesDrag, 1.0));
        v.push(at(CHECK.0, CHECK.1, diameter, rpy, LONGER));
        v
    }

    /// The scan's main points (diameter reading, `rpy`, the preset's length).
    pub fn is_scan(&self) -> bool {
        self.reading == Reading::Diameter && self.mobility == MobilityKind::Rpy && self.length == 1.0
    }

    /// The ensemble's name in the work folder.
    pub fn name(&self) -> String {
        let mut name = format!("mix-{}-r{}-f{}", self.view.name(), self.ratio, self.fraction);
        if self.reading == Reading::Radius {
            name.push_str("-radius");
        }
        if self.mobility != MobilityKind::Rpy {
            name.push('-');
            name.push_str(self.mobility.name());
        }
        if self.length != 1.0 {
            name.push_str(&format!("-x{}", self.length));
        }
        name
    }

    /// The reading column of its rows: the reading, and the mobility where
    /// it is not `rpy`.
    pub fn reading(&self) -> String {
        match self.mobility {
            MobilityKind::Rpy => self.reading.name().to_string(),
            m => format!("{}, {}", self.reading.name(), m.name()),
        }
    }

    /// How the tables name it: the reading column, and a longer run's length.
    pub fn label(&self) -> String {
        if self.length == 1.0 {
            self.reading()
        } else {
            format!("{}, {} x longer", self.reading(), self.length)
        }
    }

    /// The mean cross-section of the mixture over one small sphere's.
    pub fn sections(&self) -> f64 {
        1.0 - self.fraction + self.fraction * self.ratio * self.ratio
    }

    /// The view's small-sphere preset with this mixture: the starter grown
    /// in every length by the square root of the mean section (and the
    /// side view's pile cut to [`SIDE_COUNT`] spheres, shrunk in
    /// proportion), so that the area fraction stays the preset's.
    pub fn scene(&self) -> Result<Scene> {
        let base = Scene::preset(&preset_name(self.view.name(), "small", self.reading))?;
        let mut config = base.config.clone();
        let r = config.initial.random_mut().expect(PAPER_PRESETS_ARE_RANDOM);
        let count = if self.view == View::Side { SIDE_COUNT } else { r.count };
        if count < r.count {
            config.hydrodynamics.direct();
        }
        let grow = (count as f64 / r.count as f64 * self.sections()).sqrt();
        r.count = count;
        r.shape = r.shape.scaled(grow);
        r.mixture = Some(Mixture {
            size_ratio: self.ratio,
            large_fraction: self.fraction,
        });
        config.hydrodynamics.mobility = self.mobility;
        config.run.t_end *= self.length;
        Scene::from_config(config, &base.source, &base.base)
    }

    /// What the ensemble is, for the table of runs.
    pub fn what(&self, scene: &Scene) -> String {
        let (starter, phi) = scene.starter().unwrap_or_default();
        format!(
            "{}-small{}: {} spheres in a {starter} (area fraction {phi:.2}), {:.0} % of them {} times larger, {}, {:.0} flow times",
            self.view.name(),
            if self.reading == Reading::Radius { "-radius" } else { "" },
            scene.initial.len(),
            100.0 * self.fraction,
            self.ratio,
            self.mobility.name(),
            scene.t_end / scene.flow_time()
        )
    }

    /// Above this radius (m) a sphere of the scene is large: the geometric
    /// mean of the two sizes.
    pub fn threshold(&self, scene: &Scene) -> f64 {
        scene.config.initial.radius * self.ratio.sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every point's scene is valid, keeps the preset's area fraction and
    /// holds the fraction of large spheres it names.
    #[test]
    fn every_point_builds_its_mixture_at_the_presets_area_fraction() {
        for view in View::ALL {
            let points = Point::all(view);
            assert_eq!(points.len(), 11);
            for p in points {
                let base = Scene::preset(&preset_name(view.name(), "small", p.reading)).unwrap();
                let (_, phi0) = base.starter().unwrap();
                let scene = p.scene().unwrap();
                let (_, phi) = scene.starter().unwrap();
                assert!(
                    (phi / phi0 - 1.0).abs() < 0.05,
                    "{}: area fraction {phi} against {phi0}",
                    p.name()
                );
                let t = p.threshold(&scene);
                let large = scene.initial.radius.iter().filter(|&&r| r > t).count();
                let n = scene.initial.len() as f64;
                assert!(
                    (large as f64 / n - p.fraction).abs() < 0.01,
                    "{}: {large} large of {n}",
                    p.name()
                );
                assert_eq!(scene.mobility, p.mobility);
            }
        }
    }
}
