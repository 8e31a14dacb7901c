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
