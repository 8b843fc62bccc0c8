//! The results store: a folder of run records, `<key>.json` each (the key is the run's
//! [`RunKey`]), and a marker `.gspm-store.json` saying which gspm made it.
//!
//! - A record is written atomically when its run finishes, so a killed `verify` leaves only
//!   whole records; a rerun with the same store skips every run whose record is there (resume
//!   is the default).
//! - The store owns only what it wrote, checked by content: a folder that is not empty and
//!   holds no marker is refused, and a record is read only if its name is a key, its format,
//!   version and key are this build's, and its description is the planned run's. A record that
//!   fails any check refuses the store, naming the file; nothing in the folder is ever deleted
//!   or overwritten by another run's record.
//! - Every read is bounded ([`RECORD_LIMIT`]).

use super::exact_bits::{array, from_array};
use super::external::EXTERNAL_RUNNER;
use super::planned_run::{PlannedRun, RunKey};
use super::recorded::{ExternalState, Measured, Recorded};
use super::stored::{FORMAT, StoredRun};
use crate::run::atomic::write_atomic;
use crate::run::bounded_read::read_bounded;
use crate::run::provenance::BUILD;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The marker file of a store.
pub const MARKER: &str = ".gspm-store.json";

/// The largest record read, in bytes (a TNT run at N = 16 000 with its snapshots and per-step
/// budgets is about 30 MB).
pub const RECORD_LIMIT: u64 = 512 << 20;

/// A store that cannot be used: the message names the folder or file and why.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("results store {}: {reason}", path.display())]
pub struct StoreError {
    /// The folder or file.
    pub path: PathBuf,
    /// Why.
    pub reason: String,
}

/// The marker's content.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Marker {
    format: u32,
    gspm: String,
}

/// A record file.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RecordFile {
    format: u32,
    key: String,
    /// The build that ran it.
    gspm: serde_json::Value,
    /// The hash of the catalog whose plan asked for it.
    catalog: String,
    /// The run's description (its identity).
    run: serde_json::Value,
    /// Readable outcome: `ok`, `failed` (with cause and time) or `panicked`.
    outcome: serde_json::Value,
    /// Its record, exactly (absent for a panic, or for a run that keeps measurements only).
    data: Option<StoredRun>,
    /// The panic's message.
    panic: Option<String>,
    /// The measurements of a run that keeps only those ([`PlannedRun::measured`]).
    measured: Option<Measured>,
    /// An external state's columns, exactly ([`PlannedRun::external`]).
    external: Option<BTreeMap<String, String>>,
}

/// An open results store.
#[derive(Debug, Clone)]
pub struct Store {
    dir: PathBuf,
}

fn refuse(path: &Path, reason: impl Into<String>) -> StoreError {
    StoreError {
        path: path.to_path_buf(),
        reason: reason.into(),
    }
}

impl Store {
    /// Open the store in `dir`, creating it (and its marker) if it does not exist or is empty;
    /// a folder with other files and no marker, or a marker of another gspm, is refused.
    pub fn open(dir: &Path) -> Result<Self, StoreError> {
        let empty = |dir: &Path| std::fs::read_dir(dir).map(|mut e| e.next().is_none());
        Self::existing(dir).or_else(|e| match empty(dir) {
            Err(_) | Ok(true) => Self::create(dir),
            Ok(false) => Err(e),
        })
    }

    /// Open a store that exists (for `--merge`): its marker must be this gspm's.
    pub fn existing(dir: &Path) -> Result<Self, StoreError> {
        let path = dir.join(MARKER);
        if path
            .symlink_metadata()
            .is_ok_and(|m| !m.file_type().is_file())
        {
            return Err(refuse(&path, "the marker is not a regular file (a link?)"));
        }
        let bytes = read_bounded(&path, 1 << 16, "a store marker")
            .map_err(|e| refuse(dir, format!("no gspm store here ({e})")))?;
        let marker: Marker = serde_json::from_slice(&bytes)
            .map_err(|e| refuse(&path, format!("not a store marker: {e}")))?;
        if marker.format != FORMAT || marker.gspm != BUILD.version {
            return Err(refuse(
                &path,
                format!(
                    "made by gspm {} (record format {}), not by this gspm {} (format {FORMAT}): \
                     records of another version are other runs",
                    marker.gspm, marker.format, BUILD.version
                ),
            ));
        }
        Ok(Self {
            dir: dir.to_path_buf(),
        })
    }

    fn create(dir: &Path) -> Result<Self, StoreError> {
        std::fs::create_dir_all(dir).map_err(|e| refuse(dir, e.to_string()))?;
        let marker = Marker {
            format: FORMAT,
            gspm: BUILD.version.into(),
        };
        let text = serde_json::to_vec_pretty(&marker).expect("a marker serializes");
        write_atomic(&dir.join(MARKER), &text).map_err(|e| refuse(dir, e.to_string()))?;
        Ok(Self {
            dir: dir.to_path_buf(),
        })
    }

    /// The folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    fn path(&self, key: &RunKey) -> PathBuf {
        self.dir.join(format!("{}.json", key.as_str()))
    }

    /// Whether the store holds an entry for `run` (not yet checked: a link is an entry).
    pub fn has(&self, run: &PlannedRun) -> bool {
        self.path(&run.key).symlink_metadata().is_ok()
    }

    /// The record of `run`, if the store holds it, checked against the planned run. A link
    /// in a record's place is refused, not followed: the store reads only its own files.
    pub fn load(&self, run: &PlannedRun) -> Result<Option<Recorded>, StoreError> {
        let path = self.path(&run.key);
        match path.symlink_metadata() {
            Err(_) => return Ok(None),
            Ok(m) if !m.file_type().is_file() => {
                return Err(refuse(
                    &path,
                    "not a regular file (a link or a folder in a record's place): not a record \
                     this gspm wrote",
                ));
            }
            Ok(_) => {}
        }
        let bytes = read_bounded(&path, RECORD_LIMIT, "a run record")
            .map_err(|e| refuse(&path, e.to_string()))?;
        let file: RecordFile = serde_json::from_slice(&bytes)
            .map_err(|e| refuse(&path, format!("not a gspm run record: {e}")))?;
        let description = serde_json::to_value(&run.description).expect("a description serializes");
        if file.format != FORMAT || file.key != run.key.as_str() || file.run != description {
            return Err(refuse(
                &path,
                "its format, key or description is not the planned run's: not a record this \
                 gspm wrote for this run",
            ));
        }
        let external = run.description.runner == EXTERNAL_RUNNER;
        let whole = run.description.measure.is_empty() && !external;
        match (file.data, file.panic, file.measured, file.external) {
            (Some(data), None, None, None) if whole => data
                .read()
                .map(|r| Some(Recorded::Whole(Ok(Arc::new(r)))))
                .map_err(|e| refuse(&path, format!("malformed data: {e}"))),
            (None, Some(message), None, None) if whole => Ok(Some(Recorded::Whole(Err(message)))),
            (None, None, Some(m), None) if !whole && !external => {
                Ok(Some(Recorded::Measured(Arc::new(m))))
            }
            (None, None, None, Some(columns)) if external => read_columns(&columns)
                .map(|state| Some(Recorded::External(Arc::new(state))))
                .map_err(|e| refuse(&path, format!("malformed columns: {e}"))),
            _ => Err(refuse(
                &path,
                "not the one part its run keeps (data or a panic for a whole record, \
                 measurements for a measured run, columns for an external state)",
            )),
        }
    }

    /// Write the record of `run` (atomically; the catalog's hash is its provenance).
    pub fn save(
        &self,
        run: &PlannedRun,
        recorded: &Recorded,
        catalog: &str,
    ) -> Result<(), StoreError> {
        let (mut data, mut panic, mut measured, mut external) = (None, None, None, None);
        match recorded {
            Recorded::Whole(Ok(r)) => data = Some(StoredRun::of(r)),
            Recorded::Whole(Err(message)) => panic = Some(message.clone()),
            Recorded::Measured(m) => measured = Some((**m).clone()),
            Recorded::External(state) => {
                external = Some(
                    state
                        .columns
                        .iter()
                        .map(|(k, v)| (k.clone(), array(v)))
                        .collect(),
                )
            }
        }
        let file = RecordFile {
            format: FORMAT,
            key: run.key.as_str().into(),
            gspm: BUILD.to_value(),
            catalog: catalog.into(),
            run: serde_json::to_value(&run.description).expect("a description serializes"),
            outcome: recorded.outcome(),
            data,
            panic,
            measured,
            external,
        };
        let text = serde_json::to_vec(&file).expect("a record serializes");
        let path = self.path(&run.key);
        write_atomic(&path, &text).map_err(|e| refuse(&path, e.to_string()))?;
        abort_point();
        Ok(())
    }
}

/// The external state of its stored columns.
fn read_columns(columns: &BTreeMap<String, String>) -> Result<ExternalState, String> {
    let columns = columns
        .iter()
        .map(|(k, v)| from_array(v).map(|v| (k.clone(), v)))
        .collect::<Result<_, _>>()?;
    Ok(ExternalState { columns })
}

/// The environment variable of the store's fault-injection point (for the resume tests):
/// with `GSPM_TEST_ABORT_AFTER_RECORDS=K`, the process aborts (as SIGKILL would end it) right
/// after writing its K-th record.
pub const ABORT_VARIABLE: &str = "GSPM_TEST_ABORT_AFTER_RECORDS";

fn abort_point() {
    use std::sync::OnceLock;
    use std::sync::atomic::{AtomicU64, Ordering};
    static WRITTEN: AtomicU64 = AtomicU64::new(0);
    static AT: OnceLock<Option<u64>> = OnceLock::new();
    let at = *AT.get_or_init(|| std::env::var(ABORT_VARIABLE).ok()?.parse().ok());
    if let Some(at) = at
        && WRITTEN.fetch_add(1, Ordering::Relaxed) + 1 == at
    {
        std::process::abort();
    }
}
