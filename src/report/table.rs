//! Markdown tables: the one writer every report table goes through, so that every cell is
//! escaped in one place.
//!
//! GitHub-flavoured markdown splits a table row on every `|` that is not escaped, inside a
//! code span too, so a cell holding `|v|` would become three cells and shift the rest of its
//! row (or, in the header, stop the table from rendering). A cell is escaped as `\|`, which
//! the table parser reads as a literal `|` (in code spans as well), and a line break in a
//! cell, which would end the row, becomes a space.

/// `text` as one table cell: every `|` escaped as `\|`, every line break a space.
pub fn cell(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '|' => out.push_str("\\|"),
            '\n' | '\r' => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

/// One table row of `cells`, each escaped ([`cell`]), with its line break.
fn row<S: AsRef<str>>(cells: &[S]) -> String {
    let cells: Vec<String> = cells.iter().map(|c| cell(c.as_ref())).collect();
    format!("| {} |\n", cells.join(" | "))
}

/// A markdown table from a header and rows, every cell escaped ([`cell`]); a row shorter than
/// the header (such as a failed run's, whose figures do not exist) is padded with empty
/// cells, as GitHub would render it, so that every row of the source has the header's count.
pub fn table<S: AsRef<str>>(header: &[S], rows: &[Vec<String>]) -> String {
    let mut out = row(header);
    out.push_str(&format!("|{}\n", "---|".repeat(header.len())));
    for r in rows {
        let mut r = r.clone();
        r.resize(r.len().max(header.len()), String::new());
        out.push_str(&row(&r));
    }
    out
}
