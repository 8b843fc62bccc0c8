//! The study's parameters and their checks: the scenes, their variants and one accuracy
//! measure per study.

use super::accuracy::accuracy;
use crate::methods::MethodName;
use crate::run::SceneName;
use crate::verify::studies::StudyError;
use serde::Deserialize;

/// Parameters of the study.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Params {
    /// Scenes: `shock-tube`.
    pub scenes: Vec<SceneName>,
    /// Scheme variants (names as `gspm run` writes them).
    pub variants: Vec<MethodName>,
    /// Refinement factors `k` (shock tube: `N = 400 k`, `h` and `dt` scaled by `1/k`).
    pub refinement: Vec<usize>,
    /// The refinement factor of each variant's run one refinement beyond the studied range
    /// (above every factor of `refinement`): not used for any cost, only to show whether a
    /// ranked variant survives refinement.
    pub beyond_refinement: usize,
    /// Accuracy levels of L1(rho) for the cheapest-scheme table (descending).
    pub levels: Vec<f64>,
    /// Repeat a run until its repetitions add up to this many seconds ...
    pub min_timing_seconds: f64,
    /// ... but at most this many times.
    pub max_repeats: usize,
    /// Peer codes (`data/peers/`) whose L1(rho) joins the pair-interaction chart (error only).
    pub peers: Vec<String>,
    /// Variants that run at the scene's step divided by a factor (the same at every `k`).
    pub step_divisors: crate::verify::studies::step_divisors::StepDivisors,
}

impl Default for Params {
    fn default() -> Self {
        Self {
            scenes: vec![SceneName::ShockTube],
            variants: crate::methods::registry::names(&["sph", "gspm"]),
            refinement: vec![1, 2, 4],
            beyond_refinement: 8,
            levels: vec![1e-2, 5e-3],
            min_timing_seconds: 0.1,
            max_repeats: 3,
            peers: Vec::new(),
            step_divisors: Default::default(),
        }
    }
}

/// A listed variant the scene refuses is a parameter error (it would break at run time).
pub(super) fn refused_variants(p: &Params, scene: SceneName) -> Result<(), StudyError> {
    match p
        .variants
        .iter()
        .find_map(|v| crate::problems::refuses(scene, &v.method()).map(|why| (v, why)))
    {
        Some((v, why)) => Err(StudyError::parameter(format!(
            "variant '{v}' cannot run on {}: {why}",
            scene.name()
        ))),
        None => Ok(()),
    }
}

/// The scenes of one study must share their error measure, since `levels` is one list.
pub(super) fn check_scene_accuracies(scenes: &[SceneName]) -> Result<(), StudyError> {
    let Some(first) = scenes.first() else {
        return Ok(());
    };
    match scenes.iter().find(|s| accuracy(**s) != accuracy(*first)) {
        Some(other) => Err(StudyError::parameter(format!(
            "scenes '{}' ({}) and '{}' ({}) are judged by different errors, so one list of \
             levels cannot serve both: make them two studies",
            first.name(),
            accuracy(*first).symbol,
            other.name(),
            accuracy(*other).symbol
        ))),
        None => Ok(()),
    }
}

pub(super) fn check_params(p: &Params) -> Result<(), StudyError> {
    if p.scenes.is_empty() || p.variants.is_empty() {
        return Err(StudyError::parameter(
            "scenes and variants must not be empty",
        ));
    }
    if p.refinement.is_empty()
        || p.refinement.contains(&0)
        || p.refinement.windows(2).any(|w| w[1] <= w[0])
    {
        return Err(StudyError::parameter(
            "refinement must be ascending positive integers",
        ));
    }
    if p.refinement
        .last()
        .is_some_and(|&k| p.beyond_refinement <= k)
    {
        return Err(StudyError::parameter(format!(
            "beyond_refinement ({}) must be above every factor of refinement (the largest is {})",
            p.beyond_refinement,
            p.refinement.last().unwrap_or(&0)
        )));
    }
    if p.levels.is_empty()
        || p.levels.iter().any(|l| !(l.is_finite() && *l > 0.0))
        || p.levels.windows(2).any(|w| w[1] >= w[0])
    {
        return Err(StudyError::parameter(
            "levels must be descending positive numbers",
        ));
    }
    if !(p.min_timing_seconds.is_finite() && p.min_timing_seconds >= 0.0) || p.max_repeats == 0 {
        return Err(StudyError::parameter(
            "min_timing_seconds must be finite and non-negative, and max_repeats positive",
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::WorkPrecision;
    use super::super::scenes::scene_case;
    use super::*;

    #[test]
    fn scenes_without_an_arm_are_refused_at_load() {
        let Err(StudyError::Parameter(e)) = scene_case(SceneName::Toro1, 1) else {
            panic!("the study measures the shock tube and the TNT slab only")
        };
        assert!(
            e.contains("toro-1") && e.contains("not in this study"),
            "{e}"
        );
        assert!(toml::from_str::<Params>("scenes = [\"nope\"]").is_err());
        let p = Params {
            scenes: vec![SceneName::Toro1],
            ..Params::default()
        };
        assert!(<WorkPrecision as crate::verify::studies::Study>::validate(&p).is_err());
    }

    #[test]
    fn the_run_beyond_the_range_must_be_beyond_it() {
        for beyond in [0, 3, 4] {
            let p = Params {
                refinement: vec![1, 2, 4],
                beyond_refinement: beyond,
                ..Params::default()
            };
            let Err(StudyError::Parameter(e)) = check_params(&p) else {
                panic!("beyond_refinement = {beyond} is not beyond 4")
            };
            assert!(
                e.contains("beyond_refinement") && e.contains(&format!("({beyond})")),
                "{e}"
            );
        }
        let ok = Params {
            refinement: vec![1, 2, 4],
            beyond_refinement: 5,
            ..Params::default()
        };
        assert!(check_params(&ok).is_ok());
    }

    #[test]
    fn a_study_refuses_mixed_errors_and_variants_its_scene_refuses() {
        let mixed = Params {
            scenes: vec![SceneName::ShockTube, SceneName::TntSlab],
            ..Params::default()
        };
        let Err(StudyError::Parameter(e)) =
            <WorkPrecision as crate::verify::studies::Study>::validate(&mixed)
        else {
            panic!("two error measures under one list of levels")
        };
        assert!(e.contains("different errors"), "{e}");
        let gsph = Params {
            scenes: vec![SceneName::TntSlab],
            variants: crate::methods::registry::names(&["sph", "gsph"]),
            ..Params::default()
        };
        let Err(StudyError::Parameter(e)) =
            <WorkPrecision as crate::verify::studies::Study>::validate(&gsph)
        else {
            panic!("gsph cannot run on the JWL slab")
        };
        assert!(e.contains("'gsph'") && e.contains("tnt-slab"), "{e}");
    }
}
