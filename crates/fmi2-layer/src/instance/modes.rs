//! The states of the co-simulation state machine (FMI 2.0 section 4.2.4), the
//! bit masks of the states each function is allowed in, and what a state means
//! for the model (its [`Phase`]).

use crate::Phase;

/// The states of the co-simulation state machine. `stepInProgress` and
/// `stepCanceled` are never entered: fmi2DoStep is synchronous.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
    Fatal,
}

pub const INSTANTIATED: u32 = 1;
pub const INITIALIZATION_MODE: u32 = 2;
pub const STEP_COMPLETE: u32 = 4;
pub const STEP_FAILED: u32 = 8;
pub const TERMINATED: u32 = 16;
pub const ERROR: u32 = 32;
pub const FATAL: u32 = 64;
/// Never entered (asynchronous steps are not supported).
pub const STEP_IN_PROGRESS: u32 = 128;

impl Mode {
    pub fn bit(self) -> u32 {
        match self {
            Mode::Instantiated => INSTANTIATED,
            Mode::InitializationMode => INITIALIZATION_MODE,
            Mode::StepComplete => STEP_COMPLETE,
            Mode::StepFailed => STEP_FAILED,
            Mode::Terminated => TERMINATED,
            Mode::Error => ERROR,
            Mode::Fatal => FATAL,
        }
    }
    pub fn name(self) -> &'static str {
        match self {
            Mode::Instantiated => "instantiated",
            Mode::InitializationMode => "initializationMode",
            Mode::StepComplete => "stepComplete",
            Mode::StepFailed => "stepFailed",
            Mode::Terminated => "terminated",
            Mode::Error => "error",
            Mode::Fatal => "fatal",
        }
    }
    pub(super) fn to_byte(self) -> u8 {
        self.bit().trailing_zeros() as u8
    }
    pub(super) fn from_byte(b: u8) -> Option<Mode> {
        [
            Mode::Instantiated,
            Mode::InitializationMode,
            Mode::StepComplete,
            Mode::StepFailed,
            Mode::Terminated,
            Mode::Error,
            Mode::Fatal,
        ]
        .into_iter()
        .find(|m| m.to_byte() == b)
    }
}

/// The states a mask allows, by name, for the message that refuses a call.
pub(super) fn mask_names(mask: u32) -> String {
    let mut names: Vec<&str> =
        [Mode::Instantiated, Mode::InitializationMode, Mode::StepComplete, Mode::StepFailed, Mode::Terminated, Mode::Error]
            .into_iter()
            .filter(|m| mask & m.bit() != 0)
            .map(|m| m.name())
            .collect();
    if mask & STEP_IN_PROGRESS != 0 {
        names.push("stepInProgress, which this FMU never enters: fmi2DoStep never returns fmi2Pending");
    }
    names.join(", ")
}

// Allowed states, as in FMI 2.0's table for co-simulation (and Reference FMUs).
pub const MASK_SET_DEBUG_LOGGING: u32 = INSTANTIATED | INITIALIZATION_MODE | STEP_COMPLETE | STEP_FAILED | TERMINATED | ERROR;
pub const MASK_SETUP_EXPERIMENT: u32 = INSTANTIATED;
pub const MASK_ENTER_INITIALIZATION_MODE: u32 = INSTANTIATED;
pub const MASK_EXIT_INITIALIZATION_MODE: u32 = INITIALIZATION_MODE;
pub const MASK_TERMINATE: u32 = STEP_COMPLETE | STEP_FAILED;
pub const MASK_RESET: u32 = INSTANTIATED | INITIALIZATION_MODE | STEP_COMPLETE | STEP_FAILED | TERMINATED | ERROR;
pub const MASK_GET: u32 = INITIALIZATION_MODE | STEP_COMPLETE | STEP_FAILED | TERMINATED | ERROR;
pub const MASK_SET: u32 = INSTANTIATED | INITIALIZATION_MODE | STEP_COMPLETE;
pub const MASK_FMU_STATE: u32 = INSTANTIATED | INITIALIZATION_MODE | STEP_COMPLETE | STEP_FAILED | TERMINATED | ERROR;
pub const MASK_DIRECTIONAL_DERIVATIVE: u32 = INITIALIZATION_MODE | STEP_COMPLETE | STEP_FAILED | TERMINATED | ERROR;
pub const MASK_SET_REAL_INPUT_DERIVATIVES: u32 = INSTANTIATED | INITIALIZATION_MODE | STEP_COMPLETE;
pub const MASK_GET_REAL_OUTPUT_DERIVATIVES: u32 = STEP_COMPLETE | STEP_FAILED | TERMINATED | ERROR;
pub const MASK_DO_STEP: u32 = STEP_COMPLETE;
pub const MASK_CANCEL_STEP: u32 = STEP_IN_PROGRESS;
pub const MASK_GET_STATUS: u32 = STEP_COMPLETE | STEP_FAILED | TERMINATED;
pub const MASK_ANY: u32 = INSTANTIATED | INITIALIZATION_MODE | STEP_COMPLETE | STEP_FAILED | TERMINATED | ERROR;

/// Where a state machine state stands for the model: before the end of
/// initialization (fixed parameters may change) or after.
pub(super) fn phase_of(mode: Mode) -> Phase {
    match mode {
        Mode::Instantiated | Mode::InitializationMode => Phase::Setup,
        _ => Phase::Running,
    }
}
