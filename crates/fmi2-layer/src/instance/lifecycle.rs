//! Creation, destruction and logging (fmi2Instantiate, fmi2FreeInstance,
//! fmi2SetDebugLogging), then initialization, termination and reset.

use std::ffi::{c_char, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};

use fmi_sys::fmi2::*;

use super::{c_str, c_text, entry, report, Buffers, Instance, Mode};
use super::{
    MASK_ENTER_INITIALIZATION_MODE, MASK_EXIT_INITIALIZATION_MODE, MASK_RESET, MASK_SETUP_EXPERIMENT, MASK_SET_DEBUG_LOGGING,
    MASK_TERMINATE,
};
use crate::logger::Logger;
use crate::text::{num, short};
use crate::{uri, FmiModel, Status};

pub fn get_types_platform() -> *const c_char {
    fmi2TypesPlatform.as_ptr() as *const c_char
}

pub fn get_version() -> *const c_char {
    fmi2Version.as_ptr() as *const c_char
}

/// fmi2Instantiate: checks the type (co-simulation only) and the guid, reads the
/// resources location, and creates an instance holding the start values.
///
/// # Safety
/// The pointers are null or valid C strings / a valid callback struct.
pub unsafe fn instantiate<M: FmiModel>(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    guid: fmi2String,
    resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let result = catch_unwind(AssertUnwindSafe(|| {
        if functions.is_null() {
            return std::ptr::null_mut();
        }
        let f = unsafe { &*functions };
        let name = unsafe { c_text(instance_name) };
        // The logger needs a name even when the one given is refused: the bytes as
        // they are (lossy) if it has any, else the model identifier.
        let shown = match &name {
            Ok(n) if !n.is_empty() => n.to_string(),
            Err(_) if !instance_name.is_null() => {
                String::from_utf8_lossy(unsafe { CStr::from_ptr(instance_name) }.to_bytes()).into_owned()
            }
            _ => M::MODEL_IDENTIFIER.to_string(),
        };
        let logger = Logger::new(f.logger, f.componentEnvironment, &shown, M::LOG_CATEGORIES, logging_on != 0);
        let name = match name {
            Ok("") => {
                logger.error("fmi2Instantiate: instanceName is empty: it must be a non-empty string");
                return std::ptr::null_mut();
            }
            Ok(n) => n,
            Err(why) => {
                logger.error(&format!("fmi2Instantiate: instanceName is {why}: it must be a non-empty UTF-8 string"));
                return std::ptr::null_mut();
            }
        };
        if fmu_type != fmi2Type_fmi2CoSimulation {
            logger.error(&format!(
                "fmi2Instantiate: fmuType {fmu_type} not supported: {} is a co-simulation FMU only (fmi2CoSimulation = 1)",
                M::MODEL_IDENTIFIER
            ));
            return std::ptr::null_mut();
        }
        let given = match unsafe { c_text(guid) } {
            Ok(g) => g,
            Err(why) => {
                logger.error(&format!("fmi2Instantiate: fmuGUID is {why}; this binary's guid is {}", M::GUID));
                return std::ptr::null_mut();
            }
        };
        if given != M::GUID {
            logger.error(&format!(
                "fmi2Instantiate: guid {} does not match this binary's {} (modelDescription.xml and binary do not belong together)",
                short(given),
                M::GUID
            ));
            return std::ptr::null_mut();
        }
        let location = match unsafe { c_text(resource_location) } {
            Ok(l) => Some(l),
            Err(why) if !resource_location.is_null() => {
                logger.status(
                    Status::Warning,
                    &format!(
                        "fmi2Instantiate: fmuResourceLocation is {why}; {} in the FMU's resources cannot be read",
                        M::RESOURCES_HOLD
                    ),
                );
                None
            }
            Err(_) => None,
        };
        let resources = location.and_then(uri::resource_path);
        if location.is_some_and(|l| !l.is_empty()) && resources.is_none() {
            logger.status(
                Status::Warning,
                &format!(
                    "fmi2Instantiate: fmuResourceLocation {} is not a local file URI; {} in the FMU's resources cannot be read",
                    short(location.unwrap_or("")),
                    M::RESOURCES_HOLD
                ),
            );
        }
        logger.event(&format!(
            "fmi2Instantiate: instance {} of {}, resources at {}",
            short(name),
            M::MODEL_IDENTIFIER,
            match &resources {
                Some(p) => p.display().to_string(),
                None => "none (no local fmuResourceLocation)".into(),
            }
        ));
        let inst = Box::new(Instance::<M> {
            mode: Mode::Instantiated,
            logger,
            model: M::instantiate(resources.clone()),
            resources,
            last_successful_time: 0.0,
            strings: Vec::new(),
            buffers: Buffers::default(),
        });
        Box::into_raw(inst) as fmi2Component
    }));
    result.unwrap_or(std::ptr::null_mut())
}

/// # Safety
/// `c` is null or an instance not yet freed.
pub unsafe fn free_instance<M: FmiModel>(c: fmi2Component) {
    if c.is_null() {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        let inst = unsafe { Box::from_raw(c as *mut Instance<M>) };
        inst.logger.call(|| "fmi2FreeInstance".into());
        drop(inst);
    }));
}

/// # Safety
/// As [`entry`]; `categories` holds `n` C strings when `n > 0`.
pub unsafe fn set_debug_logging<M: FmiModel>(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    unsafe {
        entry::<M>(c, "fmi2SetDebugLogging", MASK_SET_DEBUG_LOGGING, |inst| {
            if n > 0 && categories.is_null() {
                inst.logger.error("fmi2SetDebugLogging: categories is NULL but nCategories > 0");
                return Status::Error;
            }
            let mut names = Vec::with_capacity(n);
            for i in 0..n {
                match c_str(*categories.add(i)) {
                    Some(s) => names.push(s.to_string()),
                    None => {
                        inst.logger.error(&format!("fmi2SetDebugLogging: category {i} is NULL or not UTF-8"));
                        return Status::Error;
                    }
                }
            }
            match inst.logger.set_debug_logging(logging_on != 0, &names) {
                Ok(()) => Status::Ok,
                Err(m) => {
                    inst.logger.error(&format!("fmi2SetDebugLogging: {m}"));
                    Status::Error
                }
            }
        })
    }
}

// ---------------------------------------------------------------------------
// Initialization, termination, reset

/// # Safety
/// As [`entry`].
pub unsafe fn setup_experiment<M: FmiModel>(
    c: fmi2Component,
    _tolerance_defined: fmi2Boolean,
    _tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    unsafe {
        entry::<M>(c, "fmi2SetupExperiment", MASK_SETUP_EXPERIMENT, |inst| {
            if !start_time.is_finite() {
                inst.logger.error(&format!("fmi2SetupExperiment: startTime {} must be a finite number", num(start_time)));
                return Status::Error;
            }
            let stop = if stop_time_defined != 0 { Some(stop_time) } else { None };
            if let Some(s) = stop {
                if !(s.is_finite() && s >= start_time) {
                    inst.logger.error(&format!(
                        "fmi2SetupExperiment: stopTime {} must be a finite number >= startTime {}",
                        num(s),
                        num(start_time)
                    ));
                    return Status::Error;
                }
            }
            match inst.model.setup_experiment(start_time, stop, &inst.logger) {
                Ok(()) => {
                    inst.last_successful_time = start_time;
                    Status::Ok
                }
                Err(e) => report(&inst.logger, "fmi2SetupExperiment", e),
            }
        })
    }
}

/// # Safety
/// As [`entry`].
pub unsafe fn enter_initialization_mode<M: FmiModel>(c: fmi2Component) -> fmi2Status {
    unsafe {
        entry::<M>(c, "fmi2EnterInitializationMode", MASK_ENTER_INITIALIZATION_MODE, |inst| {
            inst.mode = Mode::InitializationMode;
            Status::Ok
        })
    }
}

/// # Safety
/// As [`entry`].
pub unsafe fn exit_initialization_mode<M: FmiModel>(c: fmi2Component) -> fmi2Status {
    unsafe {
        entry::<M>(c, "fmi2ExitInitializationMode", MASK_EXIT_INITIALIZATION_MODE, |inst| {
            match inst.model.exit_initialization(&inst.logger) {
                Ok(()) => {
                    inst.mode = Mode::StepComplete;
                    inst.last_successful_time = inst.model.time();
                    Status::Ok
                }
                // The instance stays in initialization mode: fix the parameter, try again.
                Err(e) => report(&inst.logger, "fmi2ExitInitializationMode", e),
            }
        })
    }
}

/// # Safety
/// As [`entry`].
pub unsafe fn terminate<M: FmiModel>(c: fmi2Component) -> fmi2Status {
    unsafe {
        entry::<M>(c, "fmi2Terminate", MASK_TERMINATE, |inst| {
            inst.mode = Mode::Terminated;
            Status::Ok
        })
    }
}

/// # Safety
/// As [`entry`].
pub unsafe fn reset<M: FmiModel>(c: fmi2Component) -> fmi2Status {
    unsafe {
        entry::<M>(c, "fmi2Reset", MASK_RESET, |inst| {
            inst.model = M::instantiate(inst.resources.clone());
            inst.mode = Mode::Instantiated;
            inst.last_successful_time = 0.0;
            inst.strings.clear();
            Status::Ok
        })
    }
}
