//! Atomic file output and output-directory checks.
//!
//! [`write_atomic`] writes to a temporary sibling file and renames it over
//! the target, so a reader sees either the old file or the complete new one,
//! never a partial write. [`check_writable_dir`] proves early that a run's
//! output directory can be written, before any expensive work is done.

use std::fs::{self, OpenOptions};
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// Per-process counter that makes temporary and probe names unique.
static COUNTER: AtomicU64 = AtomicU64::new(0);

fn unique_suffix() -> String {
    format!(
        "{}-{}",
        std::process::id(),
        COUNTER.fetch_add(1, Ordering::Relaxed)
    )
}

/// The directory a path lives in; `"."` for a bare file name.
fn parent_dir(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// Writes `contents` to `path` atomically.
///
/// The bytes go to a temporary file (`tempfile`, named `.<file name>.<random>`) in the same
/// directory as `path`, so the final rename never crosses a file system, which is then renamed
/// over `path`. On Unix the rename is atomic: other processes see either the previous file or
/// the complete new one. The data is not fsynced, so the write is atomic but not durable across
/// a power loss.
///
/// The new file gets fresh permissions (subject to the umask); the old target's permissions
/// are not carried over. If `path` is a symbolic link the link itself is replaced, not the
/// file it points to.
///
/// # Errors
///
/// Any I/O error from creating, writing or renaming the temporary file, or
/// [`io::ErrorKind::InvalidInput`] if `path` has no file name (e.g. it ends in `..`). The
/// parent directory is not created. On error the temporary file is removed and the target is
/// left untouched.
pub fn write_atomic(path: &Path, contents: &[u8]) -> io::Result<()> {
    let file_name = path.file_name().ok_or_else(|| {
        io::Error::new(
            io::ErrorKind::InvalidInput,
            format!("no file name in output path {}", path.display()),
        )
    })?;
    let mut prefix = std::ffi::OsString::from(".");
    prefix.push(file_name);
    prefix.push(".");
    let mut builder = tempfile::Builder::new();
    builder.prefix(&prefix);
    // as a plain `File::create` would (0666 less the umask), not tempfile's private 0600
    #[cfg(unix)]
    builder.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o666));
    let mut tmp = builder.tempfile_in(parent_dir(path))?;
    tmp.write_all(contents)?;
    tmp.flush()?;
    // on failure the temporary file is removed when the error drops it
    tmp.persist(path).map(drop).map_err(|e| e.error)
}

/// Makes sure `dir` exists and files can be created in it.
///
/// Missing directories (including parents) are created, then a probe file
/// `.write-probe-<pid>-<counter>` is created, written and removed.
///
/// # Errors
///
/// Any I/O error from creating the directories or the probe file, e.g. when
/// `dir` or one of its ancestors is a regular file
/// ([`io::ErrorKind::NotADirectory`]), or permissions forbid writing;
/// [`io::ErrorKind::InvalidInput`] for an empty path (pass `"."` for the
/// current directory). On error, every directory this call created is removed again
/// (deepest first), so a failed check leaves the file system as it was.
pub fn check_writable_dir(dir: &Path) -> io::Result<()> {
    check_writable_dir_with(dir, probe_write)
}

fn probe_write(dir: &Path) -> io::Result<()> {
    let probe = dir.join(format!(".write-probe-{}", unique_suffix()));
    let mut file = OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&probe)?;
    let written = file.write_all(b"probe").and_then(|()| file.flush());
    drop(file);
    let removed = fs::remove_file(&probe);
    written.and(removed)
}

/// [`check_writable_dir`] with the probe step injectable for tests.
fn check_writable_dir_with(
    dir: &Path,
    probe: impl FnOnce(&Path) -> io::Result<()>,
) -> io::Result<()> {
    let mut created: Vec<PathBuf> = Vec::new();
    let result = create_dirs_recording(dir, &mut created).and_then(|()| probe(dir));
    if result.is_err() {
        // `created` is ordered outermost first; remove deepest first.
        // remove_dir only removes empty directories, so nothing someone else
        // put there in the meantime is lost.
        for d in created.iter().rev() {
            let _ = fs::remove_dir(d);
        }
    }
    result
}

/// Creates `dir` and its missing ancestors one at a time, recording in
/// `created` (outermost first) exactly the directories this call created.
fn create_dirs_recording(dir: &Path, created: &mut Vec<PathBuf>) -> io::Result<()> {
    if dir.as_os_str().is_empty() {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            "empty output directory path",
        ));
    }
    let mut missing: Vec<&Path> = Vec::new();
    let mut cur = Some(dir);
    while let Some(p) = cur {
        if p.as_os_str().is_empty() {
            break;
        }
        match fs::metadata(p) {
            Ok(meta) if meta.is_dir() => break,
            Ok(_) => {
                return Err(io::Error::new(
                    io::ErrorKind::NotADirectory,
                    format!("{} exists and is not a directory", p.display()),
                ));
            }
            Err(e) if e.kind() == io::ErrorKind::NotFound => {
                missing.push(p);
                cur = p.parent();
            }
            Err(e) => return Err(e),
        }
    }
    for p in missing.into_iter().rev() {
        match fs::create_dir(p) {
            Ok(()) => created.push(p.to_path_buf()),
            // Someone else created it concurrently: fine, but not ours.
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists && p.is_dir() => {}
            Err(e) => return Err(e),
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fresh, not yet existing directory path under the system temp dir.
    fn scratch(tag: &str) -> PathBuf {
        std::env::temp_dir().join(format!("gspm-atomic-{tag}-{}", unique_suffix()))
    }

    fn entries(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn writes_new_file_and_leaves_no_temp() {
        let dir = scratch("new");
        fs::create_dir_all(&dir).unwrap();
        let target = dir.join("report.json");
        write_atomic(&target, b"{\"ok\":true}").unwrap();
        assert_eq!(fs::read(&target).unwrap(), b"{\"ok\":true}");
        assert_eq!(entries(&dir), vec!["report.json".to_string()]);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    #[cfg(unix)]
    fn written_files_get_the_permissions_of_a_plain_create() {
        use std::os::unix::fs::PermissionsExt;
        let dir = scratch("mode");
        fs::create_dir_all(&dir).unwrap();
        let plain = dir.join("plain.txt");
        fs::File::create(&plain).unwrap();
        let atomic = dir.join("atomic.txt");
        write_atomic(&atomic, b"x").unwrap();
        let mode = |p: &Path| fs::metadata(p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode(&atomic), mode(&plain));
        let _ = fs::remove_dir_all(&dir);
    }

    #[test]
    fn replaces_existing_file_completely() {
        let dir = scratch("replace");
        fs::create_dir_all(&dir).unwrap();
        let target = dir.join("data.csv");
        fs::write(&target, vec![b'x'; 10_000]).unwrap();
        write_atomic(&target, b"short").unwrap();
        assert_eq!(fs::read(&target).unwrap(), b"short");
        assert_eq!(entries(&dir), vec!["data.csv".to_string()]);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn readers_only_ever_see_complete_contents() {
        let dir = scratch("readers");
        fs::create_dir_all(&dir).unwrap();
        let target = dir.join("big.bin");
        let a = vec![b'a'; 1 << 20];
        let b = vec![b'b'; 1 << 20];
        write_atomic(&target, &a).unwrap();
        let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
        let reader = {
            let target = target.clone();
            let stop = stop.clone();
            std::thread::spawn(move || {
                let mut reads = 0usize;
                while !stop.load(Ordering::Relaxed) {
                    let got = fs::read(&target).expect("target must always exist");
                    assert_eq!(got.len(), 1 << 20, "partial file observed");
                    let first = got[0];
                    assert!(got.iter().all(|&c| c == first), "mixed contents observed");
                    reads += 1;
                }
                reads
            })
        };
        for i in 0..40 {
            write_atomic(&target, if i % 2 == 0 { &b } else { &a }).unwrap();
        }
        stop.store(true, Ordering::Relaxed);
        assert!(reader.join().unwrap() > 0);
        assert_eq!(entries(&dir), vec!["big.bin".to_string()]);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn bare_relative_name_uses_current_dir_parent() {
        assert_eq!(parent_dir(Path::new("out.svg")), Path::new("."));
        assert_eq!(parent_dir(Path::new("a/out.svg")), Path::new("a"));
    }

    #[test]
    fn write_under_regular_file_fails_and_leaves_nothing() {
        let dir = scratch("underfile");
        fs::create_dir_all(&dir).unwrap();
        let file = dir.join("plain");
        fs::write(&file, b"i am a file").unwrap();
        let err = write_atomic(&file.join("out.txt"), b"data").unwrap_err();
        assert_ne!(err.kind(), io::ErrorKind::InvalidInput);
        assert_eq!(entries(&dir), vec!["plain".to_string()]);
        assert_eq!(fs::read(&file).unwrap(), b"i am a file");
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn failed_rename_removes_temp_and_keeps_target() {
        // Renaming a file over a non-empty directory fails after the temp
        // file has been written: the temp must be cleaned up.
        let dir = scratch("renamefail");
        let target = dir.join("occupied");
        fs::create_dir_all(target.join("inner")).unwrap();
        assert!(write_atomic(&target, b"data").is_err());
        assert_eq!(entries(&dir), vec!["occupied".to_string()]);
        assert!(target.join("inner").is_dir());
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn path_without_file_name_is_invalid_input() {
        let err = write_atomic(Path::new("/"), b"x").unwrap_err();
        assert_eq!(err.kind(), io::ErrorKind::InvalidInput);
    }

    #[test]
    fn check_creates_missing_dirs_and_leaves_no_probe() {
        let root = scratch("check");
        let dir = root.join("a").join("b");
        check_writable_dir(&dir).unwrap();
        assert!(dir.is_dir());
        assert!(entries(&dir).is_empty());
        // Existing directory: still fine, still clean.
        check_writable_dir(&dir).unwrap();
        assert!(entries(&dir).is_empty());
        fs::remove_dir_all(&root).unwrap();
    }

    #[test]
    fn check_under_regular_file_fails_and_leaves_nothing() {
        let root = scratch("checkfile");
        fs::create_dir_all(&root).unwrap();
        let file = root.join("plain");
        fs::write(&file, b"x").unwrap();
        assert!(check_writable_dir(&file).is_err());
        assert!(check_writable_dir(&file.join("sub").join("deeper")).is_err());
        assert_eq!(entries(&root), vec!["plain".to_string()]);
        fs::remove_dir_all(&root).unwrap();
    }

    #[test]
    fn failed_probe_removes_only_the_dirs_it_created() {
        let root = scratch("probefail");
        fs::create_dir_all(&root).unwrap();
        let dir = root.join("x").join("y").join("z");
        let err = check_writable_dir_with(&dir, |d| {
            assert!(d.is_dir());
            Err(io::Error::new(io::ErrorKind::PermissionDenied, "simulated"))
        })
        .unwrap_err();
        assert_eq!(err.kind(), io::ErrorKind::PermissionDenied);
        assert!(root.is_dir(), "pre-existing directory must stay");
        assert!(entries(&root).is_empty(), "created dirs must be removed");

        // A pre-existing target directory is never removed.
        let existing = root.join("keep");
        fs::create_dir(&existing).unwrap();
        assert!(check_writable_dir_with(&existing, |_| Err(io::Error::other("no"))).is_err());
        assert!(existing.is_dir());
        fs::remove_dir_all(&root).unwrap();
    }

    #[test]
    fn empty_dir_path_is_rejected() {
        let err = check_writable_dir(Path::new("")).unwrap_err();
        assert_eq!(err.kind(), io::ErrorKind::InvalidInput);
    }
}
