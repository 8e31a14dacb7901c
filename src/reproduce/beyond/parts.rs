//! BEYOND.md's parts, one per open question, each with its own runs,
//! rows and text, so that `nadare reproduce --beyond-only --question NAME`
//! can answer one again and keep the others as they stand: their text
//! from the committed document, their rows from `results.csv`, their
//! lines of the Runs table.

use crate::error::{Error, Result};

/// One part of the document, in the document's order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Question {
    Law,
    Mixtures,
    ThreeD,
    Inertia,
    InertiaTop,
    InertiaLaw,
    Frontal,
    FrontalInertia,
}

impl Question {
    pub const ALL: [Question; 8] = [
        Question::Law,
        Question::Mixtures,
        Question::ThreeD,
        Question::Inertia,
        Question::InertiaTop,
        Question::InertiaLaw,
        Question::Frontal,
        Question::FrontalInertia,
    ];

    /// The name `--question` takes.
    pub fn name(self) -> &'static str {
        match self {
            Question::Law => "law",
            Question::Mixtures => "mixtures",
            Question::ThreeD => "3d",
            Question::Inertia => "inertia",
            Question::InertiaTop => "inertia-top",
            Question::InertiaLaw => "inertia-law",
            Question::Frontal => "frontal",
            Question::FrontalInertia => "frontal-inertia",
        }
    }

    /// How its text begins (its section writes its heading from this):
    /// where a kept part is cut from the document.
    pub fn start(self) -> &'static str {
        match self {
            Question::Law => "## 1. What sets the head count and size\n",
            Question::Mixtures => "## 2. Size mixtures: which spheres lead?\n",
            Question::ThreeD => "## 3. A three-dimensional avalanche\n",
            Question::Inertia => "\n## 4. Particle inertia\n",
            Question::InertiaTop => "\n### The top view with inertia\n",
            Question::InertiaLaw => "\n### The line's law with inertia\n",
            Question::Frontal => "\n### The frontal angle over ",
            Question::FrontalInertia => "\n### The frontal angle at finite St\n",
        }
    }

    /// Whether a row of `results.csv` (by its figure and reading) is this
    /// part's: the long runs' rows are the two frontal parts', by dynamics.
    pub fn owns_row(self, figure: &str, reading: &str) -> bool {
        let frontal = figure == "frontal-angle-long";
        match self {
            Question::Law => figure == "beyond-law",
            Question::Mixtures => figure == "beyond-mixture",
            Question::ThreeD => figure == "beyond-3d",
            Question::Inertia => figure == "beyond-inertia",
            Question::InertiaTop => figure == super::inertia_top::FIGURE,
            Question::InertiaLaw => figure == super::inertia_law::FIGURE,
            Question::Frontal => frontal && !super::frontal::finite_reading(reading),
            Question::FrontalInertia => frontal && super::frontal::finite_reading(reading),
        }
    }

    /// Whether an ensemble (a line of the Runs table, by its name) is this
    /// part's.
    pub fn owns_ensemble(self, name: &str) -> bool {
        let long = name.starts_with("beyond-inertia-long");
        let top = name.starts_with("beyond-inertia-top-");
        let law = name.starts_with("beyond-inertia-law-");
        match self {
            Question::Law => name.starts_with("line-small"),
            Question::Mixtures => name.starts_with("mix-"),
            Question::ThreeD => name.starts_with("3d-"),
            Question::Inertia => name.starts_with("beyond-inertia-") && !long && !top && !law,
            Question::InertiaTop => top,
            Question::InertiaLaw => law,
            Question::Frontal => long && !super::frontal::finite_ensemble(name),
            Question::FrontalInertia => long && super::frontal::finite_ensemble(name),
        }
    }
}

/// The questions `--question` names (comma separated); all of them for
/// an empty list.
pub fn select(names: &[String]) -> Result<Vec<Question>> {
    if names.is_empty() {
        return Ok(Question::ALL.to_vec());
    }
    let mut out = vec![];
    for n in names {
        let q = Question::ALL
            .into_iter()
            .find(|q| q.name() == n)
            .ok_or_else(|| Error::Unknown {
                what: "question",
                name: n.clone(),
                valid: Question::ALL.map(Question::name).join(", "),
            })?;
        if !out.contains(&q) {
            out.push(q);
        }
    }
    Ok(out)
}

/// Where the Runs table begins.
pub const RUNS: &str = "\n## Runs\n";

/// A kept part's text, cut from the document `doc` (`path` for errors).
pub fn kept_text(doc: &str, q: Question, path: &std::path::Path) -> Result<String> {
    let missing = |what: &str| Error::Invalid {
        path: path.into(),
        key: "--question".into(),
        message: format!(
            "{what}: the parts not asked for are kept from this document; run every question once \
             (without --question) first"
        ),
    };
    let begin = doc
        .find(q.start())
        .ok_or_else(|| missing(&format!("no part `{}`", q.name())))?;
    let next = Question::ALL
        .iter()
        .skip_while(|&&p| p != q)
        .skip(1)
        .map(|p| p.start())
        .chain([RUNS])
        .find_map(|s| doc[begin + 1..].find(s).map(|k| k + begin + 1))
        .ok_or_else(|| missing("no Runs table"))?;
    Ok(doc[begin..next].to_string())
}

/// The Runs table's lines of the kept parts, from the document `doc`.
pub fn kept_runs(doc: &str, keep: impl Fn(&str) -> bool) -> Vec<String> {
    let Some(at) = doc.find(RUNS) else { return vec![] };
    doc[at..]
        .lines()
        .filter(|l| l.starts_with("| ") && !l.starts_with("| ensemble |"))
        .filter(|l| {
            let name = l.trim_start_matches("| ").split(" |").next().unwrap_or("");
            keep(name)
        })
        .map(str::to_string)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    /// A document of every part, as the sections write them.
    fn doc() -> String {
        let mut d = String::from("# Beyond the paper\n\nintro\n\n");
        for q in Question::ALL {
            d.push_str(q.start());
            d.push_str(&format!("text of {}\n", q.name()));
        }
        d.push_str(RUNS);
        d.push_str("\n| ensemble | samples |\n|---|---|\n| line-small-L175-N500 | 3 |\n| mix-side-r2-f0.2 | 10 |\n");
        d.push_str("| beyond-inertia-st10.00 | 5 |\n| beyond-inertia-long-od | 5 |\n\nnote\n");
        d
    }

    #[test]
    fn a_kept_part_is_cut_where_it_and_the_next_begin() {
        let d = doc();
        for q in Question::ALL {
            let t = kept_text(&d, q, Path::new("B.md")).unwrap();
            assert_eq!(t, format!("{}text of {}\n", q.start(), q.name()), "{q:?}");
        }
        // The parts, put back together, are the document up to its runs.
        let all: String = Question::ALL
            .iter()
            .map(|&q| kept_text(&d, q, Path::new("B.md")).unwrap())
            .collect();
        assert!(d.contains(&all));
        assert!(d[d.find(&all).unwrap() + all.len()..].starts_with(RUNS));
    }

    #[test]
    fn each_runs_line_and_row_belongs_to_one_part() {
        let d = doc();
        let of =
            |name: &str| -> Vec<Question> { Question::ALL.into_iter().filter(|q| q.owns_ensemble(name)).collect() };
        assert_eq!(of("line-small-L175-N500"), [Question::Law]);
        assert_eq!(of("mix-side-r2-f0.2"), [Question::Mixtures]);
        assert_eq!(of("3d-wedge-small-radius"), [Question::ThreeD]);
        assert_eq!(of("3d-wedge-3e4-small-radius"), [Question::ThreeD]);
        assert_eq!(of("3d-layer-small-radius"), [Question::ThreeD]);
        assert_eq!(of("beyond-inertia-st10.00"), [Question::Inertia]);
        assert_eq!(of("beyond-inertia-top-line-od"), [Question::InertiaTop]);
        assert_eq!(of("beyond-inertia-law-L700-st1.000"), [Question::InertiaLaw]);
        assert_eq!(of("beyond-inertia-long-od-f70"), [Question::Frontal]);
        assert_eq!(of("beyond-inertia-long-st68.74"), [Question::Frontal]);
        assert_eq!(of("beyond-inertia-long-st1.000-f90"), [Question::FrontalInertia]);
        assert_eq!(of("beyond-inertia-long-st10.00"), [Question::FrontalInertia]);
        let kept = kept_runs(&d, |n| !Question::Inertia.owns_ensemble(n));
        assert_eq!(kept.len(), 3);
        assert!(kept.iter().all(|l| !l.contains("st10.00")), "{kept:?}");
        for (fig, reading) in [
            ("beyond-law", "L/W"),
            ("beyond-mixture", "R = 2"),
            ("beyond-3d", "rpy-wall"),
            ("beyond-inertia", "St = 1.000"),
            ("beyond-inertia-top", "line, St = 1.000"),
            ("beyond-inertia-law", "line, St = 1.000"),
            ("frontal-angle-long", "overdamped, 45 deg front"),
            ("frontal-angle-long", "St = 68.74, 90 deg front"),
            ("frontal-angle-long", "St = 1.000, 70 deg front"),
            ("frontal-angle-long", "St = 10.00, 45 deg front"),
        ] {
            let owners: Vec<Question> = Question::ALL.into_iter().filter(|q| q.owns_row(fig, reading)).collect();
            assert_eq!(owners.len(), 1, "{fig}, {reading}");
            let finite = reading.starts_with("St = 1.000") || reading.starts_with("St = 10.00");
            assert_eq!(
                owners[0] == Question::FrontalInertia,
                fig.starts_with("frontal") && finite
            );
        }
    }

    #[test]
    fn questions_by_name_and_a_missing_part_named() {
        let names = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        assert_eq!(select(&[]).unwrap(), Question::ALL);
        assert_eq!(
            select(&names(&["3d", "law", "3d"])).unwrap(),
            [Question::ThreeD, Question::Law]
        );
        let e = select(&names(&["inertial"])).unwrap_err().to_string();
        assert!(e.contains("inertial") && e.contains("frontal"), "{e}");
        let cut = doc().replace(Question::Mixtures.start(), "");
        let e = kept_text(&cut, Question::Mixtures, Path::new("B.md"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("B.md") && e.contains("mixtures"), "{e}");
    }
}
