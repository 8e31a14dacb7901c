use super::pile::peaks;
use super::*;

const A: f64 = 1e-3;

/// Spheres of radius A on a hexagonal lattice (rows 2 A apart along the
/// slope, sqrt(3) A apart in height, touching), wherever a sphere fits
/// wholly under the height profile `top(y)`, for y in [y0, y1].
fn pile(y0: f64, y1: f64, top: impl Fn(f64) -> f64) -> Vec<[f64; 3]> {
    let mut pos = vec![];
    for row in 0..200 {
        let z = A + row as f64 * 3f64.sqrt() * A;
        let shift = if row % 2 == 1 { A } else { 0.0 };
        let mut y = y0 + shift;
        while y <= y1 {
            if z + A <= top(y) + 1e-12 {
                pos.push([0.0, y, z]);
            }
            y += 2.0 * A;
        }
    }
    pos
}

fn measure(pos: &[[f64; 3]]) -> SideProfile {
    profile(pos, &vec![A; pos.len()]).expect("a dense pile")
}

/// A wedge head (front face at `angle` degrees, 30 A high, its top
/// 30 A long) and behind it a tail two layers thick, 400 A long.
fn head_and_tail(angle: f64) -> (Vec<[f64; 3]>, f64) {
    let rise = 30.0 * A / angle.to_radians().tan();
    let head_end = rise + 30.0 * A;
    let pos = pile(0.0, head_end + 400.0 * A, |y| {
        if y < rise {
            y * angle.to_radians().tan()
        } else if y < head_end {
            30.0 * A
        } else {
            2.0 * A + 3f64.sqrt() * A
        }
    });
    (pos, head_end)
}

#[test]
fn a_wedge_head_with_a_tail_and_stragglers_behind_it() {
    let (mut pos, head_end) = head_and_tail(60.0);
    let spheres = pos.len();
    let (tail_rear, tail_spheres) = (head_end + 400.0 * A, pos.iter().filter(|p| p[1] > head_end).count());
    // Lone spheres left behind by the starter: a line rising upslope
    // from the tail's rear end to 100 A, higher than the head.
    for k in 1..=20 {
        pos.push([0.0, tail_rear + k as f64 * 3.0 * A, 5.0 * k as f64 * A]);
    }
    let s = measure(&pos);
    assert!((s.front_y - 0.0).abs() < 2.0 * A, "{}", s.front_y / A);
    assert!((s.head_height / A - 30.0).abs() < 2.0, "head {} a", s.head_height / A);
    assert!(s.head_y < head_end, "head at {} a", s.head_y / A);
    // The head ends where the wedge's top falls to the tail.
    assert!((s.head_rear_y - head_end).abs() < 5.0 * A, "{} a", s.head_rear_y / A);
    assert!(
        (s.tail_length / (400.0 * A) - 1.0).abs() < 0.05,
        "tail {} a",
        s.tail_length / A
    );
    assert!(
        (s.tail_thickness / A - 4.0).abs() < 1.0,
        "tail {} a thick",
        s.tail_thickness / A
    );
    assert!(
        s.tail_count.abs_diff(tail_spheres) < 20,
        "{} of {tail_spheres}",
        s.tail_count
    );
    // The 20 lone spheres, and perhaps a sphere at the wedge's thin tip.
    assert!((20..=22).contains(&s.stragglers), "{} stragglers", s.stragglers);
    assert_eq!(s.head_count + s.tail_count + s.stragglers, spheres + 20);
    assert!((s.angle_fit_deg - 60.0).abs() < 3.0, "fit {}", s.angle_fit_deg);
    // The chord runs from the front to the top's middle, shallower.
    let chord = s.head_height.atan2(s.head_y - s.front_y).to_degrees();
    assert!((s.angle_chord_deg - chord).abs() < 0.1 && s.angle_chord_deg < 60.0);
}

#[test]
fn a_clean_wedge_gives_its_angle() {
    for angle in [20.0, 35.0, 50.0, 60.0, 75.0] {
        let (pos, _) = head_and_tail(angle);
        let s = measure(&pos);
        assert!(
            (s.angle_fit_deg - angle).abs() < 3.0,
            "{angle}: fit {}",
            s.angle_fit_deg
        );
        assert!(
            (s.head_height / A - 30.0).abs() < 2.0,
            "{angle}: head {}",
            s.head_height / A
        );
        // The fitted segment the pictures draw spans the band fitted, in
        // the head's lower part.
        let (lo, hi) = s.fit_z;
        let h = s.head_height;
        assert!(
            0.1 * h <= lo && lo < hi && hi <= 0.7 * h,
            "{angle}: fit from {lo} to {hi}, head {h}"
        );
        // The outline the pictures draw tops out at the head.
        let top = s.outline.iter().map(|p| p.1).fold(0.0, f64::max);
        assert!(
            s.outline.len() > 100 && (top - h).abs() < 2.0 * A,
            "{angle}: outline of {} columns, top {top}",
            s.outline.len()
        );
    }
}

/// A head with a rounded nose (a half disk of radius 20 A on the slope)
/// ahead of a tail: the fit over 15-60 % of the height sees the steep
/// lower face, the chord a shallower line.
#[test]
fn a_rounded_nose() {
    let r = 20.0 * A;
    let pos = pile(0.0, 2.0 * r + 300.0 * A, |y| {
        if y < 2.0 * r {
            (r * r - (y - r).powi(2)).max(0.0).sqrt()
        } else {
            4.0 * A
        }
    });
    let s = measure(&pos);
    assert!((s.head_height / r - 1.0).abs() < 0.1, "{}", s.head_height / A);
    assert!((s.head_y - r).abs() < 4.0 * A, "{}", s.head_y / A);
    // The circle's front between 15 and 60 % of r rises at 60-80 degrees.
    assert!(
        s.angle_fit_deg > 55.0 && s.angle_fit_deg < 85.0,
        "fit {}",
        s.angle_fit_deg
    );
    assert!((s.angle_chord_deg - 45.0).abs() < 5.0, "chord {}", s.angle_chord_deg);
    assert!(
        (s.tail_length / (300.0 * A + r) - 1.0).abs() < 0.2,
        "tail {}",
        s.tail_length / A
    );
}

/// The starting triangle (highest at the rear, no tail): the head is
/// the whole pile, its top at the rear.
#[test]
fn a_pile_with_no_tail() {
    let pos = pile(0.0, 100.0 * A, |y| 0.6 * y);
    let s = measure(&pos);
    assert!(s.tail_length < 2.0 * A, "tail {}", s.tail_length / A);
    assert_eq!(s.tail_count, 0);
    assert!((s.head_height / (60.0 * A) - 1.0).abs() < 0.05, "{}", s.head_height / A);
    assert!(s.head_y > 95.0 * A);
    let slope = 0.6f64.atan().to_degrees();
    assert!((s.angle_fit_deg - slope).abs() < 3.0, "fit {}", s.angle_fit_deg);
    assert!((s.angle_chord_deg - slope).abs() < 3.0, "chord {}", s.angle_chord_deg);
}

/// A small bump running ahead of the head is part of the head's front,
/// not a head of its own; a higher remnant behind a tail does not take
/// the head from the front.
#[test]
fn the_head_is_the_front_maximum_that_stands_out() {
    let pos = pile(0.0, 700.0 * A, |y| {
        let y = y / A;
        A * if y < 10.0 {
            5.0
        } else if y < 20.0 {
            3.5
        } else if y < 60.0 {
            25.0
        } else if y < 400.0 {
            4.0
        } else {
            (60.0 - (y - 550.0).abs() * 0.5).max(4.0)
        }
    });
    let s = measure(&pos);
    assert!((s.head_height / A - 25.0).abs() < 2.0, "{}", s.head_height / A);
    assert!(s.head_y > 20.0 * A && s.head_y < 60.0 * A, "{}", s.head_y / A);
    assert!(s.head_rear_y < 70.0 * A, "{}", s.head_rear_y / A);
}

/// Late in a run the head is small: 9 radii high, 5 above a tail two
/// layers thick, with a 13-radius remnant far behind. The head is still
/// the small front maximum (its prominence, 5 radii, is at least the 4
/// radii asked and a quarter of the pile's height), not the remnant.
#[test]
fn a_small_head_ahead_of_a_higher_remnant() {
    let pos = pile(0.0, 600.0 * A, |y| {
        let y = y / A;
        A * if y < 30.0 {
            10.0
        } else if y < 450.0 {
            2.0 + 3f64.sqrt()
        } else {
            14.0
        }
    });
    let s = measure(&pos);
    assert!(s.head_y < 40.0 * A, "head at {} a", s.head_y / A);
    assert!((s.head_height / A - 9.0).abs() < 1.5, "head {} a", s.head_height / A);
}

/// Two spheres ahead of the pile are dense but far: they are not the
/// front.
#[test]
fn a_detached_cluster_is_not_the_front() {
    let mut pos = pile(0.0, 200.0 * A, |_| 10.0 * A);
    pos.push([0.0, -40.0 * A, A]);
    pos.push([0.0, -42.0 * A, A]);
    let s = measure(&pos);
    assert!(s.front_y.abs() < 2.0 * A, "{}", s.front_y / A);
    // The two, and perhaps the block's thin front corner.
    assert!((2..=4).contains(&s.stragglers), "{} stragglers", s.stragglers);
}

/// The starter itself: spheres placed at random without contact in a
/// right triangle (area fraction 0.39, loose, with holes): one pile, the
/// head its whole, its top at the vertical rear side, its front the
/// hypotenuse at 45 degrees.
#[test]
fn the_loose_starting_triangle_is_one_pile() {
    let (pos, radius) = crate::scenes::starters::triangle(500, A, 0.05, None, [90.0 * A, 90.0 * A, 0.0], 3).unwrap();
    let s = profile(&pos, &radius).unwrap();
    // Spheres fit wholly inside only a few radii behind the thin tip.
    assert!((s.front_y / A + 90.0).abs() < 5.0, "front {}", s.front_y / A);
    // The highest sphere that fits in the 45 degree top corner reaches
    // 90 - 1/tan(22.5 deg) = 87.6 radii.
    assert!((s.head_height / A - 87.6).abs() < 3.0, "head {}", s.head_height / A);
    // At the surface of so loose a packing the smoothed density falls
    // below the threshold within a radius: a few surface spheres read
    // as stragglers (26 of 500 here).
    assert!(
        s.tail_count == 0 && s.stragglers < 40,
        "{} tail, {} stragglers",
        s.tail_count,
        s.stragglers
    );
    assert!((s.angle_fit_deg - 45.0).abs() < 4.0, "fit {}", s.angle_fit_deg);
    assert!((s.angle_chord_deg - 45.0).abs() < 4.0, "chord {}", s.angle_chord_deg);
}

#[test]
fn peaks_and_their_prominence() {
    let h = [0.0, 1.0, 3.0, 2.0, 5.0, 5.0, 1.0, 4.0, 0.0];
    let p = peaks(&h, 0, h.len());
    assert_eq!(p, vec![(2, 1.0), (4, 5.0), (7, 3.0)]);
}
