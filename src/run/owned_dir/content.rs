//! Ownership by content: a file is a command's own only if its size and SHA-256 are those the
//! command's manifest recorded when it wrote it.

use crate::run::checksum::{Sha256, sha256_hex};
use serde::{Deserialize, Serialize};
use std::fs;
use std::io::{self, Read};
use std::path::Path;

/// One file as its command wrote it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Entry {
    /// Its size in bytes.
    pub bytes: u64,
    /// Its SHA-256, lower-case hex.
    pub sha256: String,
}

impl Entry {
    /// The entry of a file holding `contents`.
    pub fn of(contents: &[u8]) -> Self {
        Self {
            bytes: contents.len() as u64,
            sha256: sha256_hex(contents),
        }
    }

    /// Whether the digest is 64 lower-case hex digits.
    pub fn is_well_formed(&self) -> bool {
        self.sha256.len() == 64
            && self
                .sha256
                .bytes()
                .all(|b| b.is_ascii_digit() || (b'a'..=b'f').contains(&b))
    }
}

/// The entry of the regular file at `path` if its size is one of `sizes`, read in chunks so
/// that no more than its recorded size is read; `None` if there is no such file, it is not
/// a regular file (a link, a folder, a device) or its size is none of those.
pub fn entry_of_file(path: &Path, sizes: &[u64]) -> io::Result<Option<Entry>> {
    let meta = match fs::symlink_metadata(path) {
        Ok(meta) => meta,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(e),
    };
    if !meta.is_file() || !sizes.contains(&meta.len()) {
        return Ok(None);
    }
    let mut file = fs::File::open(path)?.take(meta.len() + 1);
    let mut hasher = Sha256::default();
    let mut buffer = vec![0u8; 1 << 16];
    let mut read = 0u64;
    loop {
        let n = file.read(&mut buffer)?;
        if n == 0 {
            break;
        }
        read += n as u64;
        hasher.update(&buffer[..n]);
    }
    Ok((read == meta.len()).then(|| Entry {
        bytes: read,
        sha256: hasher.hex(),
    }))
}

/// Whether anything (a file, a link, even a dangling one, a folder) is at `path`.
pub fn exists(path: &Path) -> bool {
    fs::symlink_metadata(path).is_ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_matches_the_entry_of_its_bytes_only() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("final.csv");
        fs::write(&path, b"x,m\n1,2\n").unwrap();
        let entry = Entry::of(b"x,m\n1,2\n");
        assert!(entry.is_well_formed());
        assert_eq!(
            entry_of_file(&path, &[entry.bytes]).unwrap(),
            Some(entry.clone())
        );
        // same size, other bytes: another digest
        fs::write(&path, b"x,m\n1,3\n").unwrap();
        assert_ne!(
            entry_of_file(&path, &[entry.bytes]).unwrap(),
            Some(entry.clone())
        );
        // another size is not read at all
        assert_eq!(entry_of_file(&path, &[3]).unwrap(), None);
        assert_eq!(entry_of_file(&dir.path().join("none"), &[8]).unwrap(), None);
    }

    #[cfg(unix)]
    #[test]
    fn a_link_is_never_a_commands_own_file() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("victim.csv");
        fs::write(&target, b"precious").unwrap();
        let link = dir.path().join("final.csv");
        std::os::unix::fs::symlink(&target, &link).unwrap();
        assert_eq!(entry_of_file(&link, &[8]).unwrap(), None);
        assert!(exists(&link));
        fs::remove_file(&target).unwrap();
        assert!(exists(&link), "a dangling link still exists");
    }

    /// A path that cannot be looked up (its parent is a file) is an error, not an absent file.
    #[test]
    fn a_path_that_cannot_be_looked_up_is_an_error() {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("a.csv");
        fs::write(&file, b"x").unwrap();
        assert!(entry_of_file(&file.join("b.csv"), &[1]).is_err());
    }

    /// A file whose metadata understates its size (here a `/proc` file, which says 0) is read
    /// one byte past its recorded size, so it never passes for the recorded file.
    #[cfg(target_os = "linux")]
    #[test]
    fn a_file_longer_than_its_metadata_is_not_the_recorded_one() {
        let status = Path::new("/proc/self/status");
        assert_eq!(fs::symlink_metadata(status).unwrap().len(), 0);
        assert_eq!(entry_of_file(status, &[0]).unwrap(), None);
    }

    #[test]
    fn malformed_digests_are_named() {
        let mut e = Entry::of(b"");
        e.sha256 = e.sha256.to_uppercase();
        assert!(!e.is_well_formed());
        e.sha256 = "ab".into();
        assert!(!e.is_well_formed());
    }
}
