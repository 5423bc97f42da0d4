//! Error kinds shared by the library and the binary.
//!
//! Library modules return their own typed errors (thiserror) naming the field, the value and the
//! limit. Errors that mean "the user's input is wrong" are wrapped in (or converted to)
//! [`InputError`]; the binary maps any error whose chain contains an `InputError` to exit code 2,
//! every other error (numerical failure, GPU failure, I/O failure while writing) to exit code 1.

use std::fmt;

/// Bad input or usage: a missing file, a malformed value, a value outside its limits.
/// The message names the file, line, column or field and the limit that was violated.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct InputError(pub String);

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for InputError {}

/// Build an [`anyhow::Error`] that the binary reports with exit code 2.
pub fn bad_input(msg: impl Into<String>) -> anyhow::Error {
    anyhow::Error::new(InputError(msg.into()))
}

/// True when the error (or anything in its cause chain) is an [`InputError`].
pub fn is_input_error(err: &anyhow::Error) -> bool {
    err.chain().any(|c| c.is::<InputError>())
}

/// The error and its causes on one line, joined by ": ", each cause left out when the text so far
/// already ends with it (an error that both shows and sources its cause, `#[error("{0}")]` with
/// `#[source]`, would otherwise print the cause twice).
pub fn describe(err: &anyhow::Error) -> String {
    let mut msg = String::new();
    for c in err.chain() {
        let s = c.to_string();
        if s.is_empty() || msg.ends_with(&s) {
            continue;
        }
        if !msg.is_empty() {
            msg.push_str(": ");
        }
        msg.push_str(&s);
    }
    msg
}

/// Process exit code for an error: 2 for bad input, 1 otherwise.
pub fn exit_code(err: &anyhow::Error) -> i32 {
    if is_input_error(err) {
        2
    } else {
        1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, thiserror::Error)]
    enum Outer {
        #[error("{0}")]
        Shown(#[source] InputError),
        #[error("while reading: {0}")]
        Prefixed(#[source] InputError),
    }

    /// A cause the outer message already shows is printed once; a different cause is kept;
    /// the exit code still sees the input error in the chain.
    #[test]
    fn describe_prints_each_cause_once() {
        let e = anyhow::Error::new(Outer::Shown(InputError("wake.dpsi_deg = 5".into())));
        assert_eq!(describe(&e), "wake.dpsi_deg = 5");
        assert_eq!(exit_code(&e), 2);
        let e = anyhow::Error::new(Outer::Prefixed(InputError("x = 1".into())));
        assert_eq!(describe(&e), "while reading: x = 1");
        let e = anyhow::Error::new(InputError("line 3: bad".into())).context("rotor.toml");
        assert_eq!(describe(&e), "rotor.toml: line 3: bad");
        assert_eq!(exit_code(&anyhow::anyhow!("numerical")), 1);
    }
}
