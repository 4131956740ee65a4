//! The cases of `tests/data/golden.json` (a copy of `shared/reference/golden.json`,
//! kept in the repository so that a clean clone anywhere runs it): values from an
//! independent implementation of METHOD.md after a fixed number of steps from
//! rest, matched to 1e-9 relative (issue 2, item 10). A missing or unreadable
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
    let scene = Scene::from_json(&case["scene"].to_string()).expect("reference scene loads");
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
        let got = sim
            .points()
            .iter()
            .zip(&x0)
            .flat_map(|(x, y)| (0..3).map(move |q| (x[q] - y[q]).abs()))
            .fold(0.0, f64::max);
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
    c
}

#[test]
fn golden_cases_match_the_independent_implementation() {
    let g = golden();
    assert!(!g["cases"].as_object().expect("golden.json has `cases`").is_empty(), "{GOLDEN} has no cases");
    let mut all = Vec::new();
    for (name, case) in g["cases"].as_object().unwrap() {
        let c = run_case(name, case);
        println!("worst relative error in {name}: {:.2e}", c.worst);
        all.extend(c.failures.into_iter().map(|f| format!("{name}: {f}")));
    }
    assert!(all.is_empty(), "values off by more than {REL:e} relative:\n{}", all.join("\n"));
}
