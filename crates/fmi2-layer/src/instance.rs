//! The instance and its state machine (FMI 2.0 section 4.2.4), and the body of every
//! FMI function, generic over the model. Each entry point: checks the instance
//! pointer, refuses a call the current state does not allow (fmi2Error, logged),
//! checks its arguments, and runs inside `catch_unwind`, so that no panic crosses
//! the C boundary (a caught panic is logged and answers fmi2Fatal).

#![allow(non_upper_case_globals)]

use std::ffi::{c_char, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;

use fmi_sys::fmi2::*;

use super::logger::Logger;
use super::text::num;
use super::variables::{Causality, VarType, Variability};
use super::{uri, FmiModel, ModelError, Phase, Status, Value};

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
    fn to_byte(self) -> u8 {
        self.bit().trailing_zeros() as u8
    }
    fn from_byte(b: u8) -> Option<Mode> {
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

fn mask_names(mask: u32) -> String {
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

pub struct Instance<M: FmiModel> {
    mode: Mode,
    pub logger: Logger,
    model: M,
    resources: Option<PathBuf>,
    last_successful_time: f64,
    /// What the last fmi2GetString handed out (valid until the next call).
    strings: Vec<CString>,
}

/// An FMU state: the model's snapshot and where the state machine stood.
pub struct FmuState<S> {
    mode: Mode,
    last_successful_time: f64,
    model: S,
    /// The serialized form, once asked for (fmi2SerializedFMUstateSize then
    /// fmi2SerializeFMUstate serialize once).
    bytes: Option<Vec<u8>>,
}

const STATE_MAGIC: &[u8; 8] = b"FMI2STAT";
/// Format 2: format 1 with the payload's length and a checksum in the header.
const STATE_FORMAT: u32 = 2;

/// The serialized form (docs/fmu.md): magic, format (u32 LE), guid (u8 length +
/// bytes), state machine state (u8), last successful time (f64 LE), payload length
/// (u64 LE), FNV-1a-64 checksum (u64 LE) of every byte before it and of the
/// payload, then the payload (the model's snapshot). Nothing may follow.
struct Header<'a> {
    mode_byte: u8,
    last_successful_time: f64,
    payload: &'a [u8],
}

impl<S> FmuState<S> {
    fn serialized<M: FmiModel<Snapshot = S>>(&mut self) -> &[u8] {
        if self.bytes.is_none() {
            let model = M::snapshot_to_bytes(&self.model);
            let mut b = Vec::with_capacity(model.len() + 64);
            b.extend_from_slice(STATE_MAGIC);
            b.extend_from_slice(&STATE_FORMAT.to_le_bytes());
            b.push(M::GUID.len() as u8);
            b.extend_from_slice(M::GUID.as_bytes());
            b.push(self.mode.to_byte());
            b.extend_from_slice(&self.last_successful_time.to_le_bytes());
            b.extend_from_slice(&(model.len() as u64).to_le_bytes());
            let sum = super::checksum::fnv1a64(&[&b, &model]);
            b.extend_from_slice(&sum.to_le_bytes());
            b.extend_from_slice(&model);
            self.bytes = Some(b);
        }
        self.bytes.as_deref().unwrap()
    }

    /// Reads the header and checks the length and the checksum.
    fn header<M: FmiModel>(b: &[u8]) -> Result<Header<'_>, String> {
        let bad = |what: &str| format!("not a serialized state of this FMU ({what})");
        let rest = b.strip_prefix(STATE_MAGIC.as_slice()).ok_or_else(|| bad("no header"))?;
        let short = || bad(&format!("too short: {} bytes", b.len()));
        let format = u32::from_le_bytes(rest.get(..4).ok_or_else(short)?.try_into().unwrap());
        if format != STATE_FORMAT {
            return Err(format!("serialized state format {format}; this FMU reads format {STATE_FORMAT}"));
        }
        let n = *rest.get(4).ok_or_else(short)? as usize;
        let guid = rest.get(5..5 + n).ok_or_else(short)?;
        if guid != M::GUID.as_bytes() {
            return Err(format!(
                "the state was serialized by an FMU with guid {}; this FMU's guid is {}",
                super::text::short(&String::from_utf8_lossy(guid)),
                M::GUID
            ));
        }
        let rest = &rest[5 + n..];
        let fixed = rest.get(..25).ok_or_else(short)?;
        let mode_byte = fixed[0];
        let last_successful_time = f64::from_le_bytes(fixed[1..9].try_into().unwrap());
        let length = u64::from_le_bytes(fixed[9..17].try_into().unwrap());
        let sum = u64::from_le_bytes(fixed[17..25].try_into().unwrap());
        let payload = &rest[25..];
        if length != payload.len() as u64 {
            return Err(format!(
                "the serialized state's header says {length} bytes of payload but {} follow (a state must be passed whole, nothing after it)",
                payload.len()
            ));
        }
        let covered = b.len() - payload.len() - 8;
        if super::checksum::fnv1a64(&[&b[..covered], payload]) != sum {
            return Err("the serialized state is damaged: its checksum does not match".into());
        }
        Ok(Header { mode_byte, last_successful_time, payload })
    }

    fn from_bytes<M: FmiModel<Snapshot = S>>(b: &[u8]) -> Result<FmuState<S>, String> {
        let h = Self::header::<M>(b)?;
        let mode = match Mode::from_byte(h.mode_byte) {
            Some(Mode::Fatal) => {
                return Err("the serialized state is of an instance in the fatal state: it cannot be restored".into())
            }
            Some(m) => m,
            None => return Err(format!("the serialized state's state machine state {} is none of FMI 2.0's", h.mode_byte)),
        };
        if !h.last_successful_time.is_finite() {
            return Err(format!(
                "the serialized state's last successful time is {}: allowed a finite number",
                num(h.last_successful_time)
            ));
        }
        let model = M::snapshot_from_bytes(h.payload)?;
        Ok(FmuState { mode, last_successful_time: h.last_successful_time, model, bytes: Some(b.to_vec()) })
    }
}

/// Where a state machine state stands for the model: before the end of
/// initialization (fixed parameters may change) or after.
fn phase_of(mode: Mode) -> Phase {
    match mode {
        Mode::Instantiated | Mode::InitializationMode => Phase::Setup,
        _ => Phase::Running,
    }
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
        format!(
            "not valid UTF-8 (byte {} of {}: {})",
            e.valid_up_to(),
            bytes.len(),
            super::text::short(&String::from_utf8_lossy(bytes))
        )
    })
}

unsafe fn c_str<'a>(p: *const c_char) -> Option<&'a str> {
    unsafe { c_text(p) }.ok()
}

// ---------------------------------------------------------------------------
// Creation, destruction, logging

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
                super::text::short(given),
                M::GUID
            ));
            return std::ptr::null_mut();
        }
        let location = match unsafe { c_text(resource_location) } {
            Ok(l) => Some(l),
            Err(why) if !resource_location.is_null() => {
                logger.status(
                    Status::Warning,
                    &format!("fmi2Instantiate: fmuResourceLocation is {why}; scenes in the FMU's resources cannot be read"),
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
                    "fmi2Instantiate: fmuResourceLocation {} is not a local file URI; scenes in the FMU's resources cannot be read",
                    super::text::short(location.unwrap_or(""))
                ),
            );
        }
        logger.event(&format!(
            "fmi2Instantiate: instance {} of {}, resources at {}",
            super::text::short(name),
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

// ---------------------------------------------------------------------------
// Get and set: one generic path for the four types (the Reference FMUs'
// GET_VARIABLES / SET_VARIABLES), each type described by a `CType`.

/// One of FMI 2.0's four C value types: how a value crosses the C boundary.
pub trait CType {
    /// fmi2Real, fmi2Integer, fmi2Boolean, fmi2String
    type C: Copy;
    const TYPE: VarType;
    const GET: &'static str;
    const SET: &'static str;
    /// A C value as a model value; `Err` says why it is not one (a NULL string).
    ///
    /// # Safety
    /// A string is NULL or a valid C string.
    unsafe fn read(c: Self::C) -> Result<Value, String>;
    /// A model value as a C value; strings are kept in `keep` (they must stay
    /// valid until the next fmi2GetString).
    fn write(v: Value, keep: &mut Vec<CString>) -> Option<Self::C>;
}

pub struct Real;
pub struct Integer;
pub struct Boolean;
pub struct Text;

impl CType for Real {
    type C = fmi2Real;
    const TYPE: VarType = VarType::Real;
    const GET: &'static str = "fmi2GetReal";
    const SET: &'static str = "fmi2SetReal";
    unsafe fn read(c: fmi2Real) -> Result<Value, String> {
        Ok(Value::Real(c))
    }
    fn write(v: Value, _: &mut Vec<CString>) -> Option<fmi2Real> {
        if let Value::Real(x) = v {
            Some(x)
        } else {
            None
        }
    }
}

impl CType for Integer {
    type C = fmi2Integer;
    const TYPE: VarType = VarType::Integer;
    const GET: &'static str = "fmi2GetInteger";
    const SET: &'static str = "fmi2SetInteger";
    unsafe fn read(c: fmi2Integer) -> Result<Value, String> {
        Ok(Value::Integer(c))
    }
    fn write(v: Value, _: &mut Vec<CString>) -> Option<fmi2Integer> {
        if let Value::Integer(x) = v {
            Some(x)
        } else {
            None
        }
    }
}

impl CType for Boolean {
    type C = fmi2Boolean;
    const TYPE: VarType = VarType::Boolean;
    const GET: &'static str = "fmi2GetBoolean";
    const SET: &'static str = "fmi2SetBoolean";
    unsafe fn read(c: fmi2Boolean) -> Result<Value, String> {
        // FMI 2.0: fmi2False is 0, anything else is true
        Ok(Value::Boolean(c != 0))
    }
    fn write(v: Value, _: &mut Vec<CString>) -> Option<fmi2Boolean> {
        if let Value::Boolean(b) = v {
            Some(if b { fmi2True as fmi2Boolean } else { fmi2False as fmi2Boolean })
        } else {
            None
        }
    }
}

impl CType for Text {
    type C = fmi2String;
    const TYPE: VarType = VarType::String;
    const GET: &'static str = "fmi2GetString";
    const SET: &'static str = "fmi2SetString";
    unsafe fn read(c: fmi2String) -> Result<Value, String> {
        unsafe { c_text(c) }.map(|s| Value::String(s.to_string()))
    }
    fn write(v: Value, keep: &mut Vec<CString>) -> Option<fmi2String> {
        let Value::String(s) = v else { return None };
        let c = CString::new(s.replace('\0', " ")).unwrap_or_default();
        // the CString's buffer does not move when `keep` grows
        let p = c.as_ptr();
        keep.push(c);
        Some(p)
    }
}

fn find<M: FmiModel>(ty: VarType, vr: fmi2ValueReference) -> Option<usize> {
    M::variables().iter().position(|v| v.ty == ty && v.value_reference == vr)
}

/// fmi2GetReal/Integer/Boolean/String: every reference looked up, every value
/// asked of the model; the caller's array is written only when all succeeded.
/// Strings stay valid until the next fmi2GetString on this instance (or its end).
///
/// # Safety
/// As [`entry`]; `vr` and `value` point to `nvr` elements.
pub unsafe fn get<M: FmiModel, T: CType>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut T::C,
) -> fmi2Status {
    let fname = T::GET;
    unsafe {
        entry::<M>(c, fname, MASK_GET, |inst| {
            if nvr > 0 && (vr.is_null() || value.is_null()) {
                inst.logger.error(&format!("{fname}: argument vr or value is NULL (nvr = {nvr})"));
                return Status::Error;
            }
            let vrs = if nvr == 0 { &[][..] } else { std::slice::from_raw_parts(vr, nvr) };
            let mut out = Vec::with_capacity(nvr);
            let mut keep = Vec::new();
            for &r in vrs {
                let Some(index) = find::<M>(T::TYPE, r) else {
                    inst.logger.error(&format!("{fname}: unknown value reference {r}: no {} variable has it", T::TYPE.name()));
                    return Status::Error;
                };
                match inst.model.get(index, &inst.logger) {
                    Ok(v) => match T::write(v, &mut keep) {
                        Some(x) => out.push(x),
                        None => {
                            let name = M::variables()[index].name;
                            inst.logger.error(&format!("{fname}: internal error: `{name}` gave a value of another type"));
                            return Status::Error;
                        }
                    },
                    Err(e) => return report(&inst.logger, fname, e),
                }
            }
            for (i, x) in out.into_iter().enumerate() {
                *value.add(i) = x;
            }
            if T::TYPE == VarType::String {
                inst.strings = keep;
            }
            Status::Ok
        })
    }
}

/// fmi2SetReal/Integer/Boolean/String: every value is checked first (type,
/// causality, variability now, finite and min/max); then the model sets all of
/// them or none. An input out of range is fmi2Discard (FMI 2.0 allows it for
/// fmi2Set*: the call is refused, the computation can go on); a parameter out of
/// range, or one that may not change now, is fmi2Error. Either way nothing changes.
///
/// # Safety
/// As [`entry`]; `vr` and `value` point to `nvr` elements (valid C strings for
/// fmi2SetString).
pub unsafe fn set<M: FmiModel, T: CType>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const T::C,
) -> fmi2Status {
    let fname = T::SET;
    unsafe {
        entry::<M>(c, fname, MASK_SET, |inst| {
            if nvr > 0 && (vr.is_null() || value.is_null()) {
                inst.logger.error(&format!("{fname}: argument vr or value is NULL (nvr = {nvr})"));
                return Status::Error;
            }
            if nvr == 0 {
                return Status::Ok;
            }
            let vrs = std::slice::from_raw_parts(vr, nvr);
            let mut values = Vec::with_capacity(nvr);
            for (i, &x) in std::slice::from_raw_parts(value, nvr).iter().enumerate() {
                match T::read(x) {
                    Ok(v) => values.push(v),
                    Err(why) => {
                        inst.logger.error(&format!("{fname}: value {i} (value reference {}) is {why}; nothing applied", vrs[i]));
                        return Status::Error;
                    }
                }
            }
            set_values(inst, fname, T::TYPE, vrs, values)
        })
    }
}

/// The checks of [`set`] that every type shares, then the model's set.
fn set_values<M: FmiModel>(
    inst: &mut Instance<M>,
    fname: &str,
    ty: VarType,
    vrs: &[fmi2ValueReference],
    values: Vec<Value>,
) -> Status {
    let phase = phase_of(inst.mode);
    let mut items = Vec::with_capacity(vrs.len());
    for (&vr, value) in vrs.iter().zip(values) {
        let Some(index) = find::<M>(ty, vr) else {
            inst.logger.error(&format!("{fname}: unknown value reference {vr}: no {} variable has it", ty.name()));
            return Status::Error;
        };
        let var = &M::variables()[index];
        let kind = match var.causality {
            Causality::Input => "an input",
            Causality::Parameter => "a parameter",
            Causality::Output => "an output",
            Causality::CalculatedParameter => "a calculated parameter",
            Causality::Local => "a local variable",
            Causality::Independent => "the independent variable",
        };
        if !var.is_settable() {
            inst.logger.error(&format!("{fname}: `{}` is {kind}: it cannot be set (value {value} not applied)", var.name));
            return Status::Error;
        }
        if phase == Phase::Running && var.causality != Causality::Input && var.variability != Variability::Tunable {
            inst.logger.error(&format!(
                "{fname}: `{}` is a fixed parameter: it can be set only before fmi2ExitInitializationMode (call fmi2Reset to change it); value {value} not applied",
                var.name
            ));
            return Status::Error;
        }
        let number = match value {
            Value::Real(x) => Some(x),
            Value::Integer(i) => Some(i as f64),
            _ => None,
        };
        if let Some(x) = number {
            if let Err(m) = var.check_number(x) {
                let status = if var.causality == Causality::Input { Status::Discard } else { Status::Error };
                inst.logger.status(status, &format!("{fname}: {m}; not applied"));
                return status;
            }
        }
        items.push((index, value));
    }
    match inst.model.set(&items, phase, &inst.logger) {
        Ok(()) => Status::Ok,
        Err(e) => report(&inst.logger, fname, e),
    }
}

// ---------------------------------------------------------------------------
// FMU state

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

// ---------------------------------------------------------------------------
// Derivatives: not provided (the capability flags say so)

/// # Safety
/// As [`entry`].
pub unsafe fn get_directional_derivative<M: FmiModel>(c: fmi2Component) -> fmi2Status {
    const F: &str = "fmi2GetDirectionalDerivative";
    unsafe {
        entry::<M>(c, F, MASK_DIRECTIONAL_DERIVATIVE, |inst| {
            inst.logger
                .error(&format!("{F}: not supported: providesDirectionalDerivative=\"false\" (the flow has no cheap Jacobian)"));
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

// ---------------------------------------------------------------------------
// Stepping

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

/// fmi2Terminated: always false (the pump never asks the master to stop).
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
