//! The report's findings: what the metrics say, with the step sweep's caveat where a
//! variant is not stable over it.

use super::refinement::Order;
use super::steps::{Caveat, StepSweep};
use super::versus::{Setting, Side, Sweeps, Versus};
use crate::evaluation::verdict::Verdict;
use crate::report::sci;

/// What the findings quote of one variant, NaN where it was not measured.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Figures {
    /// L1(rho) at the paper's step and N.
    pub(super) l1_rho: f64,
    /// The TV excess of rho there.
    pub(super) tv_excess_rho: f64,
    /// The largest absolute momentum change there.
    pub(super) momentum_drift: f64,
    /// `|shock position error|` there.
    pub(super) shock_position_error_abs: f64,
    /// The observed order of L1(rho) over the refinement, with its interval.
    pub(super) order_rho: Order,
}

impl Figures {
    /// Nothing measured.
    pub(super) const NONE: Figures = Figures {
        l1_rho: f64::NAN,
        tv_excess_rho: f64::NAN,
        momentum_drift: f64::NAN,
        shock_position_error_abs: f64::NAN,
        order_rho: Order::NONE,
    };
}

/// The measured answer to "why does the paper's GSPM miss?": the figures of the variants it
/// quotes, their ratios, and whether the fixes hold over the step sweep.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Findings {
    pub(super) sph: Figures,
    pub(super) gspm: Figures,
    /// `gspm-fixed-interface`, when it reached the end at the paper's step.
    pub(super) fixed_interface: Option<Figures>,
    /// `gspm-muscl`, when it reached the end at the paper's step.
    pub(super) muscl: Option<Figures>,
    pub(super) interface_energy: Figures,
    /// `gspm-conservative-muscl+summation`, when it reached the end at the paper's step.
    pub(super) conservative_muscl: Option<Figures>,
    pub(super) conservative: Figures,
    /// The net end force over the run, `(p_L - p_R) t_end`.
    pub(super) walls_momentum: f64,
    /// GSPM's L1(rho) over SPH's.
    pub(super) gspm_over_sph: f64,
    /// The change of L1(rho) without the interface motion against the paper's form, in %.
    pub(super) fixed_interface_change_percent: f64,
    /// `gspm-muscl`'s L1(rho) over SPH's.
    pub(super) muscl_over_sph: f64,
    /// `gspm-conservative-muscl+summation`'s L1(rho) over SPH's.
    pub(super) conservative_muscl_over_sph: f64,
    /// Whether `gspm-muscl` holds over the step sweep.
    pub(super) muscl_caveat: Caveat,
    /// Whether `gspm-conservative-muscl+summation` holds over the step sweep.
    pub(super) conservative_muscl_caveat: Caveat,
    /// GSPM against SPH over N and over h: L1(rho) above, TV excess below.
    pub(super) gspm_vs_sph: [Versus; 2],
    /// `gspm-fixed-interface` against GSPM over N and over h: L1(rho) above (removing the
    /// interface motion does not lower the error).
    pub(super) fixed_interface_vs_gspm: [Versus; 2],
    /// `gspm-muscl` against SPH over N and over h: L1(rho) below.
    pub(super) muscl_vs_sph: [Versus; 2],
    /// `gspm-conservative-muscl+summation` against SPH over N and over h: L1(rho) below, TV
    /// excess above.
    pub(super) conservative_muscl_vs_sph: [Versus; 2],
}

impl Findings {
    /// The findings from each variant's figures (`None` when it did not reach the end at the
    /// paper's step), the walls' momentum, the step sweep and the sweeps of N and h.
    pub(super) fn new(
        figures: impl Fn(&str) -> (Option<Figures>, Order),
        walls_momentum: f64,
        steps: Option<&StepSweep>,
        sweeps: &Sweeps,
    ) -> Self {
        let versus = |v: &str, other: &str, sides: (Side, Side)| {
            [Setting::N, Setting::H].map(|s| sweeps.versus(v, other, s, sides))
        };
        // a variant's figures, NaN where not measured (its order is the refinement's)
        let all = |v: &str| {
            let (reached, order_rho) = figures(v);
            Figures {
                order_rho,
                ..reached.unwrap_or(Figures::NONE)
            }
        };
        let reached = |v: &str| figures(v).0.map(|_| all(v));
        let (sph, gspm) = (all("sph"), all("gspm"));
        let fixed = all("gspm-fixed-interface");
        let muscl = all("gspm-muscl");
        let conservative_muscl = all("gspm-conservative-muscl+summation");
        Findings {
            gspm_over_sph: gspm.l1_rho / sph.l1_rho,
            fixed_interface_change_percent: 100.0 * (fixed.l1_rho / gspm.l1_rho - 1.0),
            muscl_over_sph: muscl.l1_rho / sph.l1_rho,
            conservative_muscl_over_sph: conservative_muscl.l1_rho / sph.l1_rho,
            muscl_caveat: StepSweep::caveat(steps, "gspm-muscl"),
            conservative_muscl_caveat: StepSweep::caveat(
                steps,
                "gspm-conservative-muscl+summation",
            ),
            fixed_interface: reached("gspm-fixed-interface"),
            muscl: reached("gspm-muscl"),
            interface_energy: all("gspm-interface-energy"),
            conservative_muscl: reached("gspm-conservative-muscl+summation"),
            conservative: all("gspm-conservative+summation"),
            gspm_vs_sph: versus("gspm", "sph", (Side::Above, Side::Below)),
            fixed_interface_vs_gspm: versus(
                "gspm-fixed-interface",
                "gspm",
                (Side::Above, Side::Below),
            ),
            muscl_vs_sph: versus("gspm-muscl", "sph", (Side::Below, Side::Below)),
            conservative_muscl_vs_sph: versus(
                "gspm-conservative-muscl+summation",
                "sph",
                (Side::Below, Side::Above),
            ),
            sph,
            gspm,
            walls_momentum,
        }
    }
}

/// The findings as the report writes them; every comparison is at the paper's step and N
/// and is redone over the sweeps of N and h wherever both methods ran.
pub(super) fn findings(f: &Findings) -> String {
    let (sph, gspm) = (&f.sph, &f.gspm);
    let mut out = String::from(
        "## What the numbers say about the paper's GSPM\n\nAt the paper's step, N = 400 and h = 0.015 \
         unless a bullet names a sweep. Each comparison of two methods drawn there is redone over \
         the refinement's N and the h sensitivity's h at every setting where both reached the end; \
         a sweep that did not run both is not named.\n\n",
    );
    let paired: Vec<&Versus> = f.gspm_vs_sph.iter().filter(|v| v.paired()).collect();
    let diffusive = if paired.is_empty() {
        "at this one setting it has fewer oscillations because it is more diffusive, not more accurate"
    } else if paired.iter().all(|v| v.both_hold_everywhere()) {
        "at every setting of the sweeps that ran both it has fewer oscillations because it is more diffusive, not more accurate"
    } else {
        "it has fewer oscillations because it is more diffusive, not more accurate, only at the settings where both comparisons hold"
    };
    out.push_str(&format!(
        "- As written, GSPM's L1(rho) is {:.2} times SPH's ({} against {}), and its TV excess is {:.4} \
         against SPH's {:.4}.{} So {diffusive}.\n",
        f.gspm_over_sph,
        sci(gspm.l1_rho),
        sci(sph.l1_rho),
        gspm.tv_excess_rho,
        sph.tv_excess_rho,
        compared(&f.gspm_vs_sph, "SPH", true),
    ));
    if let Some(fixed) = &f.fixed_interface {
        out.push_str(&format!(
            "- The interface motion of eq. (18) (`v* dt`) is not the cause{}: without it L1(rho) is {} \
             ({:+.1} % against the paper's form).{}\n",
            if f.fixed_interface_vs_gspm.iter().all(Versus::l1_holds_where_paired) {
                ""
            } else {
                " at N = 400 and h = 0.015"
            },
            sci(fixed.l1_rho),
            f.fixed_interface_change_percent,
            compared(&f.fixed_interface_vs_gspm, "GSPM", false),
        ));
    }
    if let Some(muscl) = &f.muscl {
        out.push_str(&muscl_bullets(f, muscl));
    }
    if let Some(cm) = &f.conservative_muscl {
        out.push_str(&format!(
            "- Exchanging momentum and energy pairwise antisymmetrically through the same p*, v* (Parshikov & \
             Medin's form), taking the density by summation and reconstructing the states \
             (`gspm-conservative-muscl+summation`) gives, at the paper's step, L1(rho) = {} ({:.2} of SPH's), \
             shock position error {}, momentum drift {}, observed order of L1(rho) {}; its TV excess is {:.4} \
             (SPH {:.4}), so the reconstruction's limiter still lets some oscillation through.{} Without \
             the reconstruction (`gspm-conservative+summation`) its L1(rho) {} from a larger error ({}). {} \
             This form was chosen on this problem; its check on a second one, Toro's tests 1-5 refined, is in \
             reports/toro-refinement.md (its conclusions list where it converges and where it breaks down).\n\n",
            sci(cm.l1_rho),
            f.conservative_muscl_over_sph,
            sci(cm.shock_position_error_abs),
            sci(cm.momentum_drift),
            cm.order_rho.text(),
            cm.tv_excess_rho,
            sph.tv_excess_rho,
            compared(&f.conservative_muscl_vs_sph, "SPH", true),
            converges_text(f.conservative.order_rho),
            sci(f.conservative.l1_rho),
            stability_caveat(
                &f.conservative_muscl_caveat,
                "gspm-conservative-muscl+summation",
                "a fix of the paper's GSPM"
            ),
        ));
    }
    out
}

/// The comparisons with `other` over each sweep that ran both (L1(rho), and the TV excess
/// when `tv`), as sentences; the one setting named when no sweep ran both.
fn compared(sweeps: &[Versus; 2], other: &str, tv: bool) -> String {
    let parts: Vec<String> = sweeps
        .iter()
        .filter(|v| v.paired())
        .flat_map(|v| {
            let l1 = v.l1_text(other);
            let tv = if tv { v.tv_text(other) } else { None };
            l1.into_iter().chain(tv)
        })
        .collect();
    if parts.is_empty() {
        format!(
            " (Measured at N = 400 and h = 0.015 only: no sweep of N or h ran it beside {other}.)"
        )
    } else {
        format!(" Against {other}: {}.", parts.join("; "))
    }
}

/// The two bullets on `gspm-muscl`: the dissipation, and the non-conservation it exposes.
fn muscl_bullets(f: &Findings, muscl: &Figures) -> String {
    let mut out = format!(
        "- The acoustic solver's dissipation: eqs (15)-(16) act with full strength Z |dv| on every \
         pair within 2h, i.e. as a first-order Godunov flux on a stencil of 2h rather than dx, in \
         rarefactions as well as at the shock. With the interface states reconstructed linearly and \
         limited (`gspm-muscl`) L1(rho) falls to {} ({:.2} of SPH's) at the paper's step.{} {}\n",
        sci(muscl.l1_rho),
        f.muscl_over_sph,
        compared(&f.muscl_vs_sph, "SPH", false),
        stability_caveat(
            &f.muscl_caveat,
            "gspm-muscl",
            "the dissipation is the cause"
        ),
    );
    out.push_str(&format!(
        "- But the paper's form is not conservative: its momentum changes by {} (SPH: {}) on a problem \
         whose total momentum is conserved. The change is what walls would give: the free end \
         particles barely move, the form's pair forces do not cancel, and the ends act as if \
         pressed by p_L and p_R, so the momentum tends to (p_L - p_R) t = {} at t_end. And eq. \
         (23) uses p_i outside the sum, so the work of the \
         Riemann solver's dissipation never becomes heat. Less diffusion exposes this: the \
         reconstructed shock is {} ahead of the exact one and its L1(rho) {}. Putting p* inside eq. (23) (`gspm-interface-energy`) gives L1(rho) = {}.\n",
        sci(f.gspm.momentum_drift),
        sci(f.sph.momentum_drift),
        sci(f.walls_momentum),
        sci(muscl.shock_position_error_abs),
        converges_text(muscl.order_rho),
        sci(f.interface_energy.l1_rho),
    ));
    out
}

/// Whether an L1 error converges, by the one interval rule, with its order and interval.
fn converges_text(o: Order) -> String {
    match o.converges() {
        Verdict::Pass => format!("converges, at order {} (95 % interval)", o.text()),
        Verdict::NotEstablished => format!(
            "has the order {}, whose interval straddles 0: convergence is not established",
            o.text()
        ),
        Verdict::Fail => format!("does not converge: its order is {}", o.text()),
    }
}

/// The sentence on whether `claim` about `v` holds over the step sweep: `v` must survive
/// every step the plain form survives; otherwise the claim is labelled with the single step
/// it was measured at.
fn stability_caveat(caveat: &Caveat, v: &str, claim: &str) -> String {
    match caveat {
        Caveat::NotSwept => format!(
            "(Measured at the paper's step only; no step sweep ran `{v}`, so this does not show {claim}.)"
        ),
        Caveat::Holds { first, broke } => format!(
            "Over the step sweep `{v}` survives every setting `{first}` survives{}.",
            if broke.is_empty() {
                String::new()
            } else {
                format!(
                    " (it breaks down at {}, as `{first}` does)",
                    broke.join(", ")
                )
            }
        ),
        Caveat::BreaksWhereFirstSurvives { first, settings } => format!(
            "This holds at the paper's step only, so it does not show {claim}: over the step sweep `{v}` \
             breaks down at {}, each of which `{first}` survives.",
            settings.join(", ")
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A planted interval straddling 0: "converges" is not established, whatever the slope;
    /// wholly above 0 it converges, wholly below it does not.
    #[test]
    fn convergence_is_judged_by_the_whole_interval() {
        let o = |slope, lo, hi| Order { slope, lo, hi };
        let straddling = converges_text(o(0.3, -0.05, 0.65));
        assert!(straddling.contains("not established"), "{straddling}");
        assert!(converges_text(o(0.14, 0.07, 0.2)).starts_with("converges"));
        assert!(converges_text(o(-0.2, -0.3, -0.1)).starts_with("does not converge"));
        // no interval (two points): not established, never the slope alone
        assert_eq!(
            o(0.9, f64::NAN, f64::NAN).converges(),
            Verdict::NotEstablished
        );
    }

    /// SPH's and GSPM's L1(rho) and `gspm-muscl` reaching the end, nothing else measured.
    fn findings_at(gspm_l1: f64, steps: Option<&StepSweep>) -> Findings {
        let l1 = |v: &str| match v {
            "sph" => Some(0.0125),
            "gspm" => Some(gspm_l1),
            "gspm-muscl" => Some(0.01),
            _ => None,
        };
        Findings::new(
            |v| {
                let reached = l1(v).map(|l1_rho| Figures {
                    l1_rho,
                    ..Figures::NONE
                });
                (reached, Order::NONE)
            },
            0.164,
            steps,
            &Sweeps {
                refinements: vec![],
                h_sensitivity: None,
            },
        )
    }

    #[test]
    fn a_changed_figure_changes_the_sentence() {
        // 0.03 / 0.0125 = 2.40 by hand; 0.025 / 0.0125 = 2.00
        let before = findings(&findings_at(0.03, None));
        assert!(before.contains("2.40 times SPH's (3.000e-2"), "{before}");
        // no sweep ran GSPM beside SPH: the conclusion names its one setting
        assert!(
            before.contains("No sweep of N or h ran it beside SPH.")
                || before.contains("no sweep of N or h ran it beside SPH")
        );
        assert!(before.contains("So at this one setting it has fewer oscillations"));
        let after = findings(&findings_at(0.025, None));
        assert!(after.contains("2.00 times SPH's (2.500e-2"), "{after}");
        assert!(!after.contains("2.40"));
        assert!(after.contains("(`gspm-muscl`) L1(rho) falls to 1.000e-2 (0.80 of SPH's)"));
        assert!(
            !after.contains("gspm-fixed-interface"),
            "not measured: {after}"
        );
    }

    fn sweep(fix: Vec<bool>) -> StepSweep {
        StepSweep::new(
            vec!["base".into(), "C = 0.3".into(), "C = 1".into()],
            vec!["gspm".into(), "fix".into()],
            vec![vec![true, true, false], fix],
        )
    }

    #[test]
    fn a_fix_is_judged_over_the_step_sweep() {
        let broken = sweep(vec![true, false, false]);
        let caveat = StepSweep::caveat(Some(&broken), "fix");
        let text = stability_caveat(&caveat, "fix", "a fix");
        assert!(
            text.contains("does not show a fix") && text.contains("C = 0.3"),
            "{text}"
        );
        assert!(!text.contains("C = 1"), "gspm broke there too: {text}");
        let fixed = sweep(vec![true, true, true]);
        let text = stability_caveat(&StepSweep::caveat(Some(&fixed), "fix"), "fix", "a fix");
        assert!(
            text.contains("survives every setting `gspm` survives"),
            "{text}"
        );
        let none = StepSweep::caveat(None, "fix");
        assert_eq!(none, Caveat::NotSwept);
        assert!(stability_caveat(&none, "fix", "a fix").contains("paper's step only"));
        // the findings carry the sweep's verdict on gspm-muscl
        let f = findings_at(0.03, Some(&broken));
        assert_eq!(f.muscl_caveat, Caveat::NotSwept);
    }
}
