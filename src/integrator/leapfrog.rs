//! The leapfrog's element-wise updates (the book's predictor, kick and drift), in parallel
//! pieces for large states.
//!
//! Every update writes one element from the same element of its inputs, so a piece of
//! particles updated on another thread gives the same bits as the serial loop; a state below
//! [`parallel::PARALLEL_MIN_ITEMS`] is the single piece `0..n`, the serial loop itself.

use crate::methods::Rates;
use crate::parallel;
use crate::particles::Particles;
use std::ops::Range;

/// Four fields of the same particles, as the pieces hand them out.
type Four<'a> = (
    (&'a mut [f64], &'a mut [f64]),
    (&'a mut [f64], &'a mut [f64]),
);

/// `((v, e), (h, alpha))` and `(x, rho)` of `p`, cut to `n`.
fn fields(p: &mut Particles, n: usize) -> (Four<'_>, (&mut [f64], &mut [f64])) {
    let Particles {
        x,
        v,
        e,
        h,
        alpha,
        rho,
        ..
    } = p;
    (
        ((&mut v[..n], &mut e[..n]), (&mut h[..n], &mut alpha[..n])),
        (&mut x[..n], &mut rho[..n]),
    )
}

/// The rates `(dv, de, dh, dalpha, drho)` of the particles `range`.
fn rates_of<'a>(r: &'a Rates, range: &Range<usize>) -> [&'a [f64]; 5] {
    [&r.dv, &r.de, &r.dh, &r.dalpha, &r.drho].map(|f| &f[range.clone()])
}

/// `value[i] += step * rate[i]` for every element.
pub(super) fn advance(value: &mut [f64], rate: &[f64], step: f64) {
    parallel::for_each_piece(0..value.len(), value, &|range, value: &mut [f64]| {
        for (v, r) in value.iter_mut().zip(&rate[range]) {
            *v += step * r;
        }
    });
}

/// Predict the half-step fields by `half` with the rates `r` (density only with
/// `continuity`).
pub(super) fn predict(s: &mut Particles, r: &Rates, half: f64, continuity: bool) {
    let n = s.len();
    let (now, (_, rho)) = fields(s, n);
    parallel::for_each_piece(
        0..n,
        (now, rho),
        &|range, (now, rho): (Four, &mut [f64])| {
            let [dv, de, dh, dalpha, drho] = rates_of(r, &range);
            let ((v, e), (h, alpha)) = now;
            let n = v.len();
            let (e, h, alpha, rho) = (&mut e[..n], &mut h[..n], &mut alpha[..n], &mut rho[..n]);
            let (dv, de, dh, dalpha, drho) =
                (&dv[..n], &de[..n], &dh[..n], &dalpha[..n], &drho[..n]);
            for k in 0..n {
                v[k] += half * dv[k];
                e[k] += half * de[k];
                h[k] += half * dh[k];
                alpha[k] += half * dalpha[k];
                if continuity {
                    rho[k] += half * drho[k];
                }
            }
        },
    );
}

/// Copy the half-step fields of `s` into `keep`, then [`predict`] them.
pub(super) fn predict_keeping(
    s: &mut Particles,
    keep: &mut Particles,
    r: &Rates,
    half: f64,
    continuity: bool,
) {
    let n = s.len();
    let ((now, (_, rho)), (kept, (_, krho))) = (fields(s, n), fields(keep, n));
    parallel::for_each_piece(0..n, (now, kept, (rho, krho)), &|range,
                                                               (now, kept, rho): (
        Four,
        Four,
        (&mut [f64], &mut [f64]),
    )| {
        keep_and_predict(now, kept, rho, rates_of(r, &range), half, continuity)
    });
}

parallel::simd_fn! {
/// [`predict_keeping`] on one piece of particles (compiled for AVX2 too, the same
/// operations in the same order: the same bits on either path).
fn keep_and_predict(
    now: Four,
    kept: Four,
    rho_pair: (&mut [f64], &mut [f64]),
    rates: [&[f64]; 5],
    half: f64,
    continuity: bool,
) {
    let (((v, e), (h, alpha)), ((kv, ke), (kh, kalpha))) = (now, kept);
    let ((rho, krho), [dv, de, dh, dalpha, drho]) = (rho_pair, rates);
    let n = v.len();
    let (e, h, alpha, rho) = (&mut e[..n], &mut h[..n], &mut alpha[..n], &mut rho[..n]);
    let (kv, ke, kh) = (&mut kv[..n], &mut ke[..n], &mut kh[..n]);
    let (kalpha, krho) = (&mut kalpha[..n], &mut krho[..n]);
    let (dv, de, dh, dalpha, drho) = (&dv[..n], &de[..n], &dh[..n], &dalpha[..n], &drho[..n]);
    for k in 0..n {
        (kv[k], ke[k], kh[k], kalpha[k], krho[k]) = (v[k], e[k], h[k], alpha[k], rho[k]);
        v[k] += half * dv[k];
        e[k] += half * de[k];
        h[k] += half * dh[k];
        alpha[k] += half * dalpha[k];
    }
    if continuity {
        for k in 0..n {
            rho[k] += half * drho[k];
        }
    }
}
}

/// The kick from the kept half-step fields `base` by `kick`, then the drift of `x` by `dt`
/// with the new velocities (density only with `continuity`).
pub(super) fn kick_and_drift(
    s: &mut Particles,
    base: &Particles,
    r: &Rates,
    kick: f64,
    dt: f64,
    continuity: bool,
) {
    let n = s.len();
    parallel::for_each_piece(0..n, fields(s, n), &|range,
                                                   (now, x_rho): (
        Four,
        (&mut [f64], &mut [f64]),
    )| {
        let bases = [&base.v, &base.e, &base.h, &base.alpha, &base.rho];
        let bases = bases.map(|f| &f[range.clone()]);
        kick_and_drift_piece(
            now,
            x_rho,
            bases,
            rates_of(r, &range),
            (kick, dt),
            continuity,
        )
    });
}

parallel::simd_fn! {
/// [`kick_and_drift`] on one piece of particles (compiled for AVX2 too, the same bits).
fn kick_and_drift_piece(
    now: Four,
    x_rho: (&mut [f64], &mut [f64]),
    bases: [&[f64]; 5],
    rates: [&[f64]; 5],
    steps: (f64, f64),
    continuity: bool,
) {
    let (((v, e), (h, alpha)), (x, rho)) = (now, x_rho);
    let ([bv, be, bh, balpha, brho], [dv, de, dh, dalpha, drho]) = (bases, rates);
    let (kick, dt) = steps;
    let n = v.len();
    let (e, h, alpha, x, rho) = (
        &mut e[..n],
        &mut h[..n],
        &mut alpha[..n],
        &mut x[..n],
        &mut rho[..n],
    );
    let (bv, be, bh, balpha, brho) = (&bv[..n], &be[..n], &bh[..n], &balpha[..n], &brho[..n]);
    let (dv, de, dh, dalpha, drho) = (&dv[..n], &de[..n], &dh[..n], &dalpha[..n], &drho[..n]);
    for k in 0..n {
        v[k] = bv[k] + kick * dv[k];
        e[k] = be[k] + kick * de[k];
        h[k] = bh[k] + kick * dh[k];
        alpha[k] = balpha[k] + kick * dalpha[k];
        x[k] += dt * v[k];
    }
    if continuity {
        for k in 0..n {
            rho[k] = brho[k] + kick * drho[k];
        }
    }
}
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The field-by-field parallel updates equal the serial loops they replace, bit for bit,
    /// on a state large enough to be split.
    #[test]
    fn the_updates_are_the_serial_loops() {
        let n = 3 * parallel::PARALLEL_MIN_ITEMS + 5;
        let f = |a: f64, b: f64| (0..n).map(|k| a + b * ((k * 7919) % 1013) as f64).collect();
        let state = Particles {
            x: f(0.0, 1e-3),
            v: f(-0.3, 1.1e-3),
            m: f(1.0, 0.0),
            rho: f(1.0, 2e-3),
            e: f(2.5, 3e-3),
            p: f(1.0, 0.0),
            c: f(1.0, 0.0),
            h: f(0.01, 1e-6),
            alpha: f(0.1, 1e-4),
        };
        let rates = Rates {
            drho: f(-0.5, 1.3e-3),
            dv: f(0.7, -2.1e-3),
            de: f(-1.1, 0.9e-3),
            dh: f(1e-4, 1e-7),
            dalpha: f(0.2, -1e-4),
        };
        let (half, kick, dt) = (0.37e-3, 0.61e-3, 1.3e-3);
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap();
        for continuity in [true, false] {
            // the serial loops as they were
            let (mut s, mut keep) = (state.clone(), state.clone());
            for i in 0..n {
                (keep.v[i], keep.e[i], keep.h[i]) = (s.v[i], s.e[i], s.h[i]);
                (keep.alpha[i], keep.rho[i]) = (s.alpha[i], s.rho[i]);
                s.v[i] += half * rates.dv[i];
                s.e[i] += half * rates.de[i];
                s.h[i] += half * rates.dh[i];
                s.alpha[i] += half * rates.dalpha[i];
                if continuity {
                    s.rho[i] += half * rates.drho[i];
                }
            }
            let predicted = s.clone();
            for i in 0..n {
                s.v[i] = keep.v[i] + kick * rates.dv[i];
                s.e[i] = keep.e[i] + kick * rates.de[i];
                s.h[i] = keep.h[i] + kick * rates.dh[i];
                s.alpha[i] = keep.alpha[i] + kick * rates.dalpha[i];
                s.x[i] += dt * s.v[i];
                if continuity {
                    s.rho[i] = keep.rho[i] + kick * rates.drho[i];
                }
            }
            // the parallel ones
            let (mut t, mut kept) = (state.clone(), state.clone());
            pool.install(|| predict_keeping(&mut t, &mut kept, &rates, half, continuity));
            assert_eq!(
                bits(&t),
                bits(&predicted),
                "predicted, continuity {continuity}"
            );
            assert_eq!(bits(&kept), bits(&keep), "kept, continuity {continuity}");
            pool.install(|| kick_and_drift(&mut t, &kept, &rates, kick, dt, continuity));
            assert_eq!(bits(&t), bits(&s), "kicked, continuity {continuity}");
            // the first step's predictor alone
            let mut u = state.clone();
            pool.install(|| predict(&mut u, &rates, half, continuity));
            assert_eq!(
                bits(&u),
                bits(&predicted),
                "predict, continuity {continuity}"
            );
            // the first step's drift
            let mut drifted = state.x.clone();
            pool.install(|| advance(&mut drifted, &state.v, dt));
            for (i, x) in drifted.iter().enumerate() {
                let serial = state.x[i] + dt * state.v[i];
                assert_eq!(x.to_bits(), serial.to_bits(), "drift {i}");
            }
        }
    }

    fn bits(p: &Particles) -> Vec<Vec<u64>> {
        p.fields()
            .iter()
            .map(|f| f.iter().map(|v| v.to_bits()).collect())
            .collect()
    }
}
