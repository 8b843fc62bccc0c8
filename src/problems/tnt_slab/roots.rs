//! Roots of a continuous function in a bracket, to rounding: bisection for the reference's
//! one-off roots (the C-J point, the plateau), the Illinois method for the one it solves at
//! every sampled point of the Taylor wave.

/// Steps either method takes at most.
const MAX_STEPS: usize = 200;

/// The bracket's ends in order and `f` at them, or the end where `f` is zero.
fn bracket(f: &impl Fn(f64) -> f64, a: f64, b: f64) -> Result<Ends, f64> {
    let (lo, hi) = (a.min(b), a.max(b));
    let (f_lo, f_hi) = (f(lo), f(hi));
    match (f_lo == 0.0, f_hi == 0.0) {
        (true, _) => Err(lo),
        (_, true) => Err(hi),
        _ => Ok(((lo, hi), (f_lo, f_hi))),
    }
}

/// `((lo, hi), (f(lo), f(hi)))`.
type Ends = ((f64, f64), (f64, f64));

/// Root of `f` between `a` and `b` (`f(a)`, `f(b)` of opposite signs) by bisection to rounding.
pub(super) fn bisect(f: impl Fn(f64) -> f64, a: f64, b: f64) -> f64 {
    let ((mut lo, mut hi), (f_lo, _)) = match bracket(&f, a, b) {
        Ok(ends) => ends,
        Err(root) => return root,
    };
    let lo_positive = f_lo > 0.0;
    for _ in 0..MAX_STEPS {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        let fm = f(mid);
        if fm == 0.0 {
            return mid;
        }
        if (fm > 0.0) == lo_positive {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Floats a bracket may still hold when [`illinois`] stops.
const FINAL_ULPS: f64 = 4.0;

/// Steps without the bracket halving after which [`illinois`] bisects.
const STALLED_STEPS: usize = 4;

/// Root of `f` between `a` and `b` (`f(a)`, `f(b)` of opposite signs) to rounding, by false
/// position with the Illinois modification (Dowell & Jarratt 1971, BIT 11): the new point is
/// the secant's between the bracket's ends, and an end kept twice in a row has its value
/// halved, so both ends close in, superlinearly for a smooth `f` (about 10 evaluations where
/// [`bisect`] takes about 55). A secant point outside the bracket (or NaN) is replaced by
/// the midpoint, and so is every fourth step that has not halved the bracket since it last
/// halved (false position stalls where `f` bends sharply). It stops when `f` is zero, when
/// the bracket holds at most [`FINAL_ULPS`] floats, when a step cannot split it, or after
/// [`MAX_STEPS`] steps, and returns the bracket's midpoint.
pub(super) fn illinois(f: impl Fn(f64) -> f64, a: f64, b: f64) -> f64 {
    let ((mut lo, mut hi), (mut f_lo, mut f_hi)) = match bracket(&f, a, b) {
        Ok(ends) => ends,
        Err(root) => return root,
    };
    let lo_positive = f_lo > 0.0;
    // which end the last step kept (-1 the low, 1 the high, 0 none yet); the width when the
    // bracket last halved, and the steps since
    let (mut kept, mut anchor, mut stalled) = (0i8, hi - lo, 0);
    for _ in 0..MAX_STEPS {
        let width = hi - lo;
        if width <= FINAL_ULPS * f64::EPSILON * lo.abs().max(hi.abs()) {
            break;
        }
        if width <= 0.5 * anchor {
            (anchor, stalled) = (width, 0);
        }
        stalled += 1;
        let secant = hi - f_hi * (width / (f_hi - f_lo));
        let x = if secant > lo && secant < hi && stalled < STALLED_STEPS {
            secant
        } else {
            0.5 * (lo + hi)
        };
        if x <= lo || x >= hi {
            break;
        }
        let fx = f(x);
        if fx == 0.0 {
            return x;
        }
        if (fx > 0.0) == lo_positive {
            (lo, f_lo) = (x, fx);
            if kept == 1 {
                f_hi *= 0.5;
            }
            kept = 1;
        } else {
            (hi, f_hi) = (x, fx);
            if kept == -1 {
                f_lo *= 0.5;
            }
            kept = -1;
        }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::cell::Cell;

    /// The function and a counter of its evaluations.
    fn counted(f: impl Fn(f64) -> f64) -> (impl Fn(f64) -> f64, std::rc::Rc<Cell<usize>>) {
        let calls = std::rc::Rc::new(Cell::new(0));
        let c = calls.clone();
        (
            move |x| {
                c.set(c.get() + 1);
                f(x)
            },
            calls,
        )
    }

    /// Roots known in closed form, of smooth functions rising and falling, convex and
    /// concave, and of one with a kink: both methods land within a few floats of the root,
    /// the Illinois method in far fewer evaluations on the smooth ones and in at most four
    /// times bisection's on the kink.
    #[test]
    fn both_find_closed_form_roots_to_rounding() {
        // (name, f, bracket, root)
        type Case = (&'static str, Box<dyn Fn(f64) -> f64>, f64, f64, f64);
        let cases: [Case; 5] = [
            ("x^2 - 2", Box::new(|x| x * x - 2.0), 1.0, 2.0, 2f64.sqrt()),
            (
                "cos x - x",
                Box::new(|x: f64| x.cos() - x),
                0.0,
                1.0,
                0.739_085_133_215_160_6,
            ),
            (
                "exp(-x) - 0.3",
                Box::new(|x: f64| (-x).exp() - 0.3),
                0.0,
                3.0,
                -(0.3f64.ln()),
            ),
            (
                "ln x + 0.25",
                Box::new(|x: f64| x.ln() + 0.25),
                0.1,
                1.0,
                (-0.25f64).exp(),
            ),
            (
                "kink at 1/3",
                Box::new(|x: f64| {
                    if x < 1.0 / 3.0 {
                        3.0 * x - 1.0
                    } else {
                        1e-3 * (x - 1.0 / 3.0)
                    }
                }),
                0.0,
                1.0,
                1.0 / 3.0,
            ),
        ];
        for (name, f, a, b, root) in cases {
            let (g, calls) = counted(&f);
            let fast = illinois(&g, a, b);
            let fast_calls = calls.get();
            let (g, calls) = counted(&f);
            let slow = bisect(&g, a, b);
            let slow_calls = calls.get();
            let tol = 8.0 * f64::EPSILON * root.abs();
            assert!(
                (fast - root).abs() <= tol,
                "{name}: illinois {fast} against {root}"
            );
            assert!(
                (slow - root).abs() <= tol,
                "{name}: bisect {slow} against {root}"
            );
            assert!(
                fast_calls <= 4 * slow_calls,
                "{name}: {fast_calls} against {slow_calls}"
            );
            if !name.starts_with("kink") {
                assert!(fast_calls <= 14, "{name}: {fast_calls} evaluations");
                assert!(slow_calls >= 40, "{name}: {slow_calls} evaluations");
            }
        }
    }

    /// A root at an end, either order of the ends, and a root at zero (where the bracket's
    /// relative width never gets small: the steps that cannot split it stop it).
    #[test]
    fn ends_order_and_a_root_at_zero() {
        assert_eq!(illinois(|x| x - 1.0, 1.0, 2.0), 1.0);
        assert_eq!(illinois(|x| x - 2.0, 1.0, 2.0), 2.0);
        let r = illinois(|x| 2.0 - x * x, 2.0, 1.0);
        assert!((r - 2f64.sqrt()).abs() <= 8.0 * f64::EPSILON);
        let r = illinois(|x: f64| x.powi(3) + x, -1.0, 0.5);
        assert!(r.abs() < 1e-15, "{r}");
    }
}
