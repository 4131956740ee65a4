//! A step allocates nothing: every plan and buffer is made when
//! the simulation is built. This test binary counts heap allocations.

use alloc_count::{count, one_at_a_time, Counting};
use tubepump::{Scene, Simulation};

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn steps_allocate_nothing() {
    let _turn = one_at_a_time();
    for name in ["fast", "circle"] {
        let mut scene = Scene::builtin(name).unwrap();
        scene.threads = 1;
        if name == "fast" {
            scene.set("mixing", "true").unwrap(); // tracers too
        }
        let mut sim = Simulation::new(scene).unwrap();
        sim.step().unwrap();
        let before = count();
        for _ in 0..5 {
            sim.step().unwrap();
        }
        let _ = sim.diagnostics();
        let after = count();
        assert_eq!(after - before, 0, "{name}: {} allocations in 5 steps", after - before);
    }
}

/// Allocations in `steps` steps after one warm-up step.
fn allocations_in_steps(sim: &mut Simulation, steps: usize) -> usize {
    sim.step().unwrap();
    let before = count();
    for _ in 0..steps {
        sim.step().unwrap();
    }
    let _ = sim.diagnostics();
    count() - before
}

/// As [`allocations_in_steps`] on a simulation with a pool of threads, up to
/// three times, the fewest: a pool's thread that the machine's load kept from
/// starting until the counted steps allocates its own start-up there once
/// (seen on a loaded machine: 2 allocations, none in the next run), where a
/// step that allocates does so every time.
fn fewest_allocations_in_steps_on_a_pool(sim: &mut Simulation, steps: usize) -> (usize, Vec<usize>) {
    let mut counts = Vec::new();
    while counts.len() < 3 && !counts.contains(&0) {
        counts.push(allocations_in_steps(sim, steps));
    }
    (*counts.iter().min().unwrap(), counts)
}

#[test]
fn steps_on_two_threads_allocate_nothing() {
    let _turn = one_at_a_time();
    // the partitioned loops, the pool and the two-thread spreading
    let mut scene = Scene::fast();
    scene.threads = 2;
    let mut sim = Simulation::new(scene).unwrap();
    let (n, counts) = fewest_allocations_in_steps_on_a_pool(&mut sim, 5);
    assert_eq!(n, 0, "fast on two threads: {counts:?} allocations in 5 steps");
}

#[test]
fn steps_of_the_sealed_loop_allocate_nothing() {
    let _turn = one_at_a_time();
    // the baffle's points, the load and the loop's measurements
    let mut scene = Scene::fast_loop();
    scene.threads = 1;
    scene.set("dp", "5").unwrap();
    let mut sim = Simulation::new(scene).unwrap();
    let n = allocations_in_steps(&mut sim, 5);
    assert_eq!(n, 0, "fast_loop: {n} allocations in 5 steps");
    assert!(sim.diagnostics().sealed_loop.is_some());
}

#[test]
fn steps_of_the_sealed_loop_on_two_threads_allocate_nothing() {
    let _turn = one_at_a_time();
    // the spreading split by runs of x planes (the baffle's plane shared) and
    // the plane sums split between the workers
    let mut scene = Scene::fast_loop();
    scene.threads = 2;
    let mut sim = Simulation::new(scene).unwrap();
    let (n, counts) = fewest_allocations_in_steps_on_a_pool(&mut sim, 5);
    assert_eq!(n, 0, "fast_loop on two threads: {counts:?} allocations in 5 steps");
    assert!(sim.diagnostics().sealed_loop.as_ref().unwrap().plane_flux_deviation.is_finite());
}

#[test]
fn steps_of_the_second_order_scheme_allocate_nothing() {
    let _turn = one_at_a_time();
    // the midpoint step's predictor, its Adams-Bashforth history (the first
    // step, Euler, fills it) and the skew-symmetric kernel, on one and two
    // threads: without the energy budget (the right-hand side's one-pass
    // line) and with it (its spare field and the kept convective term)
    for (threads, budget) in [(1, "false"), (2, "false"), (1, "true"), (2, "true")] {
        let mut scene = Scene::fast_loop();
        scene.threads = threads;
        for (key, value) in [("time_scheme", "midpoint"), ("advection", "skew_symmetric"), ("energy_budget", budget)] {
            scene.set(key, value).unwrap();
        }
        let mut sim = Simulation::new(scene).unwrap();
        let (n, counts) = fewest_allocations_in_steps_on_a_pool(&mut sim, 5);
        assert_eq!(n, 0, "fast_loop, midpoint, {threads} thread(s), energy budget {budget}: {counts:?} allocations in 5 steps");
    }
}

/// fmi2DoStep at H = dt (one substep a call, the shortest communication step)
/// and reading every Real output after it, on the model behind the C ABI: the
/// rollback point kept for a retry and the outputs allocate nothing either.
#[test]
fn fmu_steps_at_h_equal_dt_and_output_reads_allocate_nothing() {
    use tubepump::fmi::{FmiModel, Logger, Phase, Value};
    use tubepump::model::{table::VARIABLES, TubePump, Var};
    let _turn = one_at_a_time();
    // the last with the similarity option's target (docs/similarity.md): its
    // check of every input set and its scaled outputs allocate nothing either
    for (name, target) in [("fast", false), ("fast_loop", false), ("fast_loop", true)] {
        let log = Logger::silent();
        let mut m = TubePump::instantiate(None);
        let mut set = vec![(Var::Scene as usize, Value::String(name.into())), (Var::Threads as usize, Value::Integer(1))];
        if target {
            set.extend(
                [(Var::TargetRadius, 0.4), (Var::TargetHeartRate, 16.0), (Var::TargetDensity, 1.0), (Var::TargetViscosity, 0.01)]
                    .map(|(v, x)| (v as usize, Value::Real(x))),
            );
        }
        m.set(&set, Phase::Setup, &log).unwrap();
        m.exit_initialization(&log).unwrap();
        let dt = m.effective_scene().unwrap().dt;
        let outputs: Vec<usize> = (0..VARIABLES.len()).filter(|&i| VARIABLES[i].is_real_output()).collect();
        let mut sum = 0.0;
        let mut read = |m: &mut TubePump| {
            for &i in &outputs {
                match m.get(i, &log).unwrap() {
                    Value::Real(x) => sum += x,
                    v => panic!("{}: {v:?}", VARIABLES[i].name),
                }
            }
        };
        m.do_step(m.time(), dt, &log).unwrap();
        read(&mut m);
        let before = count();
        for k in 0..5 {
            if target {
                m.set(&[(Var::PressureHead as usize, Value::Real(k as f64))], Phase::Running, &log).unwrap();
            }
            m.do_step(m.time(), dt, &log).unwrap();
            read(&mut m);
        }
        let after = count();
        assert!(sum.is_finite());
        if target {
            assert_ne!(m.get(Var::StepLoopFlowScaled as usize, &log).unwrap(), Value::Real(0.0));
        }
        assert_eq!(after - before, 0, "{name}: {} allocations in 5 steps at H = dt with their outputs read", after - before);
    }
}

/// The same through the exported C functions, as a master calls them at every
/// communication step: fmi2SetReal of the head, fmi2DoStep at H = dt and one
/// fmi2GetReal of every Real output (the layer keeps what a call gathers in
/// the instance's buffers).
#[test]
fn c_abi_communication_steps_allocate_nothing() {
    use fmi_sys::fmi2::*;
    use tubepump::fmi::export::*;
    use tubepump::model::in_process::{instance, real_outputs, vr};
    let _turn = one_at_a_time();
    let outputs: Vec<u32> = real_outputs();
    let head = vr("pressure_head").unwrap();
    let dt = Scene::fast_loop().dt;
    let mut values = vec![0.0; outputs.len()];
    unsafe {
        let c = instance("fast_loop", "fast_loop").unwrap();
        let mut t = 0.0;
        let mut step = |k: usize| {
            let dp = 5.0 + k as f64;
            assert_eq!(fmi2SetReal(c, &head, 1, &dp), fmi2Status_fmi2OK);
            assert_eq!(fmi2DoStep(c, t, dt, 1), fmi2Status_fmi2OK);
            assert_eq!(fmi2GetReal(c, outputs.as_ptr(), outputs.len(), values.as_mut_ptr()), fmi2Status_fmi2OK);
            t += dt;
        };
        step(0);
        let before = count();
        for k in 1..6 {
            step(k);
        }
        let after = count();
        fmi2FreeInstance(c);
        assert!(values.iter().all(|v| v.is_finite()));
        assert_eq!(after - before, 0, "fast_loop: {} allocations in 5 communication steps through the C ABI", after - before);
    }
}
