//! The report's setup: the slab, the modelling choices, what is measured where, the exact
//! reference and the methods of each part of the study.

use super::params::Params;
use super::setting::Setting;
use super::{Study, families};
use crate::kernel::lattice_sum;
use crate::methods::Method;
use crate::problems::Problem;
use crate::problems::tnt_slab::measure::{PLATEAU_FRACTION, weak_detonation};
use crate::problems::tnt_slab::reference::{
    ESTIMATE_GAMMA, PAPER_P_CJ_GPA, PAPER_RHO_CJ, gamma3_cj_density,
};
use crate::problems::tnt_slab::{
    BURN_RAMP, FRONT_BAND_H0, PAPER_DT, PAPER_PARTICLES, TntSlab, WILKINS_BURN_CELLS,
};
use crate::report::{Report, fixed, round6};
use crate::verify::studies::coverage::Coverage;

/// The metrics of the setup: the C-J state, the flat top, the plateau's stiffness and the
/// kernel's bias, in the order [`setup_section`] writes them.
pub(super) const SETUP_METRICS: [&str; 7] = [
    "reference.p_cj_gpa",
    "reference.rho_cj",
    "reference.d_cj",
    "reference.flat_top_mm",
    "reference.plateau_stiffness",
    "kernel.sum_dx_w_minus_one",
    "sph.expected_plateau_p_bias",
];

/// "A few tens of m/s": the speed excesses over `D_cj` at which the reference text quotes the
/// weak detonation's pressure deficit.
const FEW_TENS_OF_M_S: [f64; 2] = [20.0, 40.0];

/// What the setup section quotes besides the setting: the reference's plateau and initial
/// pressure, the kernel's bias, the Courant number at the C-J state and the methods covered.
#[derive(Debug, Clone)]
pub(super) struct Setup {
    /// The exact plateau `(rho, p, c, x)`.
    pub(super) plateau: (f64, f64, f64, f64),
    /// The reference's pressure ahead of the front (`p0`).
    p0: f64,
    /// `rho c^2 / p` on the exact plateau: how much a relative density error there moves p.
    pub(super) stiffness: f64,
    /// The cubic spline's lattice sum `dx W` less one at the main scene's `h0/dx`.
    bias: f64,
    /// The plateau pressure's bias that over-count gives summation density: `bias` times
    /// the stiffness.
    p_bias: f64,
    /// The burn fraction the two particles next to the detonation point start with.
    initiation: f64,
    /// The Courant number `(c + |v|) dt / h` at the C-J state.
    courant_cj: f64,
    /// When the fronts reach the ends `(left, right)` (s).
    arrival: (f64, f64),
    /// For each of [`FEW_TENS_OF_M_S`]: `p_cj` less the weak detonation's pressure at `D_cj`
    /// plus that excess (Pa), if there is one.
    weak_deficits: [Option<f64>; 2],
    /// The methods of the main comparison against the registry.
    main: Coverage,
    /// The methods of the particle-number and order study against the registry.
    families: Coverage,
}

/// The setup of the study `s`.
pub(super) fn evaluate(s: &Study) -> Setup {
    let (scene, cj) = (&s.set.scene, s.set.cj);
    let dx = scene.dx();
    let plateau = s.reference.plateau();
    // the Courant number at the C-J state: u + c = D_cj there, h compressed by eq. (28)
    let h_cj = scene.h0 * scene.jwl.rho0 / cj.rho;
    let refuses = |m: &Method| scene.refuses(m);
    let family_names: Vec<String> = families(s.p)
        .iter()
        .filter(|f| f.candidate.is_none())
        .map(|f| f.key.clone())
        .collect();
    let main: Vec<String> = s.p.variants.iter().map(|v| v.to_string()).collect();
    let (rho, p, c, _) = plateau;
    let stiffness = rho * c * c / p;
    let bias = lattice_sum(scene.h0 / dx) - 1.0;
    Setup {
        plateau,
        p0: s.reference.sample(0.0, 0.0).p,
        stiffness,
        bias,
        p_bias: bias * stiffness,
        initiation: 0.5 - dx / (2.0 * scene.burn_width),
        courant_cj: cj.d * scene.dt / h_cj,
        arrival: scene.arrival_at_ends(),
        weak_deficits: FEW_TENS_OF_M_S.map(|excess| {
            weak_detonation(&scene.jwl, scene.e0, cj.d + excess, scene.jwl.rho0 / cj.rho)
                .map(|w| cj.p - w.0)
        }),
        main: Coverage::of(&main, refuses),
        families: Coverage::of(&family_names, refuses),
    }
}

/// The setup's text, metrics and golden reference values.
pub(super) fn setup_section(p: &Params, set: &Setting, setup: &Setup, r: &mut Report) {
    let scene = &set.scene;
    let (a, b) = scene.domain;
    r.push(&format!(
        "A {} m TNT slab on [{a}, {b}] m detonated at x = {} (the paper's section 5.3). {} particles at the centres \
         of equal cells (dx = {} m), at rest, rho0 = {} kg/m^3, e = e0 = {:.4e} J/kg everywhere initially (the chemical \
         energy is in e from the start, so internal + kinetic energy must stay constant); LLNL JWL set A = {:.4e} Pa, \
         B = {:.4e} Pa, R1 = {}, R2 = {}, omega = {} (eq. 27 with e per unit mass); free ends.\n\n",
        round6(b - a),
        scene.detonation_point,
        p.particles,
        scene.dx(),
        scene.jwl.rho0,
        scene.e0,
        scene.jwl.a,
        scene.jwl.b,
        scene.jwl.r1,
        scene.jwl.r2,
        scene.jwl.omega
    ));
    r.push(&modelling_choices(set, setup));
    r.push(&reference_text(set, setup));
    r.push(&measurements(scene, setup.arrival));
    r.push(&format!(
        "Reproduce one run: `gspm run tnt-slab --scheme S [--gspm-form conservative] --particles N --snapshots {} --out DIR` \
         (its summary.json holds the same errors, energy block and metrics).\n\n",
        p.snapshots
            .iter()
            .map(|t| format!("{t:e}"))
            .collect::<Vec<_>>()
            .join(",")
    ));
    let (cj, (_, p_p, _, _)) = (set.cj, setup.plateau);
    let values = [
        cj.p / 1e9,
        cj.rho,
        cj.d,
        set.flat_exact * 1e3,
        setup.stiffness,
        setup.bias,
        setup.p_bias,
    ];
    for (name, value) in SETUP_METRICS.into_iter().zip(values) {
        r.metric(name, value);
    }
    r.golden(
        "reference",
        serde_json::json!({"p_cj": round6(cj.p), "rho_cj": round6(cj.rho), "d_cj": round6(cj.d), "p_plateau": round6(p_p),
            "weak_p": set.weak.map(|w| round6(w.0))}),
    );
}

/// The modelling choices, from the main scene's settings.
fn modelling_choices(set: &Setting, setup: &Setup) -> String {
    let scene = &set.scene;
    let dx = scene.dx();
    format!(
        "**Modelling choices** (the paper is silent on them; `src/problems/tnt_slab/mod.rs`, `src/material.rs`):\n\n\
     - *Programmed burn*: fronts leave x_d = {x_d} initially, at D = {} m/s. Particle i burns with the linear ramp \
     {BURN_RAMP} of its **initial** position X_i (a Lagrangian label: the \
     explosive ahead of the front is at rest, so nothing depends on how a scheme moves unburnt particles); \
     p_i = F_i p_JWL(rho_i, e_i). The ramp is centred on the particle (half burnt when the front passes its \
     centre) and w = {} dx, the {WILKINS_BURN_CELLS} cells of Wilkins' lighting-time burn as hydrocodes use it; the front takes \
     w/D to cross a particle. The two particles next to x = {x_d} start with F = {}: that is the initiation.\n\
     - *Sound speed* of a partly burnt particle: the adiabatic one of F p_JWL at frozen F, \
     c^2 = F((dp/drho)_e + F p (dp/de)_rho / rho^2). It vanishes with F, so the unreacted explosive is \
     pressureless with zero impedance, as in the reference (p0 = {}): neither SPH's viscosity nor GSPM's interface \
     solver (eqs 15-17) can load it before the front arrives. The alternative (the products' sound speed for every \
     particle) is in the sensitivity table.\n\
     - *Smoothing length*: h0 = {} dx, evolved by eq. (28) for every scheme.\n\
     - *Time step*: dt = {PAPER_DT:e} s at N = {PAPER_PARTICLES} (the paper's) and dt = {PAPER_DT:e} ({PAPER_PARTICLES}/N) s in general, so dt/dx and the \
     Courant number (c + |v|) dt / h (about {:.2} at the C-J state) are the same at every N.\n\
     - *Schemes*: SPH as in Liu & Liu (summation density, Monaghan viscosity {}); CSPM eqs 11-13 \
     (continuity density, no viscosity); GSPM (paper) eqs 18-23; GSPM (conservative) the pairwise antisymmetric \
     exchange through p*, v* of `src/methods/gspm.rs`. All-pairs and sorted neighbour searches give identical \
     pairs; the sorted one is used.\n\n",
        scene.detonation_speed,
        round6(scene.burn_width / dx),
        crate::verify::studies::prose::fraction(setup.initiation),
        setup.p0,
        round6(scene.h0 / dx),
        setup.courant_cj,
        crate::verify::studies::prose::viscosity_coefficients(),
        x_d = scene.detonation_point,
    )
}

/// What is measured and where, from the scene's bands.
fn measurements(scene: &TntSlab, arrival: (f64, f64)) -> String {
    format!(
        "**Measurements** (`src/problems/tnt_slab/measure.rs`): L1 (volume weighted) and L∞ of p, rho, v *behind the \
     front* (|x| <= D t - {FRONT_BAND_H0} h0, two kernel supports behind each front, and clear of the free ends; nothing reaches \
     the ends before the fronts do, at {:.2} us) and over the *whole slab* (front included); peaks max p, max |v|, \
     max rho, max e over all particles; the front position where p falls through p_cj/2 searching from the ends, \
     minus D t (positive: ahead); the plateau, volume-weighted means over |x| <= {PLATEAU_FRACTION} c t; the *fluctuation* of q: \
     on each side, from x = {} out to the particle of highest pressure the exact profile rises monotonically, so \
     (TV(q) - |q_last - q_first|) / (q_cj - q_plateau) is the spurious variation (nothing for a monotone profile), \
     averaged over the two sides.\n\n",
        arrival.0.min(arrival.1) * 1e6,
        scene.detonation_point,
    )
}

fn reference_text(set: &Setting, setup: &Setup) -> String {
    let (cj, scene) = (set.cj, &set.scene);
    let (rho_p, p_p, c_p, _) = setup.plateau;
    format!(
        "**Reference** (`src/problems/tnt_slab/reference.rs`): the C-J state of this JWL set on its Hugoniot, p_cj = {:.4} GPa, \
         rho_cj = {:.1} kg/m^3, u_cj = {:.1} m/s, e_cj = {:.4e} J/kg, D_cj = {:.1} m/s; the Taylor wave along the \
         isentrope through it down to the plateau at rest, p = {:.4} GPa, rho = {:.1} kg/m^3, filling |x| < c t with \
         c = {:.1} m/s. The paper's {PAPER_P_CJ_GPA} GPa and {PAPER_RHO_CJ} kg/m^3 are the gamma = {ESTIMATE_GAMMA} estimates rho0 D^2/{g1} = {:.4} GPa and \
         {g1} rho0/{ESTIMATE_GAMMA} = {:.1} kg/m^3. The fronts are placed at D t; since D = {} m/s is {:.1} m/s above D_cj, the \
         reference puts a C-J sliver between the Taylor wave's head and the front. Note: a front *forced* at D > D_cj \
         is a weak detonation, whose state (the Rayleigh line at D crossing the Hugoniot on the weak side) is \
         p = {} GPa, rho = {} kg/m^3; near the C-J point that state moves as the square root of the speed excess, so \
         a numerical front whose effective speed exceeds D_cj by a few tens of m/s already sits {} GPa below \
         p_cj (see the reading below).\n\n",
        cj.p / 1e9,
        cj.rho,
        cj.u,
        cj.e,
        cj.d,
        p_p / 1e9,
        rho_p,
        c_p,
        set.g3p / 1e9,
        gamma3_cj_density(scene.jwl.rho0),
        scene.detonation_speed,
        scene.detonation_speed - cj.d,
        set.weak_p_gpa(),
        set.weak.map(|w| fixed(w.1, 1)).unwrap_or("n/a".into()),
        weak_deficits(&setup.weak_deficits),
        g1 = ESTIMATE_GAMMA + 1.0,
    )
}

/// The weak detonation's pressure deficits `deficits` (Pa) in whole GPa (`2-3`).
fn weak_deficits(deficits: &[Option<f64>; 2]) -> String {
    deficits
        .iter()
        .map(|d| d.map_or("n/a".into(), |d| format!("{:.0}", d / 1e9)))
        .collect::<Vec<_>>()
        .join("-")
}

/// The methods of each part of the study against the registry (nothing left out silently).
pub(super) fn methods_text(setup: &Setup) -> String {
    let file = "verification/tnt-slab.toml";
    setup.main.markdown("the main comparison", file, "variants")
        + &setup.families.markdown(
            "the particle-number and order study",
            file,
            "refinement_variants` and `order_variants",
        )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_measurement_prose_follows_the_scene() {
        // 0.1 m at 6930 m/s: the fronts reach the ends at 14.43 us
        let scene = TntSlab::default();
        let text = measurements(&scene, scene.arrival_at_ends());
        assert!(text.contains("nothing reaches the ends before the fronts do, at 14.43 us"));
        assert!(text.contains("(|x| <= D t - 4 h0,") && text.contains("|x| <= 0.8 c t;"));
        // a slab half as long, detonated off centre at x = 0.01 m: 0.04 m / 6930 m/s = 5.77 us
        let short = TntSlab {
            domain: (-0.05, 0.05),
            detonation_point: 0.01,
            ..TntSlab::default()
        };
        let text = measurements(&short, short.arrival_at_ends());
        assert!(text.contains("the fronts do, at 5.77 us"), "{text}");
        assert!(text.contains("from x = 0.01 out to the particle"));
    }
}
