//! The sensitivity to the burn model: other burn widths, the products' sound speed and
//! other smoothing lengths.

use super::params::label;
use super::{Done, Study, us};
use crate::kernel::lattice_sum;
use crate::material::BurnSoundSpeed;
use crate::problems::tnt_slab::TntSlab;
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

pub(super) fn sensitivity_section(s: &Study, r: &mut Report) {
    let sens: Vec<&Done> = s.done.iter().filter(|d| d.tag == "sensitivity").collect();
    if sens.is_empty() {
        return;
    }
    r.push(&format!(
        "## Sensitivity to the burn model (N = {}, at {} us)\n\n",
        s.p.sensitivity_particles,
        us(s.set.late)
    ));
    let rows: Vec<Vec<String>> = sens.iter().map(|d| sensitivity_row(s, r, d)).collect();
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

fn sensitivity_row(s: &Study, r: &mut Report, d: &Done) -> Vec<String> {
    let late = s.set.late;
    let (h_ratio, w_ratio) = (d.scene.h0 / d.scene.dx(), d.scene.burn_width / d.scene.dx());
    let model = format!(
        "h0 = {} dx, w = {} dx, c {}",
        fixed(h_ratio, 1),
        fixed(w_ratio, 2),
        match d.scene.burn_sound_speed {
            BurnSoundSpeed::Frozen => "frozen",
            BurnSoundSpeed::Products => "of the products",
        }
    );
    let Some(st) = d.snapshot(late) else {
        let why = d
            .record
            .failure
            .as_ref()
            .map_or("failed".to_string(), |f| format!("failed: {f}"));
        r.metric(failed_key(&d.variant, &d.scene), 1.0);
        return vec![
            label(&d.variant),
            model,
            fixed(lattice_sum(h_ratio), 4),
            why,
        ];
    };
    let m = s.measure(d, st, late);
    let b = EnergyBudget::new(&d.scene, &d.record.budgets);
    let [peak_key, plateau_key, drift_key] = run_keys(&d.variant, &d.scene);
    r.metric(peak_key, m.peaks.p / 1e9);
    if let Some(pl) = m.plateau {
        r.metric(plateau_key, pl.p_relative_error);
    }
    r.metric(drift_key, b.max_relative_drift);
    vec![
        label(&d.variant),
        model,
        fixed(lattice_sum(h_ratio), 4),
        fixed(m.peaks.p / 1e9, 3),
        m.plateau
            .map(|pl| format!("{:+.2} %", 100.0 * pl.p_relative_error))
            .unwrap_or("n/a".into()),
        m.front_position_error
            .map(|e| fixed(e / d.scene.dx(), 2))
            .unwrap_or("n/a".into()),
        m.fluctuation.map(|f| sci(f.p)).unwrap_or("n/a".into()),
        sci(b.max_relative_drift),
    ]
}
