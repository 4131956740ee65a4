//! The log categories the layer logs under. Every model's modelDescription.xml
//! declares them: the generator refuses an XML without them (`description`), and
//! the logger (`logger`) files each message under one.

pub const LOG_STATUS_WARNING: &str = "logStatusWarning";
pub const LOG_STATUS_DISCARD: &str = "logStatusDiscard";
pub const LOG_STATUS_ERROR: &str = "logStatusError";
pub const LOG_STATUS_FATAL: &str = "logStatusFatal";
pub const LOG_EVENTS: &str = "logEvents";
pub const LOG_CALLS: &str = "logCalls";

/// The categories this layer logs under.
pub const CATEGORIES: [&str; 6] =
    [LOG_STATUS_WARNING, LOG_STATUS_DISCARD, LOG_STATUS_ERROR, LOG_STATUS_FATAL, LOG_EVENTS, LOG_CALLS];
