//! The report, formatted from the results: the errors, the book against the raw state, the
//! gap's split, the density profile and the findings, with their metrics and golden values.

use super::results::{LevelResults, Profile, Results};
use super::{
    BOOK_OVER_RUN, BOOK_VS_RAW, DIFFERENCES, GAP, REGIONS, STATES, WAVE_BAND_H, difference_key,
    l1_key, level_key, share_key,
};
use crate::assess::peer::Peer;
use crate::problems::riemann_tube::measure::QUANTITIES;
use crate::report::plot::{Chart, Series, SeriesStyle};
use crate::report::{Report, StudyResult, round6, sci};
use std::collections::BTreeMap;

/// The report of `results`.
pub(super) fn render(results: &Results) -> StudyResult {
    let (peer, levels) = (&results.peer, &results.levels[..]);
    let mut r = Report::starting_with(intro(peer));
    errors_section(&mut r, peer, levels);
    convention_section(&mut r, peer, levels);
    gap_section(&mut r, peer, levels);
    if let Some(profile) = &results.profile {
        profile_chart(&mut r, peer, profile);
    }
    findings(&mut r, peer, levels, &results.gap_per_dt);
    r.finish()
}

fn intro(peer: &Peer) -> String {
    format!(
        "A peer code's own output, read from `data/peers/{name}/` (its README gives the \
         provenance) and measured by `gspm assess` exactly as `gspm run` measures the harness's \
         states, beside the harness's `{twin}`, which runs the same scheme. Reproduce a row: \
         `gspm assess {scene} --input {files} --columns {columns} --t {t} --out DIR` \
         and `gspm run {scene} --variant {twin} --particles N --out DIR`.\n\n\
         **Time levels.** The book's leapfrog (`time_integration.f`) ends its last step by \
         drifting `x` with the new half-step velocity; `output.f` then writes `x` at `t`, `v` \
         and `e` half a step earlier, and `rho` (and `p`) as the last `single_step` computed \
         them, a whole step earlier, at the positions before the drift. The peer's files are \
         assessed as written, at the time of their positions; the harness's run is measured \
         synchronised, every field at `t`. To separate the programs from the convention, the \
         harness's raw leapfrog state, which holds exactly the book's levels, is measured too \
         (`raw` below).\n\n",
        name = peer.name,
        twin = peer.twin,
        scene = peer.scene.name(),
        files = peer
            .files
            .iter()
            .map(|f| format!("data/peers/{}/nN/{f}", peer.name))
            .collect::<Vec<_>>()
            .join(","),
        columns = peer.columns,
        t = peer.t,
    )
}

/// The peer table: L1 of every quantity for the book and for the run, and their ratio.
fn errors_section(r: &mut Report, peer: &Peer, levels: &[LevelResults]) {
    r.push(&format!(
        "## L1 in the window: `{}` beside `{}` as `gspm run` measures it\n\n",
        peer.name, peer.twin
    ));
    let mut rows = Vec::new();
    for l in levels {
        let mut row = vec![l.n.to_string()];
        for (state, l1) in STATES.iter().zip(&l.l1).take(2) {
            for (q, &v) in QUANTITIES.iter().zip(l1) {
                r.metric(l1_key(l.n, state, q), v);
                row.push(sci(v));
            }
        }
        r.metric(level_key(l.n, BOOK_OVER_RUN), l.book_over_run);
        row.push(format!("{:.4}", l.book_over_run));
        rows.push(row);
        r.golden(
            format!("n{}", l.n),
            serde_json::json!(
                STATES
                    .iter()
                    .zip(&l.l1)
                    .map(|(s, l1)| (s.to_string(), l1.map(round6).to_vec()))
                    .collect::<BTreeMap<_, _>>()
            ),
        );
    }
    let mut header = vec!["N".to_string()];
    for who in [peer.name, peer.twin] {
        header.extend(QUANTITIES.map(|q| format!("{who} L1 {q}")));
    }
    header.push("L1(rho) book / run".into());
    r.table(&header, &rows);
    r.push("\n");
}

/// The book against the raw state (the same levels) and the run against the raw state (the
/// convention alone), particle by particle.
fn convention_section(r: &mut Report, peer: &Peer, levels: &[LevelResults]) {
    r.push(&format!(
        "## Particle by particle: `{}` against `{}`'s raw leapfrog state (the same time levels)\n\n",
        peer.name, peer.twin
    ));
    let mut rows = Vec::new();
    for l in levels {
        for (what, v) in BOOK_VS_RAW.iter().zip(l.book_vs_raw.values()) {
            r.metric(level_key(l.n, what), v);
        }
        let v = l.book_vs_raw;
        let mut row = vec![l.n.to_string(), sci(l.raw_l1_rho), sci(v.l1_rho_rel)];
        let (book, run) = (l.book_differences.values(), l.run_differences.values());
        for ((name, b), w) in DIFFERENCES.iter().zip(book).zip(run) {
            r.metric(difference_key(l.n, "book", name), b);
            r.metric(difference_key(l.n, "run", name), w);
            row.push(sci(b));
        }
        row.push(sci(v.mass_rel));
        row.push(sci(v.h_rel));
        row.push(sci(l.run_differences.drho_rel));
        rows.push(row);
    }
    r.table(
        &[
            "N",
            "raw L1 rho",
            "|book - raw| / raw, L1 rho",
            "max |dx|",
            "max |drho|/rho",
            "max |dv|",
            "max |dp|/p",
            "max |de|/e",
            "mass |dm|/m",
            "h |dh|/h",
            "run against raw: max |drho|/rho",
        ],
        &rows,
    );
    r.push(&format!(
        "\nParticles are paired in position order over the window. `dm` and `dh` compare the \
         book's written mass and smoothing length with the harness's (the book's source \
         writes both as single-precision literals). The last column is what \
         the output convention alone changes in `{}`'s own density.\n\n",
        peer.twin
    ));
}

fn gap_section(r: &mut Report, peer: &Peer, levels: &[LevelResults]) {
    r.push(&format!(
        "## Where the L1(rho) gap between `{}` and `{}` comes from\n\n",
        peer.name, peer.twin
    ));
    let mut rows = Vec::new();
    for l in levels {
        r.metric(level_key(l.n, GAP), l.gap);
        let mut row = vec![l.n.to_string(), sci(l.gap)];
        for (name, s) in REGIONS.iter().zip(l.shares) {
            r.metric(share_key(l.n, name), s);
            row.push(format!("{:.1} %", 100.0 * s));
        }
        row.push(sci(l.dt));
        rows.push(row);
    }
    r.table(
        &[
            "N",
            "L1 book - L1 run",
            "rarefaction",
            "contact",
            "shock",
            "elsewhere",
            "dt",
        ],
        &rows,
    );
    r.push(&format!(
        "\nEach particle's term `|rho - rho_exact| V / sum V` of the book's L1 minus its term of \
         the run's, summed over the particles within {WAVE_BAND_H} h of each exact wave (the \
         nearest one) and over the rest. A density written a step `dt` early is the profile \
         shifted back by each wave's speed times `dt`: the gap sits where the waves are.\n\n",
    ));
}

/// Density near the waves: exact, book, run and raw.
fn profile_chart(r: &mut Report, peer: &Peer, profile: &Profile) {
    let exact = &profile.exact;
    let mut series = vec![Series {
        label: "exact".into(),
        x: exact.x.clone(),
        y: exact.rho.clone(),
        style: SeriesStyle::Line,
    }];
    let [book, run, raw] = &profile.states;
    for (label, c, style) in [
        (peer.name.to_string(), book, SeriesStyle::Points),
        (
            format!("{} (run)", peer.twin),
            run,
            SeriesStyle::LineAndPoints,
        ),
        (
            format!("{} (raw levels)", peer.twin),
            raw,
            SeriesStyle::Dashed,
        ),
    ] {
        series.push(Series {
            label,
            x: c.x.clone(),
            y: c.rho.clone(),
            style,
        });
    }
    let chart = Chart {
        title: format!(
            "Density at N = {}: {} beside {}",
            profile.n, peer.name, peer.twin
        ),
        x_label: "x (m)".into(),
        y_label: "rho (kg/m^3)".into(),
        series,
        ..Chart::default()
    };
    r.chart(&chart, "peers-rho.svg");
}

/// The gap's ratios per step ratio, as the findings quote them.
fn per_dt_text(gap_per_dt: &[((usize, usize), f64)]) -> String {
    gap_per_dt
        .iter()
        .map(|((a, b), x)| format!("{x:.3} from N = {a} to {b}"))
        .collect::<Vec<_>>()
        .join(", ")
}

fn findings(
    r: &mut Report,
    peer: &Peer,
    levels: &[LevelResults],
    gap_per_dt: &[((usize, usize), f64)],
) {
    let per_level =
        |f: &dyn Fn(&LevelResults) -> String| levels.iter().map(f).collect::<Vec<_>>().join(", ");
    let ratios =
        per_level(&|l| format!("{:+.1} % at N = {}", 100.0 * (l.book_over_run - 1.0), l.n));
    let rel = per_level(&|l| sci(l.book_vs_raw.l1_rho_rel));
    let (drho, dv, de) = (
        per_level(&|l| sci(l.book_differences.drho_rel)),
        per_level(&|l| sci(l.book_differences.dv)),
        per_level(&|l| sci(l.book_differences.de_rel)),
    );
    let dp = per_level(&|l| sci(l.book_differences.dp_rel));
    let waves = per_level(&|l| format!("{:.1} %", 100.0 * l.near_waves));
    r.push(&format!(
        "## Findings\n\n\
         - As written and measured at the time of its positions, `{name}`'s L1(rho) differs from \
           `{twin}`'s as `gspm run` measures it by {ratios}.\n\
         - On the same time levels (the harness's raw leapfrog state) the two programs agree: \
           L1(rho) differs by {rel} (relative), and particle by particle the largest differences \
           in the window are {drho} in rho (relative), {dv} in v and {de} in e (relative), for N in \
           the order above: the size of the book's single-precision constants (mass and h differ \
           by the amounts of the second table) carried through the run. Only p differs more \
           ({dp} relative): the book writes the pressure its last force evaluation used, from e \
           predicted to the density's level, while the harness's raw state refreshes p from the \
           half-step e.\n\
         - The output convention explains the gap as far as the gap follows it: the density \
           written a step `dt` early is the profile displaced by the wave speeds times `dt`, and \
           the particles within {WAVE_BAND_H} h of the rarefaction, the contact and the shock carry \
           {waves} of the gap. Where the gap is small, the regions' shares have opposite signs \
           (the displacement adds error at one wave and removes it at another), so a share there \
           is not a fraction of a whole. A displacement by one step predicts a gap in proportion \
           to `dt`; the gap's ratio between consecutive N over the ratio of their steps (1 when \
           it is in proportion) is {per_dt}: where that ratio is far from 1 the convention does \
           not account for the gap, and another term of the same size, not identified here, does.\n\n",
        name = peer.name,
        twin = peer.twin,
        per_dt = per_dt_text(gap_per_dt),
    ));
}
