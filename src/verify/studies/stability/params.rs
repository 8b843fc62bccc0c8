//! The study's parameters, their checks, the values and seeds of each sweep, and the
//! variants (every family with its viscosity twin).

use super::Variant;
use super::problems::Sweep;
use crate::methods::{ArtificialViscosity, Method};
use crate::problems::disorder::MAX_FRACTION;
use crate::run::SceneName;
use crate::verify::studies::StudyError;
use serde::Deserialize;

/// Parameters of the study.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Params {
    /// Problems: `shock-tube`, `toro-1` ... `toro-5`.
    pub problems: Vec<SceneName>,
    /// Scheme variants (names as `gspm run` writes them); each is also run with its artificial
    /// viscosity switched (on where the variant has none, off where it has).
    pub families: Vec<Method>,
    /// Particles per unit length of the Toro tests.
    pub toro_per_unit: usize,
    /// CFL numbers of the time-step sweep (ascending).
    pub cfl: Vec<f64>,
    /// `h / dx` values of the smoothing-length sweep (ascending).
    pub h_over_dx: Vec<f64>,
    /// Disorder fractions (ascending, in `[0, 1)`).
    pub disorder: Vec<f64>,
    /// Seeds of the disorder sweep (one run per seed and fraction > 0).
    pub seeds: Vec<u64>,
    /// The oscillation limit on the TV excess of `rho` (plus the initial disorder's own).
    pub tv_limit: f64,
    /// Families that run every setting at its step divided by a factor (their twins too).
    pub step_divisors: crate::verify::studies::step_divisors::StepDivisors,
}

impl Default for Params {
    fn default() -> Self {
        Self {
            problems: vec![SceneName::ShockTube],
            families: vec![
                Method::paper(crate::methods::Scheme::Sph),
                Method::paper(crate::methods::Scheme::Gspm),
            ],
            toro_per_unit: 100,
            cfl: vec![0.1, 0.2, 0.4, 0.8],
            h_over_dx: vec![1.0, 1.5, 2.0],
            disorder: vec![0.0, 0.3],
            seeds: vec![1],
            tv_limit: 0.25,
            step_divisors: Default::default(),
        }
    }
}

/// A variant and its artificial-viscosity twin.
fn with_twin(options: Method) -> [(String, Method); 2] {
    let mut twin = options;
    twin.viscosity = match options.viscosity {
        Some(_) => None,
        None => Some(ArtificialViscosity::default()),
    };
    [(options.to_string(), options), (twin.to_string(), twin)]
}

pub(super) fn check_params(p: &Params) -> Result<(), StudyError> {
    let ascending = |name: &str, v: &[f64]| {
        if v.is_empty()
            || v.windows(2)
                .any(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
            || v.iter().any(|x| !x.is_finite())
        {
            Err(StudyError::parameter(format!(
                "{name} must be a non-empty ascending list of finite numbers"
            )))
        } else {
            Ok(())
        }
    };
    ascending("cfl", &p.cfl)?;
    ascending("h_over_dx", &p.h_over_dx)?;
    ascending("disorder", &p.disorder)?;
    if p.cfl[0] <= 0.0 || p.h_over_dx[0] <= 0.0 {
        return Err(StudyError::parameter(
            "cfl and h_over_dx values must be positive",
        ));
    }
    if p.disorder[0] < 0.0 || *p.disorder.last().unwrap() >= MAX_FRACTION {
        return Err(StudyError::parameter(format!(
            "disorder fractions must be non-negative and below {MAX_FRACTION}"
        )));
    }
    if p.seeds.is_empty() {
        return Err(StudyError::parameter("seeds must not be empty"));
    }
    if !(p.tv_limit.is_finite() && p.tv_limit >= 0.0) {
        return Err(StudyError::parameter(
            "tv_limit must be a finite non-negative number",
        ));
    }
    if p.problems.is_empty() || p.families.is_empty() {
        return Err(StudyError::parameter(
            "problems and families must not be empty",
        ));
    }
    Ok(())
}

/// The values of a sweep.
pub(super) fn sweep_values(p: &Params, sweep: Sweep) -> &[f64] {
    match sweep {
        Sweep::Cfl => &p.cfl,
        Sweep::HOverDx => &p.h_over_dx,
        Sweep::Disorder => &p.disorder,
    }
}

/// The seeds of a swept value: every seed for a disorder > 0, else one run.
pub(super) fn seeds_of(p: &Params, sweep: Sweep, value: f64) -> Vec<u64> {
    if sweep == Sweep::Disorder && value > 0.0 {
        p.seeds.clone()
    } else {
        vec![0]
    }
}

/// Every family and its artificial-viscosity twin. Two families may share a twin (`sph` and
/// `sph+switch` both lose their viscosity to `sph-noav`): it is run once, for the first.
pub(super) fn variants_of(p: &Params) -> Result<Vec<Variant>, StudyError> {
    let mut variants: Vec<Variant> = Vec::new();
    for (f, family) in p.families.iter().enumerate() {
        let [own, twin] = with_twin(*family);
        let seen = |name: &str, variants: &[Variant]| variants.iter().any(|(n, _, _)| n == name);
        if seen(&own.0, &variants) {
            return Err(StudyError::parameter(format!(
                "family '{}' appears twice (as a family or another's twin)",
                own.0
            )));
        }
        variants.push((own.0, own.1, f));
        if !seen(&twin.0, &variants) {
            variants.push((twin.0, twin.1, f));
        }
    }
    Ok(variants)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn twins_switch_the_viscosity() {
        let [a, b] = with_twin("sph".parse().unwrap());
        assert_eq!((a.0.as_str(), b.0.as_str()), ("sph", "sph-noav"));
        let [_, b] = with_twin("gspm-conservative+summation".parse().unwrap());
        assert_eq!(b.0, "gspm-conservative+av+summation");
    }

    #[test]
    fn a_shared_twin_runs_once_and_a_repeated_family_is_refused() {
        let params = |families: &[&str]| Params {
            families: families.iter().map(|f| f.parse().unwrap()).collect(),
            ..Params::default()
        };
        let names: Vec<String> = variants_of(&params(&["sph", "sph+switch"]))
            .unwrap()
            .into_iter()
            .map(|(n, _, _)| n)
            .collect();
        assert_eq!(names, ["sph", "sph-noav", "sph+switch"]);
        assert!(variants_of(&params(&["sph", "sph"])).is_err());
        assert!(variants_of(&params(&["sph", "sph-noav"])).is_err());
    }
}
