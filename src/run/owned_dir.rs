//! An output folder that a command owns only in part: the files it wrote, as its manifest
//! lists them.
//!
//! A command (`gspm run`, `gspm verify`, `gspm performance`) writes its whole set of files
//! with [`OwnedDir::commit`]:
//!
//! 1. the folder is locked (`.gspm.lock`, an advisory lock the system releases when the
//!    process ends, so a killed run never leaves it held): two commands writing into one
//!    folder take turns, and each set is written whole;
//! 2. a file of the set that exists but is not in the command's manifest
//!    (`.gspm-<command>.manifest.json`) is not its own: the commit is refused, nothing written;
//! 3. the manifest is extended by the new set before any file is written, so a kill in
//!    between leaves no file the next run does not know to be its own;
//! 4. each file is written atomically ([`write_atomic`]);
//! 5. the command's earlier files that the new set does not hold (an old `t_0.1.csv`, an old
//!    `last_good.csv`, a report of a study no longer in the catalog) are removed, with the
//!    temporary files (`.NAME.XXXXXX`) a killed earlier write of its own files left;
//! 6. the manifest is rewritten to list exactly the new set.
//!
//! Nothing else in the folder is touched.

use super::atomic::write_atomic;
use serde::{Deserialize, Serialize};
use std::collections::BTreeSet;
use std::fs::{self, File, OpenOptions};
use std::io;
use std::path::{Path, PathBuf};

/// The lock file every gspm command takes in a folder it writes into.
pub const LOCK_FILE: &str = ".gspm.lock";

/// Why a commit was refused or failed.
#[derive(Debug, thiserror::Error)]
pub enum OwnedDirError {
    /// A file of the set exists and was not written by this command (bad input).
    #[error(
        "{} already holds {} that `{command}` did not write (it is not in {}); choose another \
         output folder or move {}",
        dir.display(),
        names.join(", "),
        manifest,
        if names.len() == 1 { "it" } else { "them" }
    )]
    Foreign {
        /// The folder.
        dir: PathBuf,
        /// The command.
        command: String,
        /// Its manifest's file name.
        manifest: String,
        /// The files that are not its own.
        names: Vec<String>,
    },
    /// Reading or writing failed.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The error.
        source: io::Error,
    },
}

/// The manifest's content.
#[derive(Debug, Default, Serialize, Deserialize)]
struct Manifest {
    /// The command that wrote the files.
    command: String,
    /// The files' names, relative to the folder.
    files: BTreeSet<String>,
}

/// An output folder as one command sees it (see the module docs).
#[derive(Debug, Clone)]
pub struct OwnedDir {
    dir: PathBuf,
    command: String,
}

impl OwnedDir {
    /// The folder `dir` as written by `command` (`"run"`, `"verify"`, `"performance"`).
    pub fn new(dir: &Path, command: &str) -> Self {
        Self {
            dir: dir.to_path_buf(),
            command: command.into(),
        }
    }

    fn manifest_name(&self) -> String {
        format!(".gspm-{}.manifest.json", self.command)
    }

    fn io(&self, name: &str) -> impl Fn(io::Error) -> OwnedDirError + '_ {
        let path = self.dir.join(name);
        move |source| OwnedDirError::Io {
            path: path.clone(),
            source,
        }
    }

    /// The files this command wrote here last (empty without a manifest).
    pub fn owned(&self) -> Result<BTreeSet<String>, OwnedDirError> {
        let name = self.manifest_name();
        match fs::read_to_string(self.dir.join(&name)) {
            Ok(text) => serde_json::from_str::<Manifest>(&text)
                .map(|m| m.files)
                .map_err(|e| self.io(&name)(io::Error::other(e))),
            Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(BTreeSet::new()),
            Err(e) => Err(self.io(&name)(e)),
        }
    }

    /// Whether this command has a manifest here.
    pub fn has_manifest(&self) -> bool {
        self.dir.join(self.manifest_name()).is_file()
    }

    /// Refuse if any of `names` exists here without being this command's own.
    pub fn check(&self, names: &[String]) -> Result<(), OwnedDirError> {
        let owned = self.owned()?;
        let foreign: Vec<String> = names
            .iter()
            .filter(|n| !owned.contains(*n) && self.dir.join(n).exists())
            .cloned()
            .collect();
        if foreign.is_empty() {
            Ok(())
        } else {
            Err(OwnedDirError::Foreign {
                dir: self.dir.clone(),
                command: format!("gspm {}", self.command),
                manifest: self.manifest_name(),
                names: foreign,
            })
        }
    }

    /// Write `files` as this command's whole set here (the steps of the module docs).
    pub fn commit(&self, files: &[(String, Vec<u8>)]) -> Result<(), OwnedDirError> {
        let _lock = self.lock()?;
        let names: Vec<String> = files.iter().map(|(n, _)| n.clone()).collect();
        self.check(&names)?;
        let previous = self.owned()?;
        let new: BTreeSet<String> = names.iter().cloned().collect();
        self.write_manifest(previous.union(&new).cloned().collect())?;
        for (name, bytes) in files {
            write_atomic(&self.dir.join(name), bytes).map_err(self.io(name))?;
        }
        for stale in previous.difference(&new) {
            match fs::remove_file(self.dir.join(stale)) {
                Err(e) if e.kind() != io::ErrorKind::NotFound => return Err(self.io(stale)(e)),
                _ => {}
            }
        }
        self.remove_own_temporaries(&previous.union(&new).cloned().collect())?;
        self.write_manifest(new)
    }

    fn lock(&self) -> Result<File, OwnedDirError> {
        let lock = OpenOptions::new()
            .create(true)
            .truncate(false)
            .write(true)
            .open(self.dir.join(LOCK_FILE))
            .map_err(self.io(LOCK_FILE))?;
        lock.lock().map_err(self.io(LOCK_FILE))?;
        Ok(lock)
    }

    fn write_manifest(&self, files: BTreeSet<String>) -> Result<(), OwnedDirError> {
        let name = self.manifest_name();
        let manifest = Manifest {
            command: format!("gspm {}", self.command),
            files,
        };
        let text = serde_json::to_string_pretty(&manifest).expect("manifest serialises") + "\n";
        write_atomic(&self.dir.join(&name), text.as_bytes()).map_err(self.io(&name))
    }

    /// Remove `.NAME.XXXXXX` (the temporary files of [`write_atomic`]) for the names in `own`
    /// and for the manifest: what a killed write of this command's own files left.
    fn remove_own_temporaries(&self, own: &BTreeSet<String>) -> Result<(), OwnedDirError> {
        let manifest = self.manifest_name();
        let entries = fs::read_dir(&self.dir).map_err(self.io("."))?;
        for entry in entries.flatten() {
            let name = entry.file_name().to_string_lossy().into_owned();
            let Some((target, suffix)) = temporary_of(&name) else {
                continue;
            };
            if (own.contains(target) || target == manifest) && is_random_suffix(suffix) {
                let _ = fs::remove_file(entry.path());
            }
        }
        Ok(())
    }
}

/// `(NAME, XXXXXX)` of a temporary file name `.NAME.XXXXXX`.
fn temporary_of(name: &str) -> Option<(&str, &str)> {
    let rest = name.strip_prefix('.')?;
    let dot = rest.rfind('.')?;
    Some((&rest[..dot], &rest[dot + 1..]))
}

/// The random part `tempfile` appends: six ASCII letters or digits.
fn is_random_suffix(s: &str) -> bool {
    s.len() == 6 && s.bytes().all(|b| b.is_ascii_alphanumeric())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn files(names: &[&str]) -> Vec<(String, Vec<u8>)> {
        names
            .iter()
            .map(|n| (n.to_string(), n.as_bytes().to_vec()))
            .collect()
    }

    fn listing(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn a_second_commit_removes_only_its_own_earlier_files() {
        let dir = tempfile::tempdir().unwrap();
        let owned = OwnedDir::new(dir.path(), "run");
        owned
            .commit(&files(&["summary.json", "t_0.1.csv", "final.csv"]))
            .unwrap();
        fs::write(dir.path().join("notes.txt"), "mine").unwrap();
        fs::write(dir.path().join(".final.csv.Ab12Cd"), "killed write").unwrap();
        fs::write(dir.path().join(".notes.txt.Ab12Cd"), "someone else's").unwrap();
        owned
            .commit(&files(&["summary.json", "last_good.csv"]))
            .unwrap();
        assert_eq!(
            listing(dir.path()),
            [
                ".gspm-run.manifest.json",
                ".gspm.lock",
                ".notes.txt.Ab12Cd",
                "last_good.csv",
                "notes.txt",
                "summary.json"
            ]
        );
        assert_eq!(
            owned.owned().unwrap(),
            ["last_good.csv", "summary.json"]
                .map(String::from)
                .into_iter()
                .collect()
        );
    }

    #[test]
    fn a_file_it_did_not_write_is_never_overwritten() {
        let dir = tempfile::tempdir().unwrap();
        fs::write(dir.path().join("summary.json"), "a user's file").unwrap();
        let owned = OwnedDir::new(dir.path(), "run");
        let err = owned
            .commit(&files(&["final.csv", "summary.json"]))
            .unwrap_err();
        assert!(matches!(&err, OwnedDirError::Foreign { names, .. } if names == &["summary.json"]));
        assert!(err.to_string().contains("did not write"), "{err}");
        assert_eq!(
            fs::read_to_string(dir.path().join("summary.json")).unwrap(),
            "a user's file"
        );
        assert!(
            !dir.path().join("final.csv").exists(),
            "half a set was written"
        );
    }

    #[test]
    fn commands_keep_separate_manifests() {
        let dir = tempfile::tempdir().unwrap();
        OwnedDir::new(dir.path(), "verify")
            .commit(&files(&["README.md"]))
            .unwrap();
        OwnedDir::new(dir.path(), "performance")
            .commit(&files(&["performance.md"]))
            .unwrap();
        OwnedDir::new(dir.path(), "verify")
            .commit(&files(&["README.md", "a.md"]))
            .unwrap();
        assert!(dir.path().join("performance.md").exists());
        let err = OwnedDir::new(dir.path(), "performance")
            .check(&["README.md".into()])
            .unwrap_err();
        assert!(err.to_string().contains("gspm performance"), "{err}");
    }

    #[test]
    fn temporary_names_are_recognised() {
        assert_eq!(
            temporary_of(".final.csv.Ab12Cd"),
            Some(("final.csv", "Ab12Cd"))
        );
        assert!(is_random_suffix("Ab12Cd"));
        assert!(!is_random_suffix("Ab12C"));
        assert!(!is_random_suffix("Ab-2Cd"));
        assert_eq!(temporary_of("final.csv"), None);
    }
}
