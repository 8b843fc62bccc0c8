//! `gspm verify --list`: each study of a loaded catalog with the metrics it declares, marked
//! gated or claimed where a check of this mode names them. Nothing runs.

use super::Catalog;
use super::studies::Presence;
use serde::Serialize;

/// One declared metric of a study.
#[derive(Debug, Clone, Serialize)]
pub struct ListedMetric {
    /// The metric's name.
    pub name: String,
    /// Whether every evaluation writes it, or only one that measured it.
    pub presence: Presence,
    /// A gate of this mode names it.
    pub gated: bool,
    /// A claim of this mode names it.
    pub claimed: bool,
}

/// One study of the catalog with its declared metrics.
#[derive(Debug, Clone, Serialize)]
pub struct ListedStudy {
    /// Catalog name.
    pub name: String,
    /// Kind (the runner).
    pub kind: String,
    /// Title of its report.
    pub title: String,
    /// The study file.
    pub file: String,
    /// Its declared metrics, sorted by name.
    pub metrics: Vec<ListedMetric>,
}

/// Every study of `catalog` (in catalog order) with the metrics it declares with the
/// parameters of this mode, each marked gated or claimed by the checks that apply in it.
pub fn list(catalog: &Catalog, quick: bool) -> Vec<ListedStudy> {
    catalog
        .studies
        .iter()
        .map(|s| {
            let file = &s.file;
            let names = |checks: &[super::catalog::Check]| -> Vec<String> {
                checks
                    .iter()
                    .filter(|c| c.quick || !quick)
                    .map(|c| c.metric.clone())
                    .collect()
            };
            let (gates, claims) = (names(&file.gates), names(&file.claims));
            let metrics = s
                .params
                .get(quick)
                .metrics(&file.study.name)
                .iter()
                .map(|(name, presence)| ListedMetric {
                    name: name.to_string(),
                    presence,
                    gated: gates.iter().any(|g| g == name),
                    claimed: claims.iter().any(|c| c == name),
                })
                .collect();
            ListedStudy {
                name: file.study.name.clone(),
                kind: file.study.kind.clone(),
                title: file.study.title.clone(),
                file: file.file.display().to_string(),
                metrics,
            }
        })
        .collect()
}

/// The listing as text: per study a line `name (kind): title`, one of counts, then one line
/// per metric marked `gate`, `claim` or `gate+claim`, and `?` when it is written only when
/// measured.
pub fn list_text(studies: &[ListedStudy], quick: bool) -> String {
    let mut out = format!(
        "{} studies, metrics as declared with their {} parameters; gate / claim: a check of \
         this mode names it; ?: written only when measured (a run that did not fail, a fit)\n",
        studies.len(),
        if quick { "[quick]" } else { "full" }
    );
    for s in studies {
        let count = |f: &dyn Fn(&ListedMetric) -> bool| s.metrics.iter().filter(|m| f(m)).count();
        out.push_str(&format!(
            "\n{} ({}): {}\n  {} metrics, {} gated, {} claimed, {} only when measured ({})\n",
            s.name,
            s.kind,
            s.title,
            s.metrics.len(),
            count(&|m| m.gated),
            count(&|m| m.claimed),
            count(&|m| m.presence == Presence::IfMeasured),
            s.file
        ));
        for m in &s.metrics {
            let mark = match (m.gated, m.claimed) {
                (true, true) => "gate+claim",
                (true, false) => "gate",
                (false, true) => "claim",
                (false, false) => "",
            };
            let when = if m.presence == Presence::IfMeasured {
                "?"
            } else {
                " "
            };
            out.push_str(&format!("  {mark:<10} {when} {}\n", m.name));
        }
    }
    out
}
