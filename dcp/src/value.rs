//! Values as DAT_input_output carries them: the configured values in `pos` order, packed with no
//! padding, fixed-size types little-endian, String and Binary as a u32 length and the bytes.

use thiserror::Error;

use crate::constants::DataType;

/// One value, whatever its wire type: reals, integers (signed or not, held as i128 so every
/// DCP integer fits), and byte strings.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i128),
    Text(String),
    Binary(Vec<u8>),
}

impl Value {
    /// The zero of `data_type`, the value of an input nobody has set.
    pub fn zero(data_type: DataType) -> Value {
        match data_type {
            DataType::Float32 | DataType::Float64 => Value::Real(0.0),
            DataType::String => Value::Text(String::new()),
            DataType::Binary => Value::Binary(Vec::new()),
            _ => Value::Integer(0),
        }
    }

    /// The value as a real, for reals and integers.
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            Value::Real(v) => Some(*v),
            Value::Integer(v) => Some(*v as f64),
            _ => None,
        }
    }
}

/// A value that cannot be packed as the type it is configured with.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ValueError {
    #[error("{value:?} does not fit a {data_type:?}")]
    DoesNotFit { value: Value, data_type: DataType },
    #[error("the payload ends inside a {0:?} value")]
    Truncated(DataType),
    #[error("the payload has {0} bytes more than its configured values")]
    Trailing(usize),
    #[error("a String value is not UTF-8")]
    NotUtf8,
}

/// Appends `value` as `data_type`.
pub fn pack(value: &Value, data_type: DataType, out: &mut Vec<u8>) -> Result<(), ValueError> {
    let fit = || ValueError::DoesNotFit {
        value: value.clone(),
        data_type,
    };
    match (data_type, value) {
        (DataType::Float64, v) => out.extend_from_slice(&v.as_f64().ok_or_else(fit)?.to_le_bytes()),
        (DataType::Float32, v) => {
            out.extend_from_slice(&(v.as_f64().ok_or_else(fit)? as f32).to_le_bytes())
        }
        (DataType::String, Value::Text(text)) => bytes(text.as_bytes(), out).ok_or_else(fit)?,
        (DataType::Binary, Value::Binary(data)) => bytes(data, out).ok_or_else(fit)?,
        (_, Value::Integer(v)) => integer(*v, data_type, out).ok_or_else(fit)?,
        _ => return Err(fit()),
    }
    Ok(())
}

fn bytes(data: &[u8], out: &mut Vec<u8>) -> Option<()> {
    let length = u32::try_from(data.len()).ok()?;
    out.extend_from_slice(&length.to_le_bytes());
    out.extend_from_slice(data);
    Some(())
}

fn integer(v: i128, data_type: DataType, out: &mut Vec<u8>) -> Option<()> {
    match data_type {
        DataType::Uint8 => out.extend_from_slice(&u8::try_from(v).ok()?.to_le_bytes()),
        DataType::Uint16 => out.extend_from_slice(&u16::try_from(v).ok()?.to_le_bytes()),
        DataType::Uint32 => out.extend_from_slice(&u32::try_from(v).ok()?.to_le_bytes()),
        DataType::Uint64 => out.extend_from_slice(&u64::try_from(v).ok()?.to_le_bytes()),
        DataType::Int8 => out.extend_from_slice(&i8::try_from(v).ok()?.to_le_bytes()),
        DataType::Int16 => out.extend_from_slice(&i16::try_from(v).ok()?.to_le_bytes()),
        DataType::Int32 => out.extend_from_slice(&i32::try_from(v).ok()?.to_le_bytes()),
        DataType::Int64 => out.extend_from_slice(&i64::try_from(v).ok()?.to_le_bytes()),
        _ => return None,
    }
    Some(())
}

/// Reads one `data_type` value at the start of `payload`; returns it and the bytes it took.
pub fn unpack(payload: &[u8], data_type: DataType) -> Result<(Value, usize), ValueError> {
    let short = || ValueError::Truncated(data_type);
    if let Some(size) = data_type.size() {
        let b = payload.get(..size).ok_or_else(short)?;
        let mut w = [0u8; 8];
        w[..size].copy_from_slice(b);
        let value = match data_type {
            DataType::Float64 => Value::Real(f64::from_le_bytes(w)),
            DataType::Float32 => {
                Value::Real(f64::from(f32::from_le_bytes([w[0], w[1], w[2], w[3]])))
            }
            DataType::Uint8 => Value::Integer(i128::from(w[0])),
            DataType::Uint16 => Value::Integer(i128::from(u16::from_le_bytes([w[0], w[1]]))),
            DataType::Uint32 => {
                Value::Integer(i128::from(u32::from_le_bytes([w[0], w[1], w[2], w[3]])))
            }
            DataType::Uint64 => Value::Integer(i128::from(u64::from_le_bytes(w))),
            DataType::Int8 => Value::Integer(i128::from(w[0] as i8)),
            DataType::Int16 => Value::Integer(i128::from(i16::from_le_bytes([w[0], w[1]]))),
            DataType::Int32 => {
                Value::Integer(i128::from(i32::from_le_bytes([w[0], w[1], w[2], w[3]])))
            }
            _ => Value::Integer(i128::from(i64::from_le_bytes(w))),
        };
        return Ok((value, size));
    }
    let head = payload.get(..4).ok_or_else(short)?;
    let length = u32::from_le_bytes([head[0], head[1], head[2], head[3]]) as usize;
    let data = payload.get(4..4 + length).ok_or_else(short)?;
    let value = match data_type {
        DataType::String => Value::Text(
            std::str::from_utf8(data)
                .map_err(|_| ValueError::NotUtf8)?
                .to_owned(),
        ),
        _ => Value::Binary(data.to_vec()),
    };
    Ok((value, 4 + length))
}

/// Packs values of the given types in order (a DAT payload).
pub fn pack_all(values: &[(Value, DataType)]) -> Result<Vec<u8>, ValueError> {
    let mut out = Vec::with_capacity(8 * values.len());
    for (value, data_type) in values {
        pack(value, *data_type, &mut out)?;
    }
    Ok(out)
}

/// Unpacks a whole DAT payload of the given types; its length must match exactly.
pub fn unpack_all(payload: &[u8], types: &[DataType]) -> Result<Vec<Value>, ValueError> {
    let mut at = 0;
    let mut values = Vec::with_capacity(types.len());
    for &data_type in types {
        let (value, used) = unpack(&payload[at..], data_type)?;
        values.push(value);
        at += used;
    }
    match payload.len() - at {
        0 => Ok(values),
        extra => Err(ValueError::Trailing(extra)),
    }
}
