//! fmi2DoStep and fmi2CancelStep (steps are synchronous: never pending).

use fmi_sys::fmi2::*;

use super::{entry, report, Mode, MASK_CANCEL_STEP, MASK_DO_STEP};
use crate::text::num;
use crate::{FmiModel, Status};

/// fmi2DoStep: from `t` (which must be where the FMU stands) by `h` > 0. The model
/// takes its substeps; on fmi2Discard the FMU is back at `t` (stepFailed, and
/// fmi2LastSuccessfulTime says `t`).
///
/// # Safety
/// As [`entry`].
pub unsafe fn do_step<M: FmiModel>(c: fmi2Component, t: fmi2Real, h: fmi2Real, _no_set_prior: fmi2Boolean) -> fmi2Status {
    const F: &str = "fmi2DoStep";
    unsafe {
        entry::<M>(c, F, MASK_DO_STEP, |inst| {
            if !(h.is_finite() && h > 0.0) {
                inst.logger.error(&format!("{F}: communicationStepSize {} must be a finite number > 0", num(h)));
                return Status::Error;
            }
            let now = inst.model.time();
            let tol = 1e-8 * now.abs().max(1.0) + 1e-6 * h;
            if !t.is_finite() || (t - now).abs() > tol {
                inst.logger.error(&format!(
                    "{F}: currentCommunicationPoint {} is not where the FMU stands (t = {} s): steps must follow each other (fmi2SetFMUstate goes back)", num(t), num(now)
                ));
                return Status::Error;
            }
            inst.logger.call(|| format!("{F}(currentCommunicationPoint={}, communicationStepSize={})", num(t), num(h)));
            match inst.model.do_step(t, h, &inst.logger) {
                Ok(()) => {
                    inst.last_successful_time = inst.model.time();
                    Status::Ok
                }
                // refused before it started: nothing changed, the instance steps on
                Err(e) if e.refused => report(&inst.logger, F, e),
                Err(e) => {
                    inst.last_successful_time = inst.model.time();
                    inst.mode = match e.status {
                        Status::Discard => Mode::StepFailed,
                        Status::Fatal => Mode::Fatal,
                        Status::Error => Mode::Error,
                        _ => inst.mode,
                    };
                    report(&inst.logger, F, e)
                }
            }
        })
    }
}

/// # Safety
/// As [`entry`].
pub unsafe fn cancel_step<M: FmiModel>(c: fmi2Component) -> fmi2Status {
    unsafe { entry::<M>(c, "fmi2CancelStep", MASK_CANCEL_STEP, |_| Status::Error) }
}
