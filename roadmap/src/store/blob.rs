//! Samples in a BLOB: packed little-endian IEEE 754 doubles, 8 bytes each (the same bytes on
//! every platform, and a 20 000-sample pass is one 160 kB value instead of 20 000 rows).

use crate::error::MapError;

pub fn encode(values: &[f64]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_le_bytes()).collect()
}

pub fn decode(bytes: &[u8], column: &str) -> Result<Vec<f64>, MapError> {
    if !bytes.len().is_multiple_of(8) {
        return Err(MapError::Damaged(format!(
            "column {column} holds {} bytes, not a whole number of doubles",
            bytes.len()
        )));
    }
    Ok(bytes
        .chunks_exact(8)
        .map(|c| {
            let mut b = [0u8; 8];
            b.copy_from_slice(c);
            f64::from_le_bytes(b)
        })
        .collect())
}
