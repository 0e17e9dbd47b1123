//! The seed reproductions: every analysis on the built-in scenarios, and the
//! typed rows "seed value beside ours" built from the typed results.
//!
//! Each reproduction returns a [`Section`] (title, a Markdown narrative,
//! [`Comparison`] rows) together with the results it was built from, so that
//! the caller can also write their files and figures. The Markdown report and
//! `report.json` of `geardyn reproduce` are two renderings of these sections.
use crate::reference::Comparison;

mod apvsa;
mod housing;
mod reducer;
mod roller_screw;
mod spur_pair;

pub use apvsa::{apvsa, ApvsaResults};
pub use housing::{housing, HousingResults, HousingRows};
pub use reducer::{reducer, ReducerResults};
pub use roller_screw::{roller_screw, RollerScrewResults};
pub use spur_pair::{spur_pair, SpurPairResults};

/// One model's reproduction.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Section {
    /// Short name (`"spur-pair"`, `"apvsa"`, `"reducer"`, `"roller-screw"`).
    pub id: String,
    /// Heading.
    pub title: String,
    /// Markdown narrative: what was run and how to read the rows.
    pub markdown: String,
    /// Seed numbers beside ours.
    pub comparisons: Vec<Comparison>,
}

impl Section {
    /// The section as Markdown, `figures` (Markdown image lines) after the
    /// narrative and the comparison table last.
    pub fn to_markdown(&self, figures: &[String]) -> String {
        let mut s = format!("## {}\n\n{}\n", self.title, self.markdown);
        if !figures.is_empty() {
            s.push('\n');
            for f in figures {
                s.push_str(f);
                s.push_str("\n\n");
            }
        }
        if !self.comparisons.is_empty() {
            s.push_str("\n| quantity | seed | geardyn | difference |\n|---|---|---|---|\n");
            for c in &self.comparisons {
                let q = if c.reading.is_empty() {
                    c.quantity.clone()
                } else {
                    format!("{} [{}]", c.quantity, c.reading)
                };
                s.push_str(&format!(
                    "| {} | {} | {} | {} |\n",
                    q, c.seed, c.ours, c.difference
                ));
            }
        }
        s.push('\n');
        s
    }
}

/// `x` with three significant digits (fixed notation).
pub(crate) fn sig3(x: f64) -> String {
    if !x.is_finite() || x == 0.0 {
        return format!("{x}");
    }
    let decimals = (2 - x.abs().log10().floor() as i32).max(0) as usize;
    format!("{x:.decimals$}")
}
