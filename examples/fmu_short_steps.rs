//! The FMU at short communication steps: one fmi2DoStep per substep (H = dt),
//! with and without reading every Real output after it (one fmi2GetReal of all
//! of them, as an importer does), side by side with the core's step
//! (`Simulation::step`), in one process, on one thread. The three run in turn
//! within each round (the order rotating), so load on the machine falls on all
//! of them alike; the ratios are of the minima and of the medians over rounds.
//!
//!     cargo run --release --example fmu_short_steps -- [rounds] [scenes] [only]
//!
//! `rounds` (default 60), `scenes` comma separated (default fast,paper,paper_loop);
//! `only` = core, fmu or fmu_read runs that one alone (for callgrind) and prints
//! nothing but its checksum.
use fmi_sys::fmi2::*;
use std::time::Instant;
use tubepump::fmi::export::*;
use tubepump::model::in_process::{instance, real_outputs};
use tubepump::{Scene, Simulation};

fn min(v: &[f64]) -> f64 {
    v.iter().copied().fold(f64::INFINITY, f64::min)
}

fn median(v: &[f64]) -> f64 {
    let mut v = v.to_vec();
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let rounds: usize = args.get(1).map_or(60, |s| s.parse().expect("rounds: a whole number"));
    let scenes = args.get(2).map_or("fast,paper,paper_loop", |s| s.as_str());
    let only = args.get(3).map(|s| s.as_str());
    let outputs: Vec<u32> = real_outputs();
    let mut values = vec![0.0; outputs.len()];
    if only.is_none() {
        let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
        println!(
            "`cargo run --release --example fmu_short_steps -- {rounds} {scenes}`: one thread, H = dt, {rounds} rounds, \
             {} Real outputs read per step; load average {} before\n",
            outputs.len(),
            load.split_whitespace().next().unwrap_or("?")
        );
        println!("| scene | grid | core step [ms] | fmi2DoStep [ms] | + fmi2GetReal of all Real outputs [ms] | DoStep / core | DoStep + outputs / core |");
        println!("|---|---|---:|---:|---:|---:|---:|");
    }
    for name in scenes.split(',') {
        let scene = Scene::builtin(name).unwrap_or_else(|e| panic!("scene {name}: {e}"));
        let dt = scene.dt;
        let grid = [scene.nx, scene.ny, scene.nz];
        let mut sim = Simulation::new(Scene { threads: 1, ..scene }).unwrap();
        let (plain, read) = unsafe { (instance(name, name).unwrap(), instance(name, name).unwrap()) };
        let (mut t_plain, mut t_read) = (0.0, 0.0);
        let mut times = [Vec::new(), Vec::new(), Vec::new()];
        let mut sink = 0.0;
        // one untimed round, then the timed ones
        for round in 0..=rounds {
            for k in 0..3 {
                let which = (round + k) % 3;
                let run = matches!((only, which), (None, _) | (Some("core"), 0) | (Some("fmu"), 1) | (Some("fmu_read"), 2));
                if !run {
                    continue;
                }
                let start = Instant::now();
                unsafe {
                    match which {
                        0 => {
                            sim.step().unwrap();
                            sink += sim.diagnostics().flux[0];
                        }
                        1 => {
                            assert_eq!(fmi2DoStep(plain, t_plain, dt, 1), fmi2Status_fmi2OK);
                            t_plain += dt;
                        }
                        _ => {
                            assert_eq!(fmi2DoStep(read, t_read, dt, 1), fmi2Status_fmi2OK);
                            assert_eq!(
                                fmi2GetReal(read, outputs.as_ptr(), outputs.len(), values.as_mut_ptr()),
                                fmi2Status_fmi2OK
                            );
                            sink += values[0];
                            t_read += dt;
                        }
                    }
                }
                if round > 0 {
                    times[which].push(start.elapsed().as_secs_f64() * 1e3);
                }
            }
        }
        unsafe {
            fmi2FreeInstance(plain);
            fmi2FreeInstance(read);
        }
        assert!(sink.is_finite());
        if only.is_some() {
            println!("{name}: checksum {sink:e}");
            continue;
        }
        let [core, fmu, fmu_read] = &times;
        // the FMU steps the same scene from the same start: the same flow
        assert_eq!(values[0], sim.diagnostics().flux.last().copied().unwrap_or(0.0), "{name}: the FMU's net_flow is the core's");
        let (c, f, r) = (min(core), min(fmu), min(fmu_read));
        let (cm, fm, rm) = (median(core), median(fmu), median(fmu_read));
        println!(
            "| {name} | {}x{}x{} | {c:.3} (median {cm:.3}) | {f:.3} (median {fm:.3}) | {r:.3} (median {rm:.3}) | {:.3} (medians {:.3}) | {:.3} (medians {:.3}) |",
            grid[0],
            grid[1],
            grid[2],
            f / c,
            fm / cm,
            r / c,
            rm / cm
        );
    }
    if only.is_none() {
        let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
        println!("\nload average after: {}", load.split_whitespace().next().unwrap_or("?"));
    }
}
