//! Which gspm made a file: its version and, when the build knew it, the git commit it was
//! built from and whether its sources differed from that commit (`build.rs`). Every
//! `summary.json`, pipeline record and report header carries it.

use serde::Serialize;

/// The build's provenance.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Provenance {
    /// The crate version.
    pub version: &'static str,
    /// The git commit (40 hex digits), `None` when built outside a git checkout.
    pub commit: Option<&'static str>,
    /// Whether the sources that built it differed from `commit`; `None` when unknown.
    pub modified: Option<bool>,
}

/// The provenance of this build.
pub const BUILD: Provenance = Provenance {
    version: env!("CARGO_PKG_VERSION"),
    commit: non_empty(env!("GSPM_GIT_COMMIT")),
    modified: flag(env!("GSPM_GIT_MODIFIED")),
};

const fn non_empty(s: &'static str) -> Option<&'static str> {
    if s.is_empty() { None } else { Some(s) }
}

const fn flag(s: &'static str) -> Option<bool> {
    match s.as_bytes() {
        b"true" => Some(true),
        b"false" => Some(false),
        _ => None,
    }
}

impl Provenance {
    /// The line a report's header carries, after the text `Provenance:` (so that tools can
    /// find it): `gspm 0.1.0, commit <hash>`, and whether the build had changes of its own.
    pub fn markdown_line(&self) -> String {
        let commit = match (self.commit, self.modified) {
            (None, _) => ", commit unknown".to_string(),
            (Some(c), Some(true)) => format!(", commit {c} with uncommitted changes"),
            (Some(c), _) => format!(", commit {c}"),
        };
        format!("Provenance: gspm {}{commit}.\n\n", self.version)
    }

    /// The JSON block `summary.json` and records carry under `"gspm"`.
    pub fn to_value(&self) -> serde_json::Value {
        serde_json::to_value(self).expect("provenance serializes")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_line_says_what_is_known() {
        let p = |commit, modified| Provenance {
            version: "1.2.3",
            commit,
            modified,
        };
        assert_eq!(
            p(None, None).markdown_line(),
            "Provenance: gspm 1.2.3, commit unknown.\n\n"
        );
        assert_eq!(
            p(Some("ab"), Some(false)).markdown_line(),
            "Provenance: gspm 1.2.3, commit ab.\n\n"
        );
        assert!(
            p(Some("ab"), Some(true))
                .markdown_line()
                .contains("uncommitted")
        );
        assert_eq!(flag("true"), Some(true));
        assert_eq!(flag(""), None);
        assert_eq!(non_empty(""), None);
    }

    #[test]
    fn this_build_knows_its_version() {
        assert_eq!(BUILD.version, env!("CARGO_PKG_VERSION"));
        assert!(BUILD.commit.is_none_or(|c| c.len() == 40));
    }
}
