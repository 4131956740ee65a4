//! The FMU at short communication steps, for `tubepump bench`: one fmi2DoStep
//! per substep (H = dt), with and without one fmi2GetReal of every Real output
//! after it (as an importer reads them), beside the core's `Simulation::step`,
//! one thread, through the C ABI in this process. The three run in turn within
//! each round, the order rotating, so load on the machine falls on all three
//! alike. Run in a child process of its own (`tubepump bench-fmu`, hidden).

use clap::Args;
use serde::{Deserialize, Serialize};
use std::time::Instant;
use tubepump::fmi::export::*;
use tubepump::model::in_process::{instance, ok, real_outputs, vr};
use tubepump::{Scene, Simulation};

#[derive(Args, Debug)]
pub struct BenchFmuArgs {
    #[arg(long)]
    pub scene: String,
    /// Timed rounds (one core step, one fmi2DoStep, one fmi2DoStep with its
    /// outputs read, each), after one untimed.
    #[arg(long)]
    pub rounds: u64,
    #[command(flatten)]
    pub changes: crate::Changes,
}

/// What `bench-fmu` prints as a JSON line.
#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
pub struct FmuResult {
    pub scene: String,
    pub grid: [usize; 3],
    /// wall time of each timed core step, ms
    pub core_ms: Vec<f64>,
    /// of each timed fmi2DoStep of H = dt, ms
    pub do_step_ms: Vec<f64>,
    /// of each timed fmi2DoStep of H = dt followed by one fmi2GetReal of every Real output, ms
    pub do_step_read_ms: Vec<f64>,
    /// how many Real outputs were read
    pub outputs: usize,
}

/// The smallest value (`None` if empty).
pub fn min(xs: &[f64]) -> Option<f64> {
    xs.iter().copied().reduce(f64::min)
}

/// The measurement of one scene (see the module's doc).
pub fn measure(name: &str, scene: Scene, rounds: usize) -> Result<FmuResult, String> {
    let dt = scene.dt;
    let grid = [scene.nx, scene.ny, scene.nz];
    let json = serde_json::to_string(&Scene { threads: 1, ..scene.clone() }).map_err(|e| e.to_string())?;
    let outputs: Vec<u32> = real_outputs();
    let mut values = vec![0.0; outputs.len()];
    let mut sim = Simulation::new(Scene { threads: 1, ..scene }).map_err(|e| e.to_string())?;
    // SAFETY: each instance is used by this thread only and freed below
    let plain = unsafe { instance(name, &json)? };
    let read = match unsafe { instance(name, &json) } {
        Ok(c) => c,
        Err(e) => {
            unsafe { fmi2FreeInstance(plain) };
            return Err(e);
        }
    };
    let (mut t_plain, mut t_read) = (0.0, 0.0);
    let mut times = [Vec::with_capacity(rounds), Vec::with_capacity(rounds), Vec::with_capacity(rounds)];
    let mut run = || -> Result<(), String> {
        for round in 0..=rounds {
            for k in 0..3 {
                let which = (round + k) % 3;
                let start = Instant::now();
                // SAFETY: the instances are live and initialized; `values` has one slot per reference
                unsafe {
                    match which {
                        0 => sim.step().map_err(|e| e.to_string())?,
                        1 => {
                            ok(fmi2DoStep(plain, t_plain, dt, 1), "fmi2DoStep", name)?;
                            t_plain += dt;
                        }
                        _ => {
                            ok(fmi2DoStep(read, t_read, dt, 1), "fmi2DoStep", name)?;
                            ok(fmi2GetReal(read, outputs.as_ptr(), outputs.len(), values.as_mut_ptr()), "fmi2GetReal", name)?;
                            t_read += dt;
                        }
                    }
                }
                if round > 0 {
                    times[which].push(1e3 * start.elapsed().as_secs_f64());
                }
            }
        }
        Ok(())
    };
    let result = run();
    unsafe {
        fmi2FreeInstance(plain);
        fmi2FreeInstance(read);
    }
    result?;
    // the FMU stepped the same scene from the same start as the core: the same flow
    let net_flow = outputs.iter().position(|&r| r == vr("net_flow").unwrap_or(u32::MAX));
    let core_flow = sim.diagnostics().flux.last().copied().unwrap_or(0.0);
    if let Some(i) = net_flow.filter(|&i| values[i].to_bits() != core_flow.to_bits()) {
        return Err(format!("scene {name}: the FMU's net_flow {:e} is not the core's {core_flow:e}", values[i]));
    }
    let [core_ms, do_step_ms, do_step_read_ms] = times;
    Ok(FmuResult { scene: name.to_string(), grid, core_ms, do_step_ms, do_step_read_ms, outputs: outputs.len() })
}

pub fn bench_fmu(a: BenchFmuArgs) -> Result<(), String> {
    let scene = crate::load_scene(&a.scene, &a.changes)?;
    let name = scene.name.clone();
    let r = measure(&name, scene, a.rounds as usize)?;
    println!("{}", serde_json::to_string(&r).map_err(|e| e.to_string())?);
    Ok(())
}

pub const FMU_HEADER: &str = "| scene | grid | core step [ms] | fmi2DoStep, H = dt [ms] | + fmi2GetReal of every Real output [ms] | DoStep / core | DoStep + outputs / core |\n\
                              |---|---|---:|---:|---:|---:|---:|";

/// DoStep / core and DoStep + outputs / core: ratios of the minima over rounds.
pub fn fmu_ratios(r: &FmuResult) -> Option<(f64, f64)> {
    let (c, f, fr) = (min(&r.core_ms)?, min(&r.do_step_ms)?, min(&r.do_step_read_ms)?);
    (c > 0.0).then(|| (f / c, fr / c))
}

/// One row of the FMU table: minima over rounds, medians in brackets.
pub fn fmu_row(r: &FmuResult) -> String {
    let med = |v: &[f64]| crate::bench::median(v).unwrap_or(f64::NAN);
    let min_or_nan = |v: &[f64]| min(v).unwrap_or(f64::NAN);
    let both = |v: &[f64]| format!("{:.3} (median {:.3})", min_or_nan(v), med(v));
    let (ratio, ratio_read) = fmu_ratios(r).unwrap_or((f64::NAN, f64::NAN));
    let core_med = med(&r.core_ms);
    format!(
        "| {} | {}x{}x{} | {} | {} | {} | {ratio:.3} (medians {:.3}) | {ratio_read:.3} (medians {:.3}) |",
        r.scene,
        r.grid[0],
        r.grid[1],
        r.grid[2],
        both(&r.core_ms),
        both(&r.do_step_ms),
        both(&r.do_step_read_ms),
        med(&r.do_step_ms) / core_med,
        med(&r.do_step_read_ms) / core_med,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fmu_steps_the_scene_as_the_core_does_and_is_timed_each_round() {
        let r = measure("fast", Scene::fast(), 3).unwrap();
        assert_eq!((r.core_ms.len(), r.do_step_ms.len(), r.do_step_read_ms.len()), (3, 3, 3));
        assert!(r.outputs > 10, "{} Real outputs", r.outputs);
        assert!(r.core_ms.iter().chain(&r.do_step_ms).all(|&t| t > 0.0 && t.is_finite()));
        let (a, b) = fmu_ratios(&r).unwrap();
        assert!(a > 0.0 && b > 0.0);
        let row = fmu_row(&r);
        assert_eq!(row.matches('|').count(), FMU_HEADER.lines().next().unwrap().matches('|').count(), "{row}");
        assert!(row.starts_with("| fast | 16x16x128 | "), "{row}");
        // a scene the core runs but the FMU refuses (its frequency above the
        // XML's range) is an error naming the call, not a panic
        let mut high = Scene::fast();
        high.set("f", "60").unwrap();
        let err = measure("high", high, 1).unwrap_err();
        assert!(err.contains("fmi2SetString(scene)") && err.contains("high"), "{err}");
    }
}
