//! Derivatives and what a co-simulation FMU of this layer refuses: directional
//! derivatives where the model provides none, input and output derivatives (the
//! capability flags say none), and the model-exchange functions.

use fmi_sys::fmi2::*;

use super::get_set::find;
use super::{
    entry, report, MASK_ANY, MASK_DIRECTIONAL_DERIVATIVE, MASK_GET_REAL_OUTPUT_DERIVATIVES, MASK_SET_REAL_INPUT_DERIVATIVES,
};
use crate::variables::{Causality, VarType};
use crate::{FmiModel, Status};

/// fmi2GetDirectionalDerivative: refused unless the model's XML says
/// providesDirectionalDerivative="true"; then every reference must name a Real
/// variable (unknowns outputs, knowns inputs), and the model computes the
/// derivatives (`FmiModel::directional_derivative`); `dvUnknown` is written only
/// when all of them succeeded.
///
/// # Safety
/// As [`entry`]; the arrays hold `n_unknown` and `n_known` elements.
pub unsafe fn get_directional_derivative<M: FmiModel>(
    c: fmi2Component,
    v_unknown: *const fmi2ValueReference,
    n_unknown: usize,
    v_known: *const fmi2ValueReference,
    n_known: usize,
    dv_known: *const fmi2Real,
    dv_unknown: *mut fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2GetDirectionalDerivative";
    unsafe {
        entry::<M>(c, F, MASK_DIRECTIONAL_DERIVATIVE, |inst| {
            if !M::CAPABILITIES.provides_directional_derivative {
                let why = M::WHY_NO_DIRECTIONAL_DERIVATIVE.map(|w| format!(" ({w})")).unwrap_or_default();
                inst.logger.error(&format!("{F}: not supported: providesDirectionalDerivative=\"false\"{why}"));
                return Status::Error;
            }
            if (n_unknown > 0 && (v_unknown.is_null() || dv_unknown.is_null()))
                || (n_known > 0 && (v_known.is_null() || dv_known.is_null()))
            {
                inst.logger.error(&format!("{F}: an argument array is NULL (nUnknown = {n_unknown}, nKnown = {n_known})"));
                return Status::Error;
            }
            let refs = |p: *const fmi2ValueReference, n: usize| if n == 0 { &[][..] } else { std::slice::from_raw_parts(p, n) };
            let logger = &inst.logger;
            // the indices into the instance's buffers, kept between calls
            let lookup = |vrs: &[fmi2ValueReference], causality: Causality, what: &str, out: &mut Vec<usize>| -> bool {
                out.clear();
                for &r in vrs {
                    match find::<M>(VarType::Real, r) {
                        Some(i) if M::variables()[i].causality == causality => out.push(i),
                        Some(i) => {
                            logger.error(&format!("{F}: `{}` (value reference {r}) is not {what}", M::variables()[i].name));
                            return false;
                        }
                        None => {
                            logger.error(&format!("{F}: unknown value reference {r}: no Real variable has it"));
                            return false;
                        }
                    }
                }
                true
            };
            let b = &mut inst.buffers;
            if !lookup(refs(v_unknown, n_unknown), Causality::Output, "an output (the unknowns are outputs)", &mut b.unknown)
                || !lookup(refs(v_known, n_known), Causality::Input, "an input (the knowns are inputs)", &mut b.known)
            {
                return Status::Error;
            }
            let seed = if n_known == 0 { &[][..] } else { std::slice::from_raw_parts(dv_known, n_known) };
            b.reals.clear();
            b.reals.resize(n_unknown, 0.0);
            match inst.model.directional_derivative(&b.unknown, &b.known, seed, &mut b.reals) {
                Ok(()) => {
                    for (k, x) in b.reals.iter().enumerate() {
                        *dv_unknown.add(k) = *x;
                    }
                    Status::Ok
                }
                Err(e) => report(&inst.logger, F, e),
            }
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
