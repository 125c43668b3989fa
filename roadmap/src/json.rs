//! JSON bodies in and out, with messages that name the field a refused body got wrong.

use serde::de::DeserializeOwned;

use crate::error::MapError;

/// Parses `body` as a `T`, refusing unknown fields (the types say `deny_unknown_fields`). The
/// message names the path of the bad value (`heights[3]`) and, for the tokens some encoders write
/// for non-finite numbers (`NaN`, `Infinity`: Python's `json.dumps` does by default), says so.
pub fn parse<T: DeserializeOwned>(body: &[u8]) -> Result<T, MapError> {
    let mut deserializer = serde_json::Deserializer::from_slice(body);
    let value = serde_path_to_error::deserialize(&mut deserializer).map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner();
        MapError::Invalid(describe(&path, &inner, body))
    })?;
    deserializer
        .end()
        .map_err(|e| MapError::Invalid(format!("the body goes on after the JSON value: {e}")))?;
    Ok(value)
}

/// [`parse`] for a body that must be one JSON object (serde would also take a struct written as
/// an array of its fields, which the schema does not allow).
pub fn parse_object<T: DeserializeOwned>(body: &[u8]) -> Result<T, MapError> {
    match body.iter().find(|b| !b.is_ascii_whitespace()) {
        Some(b'{') => parse(body),
        Some(_) => Err(MapError::Invalid(
            "the body must be one JSON object ({\"vehicle_id\": ..., ...})".to_owned(),
        )),
        None => Err(MapError::Invalid("the body is empty".to_owned())),
    }
}

fn describe(path: &str, error: &serde_json::Error, body: &[u8]) -> String {
    let place = if path.is_empty() || path == "." {
        String::new()
    } else {
        format!("{path}: ")
    };
    if let Some(token) = non_finite_token(error, body) {
        return format!(
            "{place}`{token}` is not a number in JSON; heights, sigmas and positions must be finite (line {}, column {})",
            error.line(),
            error.column()
        );
    }
    format!("{place}{error}")
}

/// The non-finite token (`NaN`, `Infinity`, `-Infinity`) at the place of a syntax error, if one
/// is there.
fn non_finite_token(error: &serde_json::Error, body: &[u8]) -> Option<&'static str> {
    if !error.is_syntax() {
        return None;
    }
    let line = body
        .split(|&b| b == b'\n')
        .nth(error.line().saturating_sub(1))?;
    // serde_json's column points at (or just past) the first character it could not take.
    let start = error.column().saturating_sub(1);
    let around = &line[start.saturating_sub(1).min(line.len())..];
    ["-Infinity", "Infinity", "NaN", "-NaN"]
        .into_iter()
        .find(|t| {
            let t = t.as_bytes();
            around.starts_with(t) || around.get(1..).is_some_and(|a| a.starts_with(t))
        })
}

/// `value` as JSON bytes (our own types always serialise).
pub fn to_vec<T: serde::Serialize>(value: &T) -> Vec<u8> {
    serde_json::to_vec(value).unwrap_or_else(|e| format!("{{\"error\":\"{e}\"}}").into_bytes())
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    use super::{parse, parse_object};
    use crate::pass::Pass;

    fn message(body: &str) -> String {
        parse::<Pass>(body.as_bytes()).unwrap_err().to_string()
    }

    #[test]
    fn non_finite_tokens_are_named_wherever_they_stand() {
        // Compact, and pretty-printed as Python's json.dumps(indent=2) writes them.
        let compact = r#"{"vehicle_id":"a","time":0,"speed":1,"positions":[0,1],"heights":[NaN,0],"sigmas":[1,1]}"#;
        assert!(
            message(compact).starts_with("heights[0]: `NaN` is not a number in JSON"),
            "{}",
            message(compact)
        );
        let pretty = "{\n  \"vehicle_id\": \"a\",\n  \"time\": 0,\n  \"speed\": 1,\n  \"positions\": [\n    0,\n    -Infinity\n  ]\n}";
        assert!(
            message(pretty).starts_with("positions[1]: `-Infinity` is not a number in JSON"),
            "{}",
            message(pretty)
        );
        let first = r#"{"vehicle_id":"a","time":Infinity}"#;
        assert!(
            message(first).starts_with("time: `Infinity` is not a number"),
            "{}",
            message(first)
        );
    }

    #[test]
    fn other_errors_keep_serde_json_s_message_with_the_path() {
        let wrong = r#"{"vehicle_id":"a","time":0,"speed":1,"positions":[0,1],"heights":[0,0],"sigmas":[1,1],"extra":1}"#;
        assert!(
            message(wrong).contains("unknown field `extra`"),
            "{}",
            message(wrong)
        );
        let array = parse_object::<Pass>(br#"["a", 0, 1, [0, 1], [0, 0], [1, 1]]"#).unwrap_err();
        assert!(
            array.to_string().contains("must be one JSON object"),
            "{array}"
        );
        let empty = parse_object::<Pass>(b"  ").unwrap_err();
        assert_eq!(empty.to_string(), "the body is empty");
        assert!(message("").contains("EOF"), "{}", message(""));
    }
}
