//! The cases of `tests/data/golden.json` and `tests/data/golden_loop.json` (copies of the reference values,
//! kept in the repository so that a clean clone anywhere runs it): values from an
//! independent implementation of docs/method.md after a fixed number of steps from
//! rest, matched to 1e-9 relative. A missing or unreadable
//! file fails the test; it is never skipped.

use serde_json::Value;
use tubepump::{Scene, Simulation};

const REL: f64 = 1e-9;

const GOLDEN: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/golden.json");

fn golden() -> Value {
    let text = std::fs::read_to_string(GOLDEN).unwrap_or_else(|e| panic!("{GOLDEN}: {e}: the golden test cannot run"));
    serde_json::from_str(&text).expect("golden.json is JSON")
}

/// Relative error, against the larger of |want| and `floor` (for values near 0).
fn rel(got: f64, want: f64, floor: f64) -> f64 {
    (got - want).abs() / want.abs().max(floor)
}

struct Check {
    failures: Vec<String>,
    worst: f64,
}

impl Check {
    fn value(&mut self, what: &str, got: f64, want: f64, floor: f64) {
        let e = rel(got, want, floor);
        self.worst = self.worst.max(e);
        let line = format!("{what}: got {got:.17e}, want {want:.17e}, rel {e:.2e}");
        println!("{line}");
        // (a NaN fails too)
        if e.is_nan() || e > REL {
            self.failures.push(line);
        }
    }
}

fn run_case(name: &str, case: &Value) -> Check {
    let scene = Scene::from_reference_json(&case["scene"].to_string()).expect("reference scene loads");
    let mut sim = Simulation::new(Scene { threads: 1, ..scene }).unwrap();
    let steps = case["steps"].as_u64().unwrap();
    for _ in 0..steps {
        sim.step().unwrap();
    }
    let d = sim.diagnostics().clone();
    let g = *sim.grid();
    let mut c = Check { failures: Vec::new(), worst: 0.0 };
    println!("== {name}");
    let u_scale = case["max_abs_u"].as_f64().unwrap();
    c.value("t", d.t, case["t"].as_f64().unwrap(), 0.0);
    c.value("phase", d.phase, case["phase"].as_f64().unwrap(), 0.0);
    c.value("max_abs_u", d.max_abs_u, u_scale, 0.0);
    c.value("u_rms", d.u_rms, case["u_rms"].as_f64().unwrap(), 0.0);
    for (key, want) in case["u_at_nodes"].as_object().unwrap() {
        let ijk: Vec<usize> = key.split(',').map(|s| s.parse().unwrap()).collect();
        let n = g.index(ijk[0], ijk[1], ijk[2]);
        for q in 0..3 {
            // components near zero are compared against the field's scale
            c.value(&format!("u[{key}][{q}]"), sim.velocity()[q][n], want[q].as_f64().unwrap(), 1e-6 * u_scale);
        }
    }
    let x0 = sim.structure().initial.clone();
    for (key, want) in case["X_at_points"].as_object().unwrap() {
        let idx: Vec<usize> = key.split(',').map(|s| s.parse().unwrap()).collect();
        let k = match sim.tube() {
            Some(t) => t.index(idx[0], idx[1]),
            None => idx[0],
        };
        for q in 0..3 {
            c.value(&format!("X[{key}][{q}]"), sim.points()[k][q], want[q].as_f64().unwrap(), 1.0);
        }
    }
    if let Some(v) = case.get("max_abs_X_minus_X0") {
        let got = sim.points().iter().zip(&x0).flat_map(|(x, y)| (0..3).map(move |q| (x[q] - y[q]).abs())).fold(0.0, f64::max);
        c.value("max_abs_X_minus_X0", got, v.as_f64().unwrap(), 0.0);
    }
    if let Some(q) = case.get("Q") {
        let qs: Vec<f64> = q.as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
        let scale = qs.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for (i, want) in qs.iter().enumerate() {
            c.value(&format!("Q[{i}]"), d.flux[i], *want, 1e-6 * scale);
        }
        let qi: Vec<f64> = case["Q_int"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
        let scale = qi.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for (i, want) in qi.iter().enumerate() {
            c.value(&format!("Q_int[{i}]"), d.flux_integral[i], *want, 1e-6 * scale);
        }
    }
    for (key, got) in [
        ("power", d.pump_power),
        ("work", d.work),
        ("A_center", d.target_displacement),
        ("wall_displacement", d.wall_displacement),
        ("volume", d.volume),
        ("volume0", d.volume0),
        ("area", d.volume),
        ("area0", d.volume0),
    ] {
        if let Some(v) = case.get(key) {
            c.value(key, got, v.as_f64().unwrap(), 0.0);
        }
    }
    if let Some(n) = case.get("N_points") {
        assert_eq!(sim.points().len() as u64, n.as_u64().unwrap());
    }
    if case.get("Q_loop").is_some() {
        check_loop(case, &sim, &mut c);
    }
    c
}

/// The sealed loop's values (docs/method.md 9, `golden_loop.json`).
fn check_loop(case: &Value, sim: &Simulation, c: &mut Check) {
    let d = sim.diagnostics();
    let l = d.sealed_loop.as_ref().expect("a loop case builds the loop's diagnostics");
    let b = *sim.baffle().expect("a loop case has a baffle");
    let want = |k: &str| case[k].as_f64().unwrap_or_else(|| panic!("golden_loop case lacks {k}"));
    assert_eq!(b.count as u64, case["baffle_points"].as_u64().unwrap(), "baffle points");
    c.value("baffle_z_b", b.z_b, want("baffle_z_b"), 0.0);
    c.value("baffle_weight", sim.structure().weight[b.first], want("baffle_weight"), 0.0);
    c.value("dp", l.dp, want("dp"), 0.0);
    let q_scale = want("Q_loop").abs().max(1e-6);
    c.value("Q_loop", l.flow, want("Q_loop"), 0.0);
    c.value("Q_loop_int", l.flow_integral, want("Q_loop_int"), 0.0);
    c.value("f_ave_loop", l.mean_flow, want("f_ave_loop"), 0.0);
    c.value("hydraulic_power", l.hydraulic_power, want("hydraulic_power"), 0.0);
    c.value("hydraulic_work", l.hydraulic_work, want("hydraulic_work"), 0.0);
    // displacements are small differences of z ~ 12.5: compare against that scale
    let z_scale = 1e-3 * b.z_b;
    c.value("baffle_dz_mean", l.baffle_dz_mean, want("baffle_dz_mean"), z_scale);
    c.value("baffle_dz_min", l.baffle_dz_min, want("baffle_dz_min"), z_scale);
    c.value("baffle_dz_max", l.baffle_dz_max, want("baffle_dz_max"), z_scale);
    c.value("F_total_z", d.wall_force_z, want("F_total_z"), 0.0);
    c.value("F_total_baffle_z", l.baffle_force_z, want("F_total_baffle_z"), 0.0);
    for (key, v) in case["X_baffle_at_points"].as_object().unwrap() {
        let k = b.first + key.parse::<usize>().unwrap();
        for q in 0..3 {
            c.value(&format!("X_baffle[{key}][{q}]"), sim.points()[k][q], v[q].as_f64().unwrap(), 1.0);
        }
    }
    // a small difference of large sums: absolute, as the case's conventions say
    let (lx, ly) = (sim.grid().lx, sim.grid().ly);
    let tol = 1e-10 * want("max_abs_u") * lx * ly;
    let got = l.plane_flux_deviation;
    let wanted = want("plane_flux_minus_Q_loop_max_abs");
    println!(
        "plane_flux_minus_Q_loop_max_abs: got {got:.6e}, want {wanted:.6e}, abs diff {:.2e} (tol {tol:.1e}; Q_loop {q_scale:.3})",
        (got - wanted).abs()
    );
    // (a NaN difference is not within: it fails too)
    let within = (got - wanted).abs() <= tol;
    if !within {
        c.failures.push(format!("plane_flux_minus_Q_loop_max_abs: got {got:e}, want {wanted:e}"));
    }
}

fn check_file(g: &Value) {
    assert!(!g["cases"].as_object().expect("a golden file has `cases`").is_empty(), "a golden file with no cases");
    let mut all = Vec::new();
    for (name, case) in g["cases"].as_object().unwrap() {
        let c = run_case(name, case);
        println!("worst relative error in {name}: {:.2e}", c.worst);
        all.extend(c.failures.into_iter().map(|f| format!("{name}: {f}")));
    }
    assert!(all.is_empty(), "values off by more than {REL:e} relative:\n{}", all.join("\n"));
}

#[test]
fn golden_cases_match_the_independent_implementation() {
    check_file(&golden());
}

#[test]
fn golden_loop_cases_match_the_independent_implementation() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/golden_loop.json");
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}: the golden loop test cannot run"));
    check_file(&serde_json::from_str(&text).expect("golden_loop.json is JSON"));
}
