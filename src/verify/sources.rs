//! Where `verify` takes its runs from: run here and kept in memory, run here and kept in a
//! results store (resumable), or merged from the stores of shards; and the shards themselves,
//! which run one slice of the plan into a store and evaluate nothing.

use super::{Catalog, VerifyError, plan};
use crate::pipeline::{Plan, Runs, Store};
use crate::run::checksum::sha256_hex;

/// Where the runs of a plan come from.
pub enum RunSource {
    /// Run every unique run here, keeping the records in memory.
    Memory,
    /// Run here, keeping every record in the store; a run whose record is there already is
    /// read instead (resume).
    Store(Store),
    /// Read every run from these stores (the shards' results): none may be missing, none
    /// may be in two.
    Merge(Vec<Store>),
}

impl RunSource {
    /// The runs of `plan` (the plan of `catalog`).
    pub fn runs(&self, plan: &Plan, catalog: &Catalog) -> Result<Runs, VerifyError> {
        Ok(match self {
            RunSource::Memory => Runs::execute(plan),
            RunSource::Store(store) => {
                let (runs, ran) =
                    Runs::execute_into(plan, store, &catalog_hash(catalog), |_| true)?;
                eprintln!(
                    "verify: {ran} runs run, {} read from the store {}",
                    plan.entries().len() - ran,
                    store.dir().display()
                );
                runs
            }
            RunSource::Merge(stores) => Runs::from_stores(plan, stores)?,
        })
    }
}

/// The SHA-256 of a catalog: every study file's name and text (and the text of the study it
/// extends, if any), in catalog order (the
/// provenance of the records its plan makes).
pub fn catalog_hash(catalog: &Catalog) -> String {
    let mut bytes = Vec::new();
    for s in &catalog.studies {
        let name = s
            .file
            .file
            .file_name()
            .map(|n| n.to_string_lossy().to_string());
        bytes.extend_from_slice(name.unwrap_or_default().as_bytes());
        bytes.push(0);
        bytes.extend_from_slice(s.file.text.as_bytes());
        bytes.push(0);
        if let Some(base) = &s.file.base {
            bytes.extend_from_slice(base.text.as_bytes());
            bytes.push(0);
        }
    }
    sha256_hex(&bytes)
}

/// What a shard did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ShardReport {
    /// Unique runs in the whole plan.
    pub plan: usize,
    /// Runs in this shard's slice.
    pub slice: usize,
    /// Runs of the slice run now (the rest were in the store already).
    pub ran: usize,
}

/// Run the `k`-th of `n` slices of the catalog's plan into `store` (resuming: a run whose
/// record is there is not run again).
pub fn shard(
    catalog: &Catalog,
    quick: bool,
    store: &Store,
    k: usize,
    n: usize,
) -> Result<ShardReport, VerifyError> {
    let (plan, _) = plan(catalog, quick)?;
    let mine = plan.shard(k, n);
    let (_, ran) = Runs::execute_into(&plan, store, &catalog_hash(catalog), |r| {
        mine.contains(&r.key)
    })?;
    Ok(ShardReport {
        plan: plan.entries().len(),
        slice: mine.len(),
        ran,
    })
}
