//! The profile charts of figures 7-10: every variant against the exact solution, whole
//! and in windows around the waves.

use super::{Case, uneven_band};
use crate::problems::riemann_tube::RiemannScene;
use crate::report::Report;
use crate::report::plot::{Band, Chart, Panels, Series, SeriesStyle};
use crate::riemann::exact::RiemannSolution;

/// The profiles of figures 7-10: the layout's spacing jump and, per quantity, the exact
/// solution and every variant that reached the end, in the window.
pub(super) struct Profiles {
    /// Where the 4:1 spacing jump sits at the end (from the first final state).
    pub(super) band: Option<Band>,
    /// `v`, `p`, `rho`, `e`.
    pub(super) quantities: Vec<Profile>,
}

/// One quantity's profiles.
pub(super) struct Profile {
    pub(super) q: &'static str,
    /// How the title names it.
    pub(super) label: &'static str,
    pub(super) unit: &'static str,
    /// The paper's figure.
    pub(super) figure: u32,
    /// The exact solution on a dense grid of the window.
    pub(super) exact: Series,
    /// Each variant's particles in the window.
    pub(super) runs: Vec<Series>,
}

/// Every variant's profiles in the window against the exact solution.
pub(super) fn profiles(cases: &[&Case], scene: &RiemannScene, sol: &RiemannSolution) -> Profiles {
    let gas = scene.gas();
    let window = scene.window(scene.t_end);
    let dense: Vec<f64> = (0..=1200)
        .map(|k| window.0 + (window.1 - window.0) * k as f64 / 1200.0)
        .collect();
    let exact: Vec<_> = dense
        .iter()
        .map(|&x| sol.sample_at(x, scene.x0, scene.t_end))
        .collect();
    let band = cases
        .iter()
        .find_map(|c| c.record.final_state.as_ref().map(|s| uneven_band(s, scene)));
    let quantities = [
        ("v", "velocity v", "m/s", 7),
        ("p", "pressure p", "Pa", 8),
        ("rho", "density rho", "kg/m^3", 9),
        ("e", "internal energy e", "J/kg", 10),
    ]
    .into_iter()
    .map(|(q, label, unit, figure)| Profile {
        q,
        label,
        unit,
        figure,
        exact: Series {
            label: "exact".into(),
            x: dense.clone(),
            y: exact
                .iter()
                .map(|s| match q {
                    "v" => s.u,
                    "p" => s.p,
                    "rho" => s.rho,
                    _ => gas.energy(s.rho, s.p),
                })
                .collect(),
            style: SeriesStyle::Line,
        },
        runs: cases
            .iter()
            .filter_map(|c| window_series(c, q, window))
            .collect(),
    })
    .collect();
    Profiles { band, quantities }
}

/// Figures 7-10: every variant's profiles in the window against the exact solution.
pub(super) fn profile_charts(
    r: &mut Report,
    study: &str,
    profiles: &Profiles,
    scene: &RiemannScene,
) {
    for p in &profiles.quantities {
        // Small multiples: one panel per variant against the exact solution, shared axes.
        let panels = p
            .runs
            .iter()
            .map(|run| Chart {
                title: run.label.clone(),
                x_label: "x (m)".into(),
                y_label: format!("{} ({})", p.q, p.unit),
                // the exact line last, on top of the particles, so that it shows at every N
                series: vec![
                    Series {
                        label: "particles (the panel's variant)".into(),
                        ..run.clone()
                    },
                    p.exact.clone(),
                ],
                bands: profiles.band.clone().into_iter().collect(),
                width: 440,
                height: 330,
                ..Chart::default()
            })
            .collect();
        let figure = Panels {
            title: format!(
                "Shock tube, t = {}, N = {}: {} (paper figure {}), each variant against the exact solution",
                scene.t_end,
                scene.particle_count(),
                p.label,
                p.figure
            ),
            panels,
            columns: 3,
        };
        // named by the study, so that two shock-tube studies of one catalog do not write one file
        r.panels(&figure, &format!("{study}-{}.svg", p.q));
    }
}

/// A run's profile of `q` over the particles in `window`.
fn window_series(c: &Case, q: &str, window: (f64, f64)) -> Option<Series> {
    let s = c.record.final_state.as_ref()?;
    let keep: Vec<usize> = (0..s.len())
        .filter(|&i| s.x[i] >= window.0 && s.x[i] <= window.1)
        .collect();
    let field = match q {
        "v" => &s.v,
        "p" => &s.p,
        "rho" => &s.rho,
        _ => &s.e,
    };
    Some(Series {
        label: c.variant.clone(),
        x: keep.iter().map(|&i| s.x[i]).collect(),
        y: keep.iter().map(|&i| field[i]).collect(),
        style: SeriesStyle::LineAndPoints,
    })
}
