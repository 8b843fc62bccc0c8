//! One rate evaluation of a built-in method: the per-pair passes, the density form, the
//! scheme's rates and eq. (28).

use super::pairs::{BLOCK, Run, for_each_block, in_support, per_particle, runs, simd_fn};
use super::{
    DensityForm, Method, Rates, Scheme, Workspace, cspm, grad_h, gsph, gspm, pair_once, sph,
};
use crate::failure::SimulationFailure;
use crate::material::Material;
use crate::neighbors::Neighbours;
use crate::particles::Particles;

/// What a rate evaluation reads besides the state.
#[derive(Clone, Copy)]
pub struct RateInputs<'a> {
    /// Every interacting pair once (from [`crate::neighbors::NeighborSearch::band`]).
    pub neighbours: &'a Neighbours,
    /// Pressure and sound speed.
    pub material: &'a dyn Material,
    /// Time of the state.
    pub t: f64,
    /// The step, used by GSPM's moving interface (eq. 18).
    pub dt: f64,
}

/// Evaluate the rates of `state` into `rates`.
///
/// With summation density this first recomputes `state.rho` (and `p`, `c` through the
/// material).
///
/// **How the sums are formed.** Every pair quantity that is the same for both particles
/// (`W`, `dW/dx`, the interface state) is computed once per pair into the workspace; then each
/// particle sums its neighbours' terms in ascending rank (position order; for particles
/// indexed left to right that is the order of the [`crate::neighbors::PairList`], the order
/// in which a loop over the pairs scattering into both particles would add them). Each
/// particle's sum depends on no other's: particles are summed side by side in SIMD lanes and
/// large states are split across threads (see [`crate::parallel`]), with the same result at
/// any thread count and for either search. The paper's SPH with one smoothing length instead
/// evaluates each pair once and adds its terms to both particles in that same order (the
/// same bits, [`super::pair_once`]), without the per-slot arrays; GSPM computes its pairs'
/// values a tile of particles at a time into arrays that stay in cache (`tile.rs`; a pair at
/// a tile's edge is computed by both tiles, the same bits).
pub fn evaluate(
    options: &Method,
    state: &mut Particles,
    inputs: RateInputs<'_>,
    work: &mut Workspace,
    rates: &mut Rates,
) -> Result<(), SimulationFailure> {
    let band = inputs.neighbours;
    let n = state.len();
    assert_eq!(
        band.particles(),
        n,
        "the neighbours were found for another number of particles"
    );
    if let Some(order) = band.order() {
        return evaluate_permuted(options, state, inputs, order, work, rates);
    }
    rates.reset(n);
    work.particles(n);
    if let Some(h0) = pair_once::applies(options, state) {
        pair_once_sph(options, state, inputs, h0, work, rates);
        return Ok(());
    }
    let adaptive = options.active_adaptive_h();
    let gsph = options.scheme == Scheme::Gsph;
    let mut own = adaptive.map(|_| work.own_band.take().unwrap_or_default());
    let mut replaced = false;
    match (adaptive, own.as_deref_mut()) {
        (Some(adaptive), Some(own)) => replaced = adaptive.density(state, band, work, own)?,
        // GSPM computes its own pairs' kernel tile by tile (`tile.rs`)
        _ if options.scheme == Scheme::Gspm && !gspm::reads_band_kernel(options) => {}
        _ => {
            work.prepare(
                state,
                band,
                options.density != DensityForm::Continuity && !gsph,
            );
            match options.density {
                // GSPH sums with its own kernel width (eq. 52 in `gsph.rs`)
                DensityForm::Summation if gsph => gsph::summation_density(state, band, work),
                DensityForm::Summation => sph::summation_density(state, band, work),
                DensityForm::Normalised => cspm::normalised_summation_density(state, band, work),
                DensityForm::Continuity => {}
            }
        }
    }
    // a grad-h solve whose lengths outgrew the search found its own pairs
    let band = match &own {
        Some(own) if replaced => &own.band,
        _ => band,
    };
    if options.density != DensityForm::Continuity {
        inputs.material.update(inputs.t, state);
    }
    if options.scheme != Scheme::Sph {
        // the corrected schemes' V_j = m_j / rho_j (SPH's sums read m and rho)
        fill_volumes(state, work);
    }
    let switch = options.active_switch();
    if let Some(visc) = &options.viscosity {
        let c = visc.sound_speeds(state, inputs.material, &mut work.visc_c);
        visc.pair_pass(state, band, c, switch.is_some(), &mut work.visc_pi);
    }
    if let Some(cond) = options.active_conductivity() {
        cond.pair_pass(state, band, &mut work.cond_k);
    }
    let viscosity = options.viscosity.as_ref();
    match options.scheme {
        Scheme::Sph if adaptive.is_some() => {
            grad_h::rates(options, viscosity, state, band, work, rates)
        }
        Scheme::Sph => sph::rates(options, viscosity, state, band, work, rates),
        Scheme::Cspm => cspm::rates(viscosity, state, band, work, rates)?,
        Scheme::Gspm => gspm::rates(options, viscosity, state, band, inputs.dt, work, rates)?,
        Scheme::Gsph => gsph::rates(options, viscosity, state, band, inputs.dt, work, rates)?,
    }
    if let (Some(switch), Some(visc)) = (switch, viscosity) {
        switch.rates(visc.alpha, state, rates);
    }
    // eq. (28): the problem's choice, or adaptive-h GSPH's predictor of its next solve's first
    // guess (SPH's grad-h rates write their own dh/dt)
    let evolve_h = match adaptive {
        None => options.evolve_smoothing_length,
        Some(_) => options.scheme == Scheme::Gsph,
    };
    if evolve_h {
        if options.scheme == Scheme::Sph {
            // SPH's rates summed eq. (28)'s sum_j m_j (v_i - v_j) dW_ij/dx_i into drho, term
            // for term in the same order: scale it rather than sum it again
            smoothing_length_rate_from_divergence(state, rates);
        } else if options.scheme != Scheme::Gspm {
            // (GSPM's rates formed it in their tiles, [`smoothing_length_block`])
            smoothing_length_rate(state, band, work, rates);
        }
    }
    if options.density != DensityForm::Continuity {
        crate::parallel::fill(&mut rates.drho, 0.0);
    }
    if own.is_some() {
        work.own_band = own;
    }
    Ok(())
}

/// [`evaluate`] on the pair-once path ([`pair_once::applies`]): the same steps as the
/// gathers' path for the paper's SPH, the same bits.
fn pair_once_sph(
    options: &Method,
    state: &mut Particles,
    inputs: RateInputs<'_>,
    h0: f64,
    work: &mut Workspace,
    rates: &mut Rates,
) {
    let band = inputs.neighbours;
    pair_once::summation_density(state, band, h0);
    inputs.material.update(inputs.t, state);
    let (p, rho) = (&state.p[..], &state.rho[..]);
    {
        let stress_term = &mut work.aux;
        per_particle!(state.len(), (stress_term), |i| { p[i] / (rho[i] * rho[i]) });
    }
    let viscosity = options.viscosity.as_ref();
    let c = match viscosity {
        Some(visc) => visc.sound_speeds(state, inputs.material, &mut work.visc_c),
        None => &state.c[..],
    };
    pair_once::rates(viscosity, state, band, h0, c, &work.aux, rates);
}

/// [`evaluate`] for particles not indexed left to right: on a copy in rank order, with the
/// rates and the refreshed fields copied back.
fn evaluate_permuted(
    options: &Method,
    state: &mut Particles,
    inputs: RateInputs<'_>,
    order: &[u32],
    work: &mut Workspace,
    rates: &mut Rates,
) -> Result<(), SimulationFailure> {
    let mut sorted = work.sorted.take().unwrap_or_default();
    let (copy, sorted_rates) = &mut *sorted;
    for (to, from) in copy.fields_mut().into_iter().zip(state.fields()) {
        to.clear();
        to.extend(order.iter().map(|&k| from[k as usize]));
    }
    let band = inputs.neighbours.ranked();
    let result = evaluate(
        options,
        copy,
        RateInputs {
            neighbours: &band,
            ..inputs
        },
        work,
        sorted_rates,
    );
    rates.reset(state.len());
    for (r, &k) in order.iter().enumerate() {
        let k = k as usize;
        state.rho[k] = copy.rho[r];
        state.p[k] = copy.p[r];
        state.c[k] = copy.c[r];
        state.h[k] = copy.h[r];
        rates.drho[k] = sorted_rates.drho[r];
        rates.dv[k] = sorted_rates.dv[r];
        rates.de[k] = sorted_rates.de[r];
        rates.dh[k] = sorted_rates.dh[r];
        rates.dalpha[k] = sorted_rates.dalpha[r];
    }
    work.sorted = Some(sorted);
    result.map_err(|f| SimulationFailure {
        particle: order[f.particle] as usize,
        ..f
    })
}

/// `V_i = m_i / rho_i` of every particle.
fn fill_volumes(state: &Particles, work: &mut Workspace) {
    let (m, rho) = (state.m.as_slice(), state.rho.as_slice());
    let volume = &mut work.volume;
    per_particle!(state.len(), (volume), |i| { m[i] / rho[i] });
}

/// Eq. (28) from SPH's continuity sum `rates.drho = sum_j m_j (v_i - v_j) dW_ij/dx_i` (formed
/// by [`sph::rates`] as [`smoothing_length_rate`] forms it, so the same bits).
fn smoothing_length_rate_from_divergence(state: &Particles, rates: &mut Rates) {
    let (h, rho, drho) = (&state.h[..], &state.rho[..], &rates.drho[..]);
    let dh = &mut rates.dh;
    per_particle!(state.len(), (dh), |i| { drho[i] * (-h[i] / rho[i]) });
}

simd_fn! {
/// Eq. (28): `dh_i/dt = -(h_i / rho_i) sum_j m_j (v_i - v_j) dW_ij/dx_i`.
fn smoothing_length_rate(state: &Particles, band: &Neighbours, work: &Workspace, rates: &mut Rates) {
    let pairs = (work.dw.as_slice(), work.near.as_slice());
    for_each_block(state.len(), rates.dh.as_mut_slice(), &|start, end, out: &mut [f64]| {
        smoothing_length_block(runs(band, start, end), state, pairs, start..end, out);
    });
}
}

/// Eq. (28) for the block `ranks` from its `runs` into `out`, with `dw` and `near` the runs'
/// pair values: the band's ([`smoothing_length_rate`]) or a tile's (GSPM's rates, which form
/// it beside their own sums), the same bits either way.
#[inline(always)]
pub(super) fn smoothing_length_block(
    runs: impl Iterator<Item = Run>,
    state: &Particles,
    (dw, near): (&[f64], &[u8]),
    ranks: std::ops::Range<usize>,
    out: &mut [f64],
) {
    let (m, v, h, rho) = (&state.m[..], &state.v[..], &state.h[..], &state.rho[..]);
    let mut sum = [0.0; BLOCK];
    for run in runs {
        let nk = run.pair(near);
        let (vi, vj, mj, dwk) = (run.mine(v), run.theirs(v), run.theirs(m), run.pair(dw));
        let sign = run.sign();
        let acc = run.acc(&mut sum);
        for l in 0..run.len {
            let dw = sign * dwk[l];
            let dvw = (vi[l] - vj[l]) * dw;
            acc[l] += in_support(nk[l] != 0, mj[l] * dvw);
        }
    }
    for (l, (o, i)) in out.iter_mut().zip(ranks).enumerate() {
        *o = sum[l] * (-h[i] / rho[i]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eos::IdealGas;
    use crate::failure::FailureCause;
    use crate::kernel;
    use crate::material::GasMaterial;
    use crate::methods::{AdaptiveSmoothing, GspmForm, Reconstruction};
    use crate::neighbors::{NeighborSearch, SearchMethod};
    use proptest::prelude::*;

    /// A random ordered state: positions with random gaps, random fields.
    fn state(gaps: &[f64], v: &[f64], rho: &[f64], e: &[f64]) -> Particles {
        let n = gaps.len();
        let mut s = Particles::zeros(n);
        let mut x = 0.0;
        for i in 0..n {
            x += gaps[i];
            s.x[i] = x;
            s.v[i] = v[i];
            s.rho[i] = rho[i];
            s.e[i] = e[i];
            s.m[i] = rho[i] * gaps[i];
            s.h[i] = 0.03;
        }
        s
    }

    /// Rates of `options` for `s`; totals `(sum m dv, sum m (de + v dv), scale)`.
    fn totals(options: Method, s: Particles) -> (f64, f64, f64) {
        try_totals(options, s).expect("rates")
    }

    /// [`totals`], or the failure the rates stopped with.
    fn try_totals(options: Method, s: Particles) -> Result<(f64, f64, f64), SimulationFailure> {
        let (s, rates) = rates_of(options, s)?;
        let momentum: f64 = (0..s.len()).map(|i| s.m[i] * rates.dv[i]).sum();
        let energy: f64 = (0..s.len())
            .map(|i| s.m[i] * (rates.de[i] + s.v[i] * rates.dv[i]))
            .sum();
        let scale: f64 = (0..s.len())
            .map(|i| {
                s.m[i] * (rates.dv[i].abs() + rates.de[i].abs() + s.v[i].abs() * rates.dv[i].abs())
            })
            .sum();
        Ok((momentum, energy, scale))
    }

    /// The state (density and, with adaptive h, lengths refreshed) and the rates of `options`.
    fn rates_of(options: Method, s: Particles) -> Result<(Particles, Rates), SimulationFailure> {
        evaluated(options, s).map(|(s, rates, _, _)| (s, rates))
    }

    /// [`rates_of`] with the workspace and the pairs of the evaluation.
    fn evaluated(
        options: Method,
        mut s: Particles,
    ) -> Result<(Particles, Rates, Workspace, Neighbours), SimulationFailure> {
        use crate::methods::ParticleMethod;
        let material = GasMaterial(IdealGas::new(1.4).unwrap());
        material.update(0.0, &mut s);
        let mut neighbours = Neighbours::default();
        let rule = options.support_rule();
        NeighborSearch::new(SearchMethod::Sorted).band_with(&s.x, &s.h, rule, &mut neighbours);
        let mut work = Workspace::default();
        let mut rates = Rates::default();
        let inputs = RateInputs {
            neighbours: &neighbours,
            material: &material,
            t: 0.0,
            dt: 1e-3,
        };
        evaluate(&options, &mut s, inputs, &mut work, &mut rates)?;
        Ok((s, rates, work, neighbours))
    }

    fn fields(n: usize) -> impl Strategy<Value = (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>)> {
        (
            prop::collection::vec(0.005f64..0.015, n),
            prop::collection::vec(-1.0f64..1.0, n),
            prop::collection::vec(0.1f64..2.0, n),
            prop::collection::vec(0.5f64..3.0, n),
        )
    }

    proptest! {
        /// SPH's symmetric p/rho^2 form (with Monaghan's viscosity) conserves momentum and
        /// total energy in its rates to round-off, on any state.
        #[test]
        fn sph_rates_conserve_momentum_and_energy((gaps, v, rho, e) in fields(60)) {
            let (p, en, scale) = totals(Method::paper(Scheme::Sph), state(&gaps, &v, &rho, &e));
            prop_assert!(p.abs() <= 1e-13 * scale, "momentum rate {p:e} (scale {scale:e})");
            prop_assert!(en.abs() <= 1e-13 * scale, "energy rate {en:e} (scale {scale:e})");
        }

        /// So do SPH's modern options, alone and together: the conductivity's and the
        /// switched viscosity's pair terms are antisymmetric, and the grad-h force pairs
        /// `a_i dW(h_i)` with `a_j dW(h_j)` (Price 2012 eqs 32-33), on any state and with
        /// any `alpha_i`.
        #[test]
        fn modern_sph_rates_conserve_momentum_and_energy(
            (gaps, v, rho, e) in fields(60),
            alpha in prop::collection::vec(0.1f64..1.0, 60),
        ) {
            for name in ["sph+ac", "sph+switch", "sph+grad-h", "sph+switch+ac+grad-h", "sph+book-c+switch+ac+grad-h"] {
                let options: Method = name.parse().unwrap();
                let mut s = state(&gaps, &v, &rho, &e);
                s.alpha = alpha.clone();
                // lengths near the solution, so the grad-h solve starts close as in a run
                if options.adaptive_h.is_some() {
                    s.h = gaps.iter().map(|g| 1.2 * g).collect();
                }
                let (p, en, scale) = match try_totals(options, s) {
                    // on a rough layout the grad-h solve may not converge: a classified
                    // failure (never a panic or a number), with no rates to judge
                    Err(f) if options.adaptive_h.is_some()
                        && f.cause == crate::failure::FailureCause::SmoothingLength => continue,
                    other => other.map_err(|f| TestCaseError::fail(format!("{name}: {f:?}")))?,
                };
                prop_assert!(p.abs() <= 1e-13 * scale, "{name}: momentum rate {p:e} (scale {scale:e})");
                prop_assert!(en.abs() <= 1e-13 * scale, "{name}: energy rate {en:e} (scale {scale:e})");
            }
        }

        /// SPH's rates with Monaghan's viscosity and eq. (28) are the book's sums, written here
        /// pair by pair over every pair in the support from the formulas themselves (the
        /// viscosity as its own sum, `Pi` with its two divisions, only for approaching pairs):
        /// the engine's single sum, its one-division `Pi` and its `dh/dt` from the divergence
        /// agree to round-off on any state.
        #[test]
        fn sph_rates_are_the_books_pairwise_sums((gaps, v, rho, e) in fields(40)) {
            let mut options = Method::paper(Scheme::Sph);
            options.evolve_smoothing_length = true;
            let visc = options.viscosity.expect("the paper's SPH has a viscosity");
            let (s, rates) = rates_of(options, state(&gaps, &v, &rho, &e)).expect("rates");
            for i in 0..s.len() {
                let (mut dv, mut de, mut div, mut scale) = (0.0, 0.0, 0.0, 0.0);
                for j in (0..s.len()).filter(|&j| j != i) {
                    let dx = s.x[i] - s.x[j];
                    if dx.abs() >= s.h[i] + s.h[j] {
                        continue;
                    }
                    let hij = 0.5 * (s.h[i] + s.h[j]);
                    let dw = kernel::w_and_dw_dx(dx, hij).1;
                    let dvel = s.v[i] - s.v[j];
                    let stress = s.p[i] / (s.rho[i] * s.rho[i]) + s.p[j] / (s.rho[j] * s.rho[j]);
                    let pi = if dvel * dx < 0.0 {
                        let eta2 = visc.eta_factor * visc.eta_factor * hij * hij;
                        let mu = hij * dvel * dx / (dx * dx + eta2);
                        let c = 0.5 * (s.c[i] + s.c[j]);
                        (-visc.alpha * c * mu + visc.beta * mu * mu) / (0.5 * (s.rho[i] + s.rho[j]))
                    } else {
                        0.0
                    };
                    dv -= s.m[j] * (stress + pi) * dw;
                    de += 0.5 * s.m[j] * (stress + pi) * dvel * dw;
                    div += s.m[j] * dvel * dw;
                    scale += s.m[j] * (stress + pi.abs()) * dw.abs() * (1.0 + dvel.abs());
                }
                let dh = -(s.h[i] / s.rho[i]) * div;
                let tol = 1e-12 * scale.max(f64::MIN_POSITIVE);
                prop_assert!((rates.dv[i] - dv).abs() <= tol, "dv[{i}] {} against {dv}", rates.dv[i]);
                prop_assert!((rates.de[i] - de).abs() <= tol, "de[{i}] {} against {de}", rates.de[i]);
                let tol_h = 1e-12 * (s.h[i] / s.rho[i]) * scale.max(f64::MIN_POSITIVE);
                prop_assert!((rates.dh[i] - dh).abs() <= tol_h, "dh[{i}] {} against {dh}", rates.dh[i]);
            }
        }

        /// So does the conservative GSPM variant.
        #[test]
        fn conservative_gspm_rates_conserve_momentum_and_energy((gaps, v, rho, e) in fields(60)) {
            let mut options = Method::paper(Scheme::Gspm);
            options.gspm_form = GspmForm::Conservative;
            for reconstruction in [Reconstruction::Constant, Reconstruction::Linear] {
                options.reconstruction = reconstruction;
                let (p, en, scale) = totals(options, state(&gaps, &v, &rho, &e));
                prop_assert!(p.abs() <= 1e-13 * scale, "momentum rate {p:e} (scale {scale:e})");
                prop_assert!(en.abs() <= 1e-13 * scale, "energy rate {en:e} (scale {scale:e})");
            }
        }
    }

    /// A uniform chain with `n` particles spaced `dx` at rest, density `rho`, energy `e`.
    fn chain(n: usize, dx: f64, rho: f64, e: f64) -> Particles {
        state(&vec![dx; n], &vec![0.0; n], &vec![rho; n], &vec![e; n])
    }

    /// The conductivity vanishes where the pressure is continuous (a contact: its signal
    /// velocity `sqrt(|p_i - p_j| / rho_bar)` is zero however different the energies) and
    /// carries heat from the hot side to the cold one across a pressure jump. (Continuity
    /// density, so the states keep the densities given.)
    #[test]
    fn conductivity_acts_only_across_a_pressure_jump() {
        let (n, dx) = (40, 0.01);
        let extra = |s: &Particles| {
            let plain = rates_of("sph+continuity".parse().unwrap(), s.clone())
                .unwrap()
                .1;
            let ac = rates_of("sph+ac+continuity".parse().unwrap(), s.clone())
                .unwrap()
                .1;
            (0..n).map(|i| ac.de[i] - plain.de[i]).collect::<Vec<_>>()
        };
        // a pressure jump: hot left, cold right, one density
        let mut jump = chain(n, dx, 1.0, 2.5);
        jump.e[n / 2..].iter_mut().for_each(|e| *e = 1.0);
        let across = extra(&jump);
        let (left, right) = (across[n / 2 - 1], across[n / 2]);
        assert!(
            left < 0.0 && right > 0.0,
            "heat flows left to right: {left:e}, {right:e}"
        );
        // a contact: p = 0.4 rho e = 1 on both sides (to the last bits of 0.4 rho e)
        let mut contact = chain(n, dx, 1.0, 2.5);
        contact.rho[n / 2..].iter_mut().for_each(|r| *r = 0.25);
        contact.e[n / 2..].iter_mut().for_each(|e| *e = 10.0);
        let at_contact = extra(&contact);
        let largest = at_contact.iter().fold(0.0f64, |a, d| a.max(d.abs()));
        assert!(
            largest <= 1e-6 * left.abs(),
            "{largest:e} against {left:e} across the jump"
        );
    }

    /// At rest and uniform, a switched particle's alpha decays at
    /// `-(alpha - alpha_min) sigma c / h` (Morris & Monaghan 1997), by hand.
    #[test]
    fn switched_alpha_decays_at_rest() {
        let mut s = chain(30, 0.01, 1.0, 2.5);
        s.alpha = vec![0.7; 30];
        let (s, rates) = rates_of("sph+switch".parse().unwrap(), s).unwrap();
        let c = (1.4f64 * 0.4 * 2.5).sqrt();
        for i in 0..30 {
            assert!((s.c[i] - c).abs() < 1e-12);
            let expected = -(0.7 - 0.1) * 0.1 * c / 0.03;
            assert!(
                (rates.dalpha[i] - expected).abs() < 1e-12 * expected.abs(),
                "{i}"
            );
        }
    }

    /// The grad-h solve on a uniform chain: far from its ends every particle's `h` solves
    /// `h / dx = eta / L(h / dx)`, with `L` the lattice sum of the kernel
    /// ([`crate::kernel::lattice_sum`], summed independently), found here by bisection.
    #[test]
    fn adaptive_h_solves_rho_h_equals_eta_m_on_a_uniform_chain() {
        use crate::methods::ParticleMethod;
        let (n, dx) = (200, 0.01);
        // the default (a whole h/dx, where the lattice sum is exactly one) and Price's 1.2
        for eta in [1.0, 1.2] {
            let mut options: Method = "sph+grad-h".parse().unwrap();
            options.adaptive_h.as_mut().unwrap().eta = eta;
            let mut s = chain(n, dx, 1.0, 2.5);
            options.initialise(&mut s);
            let (mut lo, mut hi) = (0.9, 1.5);
            for _ in 0..80 {
                let mid = 0.5 * (lo + hi);
                let f = mid - eta / crate::kernel::lattice_sum(mid);
                if f > 0.0 { hi = mid } else { lo = mid }
            }
            let expected = 0.5 * (lo + hi) * dx;
            let h = s.h[n / 2];
            assert!(
                (h - expected).abs() < 1e-7 * expected,
                "eta {eta}: h = {h}, expected {expected}"
            );
            // and the density agrees with rho h = eta m
            assert!((s.rho[n / 2] * h - eta * s.m[n / 2]).abs() < 1e-7 * s.m[n / 2]);
            // the free ends, with half a support of neighbours, take longer lengths
            assert!(
                s.h[0] > 1.2 * h,
                "eta {eta}: end {} against interior {h}",
                s.h[0]
            );
        }
        // the default is a whole h/dx: h = dx exactly up to the solve's tolerance
        assert_eq!(AdaptiveSmoothing::default().eta, 1.0);
    }

    /// Each grad-h density iteration after the first visits every pair again and is counted
    /// (the integrator adds the count to its pair interactions): none from solved lengths,
    /// whole multiples of the pairs from lengths 5 % too long.
    #[test]
    fn grad_h_counts_its_extra_density_iterations() {
        use crate::methods::ParticleMethod;
        let options: Method = "sph+grad-h".parse().unwrap();
        let mut solved = chain(200, 0.01, 1.0, 2.5);
        options.initialise(&mut solved);
        let extra = |s: Particles| {
            let (_, _, mut work, band) = evaluated(options, s).unwrap();
            (
                work.take_extra_pair_visits(),
                band.pair_count(),
                work.take_extra_pair_visits(),
            )
        };
        let (none, _, _) = extra(solved.clone());
        assert_eq!(none, 0);
        let mut long = solved;
        long.h.iter_mut().for_each(|h| *h *= 1.05);
        let (visits, pairs, after) = extra(long);
        assert!(
            visits >= pairs && visits % pairs == 0,
            "{visits} visits, {pairs} pairs"
        );
        assert_eq!(after, 0, "taking the count resets it");
    }

    /// Lengths that must grow past the search's margin within one evaluation (from 0.6 of
    /// the solution, which asks for 1.67 times more against a margin of 1.1): the pairs are
    /// found again at the grown lengths and the solve ends where it ends from the solution
    /// itself, every particle's `h` and `rho` to the solve's tolerance. Were the growth
    /// missed, the sums would lack the pairs beyond the first search and end elsewhere.
    #[test]
    fn lengths_grown_past_the_search_are_searched_again() {
        use crate::methods::ParticleMethod;
        let options: Method = "sph+grad-h".parse().unwrap();
        let mut solved = chain(200, 0.01, 1.0, 2.5);
        options.initialise(&mut solved);
        let margin = options.adaptive_h.unwrap().search_margin;
        assert!(1.0 / 0.6 > margin);
        let mut short = solved.clone();
        short.h.iter_mut().for_each(|h| *h *= 0.6);
        let (from_short, _, _, _) = evaluated(options, short).unwrap();
        let (from_solved, _, _, _) = evaluated(options, solved).unwrap();
        for i in 0..200 {
            let (a, b) = (from_short.h[i], from_solved.h[i]);
            assert!((a - b).abs() < 1e-7 * b, "h[{i}]: {a} against {b}");
            let (a, b) = (from_short.rho[i], from_solved.rho[i]);
            assert!((a - b).abs() < 1e-7 * b, "rho[{i}]: {a} against {b}");
        }
    }

    /// An iteration that cannot converge in its iterations is a classified failure, not a
    /// state: one Newton step from a length three times too long.
    #[test]
    fn a_non_converged_smoothing_length_is_a_classified_failure() {
        let mut options: Method = "sph+grad-h".parse().unwrap();
        options.adaptive_h.as_mut().unwrap().max_iterations = 1;
        let s = chain(50, 0.01, 1.0, 2.5);
        let err = rates_of(options, s).unwrap_err();
        assert_eq!(err.cause, FailureCause::SmoothingLength);
        // with its iterations it converges from the same start
        let options: Method = "sph+grad-h".parse().unwrap();
        assert!(rates_of(options, chain(50, 0.01, 1.0, 2.5)).is_ok());
    }

    proptest! {
        /// Inutsuka's GSPH exchanges momentum and energy through each pair's `p*`, `v*` with
        /// `G_ji = -G_ij`: every variant (solver, reconstruction, `V_ij^2`) conserves both in
        /// its rates to round-off, on any state.
        #[test]
        fn gsph_rates_conserve_momentum_and_energy((gaps, v, rho, e) in fields(60)) {
            for name in ["gsph", "gsph-hllc", "gsph-muscl", "gsph-muscl-linear-volume", "gsph-muscl-hllc-linear-volume+av"] {
                let options: Method = name.parse().unwrap();
                let (p, en, scale) = totals(options, state(&gaps, &v, &rho, &e));
                prop_assert!(p.abs() <= 1e-13 * scale, "{name}: momentum rate {p:e} (scale {scale:e})");
                prop_assert!(en.abs() <= 1e-13 * scale, "{name}: energy rate {en:e} (scale {scale:e})");
                prop_assert!(scale > 0.0);
            }
        }

        /// So does Inutsuka's adaptive-h form: `G_ij` at each particle's own solved `h` is still
        /// antisymmetric (no grad-h factor enters), on any layout of equal masses (as every
        /// scene's; with masses that differ 60-fold a free end's `rho h = eta m` can have no
        /// solution within its neighbours, a classified failure that
        /// `a_non_converged_smoothing_length_is_a_classified_failure` covers).
        #[test]
        fn adaptive_h_gsph_rates_conserve_momentum_and_energy((gaps, v, rho, e) in fields(60)) {
            for name in ["gsph-hllc+adaptive-h", "gsph-muscl-hllc-linear-volume+adaptive-h", "gsph-muscl+adaptive-h"] {
                let options: Method = name.parse().unwrap();
                let mut s = state(&gaps, &v, &rho, &e);
                // lengths near the solution (eta = 1: h = dx), so the solve starts close as in a run
                s.h = gaps.clone();
                s.m = vec![0.01; gaps.len()];
                let (p, en, scale) = totals(options, s);
                prop_assert!(p.abs() <= 1e-13 * scale, "{name}: momentum rate {p:e} (scale {scale:e})");
                prop_assert!(en.abs() <= 1e-13 * scale, "{name}: energy rate {en:e} (scale {scale:e})");
                prop_assert!(scale > 0.0);
            }
        }
    }

    /// Inutsuka's adaptive h against a check by hand: on an even chain of uniform density the
    /// cubic spline's lattice sum at `h = dx` is `2/3 + 2 x 1/6 = 1`, so `rho h = eta m` with
    /// the default `eta = 1` is solved by `h = eta dx` exactly (away from the free ends), and the
    /// rates there are fixed-h GSPH's at `h = dx` (velocity and energy vary, so they are not
    /// zero).
    #[test]
    fn adaptive_h_gsph_is_fixed_h_gsph_at_eta_dx_on_an_even_chain() {
        use crate::methods::ParticleMethod;
        let (n, dx) = (80, 0.01);
        let eta = AdaptiveSmoothing::default().eta;
        let v: Vec<f64> = (0..n).map(|i| 0.3 * (i as f64 * 0.4).sin()).collect();
        let e: Vec<f64> = (0..n).map(|i| 2.0 + (i as f64 * 0.25).cos()).collect();
        let mut even = state(&vec![dx; n], &v, &vec![1.0; n], &e);
        even.h = vec![dx; n];
        for name in ["gsph-hllc", "gsph-muscl-hllc-linear-volume"] {
            let fixed: Method = name.parse().unwrap();
            let adaptive: Method = format!("{name}+adaptive-h").parse().unwrap();
            let mut solved = even.clone();
            adaptive.initialise(&mut solved);
            let (solved, rates) = rates_of(adaptive, solved).unwrap();
            let (_, expected) = rates_of(fixed, even.clone()).unwrap();
            let interior = 8..n - 8;
            for (got, want) in [(&rates.dv, &expected.dv), (&rates.de, &expected.de)] {
                let largest = interior.clone().fold(0.0f64, |a, i| a.max(want[i].abs()));
                assert!(largest > 1e-2, "{name}: the rates compared are not zero");
                for i in interior.clone() {
                    assert!(
                        (solved.h[i] - eta * dx).abs() <= 1e-12 * dx,
                        "{name}: h[{i}] = {}",
                        solved.h[i]
                    );
                    let (got, want) = (got[i], want[i]);
                    assert!(
                        (got - want).abs() <= 1e-10 * largest,
                        "{name}: {got} against {want} at {i}"
                    );
                }
            }
            // the free ends, with half a kernel of neighbours, take longer lengths
            assert!(solved.h[0] > 1.2 * dx, "{name}: end h {}", solved.h[0]);
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(24))]
        /// GSPM's eq. (28), summed in its tiles, is the band-wide `smoothing_length_rate`
        /// bit for bit, and a plain loop over all pairs (`dW` at the pairs' mean length
        /// within `h_i + h_j`) to round-off, on states with lengths that differ.
        #[test]
        fn gspm_forms_eq_28_in_its_tiles_as_the_band_does(
            (gaps, v, rho, e) in fields(700),
            lengths in prop::collection::vec(0.01f64..0.03, 700),
        ) {
            let mut s = state(&gaps, &v, &rho, &e);
            s.h.copy_from_slice(&lengths);
            for form in [GspmForm::Paper, GspmForm::Conservative] {
                let options = Method {
                    gspm_form: form,
                    evolve_smoothing_length: true,
                    ..Method::paper(Scheme::Gspm)
                };
                prop_assert!(!gspm::reads_band_kernel(&options));
                let (s, rates, mut work, band) = evaluated(options, s.clone()).expect("rates");
                let mut banded = Rates::default();
                banded.reset(s.len());
                work.prepare(&s, &band, false);
                smoothing_length_rate(&s, &band, &work, &mut banded);
                prop_assert!(rates.dh.iter().zip(&banded.dh).all(|(a, b)| a.to_bits() == b.to_bits()));
                for i in 0..s.len() {
                    let terms: Vec<f64> = (0..s.len())
                        .filter(|&j| j != i && (s.x[i] - s.x[j]).abs() < s.h[i] + s.h[j])
                        .map(|j| {
                            let dw = kernel::dw_dx(s.x[i] - s.x[j], 0.5 * (s.h[i] + s.h[j]));
                            s.m[j] * (s.v[i] - s.v[j]) * dw
                        })
                        .collect();
                    let factor = s.h[i] / s.rho[i];
                    let expected = -factor * terms.iter().sum::<f64>();
                    // round-off of a sum: a few ulps of the sum of its terms' sizes
                    let scale = factor * terms.iter().map(|t| t.abs()).sum::<f64>();
                    prop_assert!(
                        (rates.dh[i] - expected).abs() <= 1e-13 * scale,
                        "particle {}: {} against {}", i, rates.dh[i], expected
                    );
                }
            }
        }
    }

    /// The paper's GSPM is not pairwise antisymmetric: on a generic state its rates change the
    /// total momentum. (This documents the property the shock-tube report measures.)
    #[test]
    fn paper_gspm_does_not_conserve_momentum() {
        let n = 60;
        let gaps: Vec<f64> = (0..n)
            .map(|i| 0.01 + 0.004 * ((i * 7 % 5) as f64 - 2.0) / 2.0)
            .collect();
        let v: Vec<f64> = (0..n).map(|i| (i as f64 * 0.3).sin()).collect();
        let rho: Vec<f64> = (0..n).map(|i| 1.0 + 0.5 * (i as f64 * 0.2).cos()).collect();
        let e = vec![2.0; n];
        let (p, _, scale) = totals(Method::paper(Scheme::Gspm), state(&gaps, &v, &rho, &e));
        assert!(
            p.abs() > 1e-6 * scale,
            "momentum rate {p:e} unexpectedly conserved"
        );
    }

    #[test]
    fn mass_is_exactly_conserved_by_construction() {
        use crate::integrator::{Simulation, TimeStep};
        use crate::problems::riemann_tube::RiemannScene;
        let scene = RiemannScene::paper(1);
        let material = GasMaterial(scene.gas());
        let initial = scene.particles();
        let m0 = initial.total_mass();
        for scheme in [Scheme::Sph, Scheme::Gspm] {
            let mut sim = Simulation::new(
                initial.clone(),
                &material,
                Method::paper(scheme),
                TimeStep::Fixed(scene.dt),
                SearchMethod::Sorted,
            );
            sim.run_until(0.1).unwrap();
            assert_eq!(
                sim.state().total_mass(),
                m0,
                "{scheme}: particle masses never change"
            );
        }
    }
}
