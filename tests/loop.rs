//! The sealed loop of docs/method.md 9: the baffle, the load, the loop flow.
//! (The golden case is in tests/golden.rs.)

use tubepump::{Scene, Simulation, State};

fn sim(mut scene: Scene, changes: &[(&str, &str)]) -> Simulation {
    scene.threads = 1;
    scene.set_many(changes).unwrap();
    Simulation::new(scene).unwrap()
}

/// With conserving advection the box momentum P = rho h^3 sum u_z changes per
/// step by exactly dt times the total force: the points' and the load's,
/// -(dp/Lz) Lx Ly Lz = -dp Lx Ly.
#[test]
fn momentum_changes_by_the_points_force_and_the_load() {
    let dp = 20.0;
    let mut c = sim(Scene::fast_loop(), &[("dp", "20")]);
    let g = *c.grid();
    let momentum = |c: &Simulation| c.scene().rho * c.diagnostics().mean_uz * (g.len() as f64) * g.cell_volume();
    let load = -dp * g.lx * g.ly;
    let mut wall_seen = 0.0f64;
    for step in 0..80 {
        let before = momentum(&c);
        c.step().unwrap();
        let d = c.diagnostics();
        let rate = (momentum(&c) - before) / d.dt;
        let want = d.wall_force_z + load;
        assert_eq!(d.advection_force_z, 0.0);
        assert!((rate - want).abs() <= 1e-9 * (d.wall_force_z.abs() + load.abs()), "step {step}: dP/dt {rate} vs {want}");
        wall_seen = wall_seen.max(d.wall_force_z.abs());
    }
    assert!(wall_seen > 0.1 * load.abs(), "the test needs the baffle to push back ({wall_seen})");
}

/// A small viscous loop with a = 0 settles in about a second: then the points
/// carry exactly the load (sum F w = dp Lx Ly e_z, so the mean velocity stops
/// changing) and the idle baffle sags by about dp/kappa_bf.
#[test]
fn in_a_steady_state_the_structure_carries_the_load() {
    let dp = 20.0;
    let mut c = sim(Scene::fast_loop(), &[("a", "0"), ("mu", "1"), ("dp", "20")]);
    c.advance_to(1.0).unwrap();
    let d = c.diagnostics();
    let l = d.sealed_loop.as_ref().unwrap();
    let g = c.grid();
    let load = dp * g.lx * g.ly;
    println!(
        "t = 1 s: sum F w = {} dyne (dp Lx Ly = {load}), baffle {} dyne, sag {} cm (dp/kappa_bf = {}), Q_loop {}",
        d.wall_force_z,
        l.baffle_force_z,
        l.baffle_dz_mean,
        dp / 4e5,
        l.flow
    );
    assert!((d.wall_force_z - load).abs() <= 0.01 * load, "sum F w {} vs dp Lx Ly {load}", d.wall_force_z);
    let sag = dp / c.scene().baffle().unwrap().kappa_bf;
    assert!((l.baffle_dz_mean + sag).abs() <= 0.02 * sag, "baffle sag {} vs -dp/kappa_bf {}", l.baffle_dz_mean, -sag);
    // the head drives the fluid round the loop against +z, through the open tube
    assert!(l.flow < 0.0 && l.mean_flow < 0.0, "Q_loop {}", l.flow);
}

/// The flux through every z node plane equals Q_loop up to the kz = Nz/2 mode,
/// which the projection leaves alone and only advection feeds.
#[test]
fn every_plane_carries_the_loop_flow_up_to_the_nyquist_mode() {
    let mut with = sim(Scene::fast_loop(), &[("dp", "20")]);
    let mut without = sim(Scene::fast_loop(), &[("dp", "20"), ("advection", "off")]);
    let (mut dev_with, mut dev_without, mut q) = (0.0f64, 0.0f64, 0.0f64);
    for _ in 0..200 {
        with.step().unwrap();
        without.step().unwrap();
        dev_with = dev_with.max(with.diagnostics().sealed_loop.as_ref().unwrap().plane_flux_deviation);
        dev_without = dev_without.max(without.diagnostics().sealed_loop.as_ref().unwrap().plane_flux_deviation);
        q = q.max(with.diagnostics().sealed_loop.as_ref().unwrap().flow.abs());
    }
    println!("largest |plane flux - Q_loop| over 200 steps: {dev_with:.3e} cm3/s with advection, {dev_without:.3e} without (|Q_loop| up to {q:.3})");
    assert!(dev_with > 1e-6 && dev_with < 1e-2 * q, "with advection: {dev_with} (Q {q})");
    assert!(dev_without < 1e-11 * q.max(1.0), "without advection: {dev_without}");
}

/// The head sets the direction: with the pump running, a head that opposes
/// +z lowers the loop flow, one that helps raises it.
#[test]
fn a_pressure_head_lowers_the_loop_flow() {
    let mut mean = Vec::new();
    for dp in ["-20", "0", "20"] {
        let mut c = sim(Scene::fast_loop(), &[("dp", dp)]);
        c.advance_to(0.25).unwrap();
        mean.push(c.diagnostics().sealed_loop.as_ref().unwrap().mean_flow);
    }
    println!("mean Q_loop over 0.25 s at dp = -20, 0, 20: {mean:?}");
    assert!(mean[0] > mean[1] && mean[1] > mean[2], "{mean:?}");
}

/// Save and restore with a baffle and a head: continuing is bit-identical, and
/// the state says which parts there are.
#[test]
fn save_restore_is_bit_identical_with_a_baffle_and_a_head() {
    let mut a = sim(Scene::fast_loop(), &[("dp", "15")]);
    for _ in 0..30 {
        a.step().unwrap();
    }
    a.set_pressure_head(-7.5).unwrap();
    let saved = State::from_bytes(&a.save_state().to_bytes()).unwrap();
    assert_eq!(saved.parts, ["tube", "pumping", "baffle", "load"]);
    assert_eq!(saved.pressure_head, -7.5);
    for _ in 0..20 {
        a.step().unwrap();
    }
    let mut b = sim(Scene::fast_loop(), &[]);
    b.restore_state(&saved).unwrap();
    for _ in 0..20 {
        b.step().unwrap();
    }
    assert_eq!(a.save_state(), b.save_state());
    let (la, lb) = (a.diagnostics().sealed_loop.clone().unwrap(), b.diagnostics().sealed_loop.clone().unwrap());
    assert_eq!(la.flow.to_bits(), lb.flow.to_bits());
    // a state of the open scene does not fit the loop
    let open = sim(Scene::fast(), &[]).save_state();
    assert!(b.restore_state(&open).is_err());
}

#[test]
fn a_head_on_an_open_scene_is_refused_naming_the_baffle() {
    let mut c = sim(Scene::fast(), &[]);
    let e = c.set_pressure_head(5.0).unwrap_err().to_string();
    assert!(e.contains("baffle"), "{e}");
    assert_eq!(c.pressure_head(), 0.0);
    c.set_pressure_head(0.0).unwrap();
}
