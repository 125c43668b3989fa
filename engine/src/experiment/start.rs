//! Start values: what a file or the command line says a parameter or input starts at, set on a
//! participant by the port's type.
//!
//! The same rules serve `[participants.NAME.start]` tables and `--start-values NAME VALUE`:
//! numbers for Reals and Integers, `true`/`false` for Booleans, text for Strings, and for an
//! enumeration either the item's number or its name (`law = "skyhook"`).

use thiserror::Error;

use crate::participant::{Direction, Participant, ParticipantError, PortType};

/// A start value as written.
#[derive(Debug, Clone, PartialEq)]
pub enum StartValue {
    Real(f64),
    Integer(i64),
    Boolean(bool),
    /// A quoted string: a String value or an enumeration item's name.
    Text(String),
    /// A word from the command line, read as the port's type asks.
    Word(String),
}

/// Why a start value was not set.
#[derive(Debug, Error)]
pub enum StartError {
    #[error("`{0}` is an output: it takes no start value")]
    Output(String),
    #[error("`{0}` is calculated by its participant: it takes no start value")]
    Calculated(String),
    #[error("`{name}` is {kind:?}, but its start value is {written}")]
    Mismatch {
        name: String,
        kind: PortType,
        written: String,
    },
    #[error("`{name}` has no item `{item}` (items: {items})")]
    UnknownItem {
        name: String,
        item: String,
        items: String,
    },
    #[error(transparent)]
    Participant(#[from] ParticipantError),
}

impl StartValue {
    fn describe(&self) -> String {
        match self {
            Self::Real(_) => "a float".to_owned(),
            Self::Integer(_) => "an integer".to_owned(),
            Self::Boolean(_) => "a boolean".to_owned(),
            Self::Text(text) => format!("the string {text:?}"),
            Self::Word(word) => format!("{word:?}"),
        }
    }
}

/// Sets `value` on port `port` of `participant`; `name` (`plant.kb`) is for messages.
pub fn set_start_value(
    participant: &mut dyn Participant,
    port: usize,
    name: &str,
    value: &StartValue,
) -> Result<(), StartError> {
    let Some(desc) = participant.ports().get(port).cloned() else {
        return Err(StartError::Output(name.to_owned()));
    };
    match desc.direction {
        Direction::Output => return Err(StartError::Output(name.to_owned())),
        Direction::Local => return Err(StartError::Calculated(name.to_owned())),
        Direction::Input | Direction::Parameter => {}
    }
    let mismatch = |written: String| StartError::Mismatch {
        name: name.to_owned(),
        kind: desc.kind,
        written,
    };
    let refs = [desc.reference];
    match (desc.kind, value) {
        (PortType::Real, StartValue::Real(v)) => participant.set_real(&refs, &[*v])?,
        (PortType::Real, StartValue::Integer(v)) => participant.set_real(&refs, &[*v as f64])?,
        (PortType::Real, StartValue::Word(word)) => {
            let v = word
                .trim()
                .parse()
                .map_err(|_| mismatch(value.describe()))?;
            participant.set_real(&refs, &[v])?;
        }
        (PortType::Integer, StartValue::Integer(v)) => {
            let v = i32::try_from(*v).map_err(|_| mismatch("out of the 32-bit range".into()))?;
            participant.set_integer(&refs, &[v])?;
        }
        (PortType::Integer, StartValue::Text(word) | StartValue::Word(word)) => {
            let v = integer_or_item(participant, port, name, word, value)
                .map_err(|e| e.unwrap_or_else(|| mismatch(value.describe())))?;
            participant.set_integer(&refs, &[v])?;
        }
        (PortType::Boolean, StartValue::Boolean(v)) => participant.set_boolean(&refs, &[*v])?,
        (PortType::Boolean, StartValue::Word(word)) => {
            let v = match word.trim() {
                "1" | "true" | "True" => true,
                "0" | "false" | "False" => false,
                _ => return Err(mismatch(value.describe())),
            };
            participant.set_boolean(&refs, &[v])?;
        }
        (PortType::String, StartValue::Text(text) | StartValue::Word(text)) => {
            participant.set_string(&refs, &[text.as_str()])?;
        }
        _ => return Err(mismatch(value.describe())),
    }
    Ok(())
}

/// An Integer from a word: a number, or the name of an item of the port's enumeration.
/// `Err(None)` means "not an integer" for the caller to word.
fn integer_or_item(
    participant: &dyn Participant,
    port: usize,
    name: &str,
    word: &str,
    value: &StartValue,
) -> Result<i32, Option<StartError>> {
    let word = word.trim();
    if matches!(value, StartValue::Word(_))
        && let Ok(v) = word.parse::<i32>()
    {
        return Ok(v);
    }
    let Some(items) = participant.enumeration(port) else {
        return Err(None);
    };
    match items.iter().find(|item| item.name == word) {
        Some(item) => Ok(item.value),
        None => Err(Some(StartError::UnknownItem {
            name: name.to_owned(),
            item: word.to_owned(),
            items: items
                .iter()
                .map(|i| format!("{} = {}", i.name, i.value))
                .collect::<Vec<_>>()
                .join(", "),
        })),
    }
}
