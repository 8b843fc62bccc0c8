//! Which registered methods a study ran on its scene, which it left out and why: a study never
//! leaves a method out silently, and a conclusion about "every" or "no" method names the set
//! it was computed over.

use crate::methods::registry::REGISTRY;
use crate::methods::{Method, parse_method};

/// The registered methods against the set a study (or one of its sections) ran.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Coverage {
    /// The canonical names run, in the order given.
    pub run: Vec<String>,
    /// Registered methods that apply to the scene but were not run.
    pub left_out: Vec<String>,
    /// Registered methods the scene refuses, with the scene's reason.
    pub refused: Vec<(String, String)>,
}

/// The canonical name of a method name (the name itself if it does not parse).
fn canonical(name: &str) -> String {
    parse_method(name).map_or_else(|_| name.to_string(), |m| m.to_string())
}

impl Coverage {
    /// Compare `run` (method names) with the registry; `refuses` is the scene's
    /// (`Problem::refuses` or `problems::case::refuses`).
    pub fn of(run: &[String], refuses: impl Fn(&Method) -> Option<String>) -> Self {
        let run: Vec<String> = run.iter().map(|n| canonical(n)).collect();
        let mut left_out = Vec::new();
        let mut refused = Vec::new();
        for entry in REGISTRY {
            let method = entry.method();
            if let Some(why) = refuses(&method) {
                refused.push((entry.name.to_string(), why));
            } else if !run.contains(&method.to_string()) {
                left_out.push(entry.name.to_string());
            }
        }
        Self {
            run,
            left_out,
            refused,
        }
    }

    /// One markdown paragraph: what `what` ran, what it left out (narrowed by the catalog file
    /// `file`, key `key`), and what the scene refuses.
    pub fn markdown(&self, what: &str, file: &str, key: &str) -> String {
        let code = |v: &[String]| {
            v.iter()
                .map(|n| format!("`{n}`"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let mut out = format!("**Methods of {what}**: {}.", code(&self.run));
        if self.left_out.is_empty() {
            out.push_str(" That is every registered method that applies to this scene.");
        } else {
            out.push_str(&format!(
                " Left out, because `{key}` in `{file}` narrows the set: {}; a conclusion \
                 about every or no method covers only the methods run.",
                code(&self.left_out)
            ));
        }
        if !self.refused.is_empty() {
            let refused: Vec<String> = self
                .refused
                .iter()
                .map(|(n, why)| format!("`{n}` ({why})"))
                .collect();
            out.push_str(&format!(" Refused by the scene: {}.", refused.join("; ")));
        }
        out.push_str("\n\n");
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::methods::Scheme;

    #[test]
    fn every_registered_method_is_run_left_out_or_refused() {
        let run = vec!["sph".to_string(), "cspm".to_string()];
        let refuse_gspm = |m: &Method| (m.scheme == Scheme::Gspm).then(|| "no GSPM".to_string());
        let c = Coverage::of(&run, refuse_gspm);
        assert_eq!(c.run, run);
        assert!(c.left_out.contains(&"sph+book-c".to_string()));
        assert!(c.left_out.iter().all(|n| !n.starts_with("gspm")));
        assert_eq!(
            c.run.len() + c.left_out.len() + c.refused.len(),
            REGISTRY.len()
        );
        let md = c.markdown("the test", "t.toml", "variants");
        assert!(md.contains("`sph+book-c`") && md.contains("`variants` in `t.toml`"));
        assert!(md.contains("no GSPM"));
        let all: Vec<String> = REGISTRY.iter().map(|e| e.name.to_string()).collect();
        let full = Coverage::of(&all, |_| None);
        assert!(full.left_out.is_empty() && full.markdown("x", "f", "k").contains("every"));
    }
}
