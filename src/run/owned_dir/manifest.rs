//! A command's manifest (`.gspm-<command>.manifest.json`): the files it wrote in a folder, each
//! with its size and SHA-256, and whether the set is complete.
//!
//! ```json
//! {
//!   "command": "gspm run",
//!   "complete": true,
//!   "files": { "final.csv": { "bytes": 20512, "sha256": "3f1c…" }, … }
//! }
//! ```
//!
//! While a commit is under way the manifest says `"complete": false`, lists in `files` the
//! command's files then present and in `incoming` the set being written: a reader that finds
//! `complete` false (or no manifest) does not hold a complete set. Reading is bounded
//! ([`MAX_MANIFEST_BYTES`]) and every entry is checked before anything is deleted: an entry
//! that is not a plain file name of the command's kinds
//! ([`crate::run::file_name::check_plain_file_name`]) refuses the whole manifest.

use super::content::Entry;
use crate::run::bounded_read::{Refusal, read_bounded_text};
use crate::run::file_name::check_plain_file_name;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fs;
use std::io;
use std::path::{Path, PathBuf};

/// The largest manifest read, in bytes: 16 MiB holds about 100 000 entries, far more than any
/// command writes (a run with 10 000 snapshots lists about 1.3 MB).
pub const MAX_MANIFEST_BYTES: u64 = 16 << 20;

/// The manifest's content.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    /// The command that wrote the files (`"gspm run"`).
    pub command: String,
    /// Whether `files` is the command's whole set (false while a commit is under way).
    pub complete: bool,
    /// The command's files, by name, as it wrote them.
    pub files: BTreeMap<String, Entry>,
    /// The set a commit under way is writing (empty when `complete`).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub incoming: BTreeMap<String, Entry>,
}

/// Why a manifest was refused.
#[derive(Debug, thiserror::Error)]
#[error(
    "{}: {why}; the folder is refused and nothing in it was deleted or written",
    path.display()
)]
pub struct BadManifest {
    /// The manifest.
    pub path: PathBuf,
    /// What is wrong, naming the entry.
    pub why: String,
}

impl Manifest {
    /// The manifest at `path` of the command `command` whose files end in one of `kinds`;
    /// `Ok(None)` if there is none.
    pub fn load(path: &Path, command: &str, kinds: &[&str]) -> Result<Option<Self>, LoadError> {
        let bad = |why: String| {
            LoadError::Bad(BadManifest {
                path: path.to_path_buf(),
                why,
            })
        };
        let meta = match fs::symlink_metadata(path) {
            Ok(meta) => meta,
            Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(None),
            Err(e) => return Err(LoadError::Io(e)),
        };
        if !meta.is_file() {
            return Err(bad("it is not a regular file".into()));
        }
        let text =
            read_bounded_text(path, MAX_MANIFEST_BYTES, "a manifest").map_err(|e| {
                match e.reason {
                    Refusal::Io { .. } => LoadError::Io(io::Error::other(e.to_string())),
                    reason @ Refusal::TooLarge { .. } => bad(format!("it has {reason}")),
                    reason => bad(format!("it {reason}")),
                }
            })?;
        let manifest = parse(&text).map_err(bad)?;
        manifest.validate(command, kinds).map_err(bad)?;
        Ok(Some(manifest))
    }

    /// Every entry a plain name of `kinds`, every digest well formed, the right command.
    fn validate(&self, command: &str, kinds: &[&str]) -> Result<(), String> {
        if self.command != command {
            return Err(format!(
                "it is the manifest of `{}`, not of `{command}`",
                self.command
            ));
        }
        if self.complete && !self.incoming.is_empty() {
            return Err("it is complete and still lists incoming files".into());
        }
        for (name, entry) in self.files.iter().chain(&self.incoming) {
            check_plain_file_name(name, kinds).map_err(|why| {
                format!("its entry {name:?} is not a file name it may own: {why}")
            })?;
            if !entry.is_well_formed() {
                return Err(format!(
                    "its entry {name:?} has no well-formed SHA-256 (64 lower-case hex digits)"
                ));
            }
        }
        Ok(())
    }

    /// The manifest as written: pretty JSON and a final newline.
    pub fn to_text(&self) -> String {
        serde_json::to_string_pretty(self).expect("a manifest serialises") + "\n"
    }
}

/// Why [`Manifest::load`] failed.
#[derive(Debug)]
pub enum LoadError {
    /// The manifest is refused.
    Bad(BadManifest),
    /// It could not be read.
    Io(io::Error),
}

/// The manifest in `text`, or why not (an older gspm's list of bare names is named as such).
fn parse(text: &str) -> Result<Manifest, String> {
    serde_json::from_str::<Manifest>(text).map_err(|e| {
        let older = serde_json::from_str::<serde_json::Value>(text)
            .is_ok_and(|v| v.get("files").is_some_and(serde_json::Value::is_array));
        if older {
            "it lists bare file names without sizes and SHA-256 (an older gspm's manifest), so \
             which files are the command's own cannot be checked; remove that manifest and the \
             files it lists, or choose another folder"
                .into()
        } else {
            format!("it is not a gspm manifest ({e})")
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const KINDS: &[&str] = &[".csv", ".json"];

    fn entry() -> Entry {
        Entry::of(b"x")
    }

    fn write(dir: &Path, text: &str) -> PathBuf {
        let path = dir.join(".gspm-run.manifest.json");
        fs::write(&path, text).unwrap();
        path
    }

    fn refusal(text: &str) -> String {
        let dir = tempfile::tempdir().unwrap();
        let path = write(dir.path(), text);
        match Manifest::load(&path, "gspm run", KINDS) {
            Err(LoadError::Bad(e)) => e.to_string(),
            other => panic!("{text}: accepted as {other:?}"),
        }
    }

    fn manifest_with(name: &str) -> String {
        let mut m = Manifest {
            command: "gspm run".into(),
            complete: true,
            ..Manifest::default()
        };
        m.files.insert("final.csv".into(), entry());
        m.files.insert(name.into(), entry());
        m.to_text()
    }

    #[test]
    fn a_manifest_round_trips() {
        let dir = tempfile::tempdir().unwrap();
        let text = manifest_with("summary.json");
        let path = write(dir.path(), &text);
        let m = Manifest::load(&path, "gspm run", KINDS).unwrap().unwrap();
        assert_eq!(m.to_text(), text);
        assert!(
            Manifest::load(&dir.path().join("none"), "gspm run", KINDS)
                .unwrap()
                .is_none()
        );
    }

    #[test]
    fn an_entry_outside_the_folder_refuses_the_manifest_and_names_it() {
        for name in [
            "../victim.txt",
            "/etc/passwd",
            "../x.csv",
            ".hidden.csv",
            "notes.txt",
        ] {
            let err = refusal(&manifest_with(name));
            assert!(err.contains(&format!("{name:?}")), "{err}");
            assert!(err.contains("nothing in it was deleted"), "{err}");
        }
    }

    #[test]
    fn older_malformed_foreign_and_oversized_manifests_are_refused() {
        let older = r#"{"command": "gspm run", "files": ["final.csv"]}"#;
        assert!(refusal(older).contains("older gspm"));
        assert!(refusal("not json").contains("not a gspm manifest"));
        let other = manifest_with("summary.json").replace("gspm run", "gspm verify");
        assert!(refusal(&other).contains("not of `gspm run`"));
        let short = manifest_with("summary.json").replacen("\"sha256\": \"", "\"sha256\": \"z", 1);
        assert!(refusal(&short).contains("well-formed SHA-256"));
        let big = " ".repeat(MAX_MANIFEST_BYTES as usize + 1);
        assert!(
            refusal(&big).contains("bytes allowed for a manifest"),
            "{}",
            refusal(&big)
        );
    }

    #[test]
    fn a_manifest_that_is_a_link_or_a_folder_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join(".gspm-run.manifest.json");
        fs::create_dir(&path).unwrap();
        assert!(matches!(
            Manifest::load(&path, "gspm run", KINDS),
            Err(LoadError::Bad(_))
        ));
        fs::remove_dir(&path).unwrap();
        let target = dir.path().join("target.json");
        fs::write(&target, manifest_with("summary.json")).unwrap();
        std::os::unix::fs::symlink(&target, &path).unwrap();
        assert!(matches!(
            Manifest::load(&path, "gspm run", KINDS),
            Err(LoadError::Bad(_))
        ));
    }
}
