//! The sensitivity to the burn model: other burn widths, the products' sound speed and
//! other smoothing lengths.

use super::params::{Params, label};
use super::setting::Setting;
use super::{Study, us};
use crate::failure::SimulationFailure;
use crate::kernel::lattice_sum;
use crate::material::BurnSoundSpeed;
use crate::problems::tnt_slab::TntSlab;
use crate::problems::tnt_slab::measure::DetonationMetrics;
use crate::problems::tnt_slab::measure::EnergyBudget;
use crate::report::{Report, fixed, round6, sci};
use crate::verify::studies::MetricNames;

/// `h0` and the burn width of a sensitivity run in cells, and the name of its sound speed.
fn model_of(scene: &TntSlab) -> (f64, f64, &'static str) {
    (
        scene.h0 / scene.dx(),
        scene.burn_width / scene.dx(),
        match scene.burn_sound_speed {
            BurnSoundSpeed::Frozen => "frozen",
            BurnSoundSpeed::Products => "products",
        },
    )
}

/// The metric that the sensitivity run of `variant` on `scene` failed.
fn failed_key(variant: &str, scene: &TntSlab) -> String {
    let (h_ratio, _, _) = model_of(scene);
    format!("sensitivity.{variant}.h{}.failed", round6(h_ratio))
}

/// What the sensitivity run of `variant` on `scene` records when it reaches the late time:
/// its peak, its plateau error (when a plateau is found) and its energy drift.
fn run_keys(variant: &str, scene: &TntSlab) -> [String; 3] {
    let (h_ratio, w_ratio, sound) = model_of(scene);
    let prefix = format!(
        "sensitivity.{variant}.h{}.w{}.{sound}",
        round6(h_ratio),
        round6(w_ratio)
    );
    [
        "peak_p_gpa",
        "plateau.p_relative_error",
        "energy.max_relative_drift",
    ]
    .map(|what| format!("{prefix}.{what}"))
}

/// The metrics of the sensitivity runs `runs` (variant, scene): each failed or measured.
pub(super) fn sensitivity_metrics(m: &mut MetricNames, runs: &[(String, TntSlab)]) {
    for (v, scene) in runs {
        m.measured(failed_key(v, scene));
        m.extend_measured(run_keys(v, scene));
    }
}

/// A sensitivity run: its variant and scene, the cubic spline's lattice sum at its `h0/dx`,
/// and its measurement at the late time with its energy drift, or how it ended.
#[derive(Debug, Clone)]
pub(super) struct SensitivityRun {
    /// The variant.
    pub(super) variant: String,
    /// The scene it ran.
    pub(super) scene: TntSlab,
    /// `sum dx W` at its `h0/dx`.
    lattice_sum: f64,
    /// At the late time: the measurement and the largest energy drift; or the failure, if
    /// any.
    pub(super) outcome: Result<(DetonationMetrics, f64), Option<SimulationFailure>>,
}

impl SensitivityRun {
    /// `h0/dx`, the burn width in cells and whether the sound speed is frozen.
    pub(super) fn model(&self) -> (f64, f64, bool) {
        let (h, w, _) = model_of(&self.scene);
        (h, w, self.scene.burn_sound_speed == BurnSoundSpeed::Frozen)
    }
}

/// Every sensitivity run of the study `s`, measured.
pub(super) fn evaluate(s: &Study) -> Vec<SensitivityRun> {
    let late = s.set.late;
    s.done
        .iter()
        .filter(|d| d.tag == "sensitivity")
        .map(|d| SensitivityRun {
            variant: d.variant.clone(),
            scene: d.scene.clone(),
            lattice_sum: lattice_sum(d.scene.h0 / d.scene.dx()),
            outcome: match d.snapshot(late) {
                Some(st) => Ok((
                    s.measure(d, st, late),
                    EnergyBudget::new(&d.scene, &d.record.budgets).max_relative_drift,
                )),
                None => Err(d.record.failure),
            },
        })
        .collect()
}

pub(super) fn sensitivity_section(
    p: &Params,
    set: &Setting,
    runs: &[SensitivityRun],
    r: &mut Report,
) {
    if runs.is_empty() {
        return;
    }
    r.push(&format!(
        "## Sensitivity to the burn model (N = {}, at {} us)\n\n",
        p.sensitivity_particles,
        us(set.late)
    ));
    let rows: Vec<Vec<String>> = runs.iter().map(|d| sensitivity_row(r, d)).collect();
    r.table(
        &[
            "variant",
            "burn model",
            "sum dx W",
            "max p (GPa)",
            "plateau p error",
            "front error / dx",
            "fluctuation p",
            "max energy drift",
        ],
        &rows,
    );
    r.push("\n");
}

fn sensitivity_row(r: &mut Report, d: &SensitivityRun) -> Vec<String> {
    let (h_ratio, w_ratio) = (d.scene.h0 / d.scene.dx(), d.scene.burn_width / d.scene.dx());
    let model = format!(
        "h0 = {} dx, w = {} dx, c {}",
        fixed(h_ratio, 2),
        fixed(w_ratio, 2),
        match d.scene.burn_sound_speed {
            BurnSoundSpeed::Frozen => "frozen",
            BurnSoundSpeed::Products => "of the products",
        }
    );
    let (m, drift) = match &d.outcome {
        Ok((m, drift)) => (m, *drift),
        Err(failure) => {
            let why = failure.map_or("failed".to_string(), |f| format!("failed: {f}"));
            r.metric(failed_key(&d.variant, &d.scene), 1.0);
            return vec![label(&d.variant), model, fixed(d.lattice_sum, 4), why];
        }
    };
    let [peak_key, plateau_key, drift_key] = run_keys(&d.variant, &d.scene);
    r.metric(peak_key, m.peaks.p / 1e9);
    if let Some(pl) = m.plateau {
        r.metric(plateau_key, pl.p_relative_error);
    }
    r.metric(drift_key, drift);
    vec![
        label(&d.variant),
        model,
        fixed(d.lattice_sum, 4),
        fixed(m.peaks.p / 1e9, 3),
        m.plateau
            .map(|pl| format!("{:+.2} %", 100.0 * pl.p_relative_error))
            .unwrap_or("n/a".into()),
        m.front_position_error
            .map(|e| fixed(e / d.scene.dx(), 2))
            .unwrap_or("n/a".into()),
        m.fluctuation.map(|f| sci(f.p)).unwrap_or("n/a".into()),
        sci(drift),
    ]
}
