//! The report's findings: what the metrics say, with the step sweep's caveat where a
//! variant is not stable over it.

use super::steps::StepSweep;
use crate::report::sci;
use std::collections::BTreeMap;

/// The measured answer to "why does the paper's GSPM miss?", from this run's own numbers;
/// every comparison is at the paper's step unless the step sweep is named.
pub(super) fn findings(m: &BTreeMap<String, f64>, steps: Option<&StepSweep>) -> String {
    let get = |k: &str| m.get(k).copied().unwrap_or(f64::NAN);
    let ratio = |a: &str, b: &str| get(a) / get(b);
    let mut out = String::from(
        "## What the numbers say about the paper's GSPM\n\nAt the paper's step and N unless a bullet names \
         the step sweep.\n\n",
    );
    out.push_str(&format!(
        "- As written, GSPM's L1(rho) is {:.2} times SPH's ({} against {}), and its TV excess is {:.4} \
         against SPH's {:.4}: it has fewer oscillations because it is more diffusive, not more accurate.\n",
        ratio("gspm.l1.rho", "sph.l1.rho"),
        sci(get("gspm.l1.rho")),
        sci(get("sph.l1.rho")),
        get("gspm.tv_excess_rho"),
        get("sph.tv_excess_rho"),
    ));
    if m.contains_key("gspm-fixed-interface.l1.rho") {
        out.push_str(&format!(
            "- The interface motion of eq. (18) (`v* dt`) is not the cause: without it L1(rho) is {} \
             ({:+.1} % against the paper's form).\n",
            sci(get("gspm-fixed-interface.l1.rho")),
            100.0 * (ratio("gspm-fixed-interface.l1.rho", "gspm.l1.rho") - 1.0),
        ));
    }
    if m.contains_key("gspm-muscl.l1.rho") {
        out.push_str(&format!(
            "- The acoustic solver's dissipation: eqs (15)-(16) act with full strength Z |dv| on every \
             pair within 2h, i.e. as a first-order Godunov flux on a stencil of 2h rather than dx, in \
             rarefactions as well as at the shock. With the interface states reconstructed linearly and \
             limited (`gspm-muscl`) L1(rho) falls to {} ({:.2} of SPH's) at the paper's step. {}\n",
            sci(get("gspm-muscl.l1.rho")),
            ratio("gspm-muscl.l1.rho", "sph.l1.rho"),
            stability_caveat(steps, "gspm-muscl", "the dissipation is the cause"),
        ));
        out.push_str(&format!(
            "- But the paper's form is not conservative: its momentum changes by {} (SPH: {}) on a problem \
             whose total momentum is conserved. The change is what walls would give: the free end \
             particles barely move, the form's pair forces do not cancel, and the ends act as if \
             pressed by p_L and p_R, so the momentum tends to (p_L - p_R) t = {} at t_end. And eq. \
             (23) uses p_i outside the sum, so the work of the \
             Riemann solver's dissipation never becomes heat. Less diffusion exposes this: the \
             reconstructed shock is {} ahead of the exact one and its error converges at order {:.2} \
             only. Putting p* inside eq. (23) (`gspm-interface-energy`) gives L1(rho) = {}.\n",
            sci(get("gspm.momentum_drift")),
            sci(get("sph.momentum_drift")),
            sci(get("walls.momentum")),
            sci(get("gspm-muscl.shock_position_error_abs")),
            get("gspm-muscl.order.rho"),
            sci(get("gspm-interface-energy.l1.rho")),
        ));
    }
    if m.contains_key("gspm-conservative-muscl+summation.l1.rho") {
        out.push_str(&format!(
            "- Exchanging momentum and energy pairwise antisymmetrically through the same p*, v* (Parshikov & \
             Medin's form), taking the density by summation and reconstructing the states \
             (`gspm-conservative-muscl+summation`) gives, at the paper's step, L1(rho) = {} ({:.2} of SPH's), \
             shock position error {}, momentum drift {}, observed order {:.2}; its TV excess is {:.4} \
             (SPH {:.4}), so the reconstruction's limiter still lets some oscillation through. Without \
             the reconstruction (`gspm-conservative+summation`) it converges at order {:.2} from a \
             larger error ({}). {}\n\n",
            sci(get("gspm-conservative-muscl+summation.l1.rho")),
            ratio("gspm-conservative-muscl+summation.l1.rho", "sph.l1.rho"),
            sci(get("gspm-conservative-muscl+summation.shock_position_error_abs")),
            sci(get("gspm-conservative-muscl+summation.momentum_drift")),
            get("gspm-conservative-muscl+summation.order.rho"),
            get("gspm-conservative-muscl+summation.tv_excess_rho"),
            get("sph.tv_excess_rho"),
            get("gspm-conservative+summation.order.rho"),
            sci(get("gspm-conservative+summation.l1.rho")),
            stability_caveat(
                steps,
                "gspm-conservative-muscl+summation",
                "a fix of the paper's GSPM"
            ),
        ));
    }
    out
}

/// Whether `claim` about `v` holds over the step sweep: `v` must survive every step the plain
/// form survives; otherwise the claim is labelled with the single step it was measured at.
fn stability_caveat(steps: Option<&StepSweep>, v: &str, claim: &str) -> String {
    let Some((broke, where_first_ran)) = steps.and_then(|s| s.broke(v)) else {
        return format!(
            "(Measured at the paper's step only; no step sweep ran `{v}`, so this does not show {claim}.)"
        );
    };
    let first = &steps.expect("checked").names[0];
    if where_first_ran.is_empty() {
        format!(
            "Over the step sweep `{v}` survives every setting `{first}` survives{}.",
            if broke.is_empty() {
                String::new()
            } else {
                format!(
                    " (it breaks down at {}, as `{first}` does)",
                    broke.join(", ")
                )
            }
        )
    } else {
        format!(
            "This holds at the paper's step only, so it does not show {claim}: over the step sweep `{v}` \
             breaks down at {}, each of which `{first}` survives.",
            where_first_ran.join(", ")
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn metrics(gspm_l1: f64) -> BTreeMap<String, f64> {
        BTreeMap::from([
            ("sph.l1.rho".to_string(), 0.0125),
            ("gspm.l1.rho".to_string(), gspm_l1),
            ("gspm-muscl.l1.rho".to_string(), 0.01),
        ])
    }

    #[test]
    fn a_changed_metric_changes_the_sentence() {
        // 0.03 / 0.0125 = 2.40 by hand; 0.025 / 0.0125 = 2.00
        let before = findings(&metrics(0.03), None);
        assert!(before.contains("2.40 times SPH's (3.000e-2"), "{before}");
        let after = findings(&metrics(0.025), None);
        assert!(after.contains("2.00 times SPH's (2.500e-2"), "{after}");
        assert!(!after.contains("2.40"));
    }

    #[test]
    fn a_fix_is_judged_over_the_step_sweep() {
        let sweep = StepSweep {
            labels: vec!["base".into(), "C = 0.3".into(), "C = 1".into()],
            names: vec!["gspm".into(), "fix".into()],
            survived: vec![vec![true, true, false], vec![true, false, false]],
        };
        let text = stability_caveat(Some(&sweep), "fix", "a fix");
        assert!(
            text.contains("does not show a fix") && text.contains("C = 0.3"),
            "{text}"
        );
        assert!(!text.contains("C = 1"), "gspm broke there too: {text}");
        let fixed = StepSweep {
            survived: vec![vec![true, true, false], vec![true, true, true]],
            ..sweep
        };
        let text = stability_caveat(Some(&fixed), "fix", "a fix");
        assert!(
            text.contains("survives every setting `gspm` survives"),
            "{text}"
        );
        assert!(stability_caveat(None, "fix", "a fix").contains("paper's step only"));
    }
}
