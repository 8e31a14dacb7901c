use super::*;

fn parse(text: &str) -> Result<InitialConfig, String> {
    toml::from_str::<InitialConfig>(text).map_err(|e| e.to_string())
}

#[test]
fn a_key_of_another_starter_is_an_error_naming_its_starter() {
    let e = parse("kind = \"circle\"\nband_length = 0.3\n").unwrap_err();
    assert!(e.contains("initial.band_length belongs to the line starter"), "{e}");
    let e = parse("kind = \"file\"\npath = \"p.csv\"\nseed = 3\n").unwrap_err();
    assert!(e.contains("initial.seed belongs to the random starters"), "{e}");
    let e = parse("kind = \"triangle\"\npath = \"p.csv\"\n").unwrap_err();
    assert!(e.contains("initial.path belongs to initial.kind = \"file\""), "{e}");
    let e = parse("kind = \"spiral\"\n").unwrap_err();
    assert!(
        e.contains("unknown starter `spiral`; valid: file, circle, line, triangle"),
        "{e}"
    );
}

#[test]
fn defaults_fill_the_starters_own_keys_and_the_record_holds_only_those() {
    let c = parse("kind = \"line\"\nband_length = 0.5\n").unwrap();
    let r = c.random().unwrap();
    assert_eq!(
        r.shape,
        Shape::Line {
            band_length: 0.5,
            band_thickness: 0.04
        }
    );
    assert_eq!((r.count, r.seed), (COUNT, SEED));
    let written = toml::to_string(&c).unwrap();
    assert!(written.contains("band_thickness = 0.04"), "{written}");
    assert!(
        !written.contains("disk_radius") && !written.contains("triangle"),
        "{written}"
    );
    assert_eq!(parse(&written).unwrap(), c);
    assert_eq!(parse("").unwrap(), InitialConfig::default());
}

#[test]
fn a_mixture_has_both_keys_and_only_random_starters_take_it() {
    let c = parse("kind = \"circle\"\nsize_ratio = 2.0\nlarge_fraction = 0.25\n").unwrap();
    assert_eq!(
        c.random().unwrap().mixture,
        Some(Mixture {
            size_ratio: 2.0,
            large_fraction: 0.25
        })
    );
    let written = toml::to_string(&c).unwrap();
    assert_eq!(parse(&written).unwrap(), c, "{written}");
    let e = parse("size_ratio = 2.0\n").unwrap_err();
    assert!(e.contains("initial.size_ratio needs initial.large_fraction"), "{e}");
    let e = parse("kind = \"file\"\npath = \"p.csv\"\nlarge_fraction = 0.5\n").unwrap_err();
    assert!(
        e.contains("initial.large_fraction belongs to the random starters"),
        "{e}"
    );
    assert!(!toml::to_string(&InitialConfig::default())
        .unwrap()
        .contains("size_ratio"));
}

/// `front_angle_deg` moves the triangle's apex so that its front rises at
/// the angle given: the side view's own measure reads 45, 70 and 90
/// degrees off the starters, the record keeps the key only when given,
/// and angles the triangle cannot have, or other starters, are refused.
#[test]
fn the_triangles_front_rises_at_the_angle_given() {
    let a = 5e-4;
    for (front, want) in [(None, 45.0), (Some(70.0), 70.0), (Some(90.0), 90.0)] {
        let mut text = format!(
            "kind = \"triangle\"\ncount = 500\ntriangle_base = {}\ntriangle_height = {}\n",
            90.0 * a,
            90.0 * a
        );
        if let Some(deg) = front {
            text.push_str(&format!("front_angle_deg = {deg}\n"));
        }
        let c = parse(&text).unwrap();
        let written = toml::to_string(&c).unwrap();
        assert_eq!(written.contains("front_angle_deg"), front.is_some(), "{written}");
        assert_eq!(parse(&written).unwrap(), c);
        let (pos, radius) = c.random().unwrap().shape.place(c.random().unwrap(), a).unwrap();
        let s = crate::measures::side::profile(&pos, &radius).expect("a pile");
        // Measured: 44.7, 71.0 and 89.6 deg.
        assert!(
            (s.angle_fit_deg - want).abs() < 3.0,
            "{front:?}: fit {}",
            s.angle_fit_deg
        );
        // The highest sphere sits under the apex.
        let top = pos.iter().fold(pos[0], |t, p| if p[2] > t[2] { *p } else { t });
        let apex = 90.0 * a / want.to_radians().tan() - 90.0 * a;
        assert!(
            (top[1] - apex).abs() < 8.0 * a,
            "{front:?}: top at y = {}, apex {apex}",
            top[1]
        );
    }
    let e = parse("kind = \"triangle\"\nfront_angle_deg = 30\n").unwrap_err();
    assert!(e.contains("initial.front_angle_deg = 30 must lie between 45.0"), "{e}");
    let e = parse("kind = \"triangle\"\nfront_angle_deg = 95\n").unwrap_err();
    assert!(e.contains("must lie between"), "{e}");
    let e = parse("kind = \"wedge\"\nfront_angle_deg = 60\n").unwrap_err();
    assert!(
        e.contains("initial.front_angle_deg belongs to the triangle starter"),
        "{e}"
    );
    let e = parse("kind = \"file\"\npath = \"p.csv\"\nfront_angle_deg = 60\n").unwrap_err();
    assert!(
        e.contains("initial.front_angle_deg belongs to the triangle starter"),
        "{e}"
    );
}
