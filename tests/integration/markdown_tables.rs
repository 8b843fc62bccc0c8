//! Every markdown table renders as GitHub renders it: each report is parsed with a
//! GitHub-flavoured markdown parser (comrak, its table extension on), and a table fails when a
//! row of its source has a cell count other than its header's (a raw `|` in a cell splits it),
//! or when rows that look like a table do not parse as one (a header broken by a raw `|` stops
//! the whole table from rendering).

use comrak::nodes::{AstNode, NodeValue};
use comrak::{Arena, Options, parse_document};
use std::path::{Path, PathBuf};

/// The cells of one source row as GitHub's table parser splits it: on every `|` that no
/// backslash escapes (code spans included), less the leading and trailing pipes.
fn source_cells(line: &str) -> usize {
    let line = line.trim();
    let mut cells = 1;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '\\' => {
                chars.next();
            }
            '|' => cells += 1,
            _ => {}
        }
    }
    let leading = usize::from(line.starts_with('|'));
    let trailing = usize::from(line.len() > 1 && line.ends_with('|') && !line.ends_with("\\|"));
    cells - leading - trailing
}

/// The lines (1-based, inclusive) that `node` spans.
fn lines_of<'a>(node: &'a AstNode<'a>) -> (usize, usize) {
    let pos = node.data.borrow().sourcepos;
    (pos.start.line, pos.end.line)
}

/// What is wrong with the tables of `markdown` (empty when every table renders whole): each
/// entry names the line and the counts.
pub fn broken_tables(markdown: &str) -> Vec<String> {
    let arena = Arena::new();
    let mut options = Options::default();
    options.extension.table = true;
    let root = parse_document(&arena, markdown, &options);
    let lines: Vec<&str> = markdown.lines().collect();
    let mut problems = Vec::new();
    // lines that no table and no code block holds
    let mut outside = vec![true; lines.len() + 1];
    for node in root.descendants() {
        let columns = match &node.data.borrow().value {
            NodeValue::Table(t) => t.num_columns,
            NodeValue::CodeBlock(_) | NodeValue::HtmlBlock(_) => {
                let (a, b) = lines_of(node);
                (a..=b.min(lines.len())).for_each(|l| outside[l] = false);
                continue;
            }
            _ => continue,
        };
        let (a, b) = lines_of(node);
        (a..=b.min(lines.len())).for_each(|l| outside[l] = false);
        for row in node.children() {
            let (line, _) = lines_of(row);
            let parsed = row.children().count();
            let source = source_cells(lines[line - 1]);
            if source != columns || parsed != columns {
                problems.push(format!(
                    "line {line}: {source} cells in the source, {parsed} parsed, header has {columns}: {}",
                    lines[line - 1]
                ));
            }
        }
    }
    let mut l = 1;
    while l <= lines.len() {
        if outside[l] && lines[l - 1].trim_start().starts_with('|') {
            let start = l;
            while l <= lines.len() && outside[l] && lines[l - 1].trim_start().starts_with('|') {
                l += 1;
            }
            problems.push(format!(
                "lines {start}-{}: rows that do not render as a table: {}",
                l - 1,
                lines[start - 1]
            ));
        }
        l += 1;
    }
    problems
}

/// The number of tables that `problems` (of [`broken_tables`]) breaks: rows of one table count
/// once.
fn count_tables(markdown: &str) -> usize {
    let arena = Arena::new();
    let mut options = Options::default();
    options.extension.table = true;
    let root = parse_document(&arena, markdown, &options);
    let broken: Vec<usize> = broken_tables(markdown)
        .iter()
        .filter_map(|p| p.split([' ', ':', '-']).nth(1)?.parse().ok())
        .collect();
    let tables: Vec<(usize, usize)> = root
        .descendants()
        .filter(|n| matches!(n.data.borrow().value, NodeValue::Table(_)))
        .map(lines_of)
        .collect();
    let in_table = |l: usize| tables.iter().position(|&(a, b)| (a..=b).contains(&l));
    let mut seen: Vec<Option<usize>> = broken.iter().map(|&l| in_table(l)).collect();
    let outside = seen.iter().filter(|t| t.is_none()).count();
    seen.retain(Option::is_some);
    seen.sort();
    seen.dedup();
    seen.len() + outside
}

/// Every `.md` file of `dir` (not below it), sorted.
fn markdown_files(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "md"))
        .collect();
    files.sort();
    files
}

/// The broken tables of every report in `dir` and `dir/extended`, one line per problem, with
/// the number of broken tables.
fn broken_in(dir: &Path) -> (Vec<String>, usize) {
    let mut problems = Vec::new();
    let mut tables = 0;
    for file in [dir.to_path_buf(), dir.join("extended")]
        .iter()
        .filter(|d| d.is_dir())
        .flat_map(|d| markdown_files(d))
    {
        let text = std::fs::read_to_string(&file).unwrap();
        tables += count_tables(&text);
        problems.extend(
            broken_tables(&text)
                .into_iter()
                .map(|p| format!("{}: {p}", file.display())),
        );
    }
    (problems, tables)
}

/// The committed reports (or those of `GSPM_REPORTS_DIR`, such as a set regenerated
/// elsewhere) render: no table of `reports/` or `reports/extended/` is broken.
#[test]
fn every_report_table_renders() {
    let dir = std::env::var_os("GSPM_REPORTS_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("reports"));
    let (problems, tables) = broken_in(&dir);
    assert!(
        problems.is_empty(),
        "{tables} broken tables in {}:\n{}",
        dir.display(),
        problems.join("\n")
    );
}

#[test]
fn the_check_finds_a_split_cell_and_a_table_that_does_not_render() {
    let fine = "| a | b |\n|---|---|\n| `\\|v\\|` | 2 |\n";
    assert_eq!(broken_tables(fine), Vec::<String>::new());
    let split = "| a | b |\n|---|---|\n| `|v|` | 2 |\n";
    let found = broken_tables(split);
    assert_eq!(found.len(), 1, "{found:?}");
    assert!(found[0].starts_with("line 3: 4 cells"), "{found:?}");
    let header = "| `|dx|` | b |\n|---|---|\n| 1 | 2 |\n";
    let found = broken_tables(header);
    assert_eq!(found.len(), 1, "{found:?}");
    assert!(
        found[0].starts_with("lines 1-3: rows that do not"),
        "{found:?}"
    );
    assert_eq!(count_tables(&format!("{split}\n{header}")), 2);
    // a table inside a code block is not a table
    assert!(broken_tables("```\n| a |\n```\n").is_empty());
}

#[test]
fn the_table_writer_escapes_every_cell_and_its_tables_render() {
    use gspm::report::{cell, table};
    assert_eq!(cell("`|v|` max"), "`\\|v\\|` max");
    assert_eq!(cell("a\nb"), "a b");
    let t = table(&["|dx|", "n"], &[vec!["a|b".into(), "`|v|`".into()]]);
    assert_eq!(t, "| \\|dx\\| | n |\n|---|---|\n| a\\|b | `\\|v\\|` |\n");
    assert_eq!(broken_tables(&t), Vec::<String>::new());
}

/// A fresh `gspm verify --quick` of two cheap studies: its index (gate and claim tables
/// included) and reports render, so a regression shows before `reports/` is regenerated (each
/// study's own body is checked by its test in `catalog.rs`).
#[test]
fn freshly_written_reports_render() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("reports");
    let ran = std::process::Command::new(env!("CARGO_BIN_EXE_gspm"))
        .args([
            "verify",
            "--quick",
            "--study",
            "exact-riemann,discontinuous-function",
            "--out",
        ])
        .arg(&out)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(
        ran.status.success(),
        "{}",
        String::from_utf8_lossy(&ran.stderr)
    );
    assert_eq!(markdown_files(&out).len(), 3, "README.md and two reports");
    let (problems, tables) = broken_in(&out);
    assert!(
        problems.is_empty(),
        "{tables} broken tables:\n{}",
        problems.join("\n")
    );
}
