//! Section 3's answer, from its rows: the fingers against the top view's
//! law, the layer against the ridge and the two readings of the sizes.

use super::three_d::{ENSEMBLES, FOLLOW_UP_ANGLE, TOP_VIEW_SPACING};
use super::three_d_rows::Start;
use crate::reproduce::results::{number, Row};
use std::fmt::Write as _;

/// The answer from the rows.
pub(super) fn answer(rows: &[Row]) -> String {
    // A quantity by its name, less what its name adds in parentheses.
    let get = |q: &str, s: &Start| {
        let reading = s.reading();
        rows.iter()
            .find(|r| r.reading == reading && (r.quantity == q || r.quantity.starts_with(&format!("{q} ("))))
            .map_or((f64::NAN, f64::NAN), |r| (r.ours, r.spread))
    };
    let pm = |(v, s): (f64, f64)| format!("{} +- {}", number(v), number(s));
    // Each quantity for every ensemble, as "v +- s (label)", joined.
    let each = |q: &str| {
        ENSEMBLES
            .iter()
            .map(|e| format!("{} ({})", pm(get(q, e)), e.label()))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let fingers = "fingers per 100 a across the slope";
    let ridges: Vec<&Start> = ENSEMBLES.iter().filter(|e| !e.layer && !e.diameter).collect();
    let per: Vec<(f64, f64)> = ridges.iter().map(|e| get(fingers, e)).collect();
    let same = per.iter().all(|p| per.iter().all(|q| (p.0 - q.0).abs() <= p.1 + q.1));
    // How many ensembles put the spacing over `q`'s length within the top
    // view's law.
    let within = |q: &str| {
        ENSEMBLES
            .iter()
            .map(|e| get(q, e))
            .filter(|r| r.0 + r.1 >= TOP_VIEW_SPACING.0 && r.0 - r.1 <= TOP_VIEW_SPACING.1)
            .count()
    };
    let (thick, high, long) = (
        "finger spacing / mean layer height",
        "finger spacing / the starter's height",
        "finger spacing / the starter's length along the slope",
    );
    let below = ENSEMBLES.iter().all(|e| {
        let (v, s) = get("slices: frontal angle, chord", e);
        v + s < FOLLOW_UP_ANGLE
    });
    // Slowing: every ensemble's front in the last frame below 0.8 of its
    // second half's mean speed.
    let slowing = ENSEMBLES
        .iter()
        .all(|e| get("front speed / U0, last frame", e).0 < 0.8 * get("front speed / U0", e).0);
    let pairs = heights(&get);
    let mut md = String::from("\n**Answer.** ");
    writeln!(
        md,
        "Fingers per 100 a across the slope: {}; those of the ridges read as radii are {}. Their spacing over \
         the layer's mean height: {} ({} of {} ensembles within the top view's {:.1}-{:.1} W); over the \
         starter's height: {} ({} within); over its length along the slope, the top view's W: {} ({} within).{} \
         {}: the front's speed is {} U0 over the second half and {} in the last frame, and the fingers per 100 \
         a {} and {}. Along the slope, the side projection holds a head and tail by the side view's criterion \
         in {} of the second half's frames. The frontal angle of slices 4 a thick is {} degrees by the fit and \
         {} by the chord, {} the follow-up's ~{FOLLOW_UP_ANGLE:.0} degrees, on heads {} a high in the slices \
         over a layer {} a thick on average.{}",
        each(fingers),
        if same {
            "the same within their spreads at every width: the count grows in proportion to the ridge's width L, \
             as the top view's count ~ L / W"
        } else {
            "not all the same within their spreads: the count does not grow in proportion to the ridge's width, \
             or these samples cannot tell (more samples would)"
        },
        each(thick),
        within(thick),
        ENSEMBLES.len(),
        TOP_VIEW_SPACING.0,
        TOP_VIEW_SPACING.1,
        each(high),
        within(high),
        each(long),
        within(long),
        [pairs.as_str(), &readings(&get)].concat(),
        if slowing {
            "The flow is not steady by 36 flow times"
        } else {
            "The front holds its speed"
        },
        each("front speed / U0"),
        each("front speed / U0, last frame"),
        each(fingers),
        each("fingers per 100 a across the slope, last frame"),
        each("side projection: frames with a head and tail"),
        each("slices: frontal angle, fit"),
        each("slices: frontal angle, chord"),
        if below { "all below" } else { "not all below" },
        each("slices: head height / a"),
        each("layer mean height / a"),
        lengths(&pairs),
    )
    .unwrap();
    md
}

/// Each layer against the ridge of its spheres and reading that shares one
/// of its legs: whether the other leg (the starting height, or the length
/// along the slope) sets the fingers' spacing.
fn heights(get: &dyn Fn(&str, &Start) -> (f64, f64)) -> String {
    let mut md = String::new();
    for l in ENSEMBLES.iter().filter(|e| e.layer) {
        let Some(r) = ENSEMBLES
            .iter()
            .find(|r| !r.layer && r.diameter == l.diameter && r.spheres == l.spheres)
        else {
            continue;
        };
        let (leg, ratio) = if l.length == r.length {
            ("height", l.height / r.height)
        } else if l.height == r.height {
            ("length along the slope", l.length / r.length)
        } else {
            continue;
        };
        let gap = "finger spacing / a";
        let ((gl, sl), (gr, sr)) = (get(gap, l), get(gap, r));
        let verdict = if (gl - gr).abs() <= sl + sr {
            format!(
                "the same within their spreads (ratio {}), where a spacing in proportion to the starting {leg} \
                 would change {ratio:.2} times: the starting {leg} does not set it",
                number(gl / gr),
            )
        } else {
            format!(
                "apart by more than their spreads: the spacing changes {} times for a {ratio:.2} times starting \
                 {leg}",
                number(gl / gr)
            )
        };
        write!(
            md,
            " The layer {:.0} a long and {:.0} a high against the ridge {:.0} a long and {:.0} a high, both of {} \
             spheres: finger spacing {} a against {} a, {verdict}; fingers per 100 a {} against {}.",
            l.length,
            l.height,
            r.length,
            r.height,
            l.spheres,
            number(gl),
            number(gr),
            number(get("fingers per 100 a across the slope", l).0),
            number(get("fingers per 100 a across the slope", r).0),
        )
        .unwrap();
    }
    md
}

/// The quantities a reading of the sizes is compared on.
const BY_READING: [&str; 5] = [
    "finger spacing / a",
    "fingers per 100 a across the slope",
    "front speed / U0",
    "slices: frontal angle, fit",
    "head profile: peak height / a",
];

/// A ridge read as diameters against the same ridge read as radii: whether
/// alpha, a quarter there, changes the fingers.
fn readings(get: &dyn Fn(&str, &Start) -> (f64, f64)) -> String {
    let mut md = String::new();
    for d in ENSEMBLES.iter().filter(|e| e.diameter) {
        let Some(r) = ENSEMBLES
            .iter()
            .find(|r| !r.diameter && !r.layer && r.spheres == d.spheres && r.width == d.width)
        else {
            continue;
        };
        let pm = |(v, s): (f64, f64)| format!("{} +- {}", number(v), number(s));
        let (mut same, mut listed) = (0, vec![]);
        for q in BY_READING {
            let (x, y) = (get(q, d), get(q, r));
            same += usize::from((x.0 - y.0).abs() <= x.1 + y.1);
            listed.push(format!("{q} {} against {}", pm(x), pm(y)));
        }
        write!(
            md,
            " Read as diameters, the ridge of {} spheres against the same ridge read as radii (the same seeds, so \
             the same placement in radii: each pair of samples differs in alpha alone): {}; {same} of {} the same \
             within their spreads{}.",
            d.spheres,
            listed.join(", "),
            BY_READING.len(),
            if same == BY_READING.len() {
                ", so alpha does not set them (as in the top view, section 1)"
            } else {
                ""
            }
        )
        .unwrap();
    }
    md
}

/// What the starters leave open: their one length along the slope, or,
/// where layers halve each leg and the spacing stays within its spreads
/// both times, that neither leg sets it.
fn lengths(pairs: &str) -> String {
    let first = ENSEMBLES[0].length;
    if ENSEMBLES.iter().all(|e| e.length == first) {
        format!(
            " Every starter here is {first:.0} a long along the slope: starters of other lengths would tell \
             whether that length sets the fingers' spacing."
        )
    } else if ["height", "length along the slope"]
        .iter()
        .all(|leg| pairs.contains(&format!("the starting {leg} does not set it")))
    {
        " Halving the starter's height and, apart, its length leaves the fingers' spacing within its spreads: \
         neither leg of the starter sets it."
            .into()
    } else {
        String::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each layer against its ridge (one as long, one as high): spacings
    /// within their spreads say the leg they differ in does not set it;
    /// apart, they say by how much it changes.
    #[test]
    fn the_layer_is_read_against_the_ridge_of_its_spheres() {
        let with = |layer: (f64, f64)| {
            heights(&move |q: &str, s: &Start| match (q, s.layer) {
                ("finger spacing / a", true) => layer,
                ("finger spacing / a", false) => (30.0, 2.0),
                _ => (3.0, 0.1),
            })
        };
        let same = with((33.0, 2.0));
        assert!(
            same.contains("the starting height does not set it")
                && same.contains("layer 40 a long and 6 a high against the ridge 40 a long and 12 a high")
                && same.contains("the starting length along the slope does not set it")
                && same.contains("layer 20 a long and 12 a high"),
            "{same}"
        );
        let apart = with((15.0, 1.0));
        assert!(
            apart.contains("changes 0.5000 times for a 0.50 times starting height")
                && apart.contains("changes 0.5000 times for a 0.50 times starting length along the slope"),
            "{apart}"
        );
    }

    /// With both legs halved and the spacing kept, neither sets it; with one
    /// apart, nothing is concluded.
    #[test]
    fn neither_leg_is_said_to_set_the_spacing_only_when_both_were_halved_in_vain() {
        let both = "the starting height does not set it; the starting length along the slope does not set it";
        assert!(lengths(both).contains("neither leg of the starter sets it"));
        assert_eq!(lengths("the starting height does not set it"), "");
    }

    /// Read as diameters against radii: all five within their spreads say
    /// alpha does not set them; one apart, and the verdict is not drawn.
    #[test]
    fn the_diameter_reading_is_read_against_the_radius_reading() {
        let with = |spacing: f64| {
            readings(&move |q: &str, s: &Start| match (q, s.diameter) {
                ("finger spacing / a", true) => (spacing, 1.0),
                _ => (30.0, 1.0),
            })
        };
        let same = with(31.5);
        assert!(
            same.contains("5 of 5 the same") && same.contains("alpha does not set them"),
            "{same}"
        );
        let apart = with(40.0);
        assert!(
            apart.contains("4 of 5 the same") && !apart.contains("does not set"),
            "{apart}"
        );
        assert!(
            apart.contains("finger spacing / a 40.00 +- 1.000 against 30.00 +- 1.000"),
            "{apart}"
        );
    }
}
