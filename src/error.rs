//! Errors are values: every failure of the core names its cause, so the CLI and
//! the FMU can turn it into a message a user can act on.

use std::fmt;

#[derive(Debug, Clone, PartialEq)]
pub enum Error {
    /// A scene parameter or input outside its allowed range.
    InvalidParameter {
        key: String,
        value: String,
        allowed: String,
    },
    /// A key that no scene has, or one of a part this scene lacks; `known`
    /// says which (the parts, or the keys there are).
    UnknownKey {
        key: String,
        known: String,
    },
    /// A scene or state text that could not be read.
    Parse(String),
    /// The run blew up: what grew, when, and with which dt.
    Unstable {
        what: String,
        value: f64,
        limit: f64,
        t: f64,
        step: u64,
        dt: f64,
    },
    /// A state that does not belong to this simulation (other grid or structure).
    StateMismatch(String),
    Io(String),
}

impl Error {
    pub fn invalid(key: &str, value: impl fmt::Display, allowed: impl Into<String>) -> Error {
        Error::InvalidParameter { key: key.to_string(), value: value.to_string(), allowed: allowed.into() }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::InvalidParameter { key, value, allowed } => {
                write!(f, "invalid value {value} for `{key}`: allowed {allowed}")
            }
            Error::UnknownKey { key, known } => {
                write!(f, "scene key `{key}` refused: {known}")
            }
            Error::Parse(m) => write!(f, "could not read: {m}"),
            Error::Unstable { what, value, limit, t, step, dt } => write!(
                f,
                "unstable run: {what} reached {value:e} (limit {limit}) at t = {t} s (step {step}) with dt = {dt} s; \
                 reduce dt (or the stiffness / forcing) and try again"
            ),
            Error::StateMismatch(m) => write!(f, "state does not fit this simulation: {m}"),
            Error::Io(m) => write!(f, "i/o error: {m}"),
        }
    }
}

impl std::error::Error for Error {}

impl From<std::io::Error> for Error {
    fn from(e: std::io::Error) -> Self {
        Error::Io(e.to_string())
    }
}
