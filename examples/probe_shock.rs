use gspm::integrator::TimeStep;
use gspm::integrator::run::{RunSpec, run};
use gspm::material::GasMaterial;
use gspm::methods::{ArtificialViscosity, GspmForm, Method, Scheme};
use gspm::neighbors::SearchMethod;
use gspm::problems::riemann_tube::RiemannScene;
use gspm::problems::riemann_tube::measure::measure;

fn main() {
    let k: usize = std::env::args()
        .nth(1)
        .map(|s| s.parse().unwrap())
        .unwrap_or(1);
    let scene = RiemannScene::paper(k);
    let gas = scene.gas();
    let mat = GasMaterial(gas);
    let sol = scene.exact().unwrap();
    let window = scene.window(scene.t_end);
    let mut variants = vec![];
    for s in Scheme::all() {
        variants.push((s.name().to_string(), Method::paper(s)));
    }
    let mut c = Method::paper(Scheme::Gspm);
    c.gspm_form = GspmForm::Conservative;
    variants.push(("gspm-cons".into(), c));
    let mut c = Method::paper(Scheme::Cspm);
    c.viscosity = Some(ArtificialViscosity::default());
    variants.push(("cspm+av".into(), c));
    for (name, opts) in variants {
        let spec = RunSpec {
            initial: scene.particles(),
            options: opts,
            time_step: TimeStep::Fixed(scene.dt),
            t_end: scene.t_end,
            snapshots: vec![],
            bounds: None,
            search: SearchMethod::Sorted,
            record_budgets: true,
        };
        let rec = run(&spec, &mat);
        match &rec.final_state {
            Some(st) => {
                let m = measure(
                    st,
                    &sol,
                    &gas,
                    scene.x0,
                    scene.t_end,
                    (window, scene.nominal_h()),
                );
                let e0 = rec.budgets[0].total_energy();
                let e1 = rec.budgets.last().unwrap().total_energy();
                println!(
                    "{name:10} L1 rho {:.4e} v {:.4e} p {:.4e} e {:.4e} | shock {:?} contact {:?} TVx {:.3} over rho {:.3} dE {:.2e} wall {:.3}",
                    m.errors["rho"].l1,
                    m.errors["v"].l1,
                    m.errors["p"].l1,
                    m.errors["e"].l1,
                    m.shock_position_error,
                    m.contact_width,
                    m.tv_excess_rho,
                    m.overshoot["rho"],
                    (e1 - e0) / e0,
                    rec.wall_seconds
                );
            }
            None => println!("{name:10} FAILED {:?}", rec.failure),
        }
    }
}
