//! An assessment with its ranking (`--rank`, [`super::rank`]): `summary.json` gains
//! `ranking`, the report its table and sentence, or why the state is not ranked. A series
//! ranks each of its states at its own N the same way ([`rank_section`]).

use super::error::AssessError;
use super::problem::Problem;
use super::rank;
use super::{AssessRequest, Assessment, Loaded, finish, load};
use crate::pipeline::Store;

/// Whether `--rank` was asked for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RankAsked {
    /// `--rank`: rank, or refuse the state if it cannot be.
    Yes,
    /// `--no-rank`.
    No,
    /// Neither: rank a scene's state when it can be, say why not otherwise.
    Default,
}

/// A state's ranking: its `summary.json` value (`null` when not ranked) and its report text.
pub struct RankSection {
    /// `ranking`, or `null`.
    pub json: serde_json::Value,
    /// The report's section.
    pub markdown: String,
}

/// The ranking section of the state `loaded` of `req` (its errors in `a`), where `asked`
/// asks for one; the built-in rows read from and saved to `store` when given.
pub fn rank_section(
    req: &AssessRequest,
    loaded: &Loaded,
    a: &Assessment,
    asked: RankAsked,
    store: Option<&Store>,
) -> Result<Option<RankSection>, AssessError> {
    let why_not = rank::unrankable(&req.problem, loaded);
    let label = req.label.clone().unwrap_or_else(|| "external".into());
    match (asked, why_not, req.problem) {
        (RankAsked::No, _, _) | (RankAsked::Default, Some(_), Problem::Riemann(_)) => Ok(None),
        (RankAsked::Yes, Some(why), _) => Err(AssessError::option(
            "--rank",
            "",
            format!("this state cannot be ranked: {why}"),
        )),
        (_, Some(why), _) => Ok(Some(RankSection {
            json: serde_json::Value::Null,
            markdown: format!("## Ranking\n\nNot ranked: {why}.\n\n"),
        })),
        (_, None, Problem::Scene(name)) => {
            let ranking = rank::rank(name, loaded, &a.summary.errors, &label, store)?;
            Ok(Some(RankSection {
                json: ranking.to_json(),
                markdown: ranking.markdown(loaded.read.len, loaded.t),
            }))
        }
        (_, None, Problem::Riemann(_)) => unreachable!("a given problem is never rankable"),
    }
}

/// [`super::assess`], and where `asked` asks the state ranked among the built-in variants and
/// the peers ([`rank::rank`]), their runs read from and saved to `store` when given:
/// `summary.json` gains `ranking`, the report its table and sentence (or why the state is not
/// ranked).
pub fn assess_ranked(
    req: &AssessRequest,
    asked: RankAsked,
    store: Option<&Store>,
) -> Result<Assessment, AssessError> {
    let loaded = load(req)?;
    let label = req.label.clone().unwrap_or_else(|| "external".into());
    let mut a = finish(&loaded, &label);
    let Some(section) = rank_section(req, &loaded, &a, asked, store)? else {
        return Ok(a);
    };
    for (name, text) in &mut a.files {
        if name == "summary.json" {
            let mut json: serde_json::Value = serde_json::from_str(text).expect("JSON");
            json["ranking"] = section.json.clone();
            *text = serde_json::to_string_pretty(&json).expect("JSON") + "\n";
        }
        if name == "report.md" {
            text.push_str(&section.markdown);
        }
    }
    Ok(a)
}
