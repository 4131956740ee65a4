//! What a master calls at every communication step of Windkessel.fmu allocates
//! nothing once the instance is initialized: fmi2SetReal of the pump's flow,
//! fmi2DoStep and fmi2GetReal of every Real output through the exported C
//! functions, and the model's side of each alone, with the pulsatile source on
//! and a venous compliance (every branch of the step and of the outputs).
//! This test binary counts heap allocations.

use std::ffi::CString;

use alloc_count::{count, one_at_a_time, Counting};
use fmi2_layer::{FmiModel, Logger, Phase, Value};
use windkessel::export::*;
use windkessel::model::table::{GUID, VARIABLES};
use windkessel::model::{Var, Windkessel};

#[global_allocator]
static GLOBAL: Counting = Counting;

fn vr(var: Var) -> u32 {
    VARIABLES[var as usize].value_reference
}

fn real_outputs() -> Vec<usize> {
    (0..VARIABLES.len()).filter(|&i| VARIABLES[i].is_real_output()).collect()
}

/// The beds of the cases: (C, R, C_v, source_scale); the second has a venous
/// compliance and the pulsatile source on.
const BEDS: [(f64, f64, f64, f64); 2] = [(0.05, 20.0, 0.0, 0.0), (1e-3, 1300.0, 0.02, 1.0)];

/// One communication step through the C functions: (the sum of what it read, the allocations).
unsafe fn communication_step(c: fmi2Component, t: f64, h: f64, q: f64, outputs: &[u32]) -> (f64, usize) {
    let flow = vr(Var::Flow);
    let mut values = [0.0; 32];
    unsafe {
        let before = count();
        assert_eq!(fmi2SetReal(c, &flow, 1, &q), fmi2Status_fmi2OK);
        assert_eq!(fmi2DoStep(c, t, h, 1), fmi2Status_fmi2OK);
        assert_eq!(fmi2GetReal(c, outputs.as_ptr(), outputs.len(), values.as_mut_ptr()), fmi2Status_fmi2OK);
        let in_step = count() - before;
        (values.iter().sum::<f64>(), in_step)
    }
}

#[test]
fn c_abi_communication_steps_allocate_nothing() {
    let _turn = one_at_a_time();
    let outputs: Vec<u32> = real_outputs().iter().map(|&i| VARIABLES[i].value_reference).collect();
    assert!(outputs.len() >= 6 && outputs.len() <= 32, "{}", outputs.len());
    let callbacks = fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    };
    let name = CString::new("alloc").unwrap();
    let guid = CString::new(GUID).unwrap();
    for (cc, r, c_v, scale) in BEDS {
        unsafe {
            let c = fmi2Instantiate(name.as_ptr(), fmi2Type_fmi2CoSimulation, guid.as_ptr(), std::ptr::null(), &callbacks, 0, 0);
            assert!(!c.is_null());
            assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), fmi2Status_fmi2OK);
            let refs = [vr(Var::C), vr(Var::R), vr(Var::CV), vr(Var::SourceScale)];
            assert_eq!(fmi2SetReal(c, refs.as_ptr(), 4, [cc, r, c_v, scale].as_ptr()), fmi2Status_fmi2OK);
            assert_eq!(fmi2EnterInitializationMode(c), fmi2Status_fmi2OK);
            assert_eq!(fmi2ExitInitializationMode(c), fmi2Status_fmi2OK);
            let (h, mut t, mut sum, mut allocations) = (0.01, 0.0, 0.0, 0);
            sum += communication_step(c, t, h, 1.0, &outputs).0;
            t += h;
            // 3 s: several beats of the source
            for k in 0..300 {
                let (x, a) = communication_step(c, t, h, 2.0 + (k as f64 * 0.1).sin(), &outputs);
                sum += x;
                allocations += a;
                t += h;
            }
            assert!(sum.is_finite() && sum != 0.0, "{sum}");
            fmi2FreeInstance(c);
            assert_eq!(allocations, 0, "bed {cc} {r} {c_v} {scale}: {allocations} allocations in 300 communication steps");
        }
    }
}

#[test]
fn the_models_set_step_and_get_allocate_nothing() {
    let _turn = one_at_a_time();
    let outputs = real_outputs();
    let flow = Var::Flow as usize;
    for (cc, r, c_v, scale) in BEDS {
        let log = Logger::silent();
        let mut m = Windkessel::instantiate(None);
        let start =
            [(Var::C, cc), (Var::R, r), (Var::CV, c_v), (Var::SourceScale, scale)].map(|(v, x)| (v as usize, Value::Real(x)));
        m.set(&start, Phase::Setup, &log).unwrap();
        m.setup_experiment(0.0, None, &log).unwrap();
        m.exit_initialization(&log).unwrap();
        let mut sum = 0.0;
        let mut step = |m: &mut Windkessel, q: f64| {
            m.set(&[(flow, Value::Real(q))], Phase::Running, &log).unwrap();
            let t = m.time();
            m.do_step(t, 0.01, &log).unwrap();
            for &i in &outputs {
                match m.get(i, &log).unwrap() {
                    Value::Real(x) => sum += x,
                    v => panic!("{}: {v:?}", VARIABLES[i].name),
                }
            }
        };
        step(&mut m, 1.0);
        let before = count();
        for k in 0..300 {
            step(&mut m, 2.0 + (k as f64 * 0.1).sin());
        }
        let after = count();
        assert!(sum.is_finite() && sum != 0.0);
        assert_eq!(
            after - before,
            0,
            "bed {cc} {r} {c_v} {scale}: {} allocations in 300 steps with their set and gets",
            after - before
        );
    }
}
