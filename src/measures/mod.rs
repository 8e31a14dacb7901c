//! Measures of one configuration: what `summary.csv` records (centroid,
//! front), and the per-frame measures of the two views: the top view's
//! heads (`heads.rs`) and the side view's pile, head, tail and frontal angle
//! (`side/`), on the density fields of `grid.rs`; size segregation along
//! the flow (`segregation.rs`); the height of a 3D avalanche's layer
//! (`height.rs`) and its slices along the slope (`slices.rs`).

pub mod grid;
pub mod heads;
pub mod height;
pub mod segregation;
pub mod side;
pub mod slices;

use crate::forces::ContactStats;

/// Forces and velocities of one configuration, as full 3D vectors.
pub struct Observation {
    pub position: Vec<[f64; 3]>,
    pub force: Vec<[f64; 3]>,
    pub velocity: Vec<[f64; 3]>,
    pub contacts: ContactStats,
}

/// One row of `summary.csv`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Summary {
    pub time: f64,
    pub step: u64,
    /// Last accepted step (s).
    pub dt: f64,
    /// Rejected steps so far.
    pub rejected: u64,
    /// Mean position of the centres.
    pub centroid: [f64; 3],
    /// The front: the most downslope centre (smallest y).
    pub front_y: f64,
    pub max_overlap_ratio: f64,
    pub elastic_energy: f64,
    /// Right-hand side evaluations so far.
    pub evaluations: u64,
}

/// Centroid and front (smallest y) of full 3D positions.
pub fn centroid_and_front(position: &[[f64; 3]]) -> ([f64; 3], f64) {
    let n = position.len() as f64;
    let mut c = [0.0; 3];
    let mut front = f64::INFINITY;
    for p in position {
        for d in 0..3 {
            c[d] += p[d] / n;
        }
        front = front.min(p[1]);
    }
    (c, front)
}

/// The front of a benchmark: the mean y of the `fraction` most downslope
/// spheres (at least one).
pub fn front_mean(position: &[[f64; 3]], fraction: f64) -> f64 {
    let mut y: Vec<f64> = position.iter().map(|p| p[1]).collect();
    let k = ((fraction * y.len() as f64).round() as usize).clamp(1, y.len());
    y.select_nth_unstable_by(k - 1, |a, b| a.total_cmp(b));
    y[..k].iter().sum::<f64>() / k as f64
}

impl Summary {
    pub fn new(
        time: f64,
        step: u64,
        dt: f64,
        stats: crate::integrators::Stats,
        position: &[[f64; 3]],
        contacts: &ContactStats,
    ) -> Self {
        let (centroid, front_y) = centroid_and_front(position);
        Summary {
            time,
            step,
            dt,
            rejected: stats.rejected,
            centroid,
            front_y,
            max_overlap_ratio: contacts.max_overlap_ratio,
            elastic_energy: contacts.elastic_energy,
            evaluations: stats.evaluations,
        }
    }
}
