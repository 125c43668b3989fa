//! The numeric FMI 3 types as the master's ports carry them: every one converts to and from
//! f64 (Real ports directly; Integer ports as the i32 they hold, exact in f64; Boolean as 0/1),
//! refusing a value the target type cannot hold instead of wrapping it.

/// A value type of an fmi3Get/fmi3Set function that travels through f64.
pub trait Number: Copy + Default {
    fn to_f64(self) -> f64;
    /// `None` if `value` is not representable (fractional or out of range for an integer).
    fn from_f64(value: f64) -> Option<Self>;
}

impl Number for f64 {
    fn to_f64(self) -> f64 {
        self
    }
    fn from_f64(value: f64) -> Option<Self> {
        Some(value)
    }
}

impl Number for f32 {
    fn to_f64(self) -> f64 {
        f64::from(self)
    }
    /// Rounded to the nearest f32, as any Float32 input is.
    #[allow(clippy::cast_possible_truncation)]
    fn from_f64(value: f64) -> Option<Self> {
        Some(value as f32)
    }
}

impl Number for bool {
    fn to_f64(self) -> f64 {
        if self { 1.0 } else { 0.0 }
    }
    fn from_f64(value: f64) -> Option<Self> {
        Some(value != 0.0)
    }
}

macro_rules! integer {
    ($($t:ty),+) => {$(
        impl Number for $t {
            #[allow(clippy::cast_precision_loss)]
            fn to_f64(self) -> f64 {
                self as f64
            }
            #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
            fn from_f64(value: f64) -> Option<Self> {
                let fits = value.fract() == 0.0 && value >= <$t>::MIN as f64 && value <= <$t>::MAX as f64;
                fits.then(|| value as $t)
            }
        }
    )+};
}

integer!(i8, u8, i16, u16, i32, u32, i64, u64);

/// Binary values as the String ports carry them: lowercase hexadecimal, two digits a byte (as
/// modelDescription.xml writes Binary start values).
pub fn to_hex(bytes: &[u8]) -> String {
    const DIGITS: &[u8; 16] = b"0123456789abcdef";
    let mut text = String::with_capacity(bytes.len() * 2);
    for byte in bytes {
        text.push(char::from(DIGITS[usize::from(byte >> 4)]));
        text.push(char::from(DIGITS[usize::from(byte & 15)]));
    }
    text
}

/// The bytes of a hexadecimal text (either case), or `None` if it is not one.
pub fn from_hex(text: &str) -> Option<Vec<u8>> {
    let digits = text.as_bytes();
    if !digits.len().is_multiple_of(2) {
        return None;
    }
    let value = |d: u8| {
        char::from(d)
            .to_digit(16)
            .and_then(|v| u8::try_from(v).ok())
    };
    digits
        .chunks(2)
        .map(|pair| Some(value(pair[0])? << 4 | value(pair[1])?))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integers_refuse_what_they_cannot_hold() {
        assert_eq!(i8::from_f64(127.0), Some(127));
        assert_eq!(i8::from_f64(128.0), None);
        assert_eq!(u8::from_f64(-1.0), None);
        assert_eq!(i32::from_f64(1.5), None);
        assert_eq!(u64::from_f64(3.0), Some(3));
        assert_eq!(f32::from_f64(0.1), Some(0.1f32));
        assert_eq!(bool::from_f64(1.0), Some(true));
    }

    #[test]
    fn hex_round_trips_and_refuses_non_hex() {
        assert_eq!(to_hex(b"foo"), "666f6f");
        assert_eq!(from_hex("666F6f").as_deref(), Some(&b"foo"[..]));
        assert_eq!(from_hex("6"), None);
        assert_eq!(from_hex("zz"), None);
        assert_eq!(from_hex(""), Some(vec![]));
    }
}
