//! The six functions of FMU states: fmi2GetFMUstate, fmi2SetFMUstate,
//! fmi2FreeFMUstate, fmi2SerializedFMUstateSize, fmi2SerializeFMUstate,
//! fmi2DeSerializeFMUstate (the format is `state_format`'s).

use fmi_sys::fmi2::*;

use super::{entry, phase_of, report, FmuState, Instance, Mode, MASK_FMU_STATE};
use crate::{FmiModel, ModelError, Status};

fn check_capability<M: FmiModel>(inst: &Instance<M>, fname: &str, serialize: bool) -> bool {
    let caps = M::CAPABILITIES;
    if !caps.can_get_and_set_fmu_state || (serialize && !caps.can_serialize_fmu_state) {
        inst.logger.error(&format!("{fname}: not supported by this FMU (see its capability flags)"));
        return false;
    }
    true
}

/// # Safety
/// As [`entry`]; `state` points to a state pointer (null, or one of ours to reuse).
pub unsafe fn get_fmu_state<M: FmiModel>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    const F: &str = "fmi2GetFMUstate";
    unsafe {
        entry::<M>(c, F, MASK_FMU_STATE, |inst| {
            if !check_capability(inst, F, false) {
                return Status::Error;
            }
            if state.is_null() {
                inst.logger.error(&format!("{F}: argument FMUstate is NULL"));
                return Status::Error;
            }
            let snapshot = match inst.model.save(&inst.logger) {
                Ok(s) => s,
                Err(e) => return report(&inst.logger, F, e),
            };
            let new = FmuState { mode: inst.mode, last_successful_time: inst.last_successful_time, model: snapshot, bytes: None };
            if (*state).is_null() {
                *state = Box::into_raw(Box::new(new)) as fmi2FMUstate;
            } else {
                // FMI 2.0: a non-NULL pointer is a state of ours to overwrite.
                *((*state) as *mut FmuState<M::Snapshot>) = new;
            }
            Status::Ok
        })
    }
}

/// # Safety
/// As [`entry`]; `state` is a state of this FMU.
pub unsafe fn set_fmu_state<M: FmiModel>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    const F: &str = "fmi2SetFMUstate";
    unsafe {
        entry::<M>(c, F, MASK_FMU_STATE, |inst| {
            if !check_capability(inst, F, false) {
                return Status::Error;
            }
            if state.is_null() {
                inst.logger.error(&format!("{F}: argument FMUstate is NULL"));
                return Status::Error;
            }
            let s = &*(state as *const FmuState<M::Snapshot>);
            if s.mode == Mode::Fatal {
                inst.logger.error(&format!("{F}: the state is of an instance in the fatal state: it cannot be restored"));
                return Status::Error;
            }
            if let Err(m) = super::state_format::check_time::<M>(&s.model, s.last_successful_time) {
                inst.logger.error(&format!("{F}: {m}; the state is refused"));
                return Status::Error;
            }
            match inst.model.restore(&s.model, phase_of(s.mode), &inst.logger) {
                Ok(()) => {
                    inst.mode = s.mode;
                    inst.last_successful_time = s.last_successful_time;
                    inst.logger.event(&format!("{F}: back at t = {} s, state {}", inst.model.time(), s.mode.name()));
                    Status::Ok
                }
                Err(e) => report(&inst.logger, F, e),
            }
        })
    }
}

/// # Safety
/// As [`entry`]; `state` points to a state pointer of this FMU (or null).
pub unsafe fn free_fmu_state<M: FmiModel>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    const F: &str = "fmi2FreeFMUstate";
    unsafe {
        entry::<M>(c, F, MASK_FMU_STATE, |_inst| {
            if !state.is_null() && !(*state).is_null() {
                drop(Box::from_raw((*state) as *mut FmuState<M::Snapshot>));
                *state = std::ptr::null_mut();
            }
            Status::Ok
        })
    }
}

/// # Safety
/// As [`entry`]; `state` is a state of this FMU, `size` a valid pointer.
pub unsafe fn serialized_fmu_state_size<M: FmiModel>(c: fmi2Component, state: fmi2FMUstate, size: *mut usize) -> fmi2Status {
    const F: &str = "fmi2SerializedFMUstateSize";
    unsafe {
        entry::<M>(c, F, MASK_FMU_STATE, |inst| {
            if !check_capability(inst, F, true) {
                return Status::Error;
            }
            if state.is_null() || size.is_null() {
                inst.logger.error(&format!("{F}: argument FMUstate or size is NULL"));
                return Status::Error;
            }
            let s = &mut *(state as *mut FmuState<M::Snapshot>);
            *size = s.serialized::<M>().len();
            Status::Ok
        })
    }
}

/// # Safety
/// As [`entry`]; `buffer` holds `size` bytes.
pub unsafe fn serialize_fmu_state<M: FmiModel>(
    c: fmi2Component,
    state: fmi2FMUstate,
    buffer: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    const F: &str = "fmi2SerializeFMUstate";
    unsafe {
        entry::<M>(c, F, MASK_FMU_STATE, |inst| {
            if !check_capability(inst, F, true) {
                return Status::Error;
            }
            if state.is_null() || buffer.is_null() {
                inst.logger.error(&format!("{F}: argument FMUstate or serializedState is NULL"));
                return Status::Error;
            }
            let s = &mut *(state as *mut FmuState<M::Snapshot>);
            let bytes = s.serialized::<M>();
            if size < bytes.len() {
                inst.logger.error(&format!(
                    "{F}: the buffer has {size} bytes but the state needs {} (ask fmi2SerializedFMUstateSize)",
                    bytes.len()
                ));
                return Status::Error;
            }
            std::ptr::copy_nonoverlapping(bytes.as_ptr(), buffer as *mut u8, bytes.len());
            Status::Ok
        })
    }
}

/// # Safety
/// As [`entry`]; `buffer` holds `size` bytes; `state` points to a state pointer.
pub unsafe fn deserialize_fmu_state<M: FmiModel>(
    c: fmi2Component,
    buffer: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    const F: &str = "fmi2DeSerializeFMUstate";
    unsafe {
        entry::<M>(c, F, MASK_FMU_STATE, |inst| {
            if !check_capability(inst, F, true) {
                return Status::Error;
            }
            if buffer.is_null() || state.is_null() {
                inst.logger.error(&format!("{F}: argument serializedState or FMUstate is NULL"));
                return Status::Error;
            }
            let bytes = std::slice::from_raw_parts(buffer as *const u8, size);
            let new = match FmuState::<M::Snapshot>::from_bytes::<M>(bytes) {
                Ok(s) => s,
                Err(m) => {
                    inst.logger.error(&format!("{F}: {m}; the state is refused"));
                    return Status::Error;
                }
            };
            if let Err(e) = inst.model.check_snapshot(&new.model, phase_of(new.mode)) {
                return report(&inst.logger, F, ModelError { message: format!("{}; the state is refused", e.message), ..e });
            }
            if (*state).is_null() {
                *state = Box::into_raw(Box::new(new)) as fmi2FMUstate;
            } else {
                *((*state) as *mut FmuState<M::Snapshot>) = new;
            }
            Status::Ok
        })
    }
}
