//! Where an assessed state stands (`--rank`): its L1 errors beside those of every registered
//! variant the scene can run at the same N and time ([`crate::methods::REGISTRY`], each the
//! run `gspm run <scene> --variant NAME --particles N` makes, read from a results store when
//! one is given and holds it: [`super::builtin_row`]), and of the shipped peer states at that
//! N ([`super::peer::PEERS`]), sorted by L1(rho). Only a state compared on the harness's own layout of its N can be ranked: the
//! built-in methods run on that layout.

use super::builtin_row::{BuiltinRun, builtin_run};
use super::error::AssessError;
use super::peer::PEERS;
use super::problem::Problem;
use super::scene::Target;
use super::{Loaded, assess};
use crate::measure::norms::ErrorNorms;
use crate::methods::REGISTRY;
use crate::pipeline::Store;
use crate::problems::prepare;
use crate::problems::riemann_tube::{Layout, TORO_H_RATIO};
use crate::problems::scene::refuses;
use crate::run::{RunRequest, SceneName};
use rayon::prelude::*;
use std::collections::BTreeMap;

/// The fields ranked, L1(rho) first.
const FIELDS: [&str; 4] = ["rho", "v", "p", "e"];

/// One row of the ranking.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// The variant's, the peer's or the assessed code's name.
    pub name: String,
    /// L1 of `rho, v, p, e` (NaN where not measured).
    pub l1: [f64; 4],
    /// `external` (the assessed state), `stored` (a built-in variant's run read from the
    /// results store), `computed` (one run now) or `peer`.
    pub source: &'static str,
}

/// The ranking of one state, sorted by L1(rho) (NaN last), and the runs that did not finish.
#[derive(Debug, Clone, PartialEq)]
pub struct Ranking {
    /// The rows, best first.
    pub rows: Vec<Row>,
    /// Variants whose run did not reach the end, with why.
    pub failed: Vec<(String, String)>,
    /// The results store the built-in rows were read from and saved to, if any.
    pub store: Option<String>,
}

/// The particle count `gspm run` is given for the layout of `target` (the Toro tests take
/// particles per unit length); `None` where the state is not on a layout of the harness.
fn run_particles(target: &Target) -> Option<i64> {
    match target {
        Target::Riemann(scene, _) => match scene.layout {
            Layout::PaperUneven { k } => Some(400 * k as i64),
            Layout::Even { .. } => Some((TORO_H_RATIO / scene.nominal_h()).round() as i64),
            Layout::External { .. } => None,
        },
        Target::Tnt(scene, _) => Some(scene.particles as i64),
        Target::Function(_) => None,
    }
}

fn l1_of(errors: &BTreeMap<String, ErrorNorms>) -> [f64; 4] {
    FIELDS.map(|q| errors.get(q).map_or(f64::NAN, |n| n.l1))
}

/// Why the state of `loaded` cannot be ranked, if it cannot.
pub fn unrankable(problem: &Problem, loaded: &Loaded) -> Option<String> {
    match (problem, run_particles(&loaded.target)) {
        (Problem::Riemann(_), _) => {
            Some("the built-in methods run the harness's scenes, not a problem given by --left and --right".into())
        }
        (_, None) => Some(format!(
            "the harness has no layout of this scene with {} particles (or the state does not span its window), so its methods cannot run beside it",
            loaded.read.len
        )),
        _ => None,
    }
}

/// Rank the state of `loaded` (of scene `name`, its errors `errors`, named `label`), the
/// built-in rows read from and saved to `store` when one is given.
pub fn rank(
    name: SceneName,
    loaded: &Loaded,
    errors: &BTreeMap<String, ErrorNorms>,
    label: &str,
    store: Option<&Store>,
) -> Result<Ranking, AssessError> {
    let particles = run_particles(&loaded.target);
    let mut rows = vec![Row {
        name: label.into(),
        l1: l1_of(errors),
        source: "external",
    }];
    let mut failed = Vec::new();
    let variants: Vec<_> = REGISTRY
        .iter()
        .filter(|v| refuses(name, &v.method()).is_none())
        .collect();
    let runs = variants
        .par_iter()
        .map(|v| {
            let req = RunRequest {
                scene: Some(name),
                variant: Some(v.method()),
                particles,
                t_end: Some(loaded.t),
                ..RunRequest::default()
            };
            match prepare(&req) {
                Ok(prepared) => builtin_run(&prepared.case, store),
                Err(_) => Ok(None),
            }
        })
        .collect::<Result<Vec<_>, _>>()?;
    for (v, run) in variants.iter().zip(runs) {
        match run {
            None => {}
            Some(BuiltinRun::Failed(why)) => failed.push((v.name.to_string(), why)),
            Some(BuiltinRun::Finished(errors, source)) => rows.push(Row {
                name: v.name.into(),
                l1: l1_of(&errors),
                source: source.name(),
            }),
        }
    }
    let n = loaded.read.len;
    for peer in PEERS
        .iter()
        .filter(|p| p.scene == name && p.particles.contains(&n) && p.t == loaded.t)
    {
        let a = assess(&peer.request(n))?;
        rows.push(Row {
            name: peer.name.into(),
            l1: l1_of(&a.summary.errors),
            source: "peer",
        });
    }
    rows.sort_by(|a, b| a.l1[0].total_cmp(&b.l1[0]));
    Ok(Ranking {
        rows,
        failed,
        store: store.map(|s| s.dir().display().to_string()),
    })
}

impl Ranking {
    /// `[{name, l1: {rho, v, p, e}, source}]`, best first.
    pub fn to_json(&self) -> serde_json::Value {
        self.rows
            .iter()
            .map(|r| {
                let l1: serde_json::Map<String, serde_json::Value> = FIELDS
                    .iter()
                    .zip(r.l1)
                    .map(|(q, v)| (q.to_string(), serde_json::json!(v)))
                    .collect();
                serde_json::json!({"name": r.name, "l1": l1, "source": r.source})
            })
            .collect()
    }

    /// The assessed state's place (1-based) by L1(rho), among how many rows.
    pub fn place(&self) -> (usize, usize) {
        let i = self.rows.iter().position(|r| r.source == "external");
        (i.map_or(0, |i| i + 1), self.rows.len())
    }
}

impl Ranking {
    /// What the rows are, by source: how many built-in variants were read from the store and
    /// how many run now, at the same N and t, and how many shipped peer states.
    fn sources(&self) -> String {
        let count = |source: &str| self.rows.iter().filter(|r| r.source == source).count();
        let store = self.store.as_deref().unwrap_or("no store was given");
        format!(
            "the built-in variants at the same N and t: {} read from the results store ({store}), \
             source `stored`, and {} run now, source `computed`; shipped peer states at that N: \
             {}, source `peer`",
            count("stored"),
            count("computed"),
            count("peer")
        )
    }

    /// The report's section: the table, best first, and one sentence from the rows.
    pub fn markdown(&self, n: usize, t: f64) -> String {
        let mut out = format!("## Ranking at N = {n}, t = {t}\n\n");
        let rows: Vec<Vec<String>> = self
            .rows
            .iter()
            .enumerate()
            .map(|(i, r)| {
                let mut row = vec![(i + 1).to_string(), format!("`{}`", r.name)];
                row.extend(r.l1.iter().map(|&v| crate::report::sci(v)));
                row.push(r.source.into());
                row
            })
            .collect();
        out += &crate::report::table(
            &[
                "place", "name", "L1(rho)", "L1(v)", "L1(p)", "L1(e)", "source",
            ],
            &rows,
        );
        let (place, of) = self.place();
        let me = &self.rows[place.max(1) - 1];
        let (other, relation) = match place {
            1 => (self.rows.get(1), "the next is"),
            _ => (self.rows.first(), "the best is"),
        };
        out += &format!(
            "\nBy L1(rho), `{}` ({}) comes {place} of {of} ({})",
            me.name,
            crate::report::sci(me.l1[0]),
            self.sources()
        );
        if let Some(o) = other {
            out += &format!(
                "; {relation} `{}` at {}, a ratio of {:.2} to it",
                o.name,
                crate::report::sci(o.l1[0]),
                me.l1[0] / o.l1[0]
            );
        }
        out += ".\n";
        if !self.failed.is_empty() {
            let names: Vec<String> = self
                .failed
                .iter()
                .map(|(n, why)| format!("`{n}` ({why})"))
                .collect();
            out += &format!(
                "\nNot ranked, their runs did not finish: {}.\n",
                names.join(", ")
            );
        }
        out + "\n"
    }
}
