//! The status codes, and turning a Rust outcome into a code and a message.

use cable_runtime::coupling::CouplingError;

/// Success.
pub const CABLE_OK: i32 = 0;
/// A pointer argument was null.
pub const CABLE_NULL_POINTER: i32 = 1;
/// The scenario text is not valid UTF-8, not valid TOML, or not a valid
/// scenario (the message lists every problem, one `file:line: field:
/// message` per line), or its initial state has no equilibrium.
pub const CABLE_BAD_SCENARIO: i32 = 2;
/// An argument was refused: a length, a non-finite value, `dt` (not
/// positive, or too short for the integrators against `t`), a `t` that
/// is neither the cable's time nor the last step's start, horizontal motion
/// of a planar cable, a state of the wrong length.
pub const CABLE_BAD_ARGUMENT: i32 = 3;
/// The integration of the step failed (the cable is left at the step's start).
pub const CABLE_STEP_FAILED: i32 = 4;
/// The static solve behind the stiffness failed.
pub const CABLE_STIFFNESS_FAILED: i32 = 5;
/// A bug: the library panicked. The message says where; the cable is left as
/// it was before the call.
pub const CABLE_PANIC: i32 = 6;

/// An error as it crosses the boundary.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Failure {
    pub(crate) code: i32,
    pub(crate) message: String,
}

impl Failure {
    pub(crate) fn new(code: i32, message: impl Into<String>) -> Self {
        Failure {
            code,
            message: message.into(),
        }
    }

    /// A null `what`.
    pub(crate) fn null(what: &str) -> Self {
        Failure::new(CABLE_NULL_POINTER, format!("`{what}` is a null pointer"))
    }
}

impl From<CouplingError> for Failure {
    fn from(e: CouplingError) -> Self {
        let code = match e {
            CouplingError::Integrate(_) => CABLE_STEP_FAILED,
            CouplingError::Statics(_) | CouplingError::Stiffness(_) => CABLE_STIFFNESS_FAILED,
            _ => CABLE_BAD_ARGUMENT,
        };
        Failure::new(code, e.to_string())
    }
}

/// The message of a caught panic.
pub(crate) fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    let what = payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "a panic without a message".into());
    format!("internal error (a bug in cable, please report it): {what}")
}

/// `message` into `err[..errlen]`, NUL-terminated, cut at a character
/// boundary to fit.
pub(crate) fn truncated(message: &str, errlen: usize) -> &[u8] {
    if errlen == 0 {
        return &[];
    }
    let mut end = message.len().min(errlen - 1);
    while !message.is_char_boundary(end) {
        end -= 1;
    }
    &message.as_bytes()[..end]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_are_cut_at_character_boundaries() {
        assert_eq!(truncated("abc", 0), b"");
        assert_eq!(truncated("abc", 1), b"");
        assert_eq!(truncated("abc", 3), b"ab");
        assert_eq!(truncated("abc", 10), b"abc");
        // "é" is two bytes: never half of it.
        assert_eq!(truncated("aé", 3), b"a");
        assert_eq!(truncated("aé", 4), "aé".as_bytes());
    }
}
