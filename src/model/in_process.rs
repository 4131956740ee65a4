//! A TubePump FMU instance in this process, through the exported C ABI: what
//! the bench (`tubepump bench`) and the FMU examples time against the core.

use crate::fmi::export::*;
use crate::model::table::VARIABLES;
use fmi_sys::fmi2::*;
use std::ffi::CString;

/// The value reference of the variable `name`.
pub fn vr(name: &str) -> Result<u32, String> {
    VARIABLES
        .iter()
        .find(|v| v.name == name)
        .map(|v| v.value_reference)
        .ok_or_else(|| format!("the FMU has no variable `{name}`"))
}

/// The value references of every Real output, in the table's order (what an
/// importer reads after each step).
pub fn real_outputs() -> Vec<u32> {
    VARIABLES.iter().filter(|v| v.is_real_output()).map(|v| v.value_reference).collect()
}

/// `Ok` for fmi2OK, else an error naming the call and the scene.
pub fn ok(status: fmi2Status, call: &str, label: &str) -> Result<(), String> {
    if status == fmi2Status_fmi2OK {
        Ok(())
    } else {
        Err(format!("{call} returned status {status} on scene {label}"))
    }
}

/// An instance of `scene` (a built-in scene's name or a scene's JSON text) on
/// one thread, initialized at t = 0, without a logger; `label` names it in
/// errors. The caller frees it with `fmi2FreeInstance`.
///
/// # Safety
/// The returned component is only valid for this library's exported functions
/// until it is freed, once.
pub unsafe fn instance(label: &str, scene: &str) -> Result<fmi2Component, String> {
    let instance_name = CString::new("in_process").expect("no NUL");
    let guid = CString::new(crate::model::table::GUID).expect("no NUL");
    let cb = fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    };
    let scene = CString::new(scene).map_err(|_| "the scene holds a NUL".to_string())?;
    let (scene_vr, threads_vr) = (vr("scene")?, vr("threads")?);
    unsafe {
        let c = fmi2Instantiate(instance_name.as_ptr(), fmi2Type_fmi2CoSimulation, guid.as_ptr(), std::ptr::null(), &cb, 0, 0);
        if c.is_null() {
            return Err("fmi2Instantiate returned NULL".into());
        }
        let steps = || -> Result<(), String> {
            ok(fmi2SetString(c, &scene_vr, 1, &scene.as_ptr()), "fmi2SetString(scene)", label)?;
            ok(fmi2SetInteger(c, &threads_vr, 1, &1), "fmi2SetInteger(threads)", label)?;
            ok(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), "fmi2SetupExperiment", label)?;
            ok(fmi2EnterInitializationMode(c), "fmi2EnterInitializationMode", label)?;
            ok(fmi2ExitInitializationMode(c), "fmi2ExitInitializationMode", label)
        };
        match steps() {
            Ok(()) => Ok(c),
            Err(e) => {
                fmi2FreeInstance(c);
                Err(e)
            }
        }
    }
}
