//! A number of a participant's description outside its range: the one check and the one message
//! (`key = value unit: rule`) the `map` and `pass` kinds share.

use thiserror::Error;

/// `key = value unit: rule`, e.g. `speed = -1 m/s: must be > 0`.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{key} = {value} {unit}: {rule}")]
pub struct BadValue {
    pub key: &'static str,
    pub value: f64,
    pub unit: &'static str,
    pub rule: &'static str,
}

/// `value` must be finite and `ok` (the rule, checked by the caller, stated by `rule`).
pub fn require(
    key: &'static str,
    value: f64,
    unit: &'static str,
    ok: bool,
    rule: &'static str,
) -> Result<(), BadValue> {
    if value.is_finite() && ok {
        Ok(())
    } else {
        Err(BadValue {
            key,
            value,
            unit,
            rule,
        })
    }
}
