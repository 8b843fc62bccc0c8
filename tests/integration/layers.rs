//! The one-way data flow of `src/lib.rs`, checked on the source: no module imports one above
//! it (outside comments and test modules), so no import cycle can come back.

use std::path::Path;

/// The layers, bottom first (the numerical core, then methods, integrator, measurements, the
/// run vocabulary, problems, reports, assessments of other codes' states, the catalog,
/// performance); the CLI sits on top.
const LAYERS: [&str; 17] = [
    "parallel",
    "kernel",
    "particles",
    "failure",
    "eos",
    "riemann",
    "material",
    "neighbors",
    "methods",
    "integrator",
    "measure",
    "run",
    "problems",
    "report",
    "assess",
    "verify",
    "performance",
];

fn rank(module: &str) -> Option<usize> {
    LAYERS.iter().position(|m| *m == module)
}

fn sources(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            sources(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The top-level modules that `code` names as `crate::<module>`.
fn imports(code: &str) -> Vec<&str> {
    code.match_indices("crate::")
        .map(|(at, _)| {
            let rest = &code[at + 7..];
            let end = rest
                .find(|c: char| !(c.is_ascii_lowercase() || c == '_'))
                .unwrap_or(rest.len());
            &rest[..end]
        })
        .collect()
}

#[test]
fn no_module_imports_one_above_it() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    sources(&src, &mut files);
    let mut upward = Vec::new();
    let mut checked = 0;
    for file in &files {
        let rel = file.strip_prefix(&src).unwrap();
        let top = rel.iter().next().unwrap().to_string_lossy();
        let top = top.trim_end_matches(".rs");
        let Some(own) = rank(top) else { continue };
        let text = std::fs::read_to_string(file).unwrap();
        let text = text.split("#[cfg(test)]").next().unwrap();
        let code: String = text
            .lines()
            .filter(|l| !l.trim_start().starts_with("//"))
            .collect::<Vec<_>>()
            .join("\n");
        for module in imports(&code) {
            checked += 1;
            if rank(module).is_some_and(|r| r > own) {
                upward.push(format!("{} ({top}) imports {module}", rel.display()));
            }
        }
    }
    assert!(
        checked > 100,
        "only {checked} imports found: the scan is broken"
    );
    assert!(
        upward.is_empty(),
        "imports that go up:\n{}",
        upward.join("\n")
    );
}

#[test]
fn the_scan_sees_an_upward_import() {
    assert_eq!(
        imports("use crate::verify::studies;\nx = crate::kernel::w(0.0, 1.0);"),
        ["verify", "kernel"]
    );
    assert!(rank("verify") > rank("methods"));
}
