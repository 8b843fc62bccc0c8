//! No number typed into a report's conclusions or a gate's reason: they are built from metrics.
//!
//! The scan reads the string literals of the sources that write report prose (the studies,
//! `verify`'s report writer, `performance`) and the reasons of the catalog. In a literal the
//! `{...}` placeholders (values formatted from metrics and parameters) are removed, then a
//! number counts as *typed in* unless it is a citation (`eq. (23)`, `eqs 15-23`,
//! `figures 12-13`, `Table 4.3`, `section 5.3`, `chapter 4`, `tests 1-4`, `tests 3 and 4`),
//! notation (a digit joined to a name: `L1`, `x^2`, `2h`, `p_cj/2`, `1/k`, `toro-5`,
//! `O(dt^2)`), or the confidence level `95 %` of `src/measure/order.rs`. In a reason, a check's own limit (or the limit in percent) may also
//! be quoted; anything measured is quoted as `{metric}`.
//!
//! The conclusions (the functions that write a report's reading: `reading*`, `findings`,
//! `stability_caveat`, `limits_text`) and the reasons must have none, and so must the rest of
//! the prose (the set-up descriptions of the scenes: 185 typed-in numbers when this test was
//! written, 145 after the performance report was built from its constants, none since the
//! set-up descriptions are formatted from the scenes' and the code's values).

use std::path::{Path, PathBuf};

/// The words after which a number is a citation.
const CITING: [&str; 15] = [
    "eq.", "eq", "eqs", "eqs.", "figure", "figures", "table", "tables", "section", "sections",
    "chapter", "test", "tests", "toro", "commit",
];

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).to_path_buf()
}

/// The string literals of a Rust source, each with the name of the top-level or impl function
/// it sits in (comments, char literals and raw strings are handled; `"` inside a char literal
/// is not a string).
fn literals(src: &str) -> Vec<(String, String)> {
    let b = src.as_bytes();
    let mut out = Vec::new();
    let mut function = String::new();
    let mut i = 0;
    while i < b.len() {
        if src[i..].starts_with("\n}") {
            // the end of a top-level item: what follows is in no function until the next `fn`
            function.clear();
            i += 2;
        } else if src[i..].starts_with("//") {
            i += src[i..].find('\n').unwrap_or(src.len() - i);
        } else if src[i..].starts_with("fn ") && (i == 0 || !b[i - 1].is_ascii_alphanumeric()) {
            let name: String = src[i + 3..]
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect();
            function = name;
            i += 3;
        } else if b[i] == b'\'' && i + 2 < b.len() && (b[i + 2] == b'\'' || b[i + 1] == b'\\') {
            // a char literal such as '"' or '\n'
            let len = src[i + 1..].find('\'').map_or(1, |k| k + 2);
            i += len.max(1);
        } else if b[i] == b'"' {
            let mut j = i + 1;
            let mut text = String::new();
            while j < b.len() && b[j] != b'"' {
                if b[j] == b'\\' {
                    // a line continuation swallows the newline and the indentation
                    if b[j + 1] == b'\n' {
                        j += 2;
                        while j < b.len() && b[j] == b' ' {
                            j += 1;
                        }
                        continue;
                    }
                    text.push(' ');
                    j += 2;
                    continue;
                }
                let c = src[j..].chars().next().expect("in bounds");
                text.push(c);
                j += c.len_utf8();
            }
            out.push((function.clone(), text));
            i = j + 1;
        } else {
            i += src[i..].chars().next().map_or(1, char::len_utf8);
        }
    }
    out
}

/// `text` without its `{...}` placeholders.
fn without_placeholders(text: &str) -> String {
    let mut out = String::new();
    let mut depth = 0;
    for c in text.chars() {
        match c {
            '{' => depth += 1,
            '}' if depth > 0 => {
                depth -= 1;
                out.push(' ');
            }
            _ if depth == 0 => out.push(c),
            _ => {}
        }
    }
    out.replace("95 %", " ")
}

/// The numbers of `text` that are neither citations nor notation, as written.
fn typed_numbers(text: &str) -> Vec<String> {
    let chars: Vec<char> = text.chars().collect();
    let mut found = Vec::new();
    let mut i = 0;
    let mut citing = false;
    // whether a citation was running when the current word began (`tests 3 and 4`)
    let mut cited_before_word = false;
    let mut word = String::new();
    while i < chars.len() {
        let c = chars[i];
        if c.is_ascii_digit() {
            let start = i;
            while i < chars.len()
                && (chars[i].is_ascii_digit()
                    || (chars[i] == '.' && chars.get(i + 1).is_some_and(char::is_ascii_digit))
                    || ((chars[i] == 'e' || chars[i] == 'E')
                        && chars
                            .get(i + 1)
                            .is_some_and(|d| d.is_ascii_digit() || *d == '-')
                        && chars.get(i + 2).is_some_and(char::is_ascii_digit)))
            {
                i += if chars[i] == 'e' || chars[i] == 'E' {
                    2
                } else {
                    1
                };
            }
            let before = start.checked_sub(1).map(|k| chars[k]);
            let before2 = start.checked_sub(2).map(|k| chars[k]);
            let after = chars.get(i).copied();
            let joined_before = before.is_some_and(|b| b.is_alphanumeric() || "_^/".contains(b))
                || (before == Some('-') && before2.is_some_and(char::is_alphabetic))
                || (before == Some('(') && before2.is_some_and(|b| b.is_alphabetic() || b == '^'));
            // a reciprocal of a name, `1/k`, is notation like `p_cj/2`
            let reciprocal = chars[start..i] == ['1']
                && after == Some('/')
                && chars.get(i + 1).is_some_and(|c| c.is_alphabetic());
            let joined_after = after.is_some_and(|a| a.is_alphabetic() || a == '_') || reciprocal;
            if !(citing || joined_before || joined_after) {
                found.push(chars[start..i].iter().collect());
            }
            word.clear();
            continue;
        }
        if c.is_alphabetic() && word.is_empty() {
            cited_before_word = citing;
        }
        if c.is_alphabetic() || c == '.' && !word.is_empty() {
            word.push(c.to_ascii_lowercase());
        } else if c.is_whitespace() || c == '(' {
            if !word.is_empty() {
                citing = CITING.contains(&word.as_str()) || (cited_before_word && word == "and");
                word.clear();
            }
        } else if !(c == '-' || c == ',' || c == ')' || c == '&') {
            citing = false;
            word.clear();
        }
        if c.is_alphabetic() {
            // a new word ends a citation until it is read whole
            citing = false;
        }
        i += 1;
    }
    found
}

/// The sources that write report prose.
fn prose_sources() -> Vec<PathBuf> {
    let rust_files = |folder: &str| {
        std::fs::read_dir(root().join(folder))
            .unwrap_or_else(|e| panic!("{folder}: {e}"))
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "rs"))
            .collect::<Vec<PathBuf>>()
    };
    let mut files = rust_files("src/verify/studies");
    files.extend(rust_files("src/performance"));
    files.push(root().join("src/verify/write.rs"));
    files.sort();
    files
}

/// Whether a function writes a report's conclusions.
fn concludes(function: &str) -> bool {
    function.starts_with("reading")
        || ["findings", "stability_caveat", "limits_text"].contains(&function)
}

/// The source before its unit tests (their strings are not prose).
fn before_tests(src: &str) -> &str {
    src.find("#[cfg(test)]").map_or(src, |k| &src[..k])
}

/// `(file: function, number, literal)` of every typed-in number in the prose sources.
fn prose_hits() -> Vec<(String, bool, String, String)> {
    let mut hits = Vec::new();
    for file in prose_sources() {
        let src = std::fs::read_to_string(&file).expect("source");
        let name = file.file_name().unwrap().to_string_lossy().to_string();
        for (function, text) in literals(before_tests(&src)) {
            for n in typed_numbers(&without_placeholders(&text)) {
                hits.push((
                    format!("{name}: {function}"),
                    concludes(&function),
                    n,
                    text.chars().take(90).collect(),
                ));
            }
        }
    }
    hits
}

/// Whether `n` is one of the check's limits (or one of them in percent), or part of the
/// metric's own name (`pairs_at.1e-2`).
fn is_limit(n: &str, check: &toml::Table) -> bool {
    let Ok(v) = n.parse::<f64>() else {
        return false;
    };
    if check
        .get("metric")
        .and_then(|m| m.as_str())
        .is_some_and(|m| m.contains(n))
    {
        return true;
    }
    ["min", "max"].iter().any(|k| {
        check
            .get(*k)
            .and_then(|x| x.as_float().or(x.as_integer().map(|i| i as f64)))
            .is_some_and(|l| {
                let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * a.abs().max(b.abs());
                close(v, l) || close(v, 100.0 * l) || close(v, 100.0 * (l - 1.0).abs())
            })
    })
}

/// `(file, metric, number)` of every typed-in number in the catalog's reasons.
fn reason_hits() -> Vec<(String, String, String)> {
    let mut hits = Vec::new();
    for entry in std::fs::read_dir(root().join("verification")).expect("catalog") {
        let path = entry.expect("entry").path();
        if path.extension().is_none_or(|x| x != "toml") {
            continue;
        }
        let table: toml::Table = std::fs::read_to_string(&path).unwrap().parse().unwrap();
        for kind in ["gate", "claim"] {
            for check in table
                .get(kind)
                .and_then(|v| v.as_array())
                .into_iter()
                .flatten()
            {
                let check = check.as_table().expect("a check is a table");
                let reason = check["reason"].as_str().expect("reason");
                for n in typed_numbers(&without_placeholders(reason)) {
                    if !is_limit(&n, check) {
                        hits.push((
                            path.file_name().unwrap().to_string_lossy().to_string(),
                            check["metric"].as_str().unwrap_or("?").to_string(),
                            n,
                        ));
                    }
                }
            }
        }
    }
    hits
}

#[test]
fn the_scanner_tells_typed_numbers_from_citations_and_notation() {
    let text = "eq. (23) and eqs 15-23, figures 12-13, L1(p) at x^2 = 2h, toro-5, O(dt^2), 95 % CI: \
                measured 3e-4, ratio 0.145 at {} us; p_cj/2, his Table 4.3, scaled by 1/k, dt = 1000/N, \
                F = 1/6, tests 3 and 4, eqs (21) and (23); 5 particles";
    assert_eq!(
        typed_numbers(&without_placeholders(text)),
        vec!["3e-4", "0.145", "1000", "1", "5"]
    );
    let lits = literals("fn reading() { let a = '\"'; f(\"x = 1.5 \\\n   dx {}\", b) }");
    assert_eq!(
        lits,
        vec![("reading".to_string(), "x = 1.5 dx {}".to_string())]
    );
    let check: toml::Table = "min = 19.57\nmax = 21.0".parse().unwrap();
    assert!(is_limit("21", &check) && is_limit("19.57", &check) && !is_limit("20", &check));
}

#[test]
fn no_number_is_typed_into_a_conclusion_or_a_reason() {
    let reasons = reason_hits();
    let conclusions: Vec<String> = prose_hits()
        .into_iter()
        .filter(|h| h.1)
        .map(|h| format!("{}: {} in {:?}", h.0, h.2, h.3))
        .collect();
    assert!(
        reasons.is_empty(),
        "typed-in numbers in reasons (quote a metric as {{name}}): {reasons:?}"
    );
    assert!(
        conclusions.is_empty(),
        "typed-in numbers in conclusions:\n{}",
        conclusions.join("\n")
    );
}

#[test]
fn no_number_is_typed_into_set_up_prose() {
    let rest: Vec<String> = prose_hits()
        .into_iter()
        .filter(|h| !h.1)
        .map(|h| format!("{}: {} in {:?}", h.0, h.2, h.3))
        .collect();
    assert!(
        rest.is_empty(),
        "{} typed-in numbers in set-up prose (format them from the value the code uses):\n{}",
        rest.len(),
        rest.join("\n")
    );
}
