//! Get and set: one generic path for the four types (the Reference FMUs'
//! GET_VARIABLES / SET_VARIABLES), each type described by a [`CType`].

use std::ffi::CString;

use fmi_sys::fmi2::*;

use super::{c_text, entry, phase_of, report, Buffers, Instance, MASK_GET, MASK_SET};
use crate::variables::{Causality, VarType, Variability};
use crate::{FmiModel, Phase, Status, Value};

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
    /// The instance's buffer of this type's values.
    fn buffer(b: &mut Buffers) -> &mut Vec<Self::C>;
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
    fn buffer(b: &mut Buffers) -> &mut Vec<Self::C> {
        &mut b.reals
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
    fn buffer(b: &mut Buffers) -> &mut Vec<Self::C> {
        &mut b.ints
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
    fn buffer(b: &mut Buffers) -> &mut Vec<Self::C> {
        &mut b.ints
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
    fn buffer(b: &mut Buffers) -> &mut Vec<Self::C> {
        &mut b.strings
    }
}

pub(super) fn find<M: FmiModel>(ty: VarType, vr: fmi2ValueReference) -> Option<usize> {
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
            let mut out = std::mem::take(T::buffer(&mut inst.buffers));
            out.clear();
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
            for (i, x) in out.iter().enumerate() {
                *value.add(i) = *x;
            }
            *T::buffer(&mut inst.buffers) = out;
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
            let mut values = std::mem::take(&mut inst.buffers.values);
            values.clear();
            for (i, &x) in std::slice::from_raw_parts(value, nvr).iter().enumerate() {
                match T::read(x) {
                    Ok(v) => values.push(v),
                    Err(why) => {
                        inst.logger.error(&format!("{fname}: value {i} (value reference {}) is {why}; nothing applied", vrs[i]));
                        return Status::Error;
                    }
                }
            }
            let status = set_values(inst, fname, T::TYPE, vrs, &mut values);
            inst.buffers.values = values;
            status
        })
    }
}

/// The checks of [`set`] that every type shares, then the model's set.
fn set_values<M: FmiModel>(
    inst: &mut Instance<M>,
    fname: &str,
    ty: VarType,
    vrs: &[fmi2ValueReference],
    values: &mut Vec<Value>,
) -> Status {
    let phase = phase_of(inst.mode);
    let mut items = std::mem::take(&mut inst.buffers.items);
    items.clear();
    for (&vr, value) in vrs.iter().zip(values.drain(..)) {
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
    let status = match inst.model.set(&items, phase, &inst.logger) {
        Ok(()) => Status::Ok,
        Err(e) => report(&inst.logger, fname, e),
    };
    items.clear();
    inst.buffers.items = items;
    status
}
