//! The missed-contact rule on a scripted problem: two free spheres
//! drifting at one velocity (so a step's own error is nil), whose
//! `missed` reports a set overlap until the candidate set is widened;
//! and the first step's reference velocity on a pair that starts
//! overlapping.

use super::*;
use crate::integrators::{Contact, Contacts, Integrator, Problem, Settings};

/// Radius, and the overlap (radii) `missed` reports at the first skin.
struct Scripted {
    a: f64,
    overlap: f64,
    /// Every skin the step asked candidates for, in radii.
    skins: Vec<f64>,
    /// The springs' compliance, and the pair's starting gap: a contact
    /// the candidate search reports (only the reference velocity's test
    /// sets it: the steps' diagonal holds none).
    compliance: f64,
    start_gap: Option<f64>,
}

impl Contacts for Scripted {
    fn shape(&self) -> (usize, usize) {
        (2, 2)
    }
    fn compliance(&self) -> f64 {
        self.compliance
    }
    fn record(&mut self, _: &[f64]) {}
    fn prepare(&mut self, _: &[f64]) {}
    fn external_force(&self, f: &mut [f64]) {
        f.copy_from_slice(&[0.0, 0.0, -1.0, -1.0]);
    }
    fn mobility(&mut self, f: &[f64], v: &mut [f64]) {
        v.iter_mut().zip(f).for_each(|(v, f)| *v = f / self.a);
    }
    fn candidates(&mut self, _: &[f64], _: f64, skin: f64, out: &mut Vec<Contact>) {
        self.skins.push(skin / self.a);
        out.clear();
        if let Some(gap) = self.start_gap {
            out.push(Contact {
                i: 0,
                j: Some(1),
                normal: [1.0, 0.0, 0.0],
                gap,
            });
        }
    }
    fn diagonal(&mut self, _: &[Contact], out: &mut Vec<f64>) {
        out.clear();
    }
    fn self_mobility(&self, out: &mut Vec<f64>) {
        *out = vec![1.0 / self.a; 2];
    }
    fn gaps(&self, _: &[f64], _: &[Contact], out: &mut Vec<f64>) {
        out.clear();
    }
    fn missed(&mut self, _: &[f64], _: &[Contact]) -> f64 {
        if self.skins.last().is_some_and(|&s| s <= SKIN) {
            self.overlap
        } else {
            0.0
        }
    }
    fn length_scale(&self) -> f64 {
        self.a
    }
}

impl Problem for Scripted {
    fn evaluations(&self) -> u64 {
        0
    }
    fn velocity(&mut self, _: &[f64], v: &mut [f64]) -> f64 {
        v.copy_from_slice(&[0.0, 0.0, -1.0 / self.a, -1.0 / self.a]);
        0.0
    }
    fn error_norm(&self, e: &[f64]) -> f64 {
        e.iter().fold(0.0, |m: f64, e| m.max(e.abs())) / self.a
    }
    fn fault(&mut self, _: &[f64]) -> f64 {
        0.0
    }
    fn fault_limit(&self) -> f64 {
        1.0
    }
    fn safe_step(&self) -> f64 {
        1.0
    }
    fn contacts(&mut self) -> Option<&mut dyn Contacts> {
        Some(self)
    }
}

/// One step at tolerance 0.1 radii with `overlap` missed: the skins asked
/// for, and the rejected trials.
fn step(method: Method, overlap: f64) -> (Vec<f64>, u64) {
    let mut p = Scripted {
        a: 2.0,
        overlap,
        skins: vec![],
        compliance: 0.0,
        start_gap: None,
    };
    let mut i = Implicit::new(
        &Settings {
            dt: 0.1,
            tolerance: 0.1,
        },
        method,
    );
    let mut y = vec![0.0, 10.0, 0.0, 0.0];
    i.advance(&mut p, &mut y, 1.0).unwrap();
    (p.skins, i.stats().rejected)
}

#[test]
fn a_missed_contact_over_a_tenth_of_the_tolerance_widens_the_set() {
    for method in [Method::Euler, Method::Extrapolated] {
        // 0.02 radii: over 0.1 x 0.1, under the tolerance itself.
        let (skins, rejected) = step(method, 0.02);
        assert_eq!(rejected, 1, "{method:?}");
        assert!(skins.contains(&(4.0 * SKIN)), "{method:?}: {skins:?}");
        // 0.005 radii is below it: the first set stands (the skin-0 call
        // is the first velocity's, before any step).
        let (skins, rejected) = step(method, 0.005);
        assert_eq!(rejected, 0, "{method:?}");
        assert!(skins.iter().all(|&s| s == SKIN || s == 0.0), "{method:?}: {skins:?}");
    }
}

#[test]
fn the_first_reference_velocity_has_the_starting_springs() {
    // A pair overlapping by 0.1 m at k = 100 N/m: 10 N apart, on top of
    // the unit weights, through the mobility 1 / a.
    for (compliance, push) in [(0.01, 5.0), (0.0, 0.0)] {
        let mut p = Scripted {
            a: 2.0,
            overlap: 0.0,
            skins: vec![],
            compliance,
            start_gap: Some(-0.1),
        };
        let v = step::explicit_velocity(&mut p, &[0.0, 1.9, 0.0, 0.0]);
        let want = [push, -push, -0.5, -0.5];
        for (v, w) in v.iter().zip(want) {
            assert!((v - w).abs() < 1e-12, "compliance {compliance}: {v} against {w}");
        }
    }
}

/// The next step's warm start takes each contact's force by its key, and
/// a new contact starts from none.
#[test]
fn the_warm_start_carries_forces_by_contact() {
    let contact = |i, j| Contact {
        i,
        j,
        normal: [0.0, 1.0, 0.0],
        gap: 0.0,
    };
    let before = [contact(0, Some(1)), contact(0, None), contact(2, Some(3))];
    let warm = step::keyed(&before, &[1.5, 2.5, 3.5]);
    let after = [contact(0, None), contact(2, Some(3)), contact(4, Some(5))];
    assert_eq!(step::warm_start(&after, &warm), [2.5, 3.5, 0.0]);
}
