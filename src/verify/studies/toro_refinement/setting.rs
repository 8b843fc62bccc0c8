//! The one setting a sweep varies on Toro's tests (issue 29, item 4): the adaptive-h
//! variants' `eta` (of `rho h = eta m`, eq. 26 of `src/methods/grad_h.rs`), or the smoothing
//! length in particle spacings, `h/dx`. A [`Setting`] says how to build a variant's method and
//! the Toro scene at a value, which value is the choice under test, which values, variants and
//! resolutions the catalog sweeps, and how the report names it; [`super::sweep`] judges every
//! setting the same way.

use super::jobs::toro_scene;
use super::params::Params;
use crate::methods::Method;
use crate::problems::riemann_tube::RiemannScene;

/// A setting swept on Toro's tests.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Setting {
    /// The adaptive-h variants' `eta`; the choice is each variant's own (the default of
    /// [`crate::methods::AdaptiveSmoothing`]), chosen on the shock tube.
    Eta,
    /// The smoothing length `h = R dx`; the choice is [`Params::h_ratio_choice`] (the TNT
    /// candidate's `h0 = 2 dx`, chosen on the TNT slab), against the Toro scene's own
    /// `1.5 dx` among [`Params::h_ratio_values`].
    HOverDx,
}

impl Setting {
    /// Every setting, in the report's order.
    pub(super) const ALL: [Setting; 2] = [Setting::Eta, Setting::HOverDx];

    /// Its name in the report (`eta`, `h/dx`).
    pub(super) fn name(self) -> &'static str {
        match self {
            Setting::Eta => "eta",
            Setting::HOverDx => "h/dx",
        }
    }

    /// The first part of its metrics' names (`eta`, `h_ratio`).
    pub(super) fn key(self) -> &'static str {
        match self {
            Setting::Eta => "eta",
            Setting::HOverDx => "h_ratio",
        }
    }

    /// Its catalog keys' prefix (`eta_values`, `h_ratio_values`, ...).
    pub(super) fn catalog_key(self, what: &str) -> String {
        format!("{}_{what}", self.key())
    }

    /// Whose value is under test (`catalog`, `candidate`), in its metrics' names.
    pub(super) fn chooser_word(self) -> &'static str {
        match self {
            Setting::Eta => "catalog",
            Setting::HOverDx => "candidate",
        }
    }

    /// Whose value is under test, as the table's label (`catalog's`, `candidate's`).
    pub(super) fn chooser(self) -> String {
        format!("{}'s", self.chooser_word())
    }

    /// The values swept.
    pub(super) fn values(self, p: &Params) -> &[f64] {
        match self {
            Setting::Eta => &p.eta_values,
            Setting::HOverDx => &p.h_ratio_values,
        }
    }

    /// The variants swept (none: no sweep).
    pub(super) fn variants(self, p: &Params) -> &[Method] {
        match self {
            Setting::Eta => &p.eta_variants,
            Setting::HOverDx => &p.h_ratio_variants,
        }
    }

    /// The resolutions, particles per unit length, coarse to fine.
    pub(super) fn per_unit(self, p: &Params) -> &[usize] {
        match self {
            Setting::Eta => &p.eta_per_unit,
            Setting::HOverDx => &p.h_ratio_per_unit,
        }
    }

    /// The value under test for `variant` (`NaN` for an eta of a variant without adaptive h,
    /// refused by [`Setting::unfit`]; for h/dx without [`Params::h_ratio_choice`], refused by [`super::sweep::validate`]).
    pub(super) fn choice(self, p: &Params, variant: &Method) -> f64 {
        match self {
            Setting::Eta => variant.adaptive_h.map_or(f64::NAN, |a| a.eta),
            Setting::HOverDx => p.h_ratio_choice.unwrap_or(f64::NAN),
        }
    }

    /// Why `variant` cannot be swept in this setting, if it cannot.
    pub(super) fn unfit(self, variant: &Method) -> Option<String> {
        match self {
            Setting::Eta if variant.adaptive_h.is_none() => {
                Some(format!("'{variant}' has no adaptive h, so no eta"))
            }
            // an adaptive h evolves from h0: the h/dx a run is given would not be its h/dx
            Setting::HOverDx if variant.adaptive_h.is_some() => Some(format!(
                "'{variant}' has an adaptive h, so its h/dx is not the one given"
            )),
            _ => None,
        }
    }

    /// `variant` at `value` (validated by [`Setting::unfit`]).
    pub(super) fn method(self, variant: &Method, value: f64) -> Method {
        let mut m = *variant;
        if self == Setting::Eta {
            m.adaptive_h.as_mut().expect("validated: adaptive h").eta = value;
        }
        m
    }

    /// Toro's test `test` at `per_unit` and `value`: for h/dx the scene with `h = value dx`
    /// and everything else its own, the step and the tube's extent among them (`gspm run
    /// toro-N --particles P --h R/P`'s scene).
    pub(super) fn scene(self, test: usize, per_unit: usize, value: f64) -> RiemannScene {
        let scene = toro_scene(test, per_unit);
        match self {
            Setting::Eta => scene,
            Setting::HOverDx => RiemannScene {
                h: value * (1.0 / per_unit as f64),
                ..scene
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problems::riemann_tube::TORO_H_RATIO;

    fn variant(name: &str) -> Method {
        name.parse().expect("a registered variant")
    }

    /// The h/dx scene differs from the Toro scene in `h` alone, so the step (fixed from the
    /// scene's own `h = 1.5 dx`) and the error window are the same at every h/dx; at the
    /// scene's own ratio it is the Toro scene itself.
    #[test]
    fn the_h_over_dx_scene_changes_h_alone() {
        let own = toro_scene(1, 200);
        assert_eq!(Setting::HOverDx.scene(1, 200, TORO_H_RATIO), own);
        let wide = Setting::HOverDx.scene(1, 200, 2.0);
        assert_eq!(wide.h, 2.0 / 200.0);
        assert_eq!(
            RiemannScene {
                h: own.h,
                ..wide.clone()
            },
            own
        );
        assert_eq!(wide.nominal_h(), own.nominal_h());
    }

    /// The eta setting changes the method's eta alone and leaves the scene as it is; h/dx
    /// leaves the method as it is.
    #[test]
    fn each_setting_changes_its_own_thing() {
        let v = variant("sph+grad-h");
        let at = Setting::Eta.method(&v, 1.5);
        assert_eq!(at.adaptive_h.unwrap().eta, 1.5);
        assert_eq!(Setting::Eta.scene(2, 100, 1.5), toro_scene(2, 100));
        let g = variant("gspm-conservative+summation");
        assert_eq!(Setting::HOverDx.method(&g, 2.0), g);
    }

    /// The value under test: a variant's own eta, the catalog's h/dx choice.
    #[test]
    fn the_choice_is_the_variant_s_eta_or_the_catalog_s_h_ratio() {
        let p = Params {
            h_ratio_choice: Some(2.0),
            ..Params::default()
        };
        let v = variant("sph+grad-h");
        assert_eq!(Setting::Eta.choice(&p, &v), v.adaptive_h.unwrap().eta);
        assert_eq!(Setting::HOverDx.choice(&p, &v), 2.0);
        assert!(Setting::Eta.choice(&p, &variant("sph")).is_nan());
    }

    /// A variant without adaptive h has no eta; one with adaptive h has no fixed h/dx.
    #[test]
    fn unfit_variants_are_named() {
        let fixed = variant("sph");
        let adaptive = variant("sph+grad-h");
        assert!(Setting::Eta.unfit(&fixed).unwrap().contains("'sph'"));
        assert!(Setting::Eta.unfit(&adaptive).is_none());
        assert!(
            Setting::HOverDx
                .unfit(&adaptive)
                .unwrap()
                .contains("adaptive h")
        );
        assert!(Setting::HOverDx.unfit(&fixed).is_none());
    }

    /// The h/dx under test in both toro-refinement catalogs is the TNT candidate scene's own
    /// `h_ratio`, read from its file: the sweep checks the value the TNT slab uses.
    #[test]
    fn the_h_ratio_under_test_is_the_tnt_candidate_s() {
        let read = |path: &str| -> toml::Value {
            let full = format!("{}/{path}", env!("CARGO_MANIFEST_DIR"));
            toml::from_str(&std::fs::read_to_string(&full).expect(&full)).expect(&full)
        };
        let tnt = read("verification/scenes/tnt-slab-gcs-h2-w3.toml")["h_ratio"].as_float();
        for catalog in [
            "verification/toro-refinement.toml",
            "verification/extended/toro-refinement-long.toml",
        ] {
            let choice = read(catalog)["parameters"]["h_ratio_choice"].as_float();
            assert_eq!(choice, tnt, "{catalog}");
        }
        assert!(tnt.is_some());
    }
}
