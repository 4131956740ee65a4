//! An FMU state (what fmi2GetFMUstate hands out) and its serialized form
//! (docs/fmu.md): a header the layer writes and checks, then the model's snapshot.

use super::Mode;
use crate::checksum::fnv1a64;
use crate::text::{self, num};
use crate::FmiModel;

/// An FMU state: the model's snapshot and where the state machine stood.
pub struct FmuState<S> {
    pub(super) mode: Mode,
    pub(super) last_successful_time: f64,
    pub(super) model: S,
    /// The serialized form, once asked for (fmi2SerializedFMUstateSize then
    /// fmi2SerializeFMUstate serialize once).
    pub(super) bytes: Option<Vec<u8>>,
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
    pub(super) fn serialized<M: FmiModel<Snapshot = S>>(&mut self) -> &[u8] {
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
            let sum = fnv1a64(&[&b, &model]);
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
                text::short(&String::from_utf8_lossy(guid)),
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
        if fnv1a64(&[&b[..covered], payload]) != sum {
            return Err("the serialized state is damaged: its checksum does not match".into());
        }
        Ok(Header { mode_byte, last_successful_time, payload })
    }

    pub(super) fn from_bytes<M: FmiModel<Snapshot = S>>(b: &[u8]) -> Result<FmuState<S>, String> {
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
        check_time::<M>(&model, h.last_successful_time)?;
        Ok(FmuState { mode, last_successful_time: h.last_successful_time, model, bytes: Some(b.to_vec()) })
    }
}

/// fmi2GetRealStatus(fmi2LastSuccessfulTime) is the model's time after every call
/// that moves either (setup, initialization, a step, a failed step): a state
/// whose two differ was changed.
pub(super) fn check_time<M: FmiModel>(model: &M::Snapshot, last_successful_time: f64) -> Result<(), String> {
    match M::snapshot_time(model) {
        Some(t) if t.to_bits() != last_successful_time.to_bits() => {
            Err(format!("the state's last successful time {} s is not its model's time {} s", num(last_successful_time), num(t)))
        }
        _ => Ok(()),
    }
}

/// Reads a serialized state of model `M` with every check of
/// fmi2DeSerializeFMUstate's format (header, guid, length, checksum, state
/// machine state, last successful time), without an instance: for a model that
/// starts from a saved state. Gives where its state machine stood and the snapshot.
pub fn read_serialized_state<M: FmiModel>(bytes: &[u8]) -> Result<(crate::Phase, M::Snapshot), String> {
    let s = FmuState::<M::Snapshot>::from_bytes::<M>(bytes)?;
    Ok((super::phase_of(s.mode), s.model))
}

/// The serialized form of a snapshot, as fmi2SerializeFMUstate writes it for an
/// instance in step-complete mode at `last_successful_time` (for a model that
/// writes its states outside an instance, and for tests).
pub fn write_serialized_state<M: FmiModel>(snapshot: M::Snapshot, last_successful_time: f64) -> Vec<u8> {
    let mut s = FmuState { mode: Mode::StepComplete, last_successful_time, model: snapshot, bytes: None };
    s.serialized::<M>().to_vec()
}

/// The first bytes of every serialized state.
pub const SERIALIZED_STATE_MAGIC: &[u8; 8] = STATE_MAGIC;
