//! The markdown report of a series ([`super::series::Series`]): its states with their windows
//! and L1 errors, the observed orders with their intervals and pairwise orders, one sentence
//! per field built from the fit and its verdict, and the finest state's profile charts. Only
//! formatting: every number is read from the series' results.

use super::series::{FieldOrder, Series};
use crate::report::{Report, sci};

/// `(file name, contents)` of the series' report: the markdown, then the finest state's
/// charts.
pub fn report(series: &Series) -> Vec<(String, String)> {
    let first = &series.states[0].summary;
    let mut r = Report::starting_with(format!(
        "# Assessment of `{}` on {} at t = {}: {} states\n\n{}",
        first.scheme,
        first.scene,
        first.t_end,
        series.states.len(),
        crate::run::provenance::BUILD.markdown_line()
    ));
    states_section(&mut r, series);
    orders_section(&mut r, series);
    regions_section(&mut r, series);
    for ranking in &series.rankings {
        r.push(ranking);
    }
    let result = r.finish();
    let mut markdown = result.markdown;
    let charts = finest_charts(series, &mut markdown);
    let mut files = vec![("report.md".to_string(), markdown)];
    files.extend(charts);
    files
}

fn states_section(r: &mut Report, series: &Series) {
    r.push("## States\n\n");
    let rows: Vec<Vec<String>> = series
        .summaries
        .iter()
        .zip(&series.states)
        .map(|(json, a)| {
            let files: Vec<String> = json["source"]["files"]
                .as_array()
                .into_iter()
                .flatten()
                .map(|f| format!("`{}`", f["file"].as_str().unwrap_or("")))
                .collect();
            let window = &json["window"];
            let mut row = vec![
                a.summary.particles.to_string(),
                files.join(", "),
                format!(
                    "[{}, {}]",
                    sci(window["lo"].as_f64().unwrap_or(f64::NAN)),
                    sci(window["hi"].as_f64().unwrap_or(f64::NAN))
                ),
            ];
            row.extend(
                a.summary
                    .errors
                    .iter()
                    .filter(|(k, _)| !k.contains('.'))
                    .map(|(_, n)| sci(n.l1)),
            );
            row
        })
        .collect();
    let mut header = vec!["N".to_string(), "files".into(), "window".into()];
    header.extend(
        series.states[0]
            .summary
            .errors
            .keys()
            .filter(|k| !k.contains('.'))
            .map(|k| format!("L1({k})")),
    );
    r.table(&header, &rows);
    r.push("\nEach state's window and its rule:\n\n");
    for (json, a) in series.summaries.iter().zip(&series.states) {
        r.push(&format!(
            "- N = {}: {}.\n",
            a.summary.particles,
            json["window"]["rule"].as_str().unwrap_or("")
        ));
    }
    r.push("\n");
}

fn orders_section(r: &mut Report, series: &Series) {
    if series.orders.is_empty() {
        return;
    }
    r.push("## Observed orders of L1\n\n");
    let rows: Vec<Vec<String>> = series.orders.iter().map(order_row).collect();
    r.table(
        &[
            "field",
            "L1, coarse to fine",
            "order [95 % interval]",
            "pairwise",
            "L1 falls with N",
        ],
        &rows,
    );
    r.push(
        "\nThe fit `verify` uses: least squares of ln L1 on ln(1/N), the slope's 95 % \
         Student-t interval, the pairwise orders between consecutive states; L1 falls with N \
         when the whole interval lies above 0 (the one interval rule).\n\n",
    );
    let counts: Vec<String> = series
        .states
        .iter()
        .map(|a| a.summary.particles.to_string())
        .collect();
    let t = series.states[0].summary.t_end;
    for o in &series.orders {
        r.push(&format!(
            "- {} (N = {}, t = {t}).\n",
            sentence(o),
            counts.join(", ")
        ));
    }
    r.push("\n");
}

fn order_row(o: &FieldOrder) -> Vec<String> {
    let l1: Vec<String> = o.l1.iter().map(|&v| sci(v)).collect();
    let (order, pairwise) = match &o.fit {
        Ok(f) => {
            let interval = f.ci95.map_or("no interval (2 states)".into(), |(lo, hi)| {
                format!("[{lo:.2}, {hi:.2}]")
            });
            let pairwise: Vec<String> = f.pairwise.iter().map(|p| format!("{p:.2}")).collect();
            (format!("{:.2} {interval}", f.slope), pairwise.join(", "))
        }
        Err(e) => (format!("no fit: {e}"), String::new()),
    };
    vec![
        format!("`{}`", o.q),
        l1.join(", "),
        order,
        pairwise,
        o.converges.property_text().into(),
    ]
}

/// One sentence of field `o`'s order and verdict, from the fit.
fn sentence(o: &FieldOrder) -> String {
    let Ok(f) = &o.fit else {
        return format!("L1({}) has no order fit", o.q);
    };
    let interval = f.ci95.map_or("no interval".into(), |(lo, hi)| {
        format!("95 % interval [{lo:.2}, {hi:.2}]")
    });
    let verdict = match o.converges {
        crate::evaluation::verdict::Verdict::Pass => "L1 falls with N",
        crate::evaluation::verdict::Verdict::Fail => "L1 does not fall with N",
        crate::evaluation::verdict::Verdict::NotEstablished => {
            "whether L1 falls with N is not established"
        }
    };
    format!(
        "L1({}) has observed order {:.2} ({interval}): {verdict}",
        o.q, f.slope
    )
}

/// L1(rho) by region ([`crate::assess::regions`]) at each N: where the error lives as the
/// states refine. The regions are the finest state's, in order along x; a region a coarser
/// state lacks is blank.
fn regions_section(r: &mut Report, series: &Series) {
    let splits: Vec<_> = series.states.iter().map(|a| a.regions.as_ref()).collect();
    let Some(Some(finest)) = splits.last() else {
        return;
    };
    let field = "rho";
    let names: Vec<&str> = finest.fields[field].iter().map(|p| p.region).collect();
    r.push(&format!(
        "## Where the error lives: L1({field}) by region

"
    ));
    let mut header = vec!["region".to_string()];
    header.extend(
        series
            .states
            .iter()
            .map(|a| format!("N = {}", a.summary.particles)),
    );
    let rows: Vec<Vec<String>> = names
        .iter()
        .map(|&name| {
            let mut row = vec![name.to_string()];
            row.extend(splits.iter().map(|split| {
                split
                    .and_then(|s| s.fields[field].iter().find(|p| p.region == name))
                    .map_or(String::new(), |p| sci(p.l1))
            }));
            row
        })
        .collect();
    r.table(&header, &rows);
    r.push(&format!(
        "\nEach state's parts sum to its L1({field}). The finest state's regions: {}; each \
         coarser state's by the same rule at its own length (its `regions.rule` in \
         summary.json).\n\n",
        finest.rule
    ));
}

/// The finest state's profile charts, linked from the markdown.
fn finest_charts(series: &Series, markdown: &mut String) -> Vec<(String, String)> {
    let finest = series.states.last().expect("a series has states");
    let charts: Vec<(String, String)> = finest
        .files
        .iter()
        .filter(|(name, _)| name.ends_with(".svg"))
        .cloned()
        .collect();
    markdown.push_str(&format!(
        "## Profiles of the finest state, N = {}\n\n",
        finest.summary.particles
    ));
    for (name, _) in &charts {
        markdown.push_str(&format!("![{name}]({name})\n\n"));
    }
    charts
}
