//! Reading a whole input file with a cap on its size, whatever its metadata says.
//!
//! Every file gspm reads whole (scene files, catalog files, the states `gspm assess` measures)
//! is read through [`read_bounded`] or [`read_bounded_text`]: the file is opened, checked to
//! be a regular file, and read through [`std::io::Read::take`] for at most `limit + 1` bytes,
//! so a file larger than `limit` is an error naming the file, the size seen and the limit,
//! even where its metadata says it is small (`/proc` files say 0) or it grows while read.
//!
//! **Devices, pipes, FIFOs and sockets are refused**, with an error naming what the path is:
//! their size is unknown until read (`/dev/zero` never ends), and a FIFO without a writer
//! would block the reader. The file is opened non-blocking (`O_NONBLOCK` on Unix, which
//! regular files ignore) and its type is taken from the opened handle, so a FIFO never blocks
//! and a path swapped between a check and the open cannot slip through.

use std::fs::{File, OpenOptions};
use std::io::Read;
use std::path::{Path, PathBuf};

/// Why a file was not read.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum Refusal {
    /// Larger than the limit.
    #[error(
        "{}{seen} bytes, more than the {limit} bytes allowed for {what}",
        if *at_least { "at least " } else { "" }
    )]
    TooLarge {
        /// Bytes seen: the size its metadata gives, or `limit + 1` read before stopping.
        seen: u64,
        /// Whether `seen` is a lower bound (the read stopped there).
        at_least: bool,
        /// The limit in bytes.
        limit: u64,
        /// What the file is (and why its limit), as the message says it.
        what: String,
    },
    /// Not a regular file (a device, FIFO, socket or folder).
    #[error(
        "is a {kind}, not a regular file: gspm reads only regular files (devices, pipes, \
         FIFOs and sockets are refused: their size is unknown until read)"
    )]
    NotRegular {
        /// What it is.
        kind: &'static str,
    },
    /// The operating system's error opening or reading it.
    #[error("cannot be read: {message}")]
    Io {
        /// The error's text.
        message: String,
    },
    /// Not UTF-8 text ([`read_bounded_text`]).
    #[error("is not UTF-8 text")]
    NotUtf8,
}

/// A file that was not read, and why.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{}: {reason}", path.display())]
pub struct BoundedReadError {
    /// The file as given.
    pub path: PathBuf,
    /// Why not.
    pub reason: Refusal,
}

/// The bytes of the regular file `path`, at most `limit` of them; `what` names the file's
/// role (and the limit's reason) in the message of a file that is larger.
pub fn read_bounded(path: &Path, limit: u64, what: &str) -> Result<Vec<u8>, BoundedReadError> {
    let refuse = |reason| BoundedReadError {
        path: path.to_path_buf(),
        reason,
    };
    let io = |e: std::io::Error| {
        refuse(Refusal::Io {
            message: e.to_string(),
        })
    };
    let file = open_nonblocking(path).map_err(io)?;
    let meta = file.metadata().map_err(io)?;
    if !meta.is_file() {
        return Err(refuse(Refusal::NotRegular {
            kind: kind_of(&meta.file_type()),
        }));
    }
    let too_large = |seen, at_least| {
        refuse(Refusal::TooLarge {
            seen,
            at_least,
            limit,
            what: what.to_string(),
        })
    };
    if meta.len() > limit {
        return Err(too_large(meta.len(), false));
    }
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    file.take(limit.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > limit {
        return Err(too_large(bytes.len() as u64, true));
    }
    Ok(bytes)
}

/// [`read_bounded`] as UTF-8 text.
pub fn read_bounded_text(path: &Path, limit: u64, what: &str) -> Result<String, BoundedReadError> {
    let bytes = read_bounded(path, limit, what)?;
    String::from_utf8(bytes).map_err(|_| BoundedReadError {
        path: path.to_path_buf(),
        reason: Refusal::NotUtf8,
    })
}

/// `path` opened for reading without waiting for a FIFO's writer.
fn open_nonblocking(path: &Path) -> std::io::Result<File> {
    let mut options = OpenOptions::new();
    options.read(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        options.custom_flags(libc::O_NONBLOCK);
    }
    options.open(path)
}

/// What a file that is not a regular file is, in words.
fn kind_of(t: &std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_char_device() {
            return "character device";
        }
        if t.is_block_device() {
            return "block device";
        }
        if t.is_fifo() {
            return "FIFO (named pipe)";
        }
        if t.is_socket() {
            return "socket";
        }
    }
    if t.is_dir() { "folder" } else { "special file" }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str, bytes: &[u8]) -> (tempfile::TempDir, PathBuf) {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join(name);
        std::fs::write(&path, bytes).unwrap();
        (dir, path)
    }

    #[test]
    fn a_file_at_the_limit_is_read_and_one_byte_more_is_refused() {
        let (_d, at) = scratch("at", &[b'a'; 10]);
        assert_eq!(read_bounded(&at, 10, "a test").unwrap().len(), 10);
        let (_d, over) = scratch("over", &[b'a'; 11]);
        let err = read_bounded(&over, 10, "a test").unwrap_err();
        assert_eq!(
            err.reason,
            Refusal::TooLarge {
                seen: 11,
                at_least: false,
                limit: 10,
                what: "a test".into()
            }
        );
        let text = err.to_string();
        assert!(text.contains("over") && text.contains("11 bytes"), "{text}");
        assert!(text.contains("10 bytes allowed for a test"), "{text}");
    }

    #[test]
    fn a_file_whose_metadata_says_nothing_is_still_capped() {
        // /proc files report a size of 0 whatever they hold
        let err = read_bounded(Path::new("/proc/self/status"), 16, "a test").unwrap_err();
        assert!(
            matches!(
                err.reason,
                Refusal::TooLarge {
                    seen: 17,
                    at_least: true,
                    ..
                }
            ),
            "{err}"
        );
        assert!(err.to_string().contains("at least 17 bytes"), "{err}");
    }

    #[test]
    fn devices_and_folders_are_refused_by_what_they_are() {
        let err = read_bounded(Path::new("/dev/zero"), 1 << 20, "a test").unwrap_err();
        assert_eq!(
            err.reason,
            Refusal::NotRegular {
                kind: "character device"
            }
        );
        let dir = tempfile::tempdir().unwrap();
        let err = read_bounded(dir.path(), 1 << 20, "a test").unwrap_err();
        assert_eq!(err.reason, Refusal::NotRegular { kind: "folder" });
    }

    #[cfg(unix)]
    #[test]
    fn a_fifo_without_a_writer_is_refused_without_blocking() {
        let dir = tempfile::tempdir().unwrap();
        let fifo = dir.path().join("fifo");
        let c = std::ffi::CString::new(fifo.to_str().unwrap()).unwrap();
        // SAFETY: a valid NUL-terminated path; mkfifo only creates the node
        assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
        let (tx, rx) = std::sync::mpsc::channel();
        std::thread::spawn(move || tx.send(read_bounded(&fifo, 10, "a test")));
        let result = rx
            .recv_timeout(std::time::Duration::from_secs(10))
            .expect("reading a FIFO without a writer must not block");
        assert_eq!(
            result.unwrap_err().reason,
            Refusal::NotRegular {
                kind: "FIFO (named pipe)"
            }
        );
    }

    #[test]
    fn missing_files_and_bad_text_name_the_file() {
        let err = read_bounded(Path::new("/nonexistent/x.toml"), 10, "a test").unwrap_err();
        assert!(matches!(err.reason, Refusal::Io { .. }), "{err}");
        assert!(
            err.to_string().starts_with("/nonexistent/x.toml: "),
            "{err}"
        );
        let (_d, bad) = scratch("bad", &[0xff, 0xfe]);
        let err = read_bounded_text(&bad, 10, "a test").unwrap_err();
        assert_eq!(err.reason, Refusal::NotUtf8);
        let (_d, good) = scratch("good", b"abc");
        assert_eq!(read_bounded_text(&good, 3, "a test").unwrap(), "abc");
    }
}
