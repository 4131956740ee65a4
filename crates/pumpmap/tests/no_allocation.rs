//! What a master calls at every communication step of TubePumpMap.fmu allocates
//! nothing once the instance is initialized: fmi2SetReal of the head,
//! fmi2DoStep, fmi2GetReal of every Real output and fmi2GetDirectionalDerivative
//! through the exported C functions (the generic layer keeps what a call
//! gathers in the instance's buffers), and the model's side of each alone.
//! This test binary counts heap allocations.

use std::ffi::CString;

use alloc_count::{count, one_at_a_time, Counting};
use fmi2_layer::{FmiModel, Logger, Phase, Value};
use pumpmap::export::*;
use pumpmap::model::table::{GUID, VARIABLES};
use pumpmap::model::{PumpMap, Var};

#[global_allocator]
static GLOBAL: Counting = Counting;

fn vr(var: Var) -> u32 {
    VARIABLES[var as usize].value_reference
}

/// The master's calls of one communication step of length `h` at head `dp`
/// through the C functions; returns the sum of what it read (kept, so that
/// nothing is optimized away) and the allocations of the four calls.
unsafe fn communication_step(c: fmi2Component, t: f64, h: f64, dp: f64, outputs: &[u32]) -> (f64, usize) {
    let head = vr(Var::PressureHead);
    let flow = vr(Var::StepLoopFlow);
    let mut values = [0.0; 64];
    let (mut d, seed) = (0.0, 1.0);
    unsafe {
        let before = count();
        assert_eq!(fmi2SetReal(c, &head, 1, &dp), fmi2Status_fmi2OK);
        assert_eq!(fmi2DoStep(c, t, h, 1), fmi2Status_fmi2OK);
        assert_eq!(fmi2GetReal(c, outputs.as_ptr(), outputs.len(), values.as_mut_ptr()), fmi2Status_fmi2OK);
        assert_eq!(fmi2GetDirectionalDerivative(c, &flow, 1, &head, 1, &seed, &mut d), fmi2Status_fmi2OK);
        let in_step = count() - before;
        (values.iter().sum::<f64>() + d, in_step)
    }
}

fn map_path() -> String {
    // the small fast_loop map of the fmpy tests: frequencies 3 to 5 Hz, heads 0 to 20
    concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/data/pumpmap/fast_loop_map.json").into()
}

fn real_outputs() -> Vec<usize> {
    (0..VARIABLES.len()).filter(|&i| VARIABLES[i].is_real_output()).collect()
}

// substeps of 1/256 cycle, whole phases inside a step and at its end, the
// windows of metrics_period: each case reaches every branch of the step
const CASES: [(f64, f64); 3] = [(0.0, 0.01), (0.0, 1.0 / 64.0), (0.8333, 0.0104)];

#[test]
fn c_abi_communication_steps_allocate_nothing() {
    let _turn = one_at_a_time();
    let map = CString::new(map_path()).unwrap();
    let outputs: Vec<u32> = real_outputs().iter().map(|&i| VARIABLES[i].value_reference).collect();
    assert!(outputs.len() > 10 && outputs.len() <= 64, "{}", outputs.len());
    let callbacks = fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    };
    let name = CString::new("alloc").unwrap();
    let guid = CString::new(GUID).unwrap();
    for (metrics_period, h) in CASES {
        unsafe {
            let c = fmi2Instantiate(name.as_ptr(), fmi2Type_fmi2CoSimulation, guid.as_ptr(), std::ptr::null(), &callbacks, 0, 0);
            assert!(!c.is_null());
            assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), fmi2Status_fmi2OK);
            let map_ptr = map.as_ptr();
            assert_eq!(fmi2SetString(c, &vr(Var::Map), 1, &map_ptr), fmi2Status_fmi2OK);
            assert_eq!(fmi2SetReal(c, &vr(Var::MetricsPeriod), 1, &metrics_period), fmi2Status_fmi2OK);
            assert_eq!(fmi2EnterInitializationMode(c), fmi2Status_fmi2OK);
            assert_eq!(fmi2ExitInitializationMode(c), fmi2Status_fmi2OK);
            let (mut t, mut sum, mut allocations) = (0.0, 0.0, 0);
            for k in 0..3 {
                sum += communication_step(c, t, h, 5.0 + k as f64, &outputs).0;
                t += h;
            }
            // 3 s: a dozen forcing cycles and beats end inside the counted steps
            let n = (3.0 / h) as usize;
            for k in 0..n {
                let (x, a) = communication_step(c, t, h, 10.0 + 5.0 * (k as f64 * 0.1).sin(), &outputs);
                sum += x;
                allocations += a;
                t += h;
            }
            assert!(sum.is_finite());
            let mut cycles = 0;
            assert_eq!(fmi2GetInteger(c, &vr(Var::Cycles), 1, &mut cycles), fmi2Status_fmi2OK);
            assert!(cycles >= 3, "{cycles} cycles");
            fmi2FreeInstance(c);
            assert_eq!(
                allocations, 0,
                "metrics_period {metrics_period}, h {h}: {allocations} allocations in {n} communication steps (set, step, get, derivative)"
            );
        }
    }
}

#[test]
fn the_models_set_step_get_and_derivative_allocate_nothing() {
    let _turn = one_at_a_time();
    let outputs = real_outputs();
    let (head, flow) = (Var::PressureHead as usize, Var::StepLoopFlow as usize);
    for (metrics_period, h) in CASES {
        let log = Logger::silent();
        let mut m = PumpMap::instantiate(None);
        let start = [(Var::Map as usize, Value::String(map_path())), (Var::MetricsPeriod as usize, Value::Real(metrics_period))];
        m.set(&start, Phase::Setup, &log).unwrap();
        m.setup_experiment(0.0, None, &log).unwrap();
        m.exit_initialization(&log).unwrap();
        let mut sum = 0.0;
        let mut step = |m: &mut PumpMap, dp: f64| {
            m.set(&[(head, Value::Real(dp))], Phase::Running, &log).unwrap();
            let t = m.time();
            m.do_step(t, h, &log).unwrap();
            for &i in &outputs {
                match m.get(i, &log).unwrap() {
                    Value::Real(x) => sum += x,
                    v => panic!("{}: {v:?}", VARIABLES[i].name),
                }
            }
            let mut d = [0.0];
            m.directional_derivative(&[flow], &[head], &[1.0], &mut d).unwrap();
            sum += d[0];
        };
        for k in 0..3 {
            step(&mut m, 5.0 + k as f64);
        }
        let before = count();
        let n = (3.0 / h) as usize;
        for k in 0..n {
            step(&mut m, 10.0 + 5.0 * (k as f64 * 0.1).sin());
        }
        let after = count();
        assert!(sum.is_finite());
        assert_eq!(
            after - before,
            0,
            "metrics_period {metrics_period}, h {h}: {} allocations in {n} steps with their set, gets and derivative",
            after - before
        );
    }
}
