//! An output folder that a command owns only in part: the files it wrote, as its manifest
//! records them, by name and by content.
//!
//! A command (`gspm run`, `verify`, `assess`, `performance`) writes its whole set of files with
//! [`OwnedDir::commit`], in this order:
//!
//! 1. the folder is locked (`.gspm.lock`, an advisory lock the system releases when the
//!    process ends, so a killed command never leaves it held);
//! 2. the command's manifest (`.gspm-<command>.manifest.json`, [`manifest`]) is read, bounded,
//!    and every entry checked: an entry that is not a plain file name of the command's kinds
//!    ([`crate::run::file_name`]) refuses the folder;
//! 3. ownership is checked by content: a listed file that is present must have the size and
//!    SHA-256 the manifest recorded, and a file of the new set that is present must be listed;
//!    anything else is foreign and refuses the folder, naming the file. Nothing has been
//!    written or deleted when a folder is refused;
//! 4. the manifest is rewritten with `"complete": false`, the files present in `files` and the
//!    new set in `incoming`;
//! 5. the new set is written into the staging folder `.gspm-<command>.staging` inside the
//!    folder. If a write fails (a full disk), the staged files are removed, the manifest is
//!    put back as it was, and the folder is as before;
//! 6. each staged file is renamed over its target (one atomic step per file);
//! 7. the command's earlier files that the new set does not hold are removed, then the
//!    staging folder;
//! 8. the manifest is rewritten last, `"complete": true`, listing exactly the new set.
//!
//! So a reader checks one thing: a folder holds a complete set of a command's files only if
//! that command's manifest says `"complete": true`, and then every file it lists has the
//! recorded size and digest. A command killed at any point (SIGINT, SIGTERM, a full disk)
//! leaves either the old complete set or an incomplete manifest, never a complete manifest
//! over files of two sets; the next commit takes up what it finds (the files that match
//! either list, the staged leftovers) and finishes. Nothing else in the folder is touched,
//! whatever the manifest says.

mod content;
mod fault;
pub mod manifest;

pub use content::Entry;
pub use manifest::{BadManifest, MAX_MANIFEST_BYTES, Manifest};

use crate::run::file_name::check_plain_file_name;
use content::{entry_of_file, exists};
use manifest::LoadError;
use std::collections::{BTreeMap, BTreeSet};
use std::fs::{self, File, OpenOptions};
use std::io::{self, Write};
use std::path::{Path, PathBuf};

/// The lock file every gspm command takes in a folder it writes into.
pub const LOCK_FILE: &str = ".gspm.lock";

/// The commands that write output folders, each with the kinds of file it writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Command {
    /// `gspm run`: `final.csv`, `t_<T>.csv`, `last_good.csv`, `summary.json`.
    Run,
    /// `gspm verify`: reports, charts, `summary.json`.
    Verify,
    /// `gspm assess`: `report.md`, its charts, `summary.json`.
    Assess,
    /// `gspm performance`: `performance.md`, its chart, `performance.json`.
    Performance,
}

impl Command {
    /// The subcommand's name (`"run"`).
    pub fn name(self) -> &'static str {
        match self {
            Command::Run => "run",
            Command::Verify => "verify",
            Command::Assess => "assess",
            Command::Performance => "performance",
        }
    }

    /// The endings of the files it may own.
    pub fn kinds(self) -> &'static [&'static str] {
        match self {
            Command::Run => &[".csv", ".json"],
            Command::Verify | Command::Assess | Command::Performance => &[".md", ".svg", ".json"],
        }
    }

    fn display(self) -> String {
        format!("gspm {}", self.name())
    }
}

/// Why a commit was refused or failed.
#[derive(Debug, thiserror::Error)]
pub enum OwnedDirError {
    /// Files are present that the command did not write, or that changed since (bad input).
    #[error(
        "{} holds files that `{command}` did not write, as its manifest {manifest} records \
         them: {}; nothing was written or deleted: choose another output folder or move {}",
        dir.display(),
        names.join(", "),
        if names.len() == 1 { "it" } else { "them" }
    )]
    Foreign {
        /// The folder.
        dir: PathBuf,
        /// The command (`gspm run`).
        command: String,
        /// Its manifest's file name.
        manifest: String,
        /// Each foreign file with why (`final.csv (changed since ...)`).
        names: Vec<String>,
    },
    /// The manifest is refused (bad input).
    #[error(transparent)]
    BadManifest(#[from] BadManifest),
    /// A name of the set is not a plain file name of the command's kinds (bad input).
    #[error("{name:?} cannot be the name of a file `{command}` writes: {why}")]
    BadName {
        /// The name.
        name: String,
        /// The command.
        command: String,
        /// Why not.
        why: String,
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

impl OwnedDirError {
    /// Whether the folder or the set was refused as it is (bad input), not failed on I/O.
    pub fn is_refusal(&self) -> bool {
        !matches!(self, OwnedDirError::Io { .. })
    }
}

/// What the command finds in the folder (steps 2 and 3 of the module docs).
struct Survey {
    /// The manifest as it was.
    previous: Option<Manifest>,
    /// The command's files present, each with the entry it matches.
    present: BTreeMap<String, Entry>,
    /// The files an interrupted commit left in the staging folder.
    staged: Vec<String>,
}

/// An output folder as one command sees it (see the module docs).
#[derive(Debug, Clone)]
pub struct OwnedDir {
    dir: PathBuf,
    command: Command,
}

impl OwnedDir {
    /// The folder `dir` as written by `command`.
    pub fn new(dir: &Path, command: Command) -> Self {
        Self {
            dir: dir.to_path_buf(),
            command,
        }
    }

    fn manifest_name(&self) -> String {
        format!(".gspm-{}.manifest.json", self.command.name())
    }

    fn staging(&self) -> PathBuf {
        self.dir
            .join(format!(".gspm-{}.staging", self.command.name()))
    }

    fn io(&self, path: &Path) -> impl Fn(io::Error) -> OwnedDirError + '_ {
        let path = path.to_path_buf();
        move |source| OwnedDirError::Io {
            path: path.clone(),
            source,
        }
    }

    /// The command's manifest here, checked (`None` without one).
    pub fn manifest(&self) -> Result<Option<Manifest>, OwnedDirError> {
        let path = self.dir.join(self.manifest_name());
        Manifest::load(&path, &self.command.display(), self.command.kinds()).map_err(|e| match e {
            LoadError::Bad(bad) => bad.into(),
            LoadError::Io(source) => OwnedDirError::Io { path, source },
        })
    }

    /// Whether this command has a manifest here.
    pub fn has_manifest(&self) -> bool {
        exists(&self.dir.join(self.manifest_name()))
    }

    /// Refuse now, before any work, what [`OwnedDir::commit`] of a set named `names` would
    /// refuse: a bad manifest, a bad name, a foreign file. It writes nothing (not even the
    /// lock file); the commit checks again under the lock.
    ///
    /// Another gspm command may be committing here at the same time, and its half-made set
    /// (its staging folder, a file renamed but not yet in a complete manifest) must not read
    /// as foreign: so the folder is surveyed under its lock when it has a lock file, and a
    /// survey made without one is taken again under the lock if a commit began meanwhile (a
    /// commit creates the lock file before anything else).
    pub fn check(&self, names: &[String]) -> Result<(), OwnedDirError> {
        if let Some(_held) = self.existing_lock()? {
            return self.survey(names).map(drop);
        }
        let unlocked = self.survey(names).map(drop);
        if unlocked.is_err()
            && let Some(_held) = self.existing_lock()?
        {
            return self.survey(names).map(drop);
        }
        unlocked
    }

    /// The folder's lock, taken, if the folder has a lock file (none is created).
    fn existing_lock(&self) -> Result<Option<File>, OwnedDirError> {
        let path = self.dir.join(LOCK_FILE);
        let Ok(lock) = OpenOptions::new().write(true).open(&path) else {
            return Ok(None);
        };
        lock.lock().map_err(self.io(&path))?;
        Ok(Some(lock))
    }

    /// Write `files` as this command's whole set here (the steps of the module docs).
    pub fn commit(&self, files: &[(String, Vec<u8>)]) -> Result<(), OwnedDirError> {
        let _lock = self.lock()?;
        let names: Vec<String> = files.iter().map(|(n, _)| n.clone()).collect();
        let survey = self.survey(&names)?;
        let incoming: BTreeMap<String, Entry> = files
            .iter()
            .map(|(name, bytes)| (name.clone(), Entry::of(bytes)))
            .collect();
        self.remove_staged(&survey.staged)?;
        self.write_manifest(&Manifest {
            command: self.command.display(),
            complete: false,
            files: survey.present.clone(),
            incoming: incoming.clone(),
        })?;
        if let Err(e) = self.stage(files) {
            self.unstage(&names);
            self.restore(survey.previous.as_ref());
            return Err(e);
        }
        self.publish(&names, &survey.present, &incoming)?;
        self.write_manifest(&Manifest {
            command: self.command.display(),
            complete: true,
            files: incoming,
            incoming: BTreeMap::new(),
        })?;
        self.remove_manifest_temporaries();
        Ok(())
    }

    /// Every name plain, of the command's kinds, and given once.
    fn check_names(&self, names: &[String]) -> Result<(), OwnedDirError> {
        let mut seen = BTreeSet::new();
        for name in names {
            let why = check_plain_file_name(name, self.command.kinds())
                .err()
                .or_else(|| (!seen.insert(name)).then(|| "the set names it twice".to_string()));
            if let Some(why) = why {
                return Err(OwnedDirError::BadName {
                    name: name.clone(),
                    command: self.command.display(),
                    why,
                });
            }
        }
        Ok(())
    }

    /// Steps 2 and 3: the manifest, and which files present are the command's own.
    fn survey(&self, names: &[String]) -> Result<Survey, OwnedDirError> {
        self.check_names(names)?;
        let previous = self.manifest()?;
        let mut listed: BTreeMap<&String, Vec<&Entry>> = BTreeMap::new();
        if let Some(m) = &previous {
            for (name, entry) in m.files.iter().chain(&m.incoming) {
                listed.entry(name).or_default().push(entry);
            }
        }
        let mut present = BTreeMap::new();
        let mut foreign = Vec::new();
        for (name, entries) in &listed {
            let path = self.dir.join(name);
            if !exists(&path) {
                continue;
            }
            let sizes: Vec<u64> = entries.iter().map(|e| e.bytes).collect();
            match entry_of_file(&path, &sizes).map_err(self.io(&path))? {
                Some(found) if entries.contains(&&found) => {
                    present.insert((*name).clone(), found);
                }
                _ => foreign.push(format!(
                    "{name} (not as `{}` wrote it)",
                    self.command.display()
                )),
            }
        }
        for name in names {
            if !listed.contains_key(name) && exists(&self.dir.join(name)) {
                foreign.push(format!("{name} (not in its manifest)"));
            }
        }
        let staged = self.staged_leftovers(previous.as_ref(), &mut foreign)?;
        if !foreign.is_empty() {
            return Err(OwnedDirError::Foreign {
                dir: self.dir.clone(),
                command: self.command.display(),
                manifest: self.manifest_name(),
                names: foreign,
            });
        }
        Ok(Survey {
            previous,
            present,
            staged,
        })
    }

    /// The files an interrupted commit left in the staging folder: only names of that
    /// commit's `incoming` set, and no folder; anything else there is foreign.
    fn staged_leftovers(
        &self,
        previous: Option<&Manifest>,
        foreign: &mut Vec<String>,
    ) -> Result<Vec<String>, OwnedDirError> {
        let staging = self.staging();
        let Ok(meta) = fs::symlink_metadata(&staging) else {
            return Ok(Vec::new());
        };
        let shown = staging.file_name().unwrap_or_default().to_string_lossy();
        let under_way = previous.filter(|m| !m.complete);
        let (true, Some(manifest)) = (meta.is_dir(), under_way) else {
            foreign.push(format!("{shown} (no commit of theirs is under way)"));
            return Ok(Vec::new());
        };
        let mut staged = Vec::new();
        for entry in fs::read_dir(&staging).map_err(self.io(&staging))? {
            let entry = entry.map_err(self.io(&staging))?;
            let name = entry.file_name().to_string_lossy().into_owned();
            let is_dir = entry.file_type().map_err(self.io(&staging))?.is_dir();
            if is_dir || !manifest.incoming.contains_key(&name) {
                foreign.push(format!("{shown}/{name} (not a file of their commit)"));
                break;
            }
            staged.push(name);
        }
        Ok(staged)
    }

    /// Remove what an interrupted commit left in the staging folder, and the folder.
    fn remove_staged(&self, staged: &[String]) -> Result<(), OwnedDirError> {
        let staging = self.staging();
        if !exists(&staging) {
            return Ok(());
        }
        for name in staged {
            let path = staging.join(name);
            fs::remove_file(&path).map_err(self.io(&path))?;
        }
        fs::remove_dir(&staging).map_err(self.io(&staging))?;
        fault::point();
        Ok(())
    }

    /// Step 5: the new set in the staging folder.
    fn stage(&self, files: &[(String, Vec<u8>)]) -> Result<(), OwnedDirError> {
        let staging = self.staging();
        fs::create_dir(&staging).map_err(self.io(&staging))?;
        fault::point();
        for (name, bytes) in files {
            let path = staging.join(name);
            OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(&path)
                .and_then(|mut f| f.write_all(bytes).and_then(|()| f.flush()))
                .map_err(self.io(&path))?;
            fault::point();
        }
        Ok(())
    }

    /// Undo [`OwnedDir::stage`] after a failed write (best effort: the commit has failed).
    fn unstage(&self, names: &[String]) {
        let staging = self.staging();
        for name in names {
            let _ = fs::remove_file(staging.join(name));
        }
        let _ = fs::remove_dir(&staging);
    }

    /// Put the manifest back as it was before a failed commit (best effort: if this fails
    /// too, the manifest stays incomplete, which no reader takes for a complete set).
    fn restore(&self, previous: Option<&Manifest>) {
        match previous {
            Some(m) => {
                let _ = self.write_manifest(m);
            }
            None => {
                let _ = fs::remove_file(self.dir.join(self.manifest_name()));
            }
        }
    }

    /// Steps 6 and 7: the staged files over their targets, the earlier files the new set does
    /// not hold removed, then the staging folder.
    fn publish(
        &self,
        names: &[String],
        present: &BTreeMap<String, Entry>,
        incoming: &BTreeMap<String, Entry>,
    ) -> Result<(), OwnedDirError> {
        let staging = self.staging();
        for name in names {
            let target = self.dir.join(name);
            fs::rename(staging.join(name), &target).map_err(self.io(&target))?;
            fault::point();
        }
        for stale in present.keys().filter(|n| !incoming.contains_key(*n)) {
            let path = self.dir.join(stale);
            match fs::remove_file(&path) {
                Err(e) if e.kind() != io::ErrorKind::NotFound => return Err(self.io(&path)(e)),
                _ => fault::point(),
            }
        }
        fs::remove_dir(&staging).map_err(self.io(&staging))?;
        fault::point();
        Ok(())
    }

    fn lock(&self) -> Result<File, OwnedDirError> {
        let path = self.dir.join(LOCK_FILE);
        let lock = OpenOptions::new()
            .create(true)
            .truncate(false)
            .write(true)
            .open(&path)
            .map_err(self.io(&path))?;
        lock.lock().map_err(self.io(&path))?;
        Ok(lock)
    }

    fn write_manifest(&self, manifest: &Manifest) -> Result<(), OwnedDirError> {
        let path = self.dir.join(self.manifest_name());
        super::atomic::write_atomic(&path, manifest.to_text().as_bytes())
            .map_err(self.io(&path))?;
        fault::point();
        Ok(())
    }

    /// Remove `.<manifest>.XXXXXX`, what a killed write of the manifest left
    /// ([`super::atomic::write_atomic`]'s temporary files).
    fn remove_manifest_temporaries(&self) {
        let manifest = self.manifest_name();
        let Ok(entries) = fs::read_dir(&self.dir) else {
            return;
        };
        for entry in entries.flatten() {
            let name = entry.file_name().to_string_lossy().into_owned();
            if temporary_of(&name).is_some_and(|(t, s)| t == manifest && is_random_suffix(s)) {
                let _ = fs::remove_file(entry.path());
            }
        }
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

    fn complete_set(owned: &OwnedDir) -> Vec<String> {
        let m = owned.manifest().unwrap().unwrap();
        assert!(m.complete && m.incoming.is_empty());
        m.files.keys().cloned().collect()
    }

    fn manifest_path(dir: &Path) -> PathBuf {
        dir.join(".gspm-run.manifest.json")
    }

    #[test]
    fn a_second_commit_removes_only_its_own_earlier_files() {
        let dir = tempfile::tempdir().unwrap();
        let owned = OwnedDir::new(dir.path(), Command::Run);
        owned
            .commit(&files(&["summary.json", "t_0.1.csv", "final.csv"]))
            .unwrap();
        fs::write(dir.path().join("notes.txt"), "mine").unwrap();
        // what write_atomic of the manifest leaves when killed: `.` + the name + `.XXXXXX`
        fs::write(dir.path().join("..gspm-run.manifest.json.Ab12Cd"), "killed").unwrap();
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
        assert_eq!(complete_set(&owned), ["last_good.csv", "summary.json"]);
        let m = owned.manifest().unwrap().unwrap();
        assert_eq!(m.files["summary.json"], Entry::of(b"summary.json"));
    }

    #[test]
    fn a_file_it_did_not_write_is_never_overwritten() {
        let dir = tempfile::tempdir().unwrap();
        fs::write(dir.path().join("summary.json"), "a user's file").unwrap();
        let owned = OwnedDir::new(dir.path(), Command::Run);
        let err = owned
            .commit(&files(&["final.csv", "summary.json"]))
            .unwrap_err();
        assert!(
            matches!(&err, OwnedDirError::Foreign { names, .. } if names == &["summary.json (not in its manifest)"]),
            "{err}"
        );
        assert!(err.to_string().contains("did not write"), "{err}");
        assert_eq!(
            fs::read_to_string(dir.path().join("summary.json")).unwrap(),
            "a user's file"
        );
        assert_eq!(listing(dir.path()), [".gspm.lock", "summary.json"]);
    }

    #[test]
    fn a_listed_file_that_changed_is_foreign_and_nothing_is_deleted() {
        let dir = tempfile::tempdir().unwrap();
        let owned = OwnedDir::new(dir.path(), Command::Run);
        owned.commit(&files(&["final.csv", "t_0.1.csv"])).unwrap();
        // the user's own final.csv now, same size, other bytes
        fs::write(dir.path().join("final.csv"), "FINAL.CSV").unwrap();
        let before = listing(dir.path());
        for next in [&["summary.json"][..], &["final.csv"][..]] {
            let err = owned.commit(&files(next)).unwrap_err();
            assert!(
                err.to_string()
                    .contains("final.csv (not as `gspm run` wrote it)"),
                "{err}"
            );
            assert!(err.is_refusal());
        }
        assert_eq!(listing(dir.path()), before);
        assert_eq!(
            fs::read_to_string(dir.path().join("final.csv")).unwrap(),
            "FINAL.CSV"
        );
        assert!(dir.path().join("t_0.1.csv").exists());
    }

    /// The attack of issue 27: a crafted entry would have deleted a file outside the folder.
    #[test]
    fn a_crafted_entry_refuses_the_folder_and_deletes_nothing() {
        let top = tempfile::tempdir().unwrap();
        let dir = top.path().join("o");
        fs::create_dir(&dir).unwrap();
        let owned = OwnedDir::new(&dir, Command::Run);
        owned.commit(&files(&["final.csv"])).unwrap();
        fs::write(top.path().join("victim.txt"), "precious").unwrap();
        let text = fs::read_to_string(manifest_path(&dir)).unwrap();
        let entry = serde_json::to_string(&Entry::of(b"precious")).unwrap();
        let crafted = text.replacen(
            "\"files\": {",
            &format!("\"files\": {{\"../victim.txt\": {entry},"),
            1,
        );
        assert_ne!(crafted, text);
        fs::write(manifest_path(&dir), &crafted).unwrap();
        let err = owned.commit(&files(&["summary.json"])).unwrap_err();
        assert!(matches!(err, OwnedDirError::BadManifest(_)), "{err}");
        assert!(err.to_string().contains("\"../victim.txt\""), "{err}");
        assert_eq!(
            fs::read_to_string(top.path().join("victim.txt")).unwrap(),
            "precious"
        );
        assert!(dir.join("final.csv").exists());
        assert_eq!(fs::read_to_string(manifest_path(&dir)).unwrap(), crafted);
        assert!(owned.check(&[]).is_err(), "the early check refuses it too");
    }

    #[cfg(unix)]
    #[test]
    fn a_link_in_place_of_an_own_file_is_foreign_and_its_target_untouched() {
        let top = tempfile::tempdir().unwrap();
        let owned = OwnedDir::new(top.path(), Command::Run);
        owned.commit(&files(&["final.csv"])).unwrap();
        let victim = top.path().join("victim.csv");
        fs::write(&victim, "final.csv").unwrap();
        fs::remove_file(top.path().join("final.csv")).unwrap();
        std::os::unix::fs::symlink(&victim, top.path().join("final.csv")).unwrap();
        let err = owned.commit(&files(&["final.csv"])).unwrap_err();
        assert!(err.to_string().contains("final.csv (not as"), "{err}");
        assert_eq!(fs::read_to_string(&victim).unwrap(), "final.csv");
    }

    #[test]
    fn a_name_that_is_not_plain_is_refused_before_anything_is_written() {
        let dir = tempfile::tempdir().unwrap();
        let owned = OwnedDir::new(dir.path(), Command::Verify);
        for (name, why) in [
            ("../escape.md", "separator"),
            ("/tmp/abs.md", "separator"),
            ("notes.txt", "does not end in"),
            ("README.md", "twice"),
        ] {
            let mut set = files(&["README.md"]);
            set.push((name.into(), b"x".to_vec()));
            let err = owned.commit(&set).unwrap_err();
            assert!(matches!(&err, OwnedDirError::BadName { .. }), "{err}");
            assert!(err.to_string().contains(why), "{name}: {err}");
        }
        assert_eq!(listing(dir.path()), [".gspm.lock"]);
    }

    #[test]
    fn commands_keep_separate_manifests() {
        let dir = tempfile::tempdir().unwrap();
        OwnedDir::new(dir.path(), Command::Verify)
            .commit(&files(&["README.md"]))
            .unwrap();
        OwnedDir::new(dir.path(), Command::Performance)
            .commit(&files(&["performance.md"]))
            .unwrap();
        OwnedDir::new(dir.path(), Command::Verify)
            .commit(&files(&["README.md", "a.md"]))
            .unwrap();
        assert!(dir.path().join("performance.md").exists());
        let err = OwnedDir::new(dir.path(), Command::Performance)
            .check(&["README.md".into()])
            .unwrap_err();
        assert!(err.to_string().contains("gspm performance"), "{err}");
    }

    /// What a commit killed while renaming leaves (steps 4-6 half done): an incomplete
    /// manifest, files of both sets, leftovers in the staging folder. The next commit takes
    /// it up and leaves exactly its own set under a complete manifest.
    #[test]
    fn an_interrupted_commit_is_taken_up_by_the_next() {
        let dir = tempfile::tempdir().unwrap();
        let owned = OwnedDir::new(dir.path(), Command::Run);
        owned.commit(&files(&["final.csv", "t_0.1.csv"])).unwrap();
        let old = owned.manifest().unwrap().unwrap();
        let new: BTreeMap<String, Entry> = [("final.csv", "new final"), ("t_0.2.csv", "new t")]
            .map(|(n, b)| (n.to_string(), Entry::of(b.as_bytes())))
            .into_iter()
            .collect();
        owned
            .write_manifest(&Manifest {
                command: "gspm run".into(),
                complete: false,
                files: old.files.clone(),
                incoming: new,
            })
            .unwrap();
        fs::create_dir(owned.staging()).unwrap();
        fs::write(owned.staging().join("t_0.2.csv"), "new").unwrap(); // cut short
        fs::write(dir.path().join("final.csv"), "new final").unwrap(); // already renamed
        assert!(!owned.manifest().unwrap().unwrap().complete);
        owned
            .commit(&files(&["final.csv", "summary.json"]))
            .unwrap();
        assert_eq!(
            listing(dir.path()),
            [
                ".gspm-run.manifest.json",
                ".gspm.lock",
                "final.csv",
                "summary.json"
            ]
        );
        assert_eq!(complete_set(&owned), ["final.csv", "summary.json"]);
    }

    /// A check made while another process commits here waits for the commit's lock: the
    /// other commit's staging folder is not foreign. (Seen as a failure of two concurrent
    /// `gspm run`s into one folder, about 1 in 100 under load, before the check took the lock.)
    #[test]
    fn a_check_waits_for_a_commit_under_way_instead_of_calling_its_files_foreign() {
        let dir = tempfile::tempdir().unwrap();
        let owned = OwnedDir::new(dir.path(), Command::Run);
        owned.commit(&files(&["final.csv"])).unwrap();
        // another commit, mid-way as an unlocked reader could see it: its staging folder
        // made, its manifest not yet re-read by that reader
        let commit = owned.lock().unwrap();
        fs::create_dir(owned.staging()).unwrap();
        fs::write(owned.staging().join("final.csv"), "new").unwrap();
        let path = dir.path().to_path_buf();
        let checker = std::thread::spawn(move || {
            OwnedDir::new(&path, Command::Run).check(&["final.csv".to_string()])
        });
        std::thread::sleep(std::time::Duration::from_millis(100));
        // the commit finishes: its staging folder gone, then its lock released
        owned.remove_staged(&["final.csv".to_string()]).unwrap();
        drop(commit);
        assert!(checker.join().unwrap().is_ok());
    }

    #[test]
    fn a_staging_folder_no_commit_left_is_foreign() {
        let dir = tempfile::tempdir().unwrap();
        let owned = OwnedDir::new(dir.path(), Command::Run);
        owned.commit(&files(&["final.csv"])).unwrap();
        fs::create_dir(owned.staging()).unwrap();
        fs::write(owned.staging().join("keep.txt"), "mine").unwrap();
        let err = owned.commit(&files(&["final.csv"])).unwrap_err();
        assert!(
            err.to_string().contains(".gspm-run.staging (no commit"),
            "{err}"
        );
        assert!(owned.staging().join("keep.txt").exists());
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
