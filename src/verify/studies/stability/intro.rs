//! The report's introduction: the problems, the sweeps, the variants and how a run is
//! classified.

use super::params::Params;
use super::results::{Intro, MeasuredTv, ProblemFacts, Results};
use super::{Outcomes, bound_words};
use crate::measure::stability::short;
use crate::problems::disorder::{MAX_FRACTION, OFFSET_RANGE};
use crate::problems::riemann_tube::measure::TV_EXCESS_RHO;
use crate::problems::riemann_tube::{PAPER_H, PAPER_SPACING, TORO_H_RATIO};
use crate::report::{round6, table};

impl Intro {
    /// What the introduction quotes from the runs `o` and the parameters.
    pub(super) fn of(o: &Outcomes) -> Self {
        let measured_tv = |variant: &str| {
            let shock_tube = o.problems.iter().position(|(n, _)| n == "shock-tube");
            let found = shock_tube.zip(o.variants.iter().position(|(n, _, _)| n == variant));
            match found.map(|(pi, vi)| o.base(pi, vi)) {
                Some(base) => match base.class.tv_excess {
                    Some(tv) => MeasuredTv::Excess(tv),
                    None => MeasuredTv::Failed,
                },
                None => MeasuredTv::Absent,
            }
        };
        Self {
            measured_tv: [measured_tv("gspm"), measured_tv("sph")],
            paper_h_over_dx: PAPER_H / PAPER_SPACING.1,
            // an overshoot and an undershoot of amplitude a at every jump add 4 a to
            // TV / TV_exact
            overshoot_percent: 100.0 * o.p.tv_limit / 4.0,
        }
    }
}

impl MeasuredTv {
    /// As the introduction writes it.
    fn text(self) -> String {
        match self {
            MeasuredTv::Excess(tv) => format!("{tv:+.3}"),
            MeasuredTv::Failed => "failed".into(),
            MeasuredTv::Absent => "(not in this run)".into(),
        }
    }
}

/// The introduction: the sweeps, the classes, the variants and the problems.
pub(super) fn intro(p: &Params, results: &Results) -> String {
    let mut md = format!(
        "Where each scheme fails and why. Every scheme variant runs with and without artificial \
         viscosity (Monaghan's, {}, as SPH's) on each problem over three \
         one-at-a-time sweeps around the problem's base setting:\n\n",
        crate::verify::studies::prose::viscosity_coefficients()
    );
    md.push_str(&sweeps(&results.intro));
    md.push_str(&classes(p, &results.intro));
    md.push_str(&variants_text(p, results));
    md.push_str(&problems_table(&results.problems));
    md.push_str(
        "\nReproduce a base run: `gspm run <problem> --scheme <scheme> [options] --out DIR` (Toro \
         tests with `--particles <per unit>`); a swept one with `--dt` and `--h` as the table \
         implies. Disordered layouts exist only inside the study (`src/problems/disorder.rs`).\n\n",
    );
    md
}

/// The three sweeps and how each setting is made.
fn sweeps(found: &Intro) -> String {
    format!(
        "- **CFL number** C: dt = t_end / ceil(t_end c_max / (C h)), the largest step of Courant \
         number at most C that lands on t_end, with c_max = max |u| + c over the exact solution's \
         left, right and star states (no wave is faster). Taken at the base h.\n\
         - **h/dx**: h over the coarsest initial spacing (the shock tube's right side, {}, so \
         the paper's h = {} is {}; the even spacing of a Toro test, base {}), at the base CFL \
         number (dt scales with h).\n\
         - **Disorder** δ: each particle moves by δ s u, s its smaller initial gap, u uniform in \
         [{}, {}) from a SplitMix64 stream per seed (so the order is kept for δ < {}). Masses are \
         kept, so the densities follow the layout: rho_i is scaled by the change of the particle's \
         share of the line, (x_{{i+1}} - x_{{i-1}})/2, for every density form; v and e are kept, so p \
         carries the same relative noise. At the base C and h.\n\n",
        PAPER_SPACING.1,
        PAPER_H,
        round6(found.paper_h_over_dx),
        TORO_H_RATIO,
        crate::verify::studies::prose::fraction(OFFSET_RANGE.0),
        crate::verify::studies::prose::fraction(OFFSET_RANGE.1),
        MAX_FRACTION,
    )
}

/// How a run is classified, and why the total-variation limit is what it is.
fn classes(p: &Params, found: &Intro) -> String {
    let (factor, drift) = bound_words();
    format!(
        "**Classes.** *Broke down*: the run stopped with a classified failure (non-finite value, \
         negative density or pressure, tangled particles (a particle that has passed two or more \
         others; a swap with a neighbour alone is counted, not fatal), vanishing CSPM denominator, \
         a physically impossible state (a speed, internal energy or pressure beyond {factor} times \
         the exact solution's largest, the free ends' escape speed included, or a total energy \
         drift beyond {drift} %: `src/integrator/bounds.rs`); or a panic, \
         caught by the harness) — cause and simulated time from the failure. *Oscillatory*: it \
         reached t_end, but the total-variation excess of rho in the measurement window, \
         {TV_EXCESS_RHO}, exceeds **{}**, plus, for a disordered start, the variation the \
         disorder itself put into the initial densities (relative to the exact TV at t_end): a \
         scheme is not oscillatory for carrying the noise it was given, only for making more. \
         *Ok*: otherwise (ok says nothing about accuracy; L1 is shown beside it).\n\n\
         **Why {}.** Smearing creates no new extrema and so no extra variation: the paper's GSPM, \
         the most diffusive scheme here, measures {} on the shock tube. The wiggles the paper calls \
         SPH's 'non-physical fluctuations' on the uneven layout measure {}, and Liu & Liu's SPH at \
         the paper's setting is the reference run, which must count as ok. An excess of {} is, \
         for instance, a {:.0} % overshoot and a {:.0} % undershoot at every jump of the solution (each \
         adds twice its amplitude to the TV), or one spike of an eighth of the total variation: \
         more than a reader would accept as a captured wave. Smaller wiggles stay visible in the \
         TV column and the maps' tooltips but are not classed.\n\n",
        short(p.tv_limit),
        short(p.tv_limit),
        found.measured_tv[0].text(),
        found.measured_tv[1].text(),
        short(p.tv_limit),
        found.overshoot_percent,
        found.overshoot_percent,
    )
}

/// The variants, the Toro resolution and the divided steps.
fn variants_text(p: &Params, results: &Results) -> String {
    let mut md = String::new();
    md.push_str(&format!(
        "Variants: {}. Toro tests at {} particles per unit length.\n\n",
        results
            .variants
            .iter()
            .map(|v| format!("`{}`", v.name))
            .collect::<Vec<_>>()
            .join(", "),
        p.toro_per_unit
    ));
    if let Some(listed) = p.step_divisors.describe() {
        md.push_str(&format!(
            "Run at a divided step: {listed}, with their twins. Every setting of theirs, the base \
             included, runs at that setting's step divided by the factor (the same factor as in \
             the shock-tube study; `step_divisors` in verification/stability.toml): their C \
             columns give the nominal C, their Courant number is C over the factor.\n\n"
        ));
    }
    md
}

/// One row per problem: its size, its base setting and its window.
fn problems_table(problems: &[ProblemFacts]) -> String {
    let rows: Vec<Vec<String>> = problems
        .iter()
        .map(|pr| {
            let w = pr.window;
            vec![
                pr.name.clone(),
                pr.particles.to_string(),
                short(pr.t_end),
                short(pr.c_max),
                short(pr.dx),
                short(pr.h),
                short(pr.base_h_over_dx),
                short(pr.dt),
                short(pr.base_cfl),
                format!("[{}, {}]", short(w.0), short(w.1)),
            ]
        })
        .collect();
    table(
        &[
            "problem",
            "N",
            "t_end",
            "c_max",
            "dx",
            "base h",
            "base h/dx",
            "base dt",
            "base C",
            "window",
        ],
        &rows,
    )
}
