//! The default bytes of a model's FMU state (the payload of a serialized state,
//! `instance::state_format`): postcard, which writes an f64 as its 8 bytes, so a
//! state read back is the state written, bit for bit. A model with a format of its
//! own overrides `FmiModel::snapshot_to_bytes` / `snapshot_from_bytes`.

use serde::de::DeserializeOwned;
use serde::Serialize;

/// The postcard form of `snapshot`.
pub fn to_bytes<S: Serialize>(snapshot: &S) -> Vec<u8> {
    // postcard into a Vec fails only for a sequence of unknown length or a
    // Serialize impl that errs: a bug of the model's type, never of the input.
    postcard::to_stdvec(snapshot).expect("a snapshot always serializes")
}

/// The snapshot that `bytes` hold, all of them: trailing bytes are refused (a state
/// must be passed whole and alone).
pub fn from_bytes<S: DeserializeOwned>(bytes: &[u8]) -> Result<S, String> {
    let (s, rest) = postcard::take_from_bytes(bytes).map_err(|e| format!("cannot read the serialized state: {e}"))?;
    if !rest.is_empty() {
        return Err(format!("the serialized state has {} bytes after its end", rest.len()));
    }
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Deserialize;

    #[derive(Debug, PartialEq, Serialize, Deserialize)]
    struct Snap {
        t: f64,
        name: String,
        on: Option<[f64; 2]>,
    }

    fn snap() -> Snap {
        Snap { t: 0.1 + 0.2, name: "s".into(), on: Some([-0.0, f64::MIN_POSITIVE]) }
    }

    #[test]
    fn a_snapshot_comes_back_bit_for_bit() {
        let back: Snap = from_bytes(&to_bytes(&snap())).unwrap();
        assert_eq!(back.t.to_bits(), snap().t.to_bits());
        assert_eq!(back.on.unwrap()[0].to_bits(), (-0.0f64).to_bits());
        assert_eq!(back, snap());
    }

    #[test]
    fn cut_or_extended_bytes_are_refused_with_the_reason() {
        let bytes = to_bytes(&snap());
        let e = from_bytes::<Snap>(&bytes[..bytes.len() - 1]).unwrap_err();
        assert!(e.starts_with("cannot read the serialized state"), "{e}");
        let mut longer = bytes.clone();
        longer.push(0);
        assert_eq!(from_bytes::<Snap>(&longer).unwrap_err(), "the serialized state has 1 bytes after its end");
    }
}
