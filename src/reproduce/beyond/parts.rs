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
    Frontal,
}

impl Question {
    pub const ALL: [Question; 6] = [
        Question::Law,
        Question::Mixtures,
        Question::ThreeD,
        Question::Inertia,
        Question::InertiaTop,
        Question::Frontal,
    ];

    /// The name `--question` takes.
    pub fn name(self) -> &'static str {
        match self {
            Question::Law => "law",
            Question::Mixtures => "mixtures",
            Question::ThreeD => "3d",
            Question::Inertia => "inertia",
            Question::InertiaTop => "inertia-top",
            Question::Frontal => "frontal",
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
            Question::Frontal => "\n### The frontal angle over ",
        }
    }

    /// Whether a row of `results.csv` (by its figure) is this part's.
    pub fn owns_figure(self, figure: &str) -> bool {
        figure
            == match self {
                Question::Law => "beyond-law",
                Question::Mixtures => "beyond-mixture",
                Question::ThreeD => "beyond-3d",
                Question::Inertia => "beyond-inertia",
                Question::InertiaTop => super::inertia_top::FIGURE,
                Question::Frontal => "frontal-angle-long",
            }
    }

    /// Whether an ensemble (a line of the Runs table, by its name) is this
    /// part's.
    pub fn owns_ensemble(self, name: &str) -> bool {
        let long = name.starts_with("beyond-inertia-long");
        let top = name.starts_with("beyond-inertia-top-");
        match self {
            Question::Law => name.starts_with("line-small"),
            Question::Mixtures => name.starts_with("mix-"),
            Question::ThreeD => name.starts_with("beyond-3d-"),
            Question::Inertia => name.starts_with("beyond-inertia-") && !long && !top,
            Question::InertiaTop => top,
            Question::Frontal => long,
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
        assert_eq!(of("beyond-3d-rpy-wall"), [Question::ThreeD]);
        assert_eq!(of("beyond-inertia-st10.00"), [Question::Inertia]);
        assert_eq!(of("beyond-inertia-top-line-od"), [Question::InertiaTop]);
        assert_eq!(of("beyond-inertia-long-od-f70"), [Question::Frontal]);
        let kept = kept_runs(&d, |n| !Question::Inertia.owns_ensemble(n));
        assert_eq!(kept.len(), 3);
        assert!(kept.iter().all(|l| !l.contains("st10.00")), "{kept:?}");
        for fig in [
            "beyond-law",
            "beyond-mixture",
            "beyond-3d",
            "beyond-inertia",
            "beyond-inertia-top",
            "frontal-angle-long",
        ] {
            assert_eq!(Question::ALL.iter().filter(|q| q.owns_figure(fig)).count(), 1, "{fig}");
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
