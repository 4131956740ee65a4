//! The instance and its state machine (FMI 2.0 section 4.2.4), and the body of every
//! FMI function, generic over the model. Each entry point: checks the instance
//! pointer, refuses a call the current state does not allow (fmi2Error, logged),
//! checks its arguments, and runs inside `catch_unwind`, so that no panic crosses
//! the C boundary (a caught panic is logged and answers fmi2Fatal).
//!
//! One concern a file (as rust-fmi's `fmi-export/src/fmi3/instance/`):
//! `modes` (states and the masks of allowed calls), `state_format` and
//! `fmu_state` (FMU states: their serialized form, and the six functions),
//! `get_set`, `lifecycle` (instantiate to reset), `step`, `status`, and
//! `unsupported` (derivatives, model exchange). This file holds the instance
//! and [`entry`], the frame every call runs in.

use std::ffi::{c_char, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;

use fmi_sys::fmi2::*;

use crate::logger::Logger;
use crate::text::short;
use crate::{FmiModel, ModelError, Status, Value};

mod fmu_state;
mod get_set;
mod lifecycle;
mod modes;
mod state_format;
mod status;
mod step;
mod unsupported;

pub use fmu_state::*;
pub use get_set::{get, set, Boolean, CType, Integer, Real, Text};
pub use lifecycle::*;
pub use modes::*;
pub use state_format::{read_serialized_state, write_serialized_state, FmuState, SERIALIZED_STATE_MAGIC};
pub use status::*;
pub use step::*;
pub use unsupported::*;

/// One FMU instance (the `fmi2Component`): the model, where its state machine
/// stands, and its logger.
pub struct Instance<M: FmiModel> {
    mode: Mode,
    pub logger: Logger,
    model: M,
    resources: Option<PathBuf>,
    last_successful_time: f64,
    /// What the last fmi2GetString handed out (valid until the next call).
    strings: Vec<CString>,
    /// What the get, set and derivative calls gather before they answer, kept
    /// so that a call after the first allocates nothing (a master calls them
    /// every communication step).
    buffers: Buffers,
}

/// The reusable buffers of an [`Instance`]'s calls (cleared, never shrunk).
#[derive(Default)]
pub struct Buffers {
    pub reals: Vec<fmi2Real>,
    /// fmi2Integer and fmi2Boolean (both C ints)
    pub ints: Vec<fmi2Integer>,
    pub strings: Vec<fmi2String>,
    pub values: Vec<Value>,
    pub items: Vec<(usize, Value)>,
    pub unknown: Vec<usize>,
    pub known: Vec<usize>,
}

fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        s.to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic".into()
    }
}

/// Runs `body` on the instance if the state machine allows `fname` now; catches panics.
///
/// # Safety
/// `c` is null or a pointer returned by [`instantiate`] and not yet freed.
unsafe fn entry<M: FmiModel>(
    c: fmi2Component,
    fname: &'static str,
    mask: u32,
    body: impl FnOnce(&mut Instance<M>) -> Status,
) -> fmi2Status {
    if c.is_null() {
        return Status::Error.to_c();
    }
    let ptr = c as *mut Instance<M>;
    let result = catch_unwind(AssertUnwindSafe(|| {
        let inst = unsafe { &mut *ptr };
        if inst.mode == Mode::Fatal {
            inst.logger.status(
                Status::Fatal,
                &format!("{fname}: this instance had a fatal error before; only fmi2FreeInstance may be called"),
            );
            inst.logger.call(|| format!("{fname} -> fmi2Fatal (refused in state fatal)"));
            return Status::Fatal;
        }
        if inst.mode.bit() & mask == 0 {
            inst.logger.error(&format!(
                "{fname}: illegal call sequence: not allowed in state {} (allowed in: {})",
                inst.mode.name(),
                mask_names(mask)
            ));
            // logCalls lists every call, the refused ones too
            inst.logger.call(|| format!("{fname} -> fmi2Error (refused in state {})", inst.mode.name()));
            return Status::Error;
        }
        let status = body(inst);
        inst.logger.call(|| format!("{fname} -> {}", status.name()));
        status
    }));
    match result {
        Ok(s) => s.to_c(),
        Err(payload) => {
            let text = panic_text(payload.as_ref());
            // The instance may be half-updated: nothing but fmi2FreeInstance from now on.
            let _ = catch_unwind(AssertUnwindSafe(|| {
                let inst = unsafe { &mut *ptr };
                inst.mode = Mode::Fatal;
                inst.logger.status(
                    Status::Fatal,
                    &format!("{fname}: internal error (panic: {text}); the instance is unusable, free it"),
                );
            }));
            Status::Fatal.to_c()
        }
    }
}

/// Logs a model error and passes its status on.
fn report(logger: &Logger, fname: &str, e: ModelError) -> Status {
    logger.status(e.status, &format!("{fname}: {}", e.message));
    e.status
}

/// A C string argument, or why it is not one ("NULL", "not valid UTF-8 ...").
unsafe fn c_text<'a>(p: *const c_char) -> Result<&'a str, String> {
    if p.is_null() {
        return Err("NULL".into());
    }
    let bytes = unsafe { CStr::from_ptr(p) }.to_bytes();
    std::str::from_utf8(bytes).map_err(|e| {
        format!("not valid UTF-8 (byte {} of {}: {})", e.valid_up_to(), bytes.len(), short(&String::from_utf8_lossy(bytes)))
    })
}

unsafe fn c_str<'a>(p: *const c_char) -> Option<&'a str> {
    unsafe { c_text(p) }.ok()
}
