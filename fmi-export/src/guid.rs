//! The GUID: a fingerprint of the variable table, so a binary and a modelDescription.xml that
//! disagree are caught at fmi2Instantiate.

use crate::model::Model;
use crate::variables::{Kind, Variable};

/// 64-bit FNV-1a, enough to tell two variable tables apart; not a cryptographic hash.
pub(crate) fn fnv1a(seed: u64, bytes: &[u8]) -> u64 {
    bytes.iter().fold(seed, |hash, byte| {
        (hash ^ u64::from(*byte)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

const FNV_OFFSET: u64 = 0xcbf2_9ce4_8422_2325;

/// The model's GUID in the registry form `{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}`, computed from
/// everything an importer relies on: names, value references, types, causalities, start values.
pub fn guid<M: Model>() -> String {
    let text = fingerprint_text::<M>();
    let high = fnv1a(FNV_OFFSET, text.as_bytes());
    let low = fnv1a(high ^ 0x9e37_79b9_7f4a_7c15, text.as_bytes());
    let hex = format!("{high:016x}{low:016x}");
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}

fn fingerprint_text<M: Model>() -> String {
    let info = &M::INFO;
    let mut text = format!(
        "{}|{}|{}|",
        info.model_name, info.model_identifier, info.version
    );
    for variable in M::VARIABLES {
        text.push_str(&variable_fingerprint(variable));
    }
    text
}

fn variable_fingerprint<M>(v: &Variable<M>) -> String {
    let start = match v.kind {
        Kind::Real(real, _) => real.start.map(|s| s.to_bits().to_string()),
        Kind::Integer(integer, _) => integer.start.map(|s| s.to_string()),
        Kind::Enumeration(enumeration, _) => enumeration.start.map(|s| s.to_string()),
        Kind::Boolean(boolean, _) => boolean.start.map(|s| s.to_string()),
        Kind::String(text, _) => text.start.map(str::to_owned),
    };
    format!(
        "{}:{}:{:?}:{:?}:{:?}:{:?}:{:?}:{:?};",
        v.name,
        v.vr,
        v.kind.base_type(),
        v.causality,
        v.variability,
        v.initial,
        start,
        v.depends_on
    )
}
