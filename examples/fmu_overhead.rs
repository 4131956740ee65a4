//! What the FMI layer adds over the core (the performance target of at most 1.02x): one fmi2DoStep of
//! 10 substeps plus reading every Real output, against 10 `Simulation::step`
//! calls plus reading the diagnostics, alternated in one process on `fast`
//! (dt = 0.004, communication step 0.04), one thread. Prints the medians.
//!
//!     cargo run --release --example fmu_overhead [rounds]
use fmi_sys::fmi2::*;
use std::time::Instant;
use tubepump::fmi::export::*;
use tubepump::model::in_process::instance;
use tubepump::{Scene, Simulation};

fn main() {
    let rounds: usize = std::env::args().nth(1).map_or(200, |s| s.parse().unwrap());
    let outputs: Vec<u32> = (10..=31).collect();
    let mut values = vec![0.0; outputs.len()];
    unsafe {
        let c = instance("fast", "fast").unwrap();
        let mut sim = Simulation::new(Scene { threads: 1, ..Scene::fast() }).unwrap();
        let (mut fmu, mut core) = (Vec::new(), Vec::new());
        let h = 0.04;
        let mut t = 0.0;
        let mut sink = 0.0;
        for _ in 0..rounds {
            let start = Instant::now();
            assert_eq!(fmi2DoStep(c, t, h, 1), fmi2Status_fmi2OK);
            assert_eq!(fmi2GetReal(c, outputs.as_ptr(), outputs.len(), values.as_mut_ptr()), fmi2Status_fmi2OK);
            fmu.push(start.elapsed().as_secs_f64() * 1e3);
            t += h;
            let start = Instant::now();
            for _ in 0..10 {
                sim.step().unwrap();
            }
            let d = sim.diagnostics();
            sink += d.flux[4] + d.mean_flux[4] + d.wall_displacement;
            core.push(start.elapsed().as_secs_f64() * 1e3);
        }
        fmi2FreeInstance(c);
        let median = |v: &mut Vec<f64>| {
            v.sort_by(|a, b| a.partial_cmp(b).unwrap());
            v[v.len() / 2]
        };
        let (f, k) = (median(&mut fmu), median(&mut core));
        println!(
            "fast, 10 substeps per call, {rounds} rounds: fmi2DoStep + outputs {f:.3} ms, core {k:.3} ms, FMU/core {:.4}",
            f / k
        );
        assert!(sink.is_finite() && values.iter().all(|v| v.is_finite()));
    }
}
