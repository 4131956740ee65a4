//! The status getters (fmi2Get*Status): the last successful time and
//! fmi2Terminated; the rest have nothing to say for a synchronous FMU.

#![allow(non_upper_case_globals)]

use fmi_sys::fmi2::*;

use super::{entry, Instance, MASK_GET_STATUS};
use crate::{FmiModel, Status};

fn status_kind_name(kind: fmi2StatusKind) -> String {
    match kind {
        fmi2StatusKind_fmi2DoStepStatus => "fmi2DoStepStatus".into(),
        fmi2StatusKind_fmi2PendingStatus => "fmi2PendingStatus".into(),
        fmi2StatusKind_fmi2LastSuccessfulTime => "fmi2LastSuccessfulTime".into(),
        fmi2StatusKind_fmi2Terminated => "fmi2Terminated".into(),
        k => format!("status kind {k}"),
    }
}

/// What the status getters answer when they have nothing: fmi2Discard ("not able
/// to return the required status information", FMI 2.0 section 4.2.3).
fn no_status<M: FmiModel>(inst: &Instance<M>, fname: &str, kind: fmi2StatusKind) -> Status {
    let why = match kind {
        fmi2StatusKind_fmi2DoStepStatus | fmi2StatusKind_fmi2PendingStatus => {
            "only meaningful after fmi2DoStep returned fmi2Pending, which this FMU never does"
        }
        fmi2StatusKind_fmi2LastSuccessfulTime => "ask fmi2GetRealStatus for it",
        fmi2StatusKind_fmi2Terminated => "ask fmi2GetBooleanStatus for it",
        _ => "no such status kind",
    };
    inst.logger.status(Status::Discard, &format!("{fname}({}): {why}", status_kind_name(kind)));
    Status::Discard
}

/// # Safety
/// As [`entry`]; `value` is a valid pointer.
pub unsafe fn get_status<M: FmiModel>(c: fmi2Component, kind: fmi2StatusKind, _value: *mut fmi2Status) -> fmi2Status {
    unsafe { entry::<M>(c, "fmi2GetStatus", MASK_GET_STATUS, |inst| no_status(inst, "fmi2GetStatus", kind)) }
}

/// fmi2LastSuccessfulTime: where the FMU stands (after fmi2Discard, the failed step's start).
///
/// # Safety
/// As [`entry`]; `value` is a valid pointer.
pub unsafe fn get_real_status<M: FmiModel>(c: fmi2Component, kind: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status {
    const F: &str = "fmi2GetRealStatus";
    unsafe {
        entry::<M>(c, F, MASK_GET_STATUS, |inst| {
            if kind != fmi2StatusKind_fmi2LastSuccessfulTime {
                return no_status(inst, F, kind);
            }
            if value.is_null() {
                inst.logger.error(&format!("{F}: argument value is NULL"));
                return Status::Error;
            }
            *value = inst.last_successful_time;
            Status::Ok
        })
    }
}

/// # Safety
/// As [`entry`].
pub unsafe fn get_integer_status<M: FmiModel>(c: fmi2Component, kind: fmi2StatusKind, _value: *mut fmi2Integer) -> fmi2Status {
    unsafe { entry::<M>(c, "fmi2GetIntegerStatus", MASK_GET_STATUS, |inst| no_status(inst, "fmi2GetIntegerStatus", kind)) }
}

/// fmi2Terminated: always false (a model of this layer never asks the master to stop).
///
/// # Safety
/// As [`entry`]; `value` is a valid pointer.
pub unsafe fn get_boolean_status<M: FmiModel>(c: fmi2Component, kind: fmi2StatusKind, value: *mut fmi2Boolean) -> fmi2Status {
    const F: &str = "fmi2GetBooleanStatus";
    unsafe {
        entry::<M>(c, F, MASK_GET_STATUS, |inst| {
            if kind != fmi2StatusKind_fmi2Terminated {
                return no_status(inst, F, kind);
            }
            if value.is_null() {
                inst.logger.error(&format!("{F}: argument value is NULL"));
                return Status::Error;
            }
            *value = fmi2False as fmi2Boolean;
            Status::Ok
        })
    }
}

/// # Safety
/// As [`entry`].
pub unsafe fn get_string_status<M: FmiModel>(c: fmi2Component, kind: fmi2StatusKind, _value: *mut fmi2String) -> fmi2Status {
    unsafe { entry::<M>(c, "fmi2GetStringStatus", MASK_GET_STATUS, |inst| no_status(inst, "fmi2GetStringStatus", kind)) }
}
