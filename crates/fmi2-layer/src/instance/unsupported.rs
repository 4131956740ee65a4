//! What a co-simulation FMU of this layer refuses: derivatives (the capability
//! flags say none are provided) and the model-exchange functions.

use fmi_sys::fmi2::*;

use super::{entry, MASK_ANY, MASK_DIRECTIONAL_DERIVATIVE, MASK_GET_REAL_OUTPUT_DERIVATIVES, MASK_SET_REAL_INPUT_DERIVATIVES};
use crate::{FmiModel, Status};

/// # Safety
/// As [`entry`].
pub unsafe fn get_directional_derivative<M: FmiModel>(c: fmi2Component) -> fmi2Status {
    const F: &str = "fmi2GetDirectionalDerivative";
    unsafe {
        entry::<M>(c, F, MASK_DIRECTIONAL_DERIVATIVE, |inst| {
            let why = M::WHY_NO_DIRECTIONAL_DERIVATIVE.map(|w| format!(" ({w})")).unwrap_or_default();
            inst.logger.error(&format!("{F}: not supported: providesDirectionalDerivative=\"false\"{why}"));
            Status::Error
        })
    }
}

/// # Safety
/// As [`entry`].
pub unsafe fn set_real_input_derivatives<M: FmiModel>(c: fmi2Component) -> fmi2Status {
    const F: &str = "fmi2SetRealInputDerivatives";
    unsafe {
        entry::<M>(c, F, MASK_SET_REAL_INPUT_DERIVATIVES, |inst| {
            inst.logger.error(&format!(
                "{F}: not supported: canInterpolateInputs=\"false\" (inputs are held constant over a communication step)"
            ));
            Status::Error
        })
    }
}

/// # Safety
/// As [`entry`].
pub unsafe fn get_real_output_derivatives<M: FmiModel>(c: fmi2Component) -> fmi2Status {
    const F: &str = "fmi2GetRealOutputDerivatives";
    unsafe {
        entry::<M>(c, F, MASK_GET_REAL_OUTPUT_DERIVATIVES, |inst| {
            inst.logger.error(&format!("{F}: not supported: maxOutputDerivativeOrder=\"0\""));
            Status::Error
        })
    }
}

/// The model-exchange functions: exported so that importers which resolve every
/// FMI 2.0 symbol can load the library; each answers fmi2Error.
///
/// # Safety
/// As [`entry`].
pub unsafe fn model_exchange_only<M: FmiModel>(c: fmi2Component, fname: &'static str) -> fmi2Status {
    unsafe {
        entry::<M>(c, fname, MASK_ANY, |inst| {
            inst.logger
                .error(&format!("{fname}: model exchange is not supported: {} is a co-simulation FMU", M::MODEL_IDENTIFIER));
            Status::Error
        })
    }
}
