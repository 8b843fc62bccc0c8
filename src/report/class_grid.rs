//! A categorical grid chart in plain SVG: the stability map.
//!
//! Columns come in groups (one per sweep, one column per swept value), rows in groups (one per
//! problem, one row per scheme variant); each cell is coloured by its [`RunClass`] and may carry
//! a short text (a breakdown's cause letter) and a tooltip. The SVG text depends only on the
//! input, so it can be compared byte for byte.

use crate::measure::stability::RunClass;
use std::fmt::Write;

/// One cell.
#[derive(Debug, Clone, PartialEq)]
pub struct Cell {
    /// Its class (`None`: not run, drawn blank).
    pub class: Option<RunClass>,
    /// Short text drawn in the cell.
    pub text: String,
    /// Tooltip (`<title>`).
    pub tooltip: String,
    /// Draw a heavy outline (e.g. the base setting).
    pub highlight: bool,
}

/// A group of columns with a header, e.g. one sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct ColumnGroup {
    /// Header over the group.
    pub label: String,
    /// One label per column.
    pub columns: Vec<String>,
}

/// One row: a label and one cell per column of every group, in order.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// Label left of the row.
    pub label: String,
    /// Cells.
    pub cells: Vec<Cell>,
}

/// A group of rows with a label, e.g. one problem.
#[derive(Debug, Clone, PartialEq)]
pub struct RowGroup {
    /// Label left of the group.
    pub label: String,
    /// Its rows.
    pub rows: Vec<Row>,
}

/// The whole chart.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ClassGrid {
    /// Title line.
    pub title: String,
    /// Second line under the title.
    pub subtitle: String,
    /// Column groups.
    pub columns: Vec<ColumnGroup>,
    /// Row groups.
    pub rows: Vec<RowGroup>,
    /// Lines of the legend below the grid (after the class swatches).
    pub legend: Vec<String>,
}

const CELL_W: f64 = 34.0;
const CELL_H: f64 = 18.0;
const GROUP_GAP: f64 = 14.0;
const ROW_GROUP_GAP: f64 = 6.0;

/// Fill colour of a class.
pub fn class_colour(class: Option<RunClass>) -> &'static str {
    match class {
        Some(RunClass::Ok) => "#59a14f",
        Some(RunClass::Oscillatory) => "#f1b04c",
        Some(RunClass::BrokeDown) => "#d62728",
        None => "#ffffff",
    }
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn text_width(s: &str, size: f64) -> f64 {
    s.chars().count() as f64 * size * 0.58
}

/// Where the grid's parts go.
struct GridLayout {
    group_label_w: f64,
    /// Left edge of each column.
    col_x: Vec<f64>,
    /// Horizontal extent of each column group.
    group_spans: Vec<(f64, f64)>,
    /// Top edge of each row.
    row_y: Vec<f64>,
    /// Vertical extent of each row group.
    row_group_spans: Vec<(f64, f64)>,
    top: f64,
    legend_top: f64,
    width: f64,
    height: f64,
}

/// Consecutive spans of `counts[k]` cells of `size` from `start`, `gap` between groups:
/// every cell's start and every group's extent.
fn spans(start: f64, counts: &[usize], size: f64, gap: f64) -> (Vec<f64>, Vec<(f64, f64)>, f64) {
    let mut cells = Vec::new();
    let mut groups = Vec::new();
    let mut x = start;
    for (k, &n) in counts.iter().enumerate() {
        if k > 0 {
            x += gap;
        }
        let first = x;
        for _ in 0..n {
            cells.push(x);
            x += size;
        }
        groups.push((first, x));
    }
    (cells, groups, x)
}

fn grid_layout(grid: &ClassGrid) -> GridLayout {
    let group_label_w = grid
        .rows
        .iter()
        .map(|g| text_width(&g.label, 12.0))
        .fold(40.0, f64::max)
        + 12.0;
    let row_label_w = grid
        .rows
        .iter()
        .flat_map(|g| &g.rows)
        .map(|r| text_width(&r.label, 11.0))
        .fold(30.0, f64::max)
        + 10.0;
    let x0 = 10.0 + group_label_w + row_label_w;
    let columns: Vec<usize> = grid.columns.iter().map(|g| g.columns.len()).collect();
    let (col_x, group_spans, grid_right) = spans(x0, &columns, CELL_W, GROUP_GAP);
    let top = 74.0;
    let rows: Vec<usize> = grid.rows.iter().map(|g| g.rows.len()).collect();
    let (row_y, row_group_spans, grid_bottom) = spans(top, &rows, CELL_H, ROW_GROUP_GAP);
    let legend_top = grid_bottom + 22.0;
    let height = legend_top + 22.0 + 15.0 * grid.legend.len() as f64 + 10.0;
    let title_w = text_width(&grid.title, 14.0).max(text_width(&grid.subtitle, 11.0)) + 20.0;
    let legend_w = grid
        .legend
        .iter()
        .map(|l| text_width(l, 11.0))
        .fold(360.0, f64::max)
        + 20.0;
    let width = (grid_right + 10.0).max(title_w).max(legend_w).ceil();
    GridLayout {
        group_label_w,
        col_x,
        group_spans,
        row_y,
        row_group_spans,
        top,
        legend_top,
        width,
        height,
    }
}

/// Render the grid as SVG text.
pub fn render_grid(grid: &ClassGrid) -> String {
    let l = grid_layout(grid);
    let width = l.width;
    let mut s = String::new();
    let _ = writeln!(
        s,
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{h}" viewBox="0 0 {width} {h}" font-family="sans-serif">"##,
        h = l.height.ceil()
    );
    let _ = writeln!(
        s,
        r##"<rect x="0" y="0" width="{width}" height="{h}" fill="#ffffff"/>"##,
        h = l.height.ceil()
    );
    let _ = writeln!(
        s,
        r##"<text x="10" y="20" font-size="14" font-weight="bold">{}</text>"##,
        escape(&grid.title)
    );
    let _ = writeln!(
        s,
        r##"<text x="10" y="36" font-size="11" fill="#444444">{}</text>"##,
        escape(&grid.subtitle)
    );
    write_column_headers(&mut s, grid, &l);
    write_rows(&mut s, grid, &l);
    write_legend(&mut s, grid, l.legend_top);
    s.push_str("</svg>\n");
    s
}

fn write_column_headers(s: &mut String, grid: &ClassGrid, l: &GridLayout) {
    let mut col = 0;
    for (g, (a, b)) in grid.columns.iter().zip(&l.group_spans) {
        let _ = writeln!(
            s,
            r##"<text x="{:.1}" y="{:.1}" font-size="11" font-weight="bold" text-anchor="middle">{}</text>"##,
            0.5 * (a + b),
            l.top - 18.0,
            escape(&g.label)
        );
        for label in &g.columns {
            let _ = writeln!(
                s,
                r##"<text x="{:.1}" y="{:.1}" font-size="9" text-anchor="middle">{}</text>"##,
                l.col_x[col] + 0.5 * CELL_W,
                l.top - 4.0,
                escape(label)
            );
            col += 1;
        }
    }
}

fn write_rows(s: &mut String, grid: &ClassGrid, l: &GridLayout) {
    let mut r = 0;
    for (g, (a, b)) in grid.rows.iter().zip(&l.row_group_spans) {
        let _ = writeln!(
            s,
            r##"<text x="10" y="{:.1}" font-size="12" font-weight="bold" dominant-baseline="middle">{}</text>"##,
            0.5 * (a + b),
            escape(&g.label)
        );
        for row in &g.rows {
            let yr = l.row_y[r];
            let _ = writeln!(
                s,
                r##"<text x="{:.1}" y="{:.1}" font-size="11" dominant-baseline="middle">{}</text>"##,
                10.0 + l.group_label_w,
                yr + 0.5 * CELL_H,
                escape(&row.label)
            );
            for (c, cell) in row.cells.iter().enumerate().take(l.col_x.len()) {
                write_cell(s, cell, l.col_x[c], yr);
            }
            r += 1;
        }
    }
}

/// One cell at `(xc, yr)`: its rectangle, tooltip and text.
fn write_cell(s: &mut String, cell: &Cell, xc: f64, yr: f64) {
    let (stroke, sw) = if cell.highlight {
        ("#000000", 2.0)
    } else {
        ("#ffffff", 1.0)
    };
    let _ = write!(
        s,
        r##"<g><title>{}</title><rect x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}" fill="{}" stroke="{stroke}" stroke-width="{sw}"/>"##,
        escape(&cell.tooltip),
        xc + 0.5,
        yr + 0.5,
        CELL_W - 1.0,
        CELL_H - 1.0,
        class_colour(cell.class)
    );
    if !cell.text.is_empty() {
        let fill = if cell.class == Some(RunClass::BrokeDown) {
            "#ffffff"
        } else {
            "#000000"
        };
        let _ = write!(
            s,
            r##"<text x="{:.1}" y="{:.1}" font-size="10" text-anchor="middle" dominant-baseline="middle" fill="{fill}">{}</text>"##,
            xc + 0.5 * CELL_W,
            yr + 0.5 * CELL_H + 0.5,
            escape(&cell.text)
        );
    }
    s.push_str("</g>\n");
}

fn write_legend(s: &mut String, grid: &ClassGrid, legend_top: f64) {
    let mut lx = 10.0;
    for class in [RunClass::Ok, RunClass::Oscillatory, RunClass::BrokeDown] {
        let _ = writeln!(
            s,
            r##"<rect x="{lx:.1}" y="{:.1}" width="14" height="12" fill="{}"/><text x="{:.1}" y="{:.1}" font-size="11" dominant-baseline="middle">{}</text>"##,
            legend_top - 6.0,
            class_colour(Some(class)),
            lx + 18.0,
            legend_top,
            class.name()
        );
        lx += 18.0 + text_width(class.name(), 11.0) + 18.0;
    }
    let _ = writeln!(
        s,
        r##"<rect x="{lx:.1}" y="{:.1}" width="14" height="12" fill="#ffffff" stroke="#000000" stroke-width="2"/><text x="{:.1}" y="{:.1}" font-size="11" dominant-baseline="middle">base setting</text>"##,
        legend_top - 6.0,
        lx + 18.0,
        legend_top
    );
    for (k, line) in grid.legend.iter().enumerate() {
        let _ = writeln!(
            s,
            r##"<text x="10" y="{:.1}" font-size="11" fill="#333333">{}</text>"##,
            legend_top + 20.0 + 15.0 * k as f64,
            escape(line)
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid() -> ClassGrid {
        let cell = |class, text: &str| Cell {
            class,
            text: text.into(),
            tooltip: "a < b & c".into(),
            highlight: text == "T",
        };
        ClassGrid {
            title: "map".into(),
            subtitle: "sub".into(),
            columns: vec![
                ColumnGroup {
                    label: "C".into(),
                    columns: vec!["0.1".into(), "0.2".into()],
                },
                ColumnGroup {
                    label: "h/dx".into(),
                    columns: vec!["1".into()],
                },
            ],
            rows: vec![RowGroup {
                label: "shock-tube".into(),
                rows: vec![Row {
                    label: "AV".into(),
                    cells: vec![
                        cell(Some(RunClass::Ok), ""),
                        cell(Some(RunClass::Oscillatory), "~"),
                        cell(Some(RunClass::BrokeDown), "T"),
                    ],
                }],
            }],
            legend: vec!["T tangled".into()],
        }
    }

    #[test]
    fn the_grid_is_deterministic_escaped_svg_with_one_rect_per_cell() {
        let a = render_grid(&grid());
        assert_eq!(a, render_grid(&grid()));
        assert!(a.starts_with("<svg") && a.trim_end().ends_with("</svg>"));
        assert_eq!(a.matches("<title>a &lt; b &amp; c</title>").count(), 3);
        for class in [RunClass::Ok, RunClass::Oscillatory, RunClass::BrokeDown] {
            assert!(a.contains(class_colour(Some(class))));
        }
        assert!(!a.contains("NaN"));
    }
}
