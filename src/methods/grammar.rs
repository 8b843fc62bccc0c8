//! Method names: [`std::fmt::Display`] and [`std::str::FromStr`] for [`Method`].
//!
//! A name is the scheme followed by one part per option that differs from the scheme's paper
//! form ([`Method::paper`]), always in the order of [`Part::ALL`]:
//!
//! ```text
//! name   = scheme gspm-form? fixed-interface? muscl? hllc? linear-volume? viscosity? book-c?
//!          switch? conductivity? density? grad-h? adaptive-h?
//! scheme = "sph" | "cspm" | "gspm" | "gsph"
//! gspm-form = "-interface-energy" | "-conservative"      (GSPM only)
//! fixed-interface = "-fixed-interface"                    (GSPM only)
//! muscl = "-muscl"                                        (GSPM and GSPH: second-order states)
//! hllc = "-hllc"                                          (GSPH only: HLLC, not the exact solver)
//! linear-volume = "-linear-volume"                        (GSPH only: Inutsuka's linear V_ij^2)
//! viscosity = "+av" | "-noav"                             (against the scheme's default)
//! book-c = "+book-c"                                      (with viscosity)
//! switch = "+switch"                                      (SPH only; adds the viscosity)
//! conductivity = "+ac"                                    (SPH only)
//! grad-h = "+grad-h"                                      (SPH only; summation density)
//! adaptive-h = "+adaptive-h"                              (GSPH only: Inutsuka's variable h)
//! density = "+summation" | "+eq10-density" | "+continuity" (against the scheme's default;
//!            GSPH sums its density and takes none)
//! ```
//!
//! Every method has exactly one name (its canonical form), and every name parses back to the
//! method that prints it: `gspm-conservative-muscl+summation` is GSPM with the conservative
//! form, limited linear reconstruction and summation density. The smoothing-length update of
//! eq. (28) is not part of the name: it belongs to the problem (the TNT slab evolves `h`).

use super::conductivity::ArtificialConductivity;
use super::grad_h::AdaptiveSmoothing;
use super::options::{
    DensityForm, GsphVolume, GspmForm, Method, Reconstruction, RiemannSolver, Scheme,
};
use super::switch::ViscositySwitch;
use super::viscosity::{ArtificialViscosity, ViscositySoundSpeed};
use std::fmt;
use std::str::FromStr;

/// One option part of a method name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Part {
    /// `-interface-energy`: [`GspmForm::InterfaceEnergy`].
    InterfaceEnergy,
    /// `-conservative`: [`GspmForm::Conservative`].
    Conservative,
    /// `-fixed-interface`: no `v* dt` displacement of the interface in eq. (18).
    FixedInterface,
    /// `-muscl`: [`Reconstruction::Linear`].
    Muscl,
    /// `-hllc`: [`RiemannSolver::Hllc`].
    Hllc,
    /// `-linear-volume`: [`GsphVolume::Linear`].
    LinearVolume,
    /// `+av`: Monaghan viscosity on a scheme that has none by default.
    Viscosity,
    /// `-noav`: no viscosity on a scheme that has it by default.
    NoViscosity,
    /// `+book-c`: the viscosity uses Liu & Liu's `sqrt((gamma - 1) e)`.
    BookSoundSpeed,
    /// `+summation`: [`DensityForm::Summation`].
    Summation,
    /// `+eq10-density`: [`DensityForm::Normalised`].
    NormalisedDensity,
    /// `+continuity`: [`DensityForm::Continuity`].
    Continuity,
    /// `+switch`: a Morris & Monaghan viscosity switch ([`Method::switch`]).
    Switch,
    /// `+ac`: Price's artificial conductivity ([`Method::conductivity`]).
    Conductivity,
    /// `+grad-h`: adaptive smoothing length with grad-h terms ([`Method::adaptive_h`]).
    GradH,
    /// `+adaptive-h`: GSPH's smoothing length solved from its summation density
    /// ([`Method::adaptive_h`], Inutsuka's variable-h form: no grad-h terms, hence its own
    /// part rather than `+grad-h`).
    AdaptiveH,
}

impl Part {
    /// Every part, in the order a name writes them.
    pub const ALL: [Part; 16] = [
        Part::InterfaceEnergy,
        Part::Conservative,
        Part::FixedInterface,
        Part::Muscl,
        Part::Hllc,
        Part::LinearVolume,
        Part::Viscosity,
        Part::NoViscosity,
        Part::BookSoundSpeed,
        Part::Switch,
        Part::Conductivity,
        Part::Summation,
        Part::NormalisedDensity,
        Part::Continuity,
        Part::GradH,
        Part::AdaptiveH,
    ];

    /// The part as written in a name.
    pub fn text(self) -> &'static str {
        match self {
            Part::InterfaceEnergy => "-interface-energy",
            Part::Conservative => "-conservative",
            Part::FixedInterface => "-fixed-interface",
            Part::Muscl => "-muscl",
            Part::Hllc => "-hllc",
            Part::LinearVolume => "-linear-volume",
            Part::Viscosity => "+av",
            Part::NoViscosity => "-noav",
            Part::BookSoundSpeed => "+book-c",
            Part::Summation => "+summation",
            Part::NormalisedDensity => "+eq10-density",
            Part::Continuity => "+continuity",
            Part::Switch => "+switch",
            Part::Conductivity => "+ac",
            Part::GradH => "+grad-h",
            Part::AdaptiveH => "+adaptive-h",
        }
    }

    /// Whether `scheme` has this option (the GSPM forms and interface motion are GSPM's
    /// alone, reconstruction is GSPM's and GSPH's, the solver and `V_ij^2` GSPH's; GSPH sums
    /// its density; the switch, conductivity and grad-h are SPH's, the adaptive `h` of
    /// Inutsuka's form GSPH's).
    pub fn applies_to(self, scheme: Scheme) -> bool {
        match self {
            Part::InterfaceEnergy | Part::Conservative | Part::FixedInterface => {
                scheme == Scheme::Gspm
            }
            Part::Switch | Part::Conductivity | Part::GradH => scheme == Scheme::Sph,
            Part::Muscl => matches!(scheme, Scheme::Gspm | Scheme::Gsph),
            Part::Hllc | Part::LinearVolume | Part::AdaptiveH => scheme == Scheme::Gsph,
            Part::NormalisedDensity | Part::Continuity => scheme != Scheme::Gsph,
            _ => true,
        }
    }

    /// Whether `options` carries this part (against the paper form of its scheme).
    fn present_in(self, options: &Method) -> bool {
        let paper = Method::paper(options.scheme);
        let gspm = options.scheme == Scheme::Gspm;
        let gsph = options.scheme == Scheme::Gsph;
        let viscosity_changed = options.viscosity.is_some() != paper.viscosity.is_some();
        let density_changed = options.density != paper.density;
        match self {
            Part::InterfaceEnergy => gspm && options.gspm_form == GspmForm::InterfaceEnergy,
            Part::Conservative => gspm && options.gspm_form == GspmForm::Conservative,
            Part::FixedInterface => gspm && !options.interface_motion,
            Part::Muscl => (gspm || gsph) && options.reconstruction == Reconstruction::Linear,
            Part::Hllc => gsph && options.riemann == RiemannSolver::Hllc,
            Part::LinearVolume => gsph && options.volume == GsphVolume::Linear,
            Part::Viscosity => viscosity_changed && options.viscosity.is_some(),
            Part::NoViscosity => viscosity_changed && options.viscosity.is_none(),
            Part::BookSoundSpeed => options
                .viscosity
                .is_some_and(|v| v.sound_speed == ViscositySoundSpeed::Book),
            Part::Summation => density_changed && options.density == DensityForm::Summation,
            Part::NormalisedDensity => {
                density_changed && options.density == DensityForm::Normalised
            }
            Part::Continuity => density_changed && options.density == DensityForm::Continuity,
            Part::Switch => options.active_switch().is_some(),
            Part::Conductivity => options.active_conductivity().is_some(),
            Part::GradH => !gsph && options.active_adaptive_h().is_some(),
            Part::AdaptiveH => gsph && options.active_adaptive_h().is_some(),
        }
    }

    /// Set this part's option in `options`.
    fn apply(self, options: &mut Method) {
        match self {
            Part::InterfaceEnergy => options.gspm_form = GspmForm::InterfaceEnergy,
            Part::Conservative => options.gspm_form = GspmForm::Conservative,
            Part::FixedInterface => options.interface_motion = false,
            Part::Muscl => options.reconstruction = Reconstruction::Linear,
            Part::Hllc => options.riemann = RiemannSolver::Hllc,
            Part::LinearVolume => options.volume = GsphVolume::Linear,
            Part::Viscosity => options.viscosity = Some(ArtificialViscosity::default()),
            Part::NoViscosity => options.viscosity = None,
            Part::BookSoundSpeed => {
                let v = options
                    .viscosity
                    .get_or_insert_with(ArtificialViscosity::default);
                v.sound_speed = ViscositySoundSpeed::Book;
            }
            Part::Summation => options.density = DensityForm::Summation,
            Part::NormalisedDensity => options.density = DensityForm::Normalised,
            Part::Continuity => options.density = DensityForm::Continuity,
            Part::Switch => {
                options
                    .viscosity
                    .get_or_insert_with(ArtificialViscosity::default);
                options.switch = Some(ViscositySwitch::default());
            }
            Part::Conductivity => options.conductivity = Some(ArtificialConductivity::default()),
            Part::GradH => {
                options.density = DensityForm::Summation;
                options.adaptive_h = Some(AdaptiveSmoothing::default());
            }
            Part::AdaptiveH => options.adaptive_h = Some(AdaptiveSmoothing::default()),
        }
    }
}

impl fmt::Display for Method {
    /// The canonical name, e.g. `gspm-conservative+summation`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.scheme.name())?;
        for part in Part::ALL.into_iter().filter(|p| p.present_in(self)) {
            f.write_str(part.text())?;
        }
        Ok(())
    }
}

/// A method name that does not parse.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum NameError {
    /// The name does not start with a scheme.
    #[error("method '{name}' must start with a scheme: {}", scheme_names())]
    UnknownScheme {
        /// The name given.
        name: String,
    },
    /// A part after the scheme is not in the grammar.
    #[error(
        "method '{name}': unknown part '{rest}' (known parts: {})",
        part_names()
    )]
    UnknownPart {
        /// The name given.
        name: String,
        /// What could not be read, from the first unknown character on.
        rest: String,
    },
    /// A part that the scheme does not have.
    #[error("method '{name}': '{part}' does not apply to {scheme}")]
    NotApplicable {
        /// The name given.
        name: String,
        /// The part.
        part: &'static str,
        /// The scheme.
        scheme: Scheme,
    },
    /// Parts repeated, out of order, or restating a default.
    #[error("method '{name}' is not in canonical form (write '{canonical}')")]
    NotCanonical {
        /// The name given.
        name: String,
        /// The one name of the same method.
        canonical: String,
    },
}

fn scheme_names() -> String {
    Scheme::all()
        .map(Scheme::name)
        .collect::<Vec<_>>()
        .join(", ")
}

fn part_names() -> String {
    Part::ALL.map(Part::text).join(" ")
}

impl FromStr for Method {
    type Err = NameError;

    /// Read a method name such as `sph`, `cspm+av`, `gspm-muscl` or
    /// `gspm-conservative+summation`.
    fn from_str(name: &str) -> Result<Self, NameError> {
        // the longest scheme name that prefixes the name ("gspm" before a shorter one)
        let scheme = Scheme::all()
            .filter(|s| name.starts_with(s.name()))
            .max_by_key(|s| s.name().len())
            .ok_or_else(|| NameError::UnknownScheme { name: name.into() })?;
        let mut options = Method::paper(scheme);
        let mut rest = &name[scheme.name().len()..];
        while !rest.is_empty() {
            let part = Part::ALL
                .into_iter()
                .filter(|p| !p.text().is_empty() && rest.starts_with(p.text()))
                .max_by_key(|p| p.text().len())
                .ok_or_else(|| NameError::UnknownPart {
                    name: name.into(),
                    rest: rest.into(),
                })?;
            if !part.applies_to(scheme) {
                return Err(NameError::NotApplicable {
                    name: name.into(),
                    part: part.text(),
                    scheme,
                });
            }
            part.apply(&mut options);
            rest = &rest[part.text().len()..];
        }
        let canonical = options.to_string();
        if canonical != name {
            return Err(NameError::NotCanonical {
                name: name.into(),
                canonical,
            });
        }
        Ok(options)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for name in [
            "sph",
            "sph+book-c",
            "sph+continuity",
            "sph-noav",
            "cspm",
            "cspm+av",
            "cspm+eq10-density",
            "gspm",
            "gspm-muscl",
            "gspm-fixed-interface",
            "gspm-interface-energy",
            "gspm-conservative+summation",
            "gspm-conservative-muscl+av",
            "gspm-conservative+av+summation",
            "gspm-interface-energy-fixed-interface-muscl+av+book-c+eq10-density",
            "sph+ac",
            "sph+switch",
            "sph+grad-h",
            "sph+book-c+switch+ac+grad-h",
            "sph+switch+ac+grad-h",
            "gsph",
            "gsph-hllc",
            "gsph-muscl-linear-volume",
            "gsph-muscl-hllc-linear-volume+av",
            "gsph+adaptive-h",
            "gsph-hllc+adaptive-h",
            "gsph-muscl-hllc-linear-volume+adaptive-h",
            "gsph-muscl-hllc-linear-volume+av+adaptive-h",
        ] {
            let options: Method = name.parse().unwrap();
            assert_eq!(options.to_string(), name);
        }
    }

    #[test]
    fn every_option_combination_has_one_name_that_reads_back() {
        use crate::methods::ViscositySoundSpeed as C;
        let gsph_options = [
            (
                Reconstruction::Constant,
                RiemannSolver::Exact,
                GsphVolume::Point,
            ),
            (
                Reconstruction::Linear,
                RiemannSolver::Hllc,
                GsphVolume::Linear,
            ),
            (
                Reconstruction::Linear,
                RiemannSolver::Exact,
                GsphVolume::Point,
            ),
            (
                Reconstruction::Constant,
                RiemannSolver::Hllc,
                GsphVolume::Linear,
            ),
            (
                Reconstruction::Constant,
                RiemannSolver::Exact,
                GsphVolume::Linear,
            ),
        ];
        let mut checked = 0;
        for scheme in Scheme::all() {
            for density in [
                DensityForm::Summation,
                DensityForm::Normalised,
                DensityForm::Continuity,
            ] {
                for viscosity in [None, Some(C::Physical), Some(C::Book)] {
                    for (reconstruction, riemann, volume) in gsph_options {
                        let mut o = Method::paper(scheme);
                        o.density = density;
                        o.viscosity = viscosity.map(|sound_speed| ArtificialViscosity {
                            sound_speed,
                            ..ArtificialViscosity::default()
                        });
                        if scheme == Scheme::Gsph {
                            (o.reconstruction, o.riemann, o.volume) =
                                (reconstruction, riemann, volume);
                        }
                        if o.unsupported().is_some() {
                            let name = o.to_string();
                            assert!(name.parse::<Method>().is_err(), "{name} parses");
                            continue;
                        }
                        let back: Method = o.to_string().parse().unwrap();
                        assert_eq!(back, o, "{o}");
                        checked += 1;
                    }
                }
            }
        }
        // 3 schemes x 3 densities x 3 viscosities x 5, and GSPH's 1 density x 3 x 5
        assert_eq!(checked, 3 * 3 * 3 * 5 + 3 * 5);
    }

    #[test]
    fn every_part_is_a_distinct_suffix_that_a_name_can_carry() {
        for (k, part) in Part::ALL.into_iter().enumerate() {
            let text = part.text();
            assert!(
                text.len() > 1 && (text.starts_with('-') || text.starts_with('+')),
                "{part:?}"
            );
            assert!(
                Part::ALL[..k].iter().all(|q| q.text() != text),
                "{text} twice"
            );
            assert!(
                Scheme::all().any(|s| part.applies_to(s)),
                "{part:?} applies to some scheme"
            );
        }
    }

    #[test]
    fn bad_names_say_what_is_wrong() {
        let err = |name: &str| name.parse::<Method>().unwrap_err();
        assert!(matches!(err("spx"), NameError::UnknownScheme { .. }));
        assert!(err("spx").to_string().contains("sph, cspm, gspm"));
        let e = err("gspm+bogus");
        assert_eq!(
            e,
            NameError::UnknownPart {
                name: "gspm+bogus".into(),
                rest: "+bogus".into()
            }
        );
        assert!(e.to_string().contains("-muscl"), "{e}");
        assert!(matches!(err("sph-muscl"), NameError::NotApplicable { .. }));
        assert!(matches!(err("gspm+ac"), NameError::NotApplicable { .. }));
        assert!(matches!(
            err("cspm+grad-h"),
            NameError::NotApplicable { .. }
        ));
        assert!(
            matches!(err("sph+continuity+grad-h"), NameError::NotCanonical { canonical, .. } if canonical == "sph+grad-h"),
            "adaptive h brings its own summation density"
        );
        assert!(
            matches!(err("sph-noav+switch"), NameError::NotCanonical { canonical, .. } if canonical == "sph+switch"),
            "a switch needs the viscosity it modulates"
        );
        assert!(matches!(
            err("sph+ac+switch"),
            NameError::NotCanonical { .. }
        ));
        assert_eq!(
            err("sph+av"),
            NameError::NotCanonical {
                name: "sph+av".into(),
                canonical: "sph".into()
            },
            "SPH has viscosity by default"
        );
        assert!(matches!(
            err("gspm-muscl-conservative"),
            NameError::NotCanonical { .. }
        ));
        assert!(matches!(err(""), NameError::UnknownScheme { .. }));
        // GSPH's adaptive h is Inutsuka's form, without SPH's grad-h terms, and SPH's is not his
        assert!(matches!(
            err("gsph+grad-h"),
            NameError::NotApplicable { .. }
        ));
        assert!(matches!(
            err("sph+adaptive-h"),
            NameError::NotApplicable { .. }
        ));
        assert!(matches!(
            err("gsph+adaptive-h-hllc"),
            NameError::NotCanonical { canonical, .. } if canonical == "gsph-hllc+adaptive-h"
        ));
    }
}
