//! The named method variants that the studies use, each with what it is and where it comes
//! from. Any other name that [`super::grammar`] can build is a method too; the registry is the
//! documented set (`gspm variants`).
//!
//! Adding a variant of an existing scheme is one entry here; adding a scheme is one file of
//! rates plus an entry (see the README's "Adding a method").

use super::grammar::NameError;
use super::options::Method;

/// A registered method variant.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct NamedMethod {
    /// Its canonical name (see [`super::grammar`]).
    pub name: &'static str,
    /// A short label for charts and tables.
    pub label: &'static str,
    /// What it is, in one line.
    pub description: &'static str,
    /// Where its equations come from.
    pub reference: &'static str,
}

impl NamedMethod {
    /// The method this name stands for.
    pub fn method(&self) -> Method {
        self.name
            .parse()
            .unwrap_or_else(|e| panic!("registry entry '{}' does not parse: {e}", self.name))
    }
}

const ZHANG: &str = "Zhang & Zhang (2022), Appl. Math. Model.";
const LIU: &str =
    "Liu & Liu (2003), Smoothed Particle Hydrodynamics, World Scientific, ch. 4 and its code";

const INUTSUKA: &str = "Inutsuka (2002), J. Comput. Phys. 179, 238-267, eqs 52-66; Iwasaki & Inutsuka (2011), MNRAS 418 (monotonicity constraint)";
const PURI: &str =
    "Puri & Ramachandran (2014), J. Comput. Phys. 270 (GSPH with HLLC); Toro (2009) ch. 10";

/// Every registered variant, the paper's three schemes first, then Inutsuka's GSPH.
pub const REGISTRY: &[NamedMethod] = &[
    NamedMethod {
        name: "sph",
        label: "SPH",
        description: "traditional SPH: summation density, p/rho^2 momentum and energy, Monaghan viscosity (eqs 1-2)",
        reference: LIU,
    },
    NamedMethod {
        name: "cspm",
        label: "CSPM",
        description: "corrective smoothed particle method: normalised kernel sums, continuity density, no viscosity (eqs 8-13)",
        reference: "Chen, Beraun & Carney (1999), Int. J. Numer. Meth. Eng. 46; Zhang & Zhang (2022) eqs 8-13",
    },
    NamedMethod {
        name: "gspm",
        label: "GSPM (paper)",
        description: "the paper's Godunov-type CSPM: an acoustic Riemann problem at each pair's moving interface (eqs 15-23)",
        reference: ZHANG,
    },
    NamedMethod {
        name: "sph+book-c",
        label: "SPH (book c)",
        description: "SPH with the book code's viscosity sound speed sqrt((gamma - 1) e), which reproduces Liu & Liu's run (gases only)",
        reference: LIU,
    },
    NamedMethod {
        name: "cspm+av",
        label: "CSPM+AV",
        description: "CSPM with Monaghan's artificial viscosity (alpha = beta = 1)",
        reference: "Chen, Beraun & Carney (1999); Monaghan & Gingold (1983), J. Comput. Phys. 52",
    },
    NamedMethod {
        name: "gspm-fixed-interface",
        label: "GSPM (fixed interface)",
        description: "GSPM without the v* dt displacement of the interface in eq. (18)",
        reference: ZHANG,
    },
    NamedMethod {
        name: "gspm-muscl",
        label: "GSPM (MUSCL)",
        description: "GSPM with interface states extrapolated by each particle's CSPM gradient (eq. 9), limited to the pair's values",
        reference: "van Leer (1979), J. Comput. Phys. 32; Zhang & Zhang (2022) eq. 9",
    },
    NamedMethod {
        name: "gspm-interface-energy",
        label: "GSPM (interface energy)",
        description: "GSPM with the interface pressure inside the energy sum of eq. (23), the form implied by a p* v* energy flux",
        reference: ZHANG,
    },
    NamedMethod {
        name: "gspm-conservative",
        label: "GSPM (conservative)",
        description: "a pairwise antisymmetric exchange through the interface's p* and v*: momentum and energy conserved to round-off",
        reference: "Parshikov & Medin (2002), J. Comput. Phys. 180",
    },
    NamedMethod {
        name: "gspm-conservative+summation",
        label: "GSPM (conservative, summation)",
        description: "the conservative GSPM exchange with summation density",
        reference: "Parshikov & Medin (2002), J. Comput. Phys. 180",
    },
    NamedMethod {
        name: "gspm-conservative-muscl+summation",
        label: "GSPM (conservative, MUSCL, summation)",
        description: "the conservative GSPM exchange with limited linear interface states and summation density",
        reference: "Parshikov & Medin (2002); van Leer (1979)",
    },
    NamedMethod {
        name: "sph+ac",
        label: "SPH+AC",
        description: "SPH with artificial conductivity de_i/dt += sum_j m_j alpha_u v_sig (e_i - e_j) / rho_bar F_ij, v_sig = sqrt(|p_i - p_j| / rho_bar), alpha_u = 1",
        reference: PRICE_2008,
    },
    NamedMethod {
        name: "sph+switch",
        label: "SPH+switch",
        description: "SPH with a viscosity switch: per-particle alpha, d alpha/dt = -(alpha - 0.1) / tau + max(-div v, 0)(1 - alpha), tau = h / (0.1 c), alpha and beta scaled by the pair's mean alpha",
        reference: MORRIS_MONAGHAN,
    },
    NamedMethod {
        name: "sph+grad-h",
        label: "SPH (grad-h)",
        description: "SPH with adaptive h: rho h = eta m (eta = 1, a whole h/dx) solved with the summation density by Newton-Raphson, grad-h terms Omega in momentum and energy",
        reference: GRAD_H,
    },
    NamedMethod {
        name: "sph+switch+ac+grad-h",
        label: "SPH (switch, AC, grad-h)",
        description: "modern SPH: the viscosity switch, artificial conductivity and adaptive h with grad-h terms together (PySPH's 'mpm' scheme is of this family)",
        reference: "Morris & Monaghan (1997); Price (2008); Springel & Hernquist (2002); Price (2012), J. Comput. Phys. 231, eqs 26-33, 103-104",
    },
    NamedMethod {
        name: "gsph",
        label: "GSPH",
        description: "Inutsuka's Godunov SPH, first order: summation density, an exact Riemann problem per pair, exchange through p* and v* with V_ij^2 = 1/rho^2",
        reference: INUTSUKA,
    },
    NamedMethod {
        name: "gsph-hllc",
        label: "GSPH (HLLC)",
        description: "first-order GSPH with HLLC's star state instead of the exact solver",
        reference: PURI,
    },
    NamedMethod {
        name: "gsph-muscl",
        label: "GSPH (2nd order)",
        description: "GSPH with Inutsuka's second-order interface states: CSPM gradients, half-step characteristic tracing, Iwasaki & Inutsuka's monotonicity constraint",
        reference: INUTSUKA,
    },
    NamedMethod {
        name: "gsph-muscl-linear-volume",
        label: "GSPH (2nd order, linear V)",
        description: "second-order GSPH with Inutsuka's linear interpolation of 1/rho in V_ij^2 and each particle's own kernel width (his variable-h form)",
        reference: INUTSUKA,
    },
    NamedMethod {
        name: "gsph-muscl-hllc-linear-volume",
        label: "GSPH (2nd order, linear V, HLLC)",
        description: "the second-order, linear-V_ij^2 GSPH with HLLC's star state",
        reference: PURI,
    },
    NamedMethod {
        name: "gsph+adaptive-h",
        label: "GSPH (adaptive h)",
        description: "first-order GSPH (exact solver) with Inutsuka's variable smoothing length: h = eta m / rho (eta = 1, SPH's grad-h default) solved with the summation density, no grad-h terms",
        reference: INUTSUKA_ADAPTIVE,
    },
    NamedMethod {
        name: "gsph-muscl-linear-volume+adaptive-h",
        label: "GSPH (2nd order, linear V, adaptive h)",
        description: "the second-order, linear-V_ij^2 GSPH (exact solver) with Inutsuka's variable smoothing length h = eta m / rho (eta = 1, SPH's grad-h default), no grad-h terms",
        reference: INUTSUKA_ADAPTIVE,
    },
    NamedMethod {
        name: "gsph-hllc+adaptive-h",
        label: "GSPH (HLLC, adaptive h)",
        description: "first-order GSPH with HLLC and Inutsuka's variable smoothing length: h = eta m / rho (eta = 1, SPH's grad-h default) solved with the summation density, no grad-h terms",
        reference: INUTSUKA_ADAPTIVE,
    },
    NamedMethod {
        name: "gsph-muscl-hllc-linear-volume+adaptive-h",
        label: "GSPH (2nd order, linear V, HLLC, adaptive h)",
        description: "the second-order, linear-V_ij^2 GSPH with HLLC and Inutsuka's variable smoothing length h = eta m / rho (eta = 1, SPH's grad-h default), no grad-h terms",
        reference: INUTSUKA_ADAPTIVE,
    },
];

const INUTSUKA_ADAPTIVE: &str = "Inutsuka (2002), J. Comput. Phys. 179, eqs 52-66 and his variable smoothing length; Puri & Ramachandran (2014), J. Comput. Phys. 270 (HLLC forms); the h solve of Price (2012), J. Comput. Phys. 231, eq. 26";

const PRICE_2008: &str = "Price (2008), J. Comput. Phys. 227, eq. 28 (1D form: Price 2012, J. Comput. Phys. 231, eqs 103-104)";
const MORRIS_MONAGHAN: &str = "Morris & Monaghan (1997), J. Comput. Phys. 136; source limited as Rosswog et al. (2000), A&A 360";
const GRAD_H: &str =
    "Springel & Hernquist (2002), MNRAS 333; Price (2012), J. Comput. Phys. 231, eqs 26-33";

/// The registered variant of this name, if any.
pub fn lookup(name: &str) -> Option<&'static NamedMethod> {
    REGISTRY.iter().find(|v| v.name == name)
}

/// The registered names, comma separated (for error messages).
pub fn registered_names() -> String {
    REGISTRY
        .iter()
        .map(|v| v.name)
        .collect::<Vec<_>>()
        .join(", ")
}

/// The chart label of a method: its registry label, or its name with the scheme in capitals
/// (`SPH+switch+ac`).
pub fn label(method: &Method) -> String {
    let name = method.to_string();
    lookup(&name).map_or_else(
        || match name.split_once('+') {
            Some((scheme, options)) => format!("{}+{options}", scheme.to_uppercase()),
            None => name.to_uppercase(),
        },
        |v| v.label.to_string(),
    )
}

/// A method name that neither the registry nor the grammar knows.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{source}; registered variants: {}", registered_names())]
pub struct UnknownMethod {
    /// What the grammar could not read.
    #[from]
    pub source: NameError,
}

/// The method named `name`: a registered variant or any name the grammar builds.
pub fn parse_method(name: &str) -> Result<Method, UnknownMethod> {
    Ok(name.parse()?)
}

impl TryFrom<String> for Method {
    type Error = UnknownMethod;

    /// [`parse_method`] (what deserialising a method name does).
    fn try_from(name: String) -> Result<Self, UnknownMethod> {
        parse_method(&name)
    }
}

/// A method's canonical name, checked to parse when it is read (catalog parameters that key
/// their metrics and tables by name deserialise into it).
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Deserialize)]
#[serde(try_from = "String")]
pub struct MethodName(String);

impl MethodName {
    /// The method.
    pub fn method(&self) -> Method {
        self.0
            .parse()
            .expect("a MethodName parses: it was checked when read")
    }

    /// The name.
    pub fn as_str(&self) -> &str {
        &self.0
    }
}

/// The names in `list`, each checked (for defaults written in code; panics on a name that does
/// not parse).
pub fn names(list: &[&str]) -> Vec<MethodName> {
    list.iter()
        .map(|n| MethodName::try_from(n.to_string()).unwrap_or_else(|e| panic!("{e}")))
        .collect()
}

impl TryFrom<String> for MethodName {
    type Error = UnknownMethod;

    fn try_from(name: String) -> Result<Self, UnknownMethod> {
        parse_method(&name)?;
        Ok(Self(name))
    }
}

impl From<Method> for MethodName {
    fn from(method: Method) -> Self {
        Self(method.to_string())
    }
}

impl std::ops::Deref for MethodName {
    type Target = str;

    fn deref(&self) -> &str {
        &self.0
    }
}

impl std::fmt::Display for MethodName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_entry_is_a_canonical_name_listed_once() {
        let every: Vec<_> = REGISTRY.iter().collect();
        for (k, v) in every.iter().enumerate() {
            assert_eq!(v.method().to_string(), v.name);
            assert!(!v.description.is_empty() && !v.reference.is_empty());
            assert!(
                every[..k]
                    .iter()
                    .all(|w| w.name != v.name && w.label != v.label),
                "{} listed twice",
                v.name
            );
        }
    }

    #[test]
    fn unknown_names_list_the_registry() {
        let e = parse_method("gspm-fast").unwrap_err().to_string();
        assert!(
            e.contains("'-fast'") && e.contains("gspm-conservative-muscl+summation"),
            "{e}"
        );
        assert_eq!(label(&parse_method("gspm").unwrap()), "GSPM (paper)");
        assert_eq!(label(&parse_method("sph-noav").unwrap()), "SPH-NOAV");
        assert_eq!(
            label(&parse_method("sph+switch+ac").unwrap()),
            "SPH+switch+ac"
        );
    }
}
