//! The master's one CSV writer, shared by `results::CsvWriter` (a coupled run, columns
//! `instance.variable`) and `qcar simulate` (one FMU, plain variable names).
//!
//! The format, which scripts read, is fmpy's: a header of quoted names, `"time","a","b"`, with
//! a `"` inside a name doubled, then one row per point: the time, then each column, separated by
//! `,`, ended by `\n`. Reals are the shortest text that reads back to the same f64 (`0.001`,
//! `-0.0`, `1e-7`, `1.5e16`, `NaN`, `inf`: the text `ryu` gives), Integers are decimal,
//! Booleans 0/1 and Strings quoted as the names are.
//!
//! Rows are formatted straight into one 64 KiB block, which goes to the writer when the next row
//! might not fit, on [`CsvFile::flush`] and, as `BufWriter` does, on drop. The digits come from
//! `zmij` (the same shortest digits as `ryu`, about 40 % fewer instructions; its exponent
//! `e+16` is written `e16`, as `ryu` writes it, so the files are byte-identical to those of the
//! ryu writers before).

use std::io::{self, Write};

use crate::algorithm::Values;
use crate::participant::PortType;

/// Bytes gathered before they go to the writer.
const BLOCK: usize = 64 * 1024;
/// Room for one value and its separator: `,` and the text, which `put` writes in chunks of up
/// to 16 bytes. The text of an f64 is at most 24 bytes (`-2.2250738585072014e-308`), of an i32
/// 11.
const CELL_ROOM: usize = 32;
/// Room for a value's text after its separator.
const CELL_TEXT: usize = CELL_ROOM - 1;
/// The longest text of one value.
const LONGEST: usize = 24;

/// Where one column's value is: its type and the index into that type's values.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Cell {
    pub kind: PortType,
    pub slot: usize,
}

/// A CSV file being written: the header once, then rows.
pub struct CsvFile<W: Write> {
    /// `None` only after `into_inner`.
    out: Option<W>,
    block: Box<[u8]>,
    /// Bytes of `block` in use.
    len: usize,
    /// Room one row may need: the block is handed on before a row if less is left.
    row_room: usize,
    cells: Vec<Cell>,
    /// Whether a column is a String: its rows take the slower path of variable length.
    strings: bool,
    numbers: zmij::Buffer,
    integers: itoa::Buffer,
}

impl<W: Write> CsvFile<W> {
    /// A file with no columns but the time until `header` names them.
    pub fn new(writer: W) -> Self {
        Self {
            out: Some(writer),
            block: vec![0; BLOCK].into_boxed_slice(),
            len: 0,
            row_room: CELL_ROOM + 1,
            cells: Vec::new(),
            strings: false,
            numbers: zmij::Buffer::new(),
            integers: itoa::Buffer::new(),
        }
    }

    /// Writes the header, `"time"` then each column's name quoted, and takes the columns'
    /// cells, which `row` reads from its slices.
    pub fn header<'a>(
        &mut self,
        columns: impl IntoIterator<Item = (&'a str, Cell)>,
    ) -> io::Result<()> {
        self.cells.clear();
        self.bytes(b"\"time\"")?;
        for (name, cell) in columns {
            self.cells.push(cell);
            self.bytes(b",\"")?;
            self.bytes(name.replace('"', "\"\"").as_bytes())?;
            self.bytes(b"\"")?;
        }
        self.strings = self.cells.iter().any(|c| c.kind == PortType::String);
        self.row_room = CELL_ROOM * (self.cells.len() + 1) + 1;
        if self.block.len() < 2 * self.row_room {
            self.hand_on()?;
            self.block = vec![0; 2 * self.row_room].into_boxed_slice();
        }
        self.bytes(b"\n")
    }

    /// Writes one row: `time`, then each column's value from the slice of its type.
    ///
    /// A slot outside its slice is a bug of the caller and panics, as an index does.
    pub fn row(&mut self, time: f64, values: &Values) -> io::Result<()> {
        if self.strings {
            return self.row_with_strings(time, values);
        }
        let (reals, integers, booleans) = (&values.reals, &values.integers, &values.booleans);
        if self.block.len() - self.len < self.row_room {
            self.hand_on()?;
        }
        let mut len = self.len;
        let Some(at) = room(&mut self.block, len) else {
            return Err(overflow());
        };
        len += real(&mut self.numbers, at, time);
        for cell in &self.cells {
            self.block[len] = b',';
            len += 1;
            let Some(at) = room(&mut self.block, len) else {
                return Err(overflow());
            };
            len += match cell.kind {
                PortType::Real => real(&mut self.numbers, at, reals[cell.slot]),
                PortType::Boolean => {
                    at[0] = if booleans[cell.slot] { b'1' } else { b'0' };
                    1
                }
                PortType::Integer => put(at, self.integers.format(integers[cell.slot]).as_bytes()),
                // Rows with Strings take `row_with_strings`.
                PortType::String => 0,
            };
        }
        self.block[len] = b'\n';
        self.len = len + 1;
        Ok(())
    }

    /// A row with String columns, whose length has no bound: built apart, then copied.
    #[cold]
    fn row_with_strings(&mut self, time: f64, values: &Values) -> io::Result<()> {
        let mut row = Vec::with_capacity(self.row_room);
        let mut scratch = [0u8; CELL_TEXT];
        let n = real(&mut self.numbers, &mut scratch, time);
        row.extend_from_slice(&scratch[..n]);
        for cell in &self.cells {
            row.push(b',');
            match cell.kind {
                PortType::Real => {
                    let n = real(&mut self.numbers, &mut scratch, values.reals[cell.slot]);
                    row.extend_from_slice(&scratch[..n]);
                }
                PortType::Integer => {
                    let text = self.integers.format(values.integers[cell.slot]);
                    row.extend_from_slice(text.as_bytes());
                }
                PortType::Boolean => row.push(if values.booleans[cell.slot] {
                    b'1'
                } else {
                    b'0'
                }),
                PortType::String => {
                    row.push(b'"');
                    row.extend_from_slice(
                        values.strings[cell.slot].replace('"', "\"\"").as_bytes(),
                    );
                    row.push(b'"');
                }
            }
        }
        row.push(b'\n');
        self.bytes(&row)
    }

    /// Hands every byte so far to the writer and flushes it.
    pub fn flush(&mut self) -> io::Result<()> {
        self.hand_on()?;
        match &mut self.out {
            Some(out) => out.flush(),
            None => Ok(()),
        }
    }

    /// The writer, after every byte was handed to it and it was flushed.
    pub fn into_inner(mut self) -> io::Result<W> {
        self.flush()?;
        self.out
            .take()
            .ok_or_else(|| io::Error::other("the CSV writer was already taken"))
    }

    /// Bytes that may be longer than a row's room (the header).
    fn bytes(&mut self, bytes: &[u8]) -> io::Result<()> {
        if self.block.len() - self.len < bytes.len() {
            self.hand_on()?;
            if bytes.len() > self.block.len() {
                return match &mut self.out {
                    Some(out) => out.write_all(bytes),
                    None => Ok(()),
                };
            }
        }
        self.block[self.len..self.len + bytes.len()].copy_from_slice(bytes);
        self.len += bytes.len();
        Ok(())
    }

    /// Writes the block so far to the writer and empties it (also when the write fails: the
    /// error ends the run, and the bytes are not written twice).
    fn hand_on(&mut self) -> io::Result<()> {
        let pending = std::mem::take(&mut self.len);
        match &mut self.out {
            Some(out) if pending > 0 => out.write_all(&self.block[..pending]),
            _ => Ok(()),
        }
    }
}

impl<W: Write> Drop for CsvFile<W> {
    /// Hands on what is left, ignoring errors, as `BufWriter` does: call `flush` to see them.
    fn drop(&mut self) {
        let _ = self.hand_on();
    }
}

/// Writes the shortest round-trip text of `value` at the start of `at` and returns its length.
#[inline]
fn real(numbers: &mut zmij::Buffer, at: &mut [u8; CELL_TEXT], value: f64) -> usize {
    if value.to_bits() == 0 {
        at[..3].copy_from_slice(b"0.0");
        return 3;
    }
    let text = numbers.format(value).as_bytes();
    if value.abs() >= 1e16 {
        return without_plus(at, text);
    }
    put(at, text)
}

/// The `CELL_TEXT` bytes of `block` from `at`, there by the row's room check.
#[inline]
fn room(block: &mut [u8], at: usize) -> Option<&mut [u8; CELL_TEXT]> {
    block.get_mut(at..)?.first_chunk_mut::<CELL_TEXT>()
}

#[cold]
fn overflow() -> io::Error {
    io::Error::other("a CSV row outgrew its room (a bug of results::csv)")
}

/// zmij writes a positive exponent `1e+16`, ryu (and so our files) `1e16`.
#[cold]
fn without_plus(at: &mut [u8; CELL_TEXT], text: &[u8]) -> usize {
    match text.iter().position(|&c| c == b'+') {
        Some(plus) => {
            at[..plus].copy_from_slice(&text[..plus]);
            at[plus..text.len() - 1].copy_from_slice(&text[plus + 1..]);
            text.len() - 1
        }
        None => put(at, text),
    }
}

/// Copies `text` to the start of `at` and returns its length: two overlapping fixed-size copies
/// instead of a `memcpy` call. (zmij and itoa never write more than `LONGEST` bytes; the bound
/// lets the compiler drop the copies' bounds checks.)
#[inline]
fn put(at: &mut [u8; CELL_TEXT], text: &[u8]) -> usize {
    let text = &text[..text.len().min(LONGEST)];
    let n = text.len();
    if n >= 16 {
        at[..16].copy_from_slice(&text[..16]);
        at[n - 16..n].copy_from_slice(&text[n - 16..]);
    } else if n >= 8 {
        at[..8].copy_from_slice(&text[..8]);
        at[n - 8..n].copy_from_slice(&text[n - 8..]);
    } else if n >= 4 {
        at[..4].copy_from_slice(&text[..4]);
        at[n - 4..n].copy_from_slice(&text[n - 4..]);
    } else {
        at[..n].copy_from_slice(text);
    }
    n
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::float_cmp)]

    use proptest::prelude::*;

    use super::*;

    fn text_of(value: f64) -> String {
        let mut at = [0u8; CELL_TEXT];
        let n = real(&mut zmij::Buffer::new(), &mut at, value);
        String::from_utf8(at[..n].to_vec()).unwrap()
    }

    fn same_as_ryu_and_round_trips(value: f64) {
        let text = text_of(value);
        assert_eq!(
            text,
            ryu::Buffer::new().format(value),
            "{:#x}",
            value.to_bits()
        );
        if !value.is_nan() {
            let back: f64 = text.parse().unwrap();
            assert_eq!(back.to_bits(), value.to_bits(), "{text}");
        }
    }

    #[test]
    fn special_values_are_written_as_ryu_writes_them() {
        for (value, text) in [
            (0.0, "0.0"),
            (-0.0, "-0.0"),
            (1.0, "1.0"),
            (0.001, "0.001"),
            (1e-7, "1e-7"),
            (1e16, "1e16"),
            (-1.5e300, "-1.5e300"),
            (f64::MIN_POSITIVE, "2.2250738585072014e-308"),
            (f64::from_bits(1), "5e-324"),
            (f64::MAX, "1.7976931348623157e308"),
            (f64::INFINITY, "inf"),
            (f64::NEG_INFINITY, "-inf"),
            (f64::NAN, "NaN"),
        ] {
            assert_eq!(text_of(value), text);
            same_as_ryu_and_round_trips(value);
        }
    }

    #[test]
    fn every_decimal_exponent_and_its_neighbours() {
        for exponent in -325..=308 {
            let value: f64 = format!("1e{exponent}").parse().unwrap();
            for v in [value, value.next_up(), value.next_down(), -value] {
                same_as_ryu_and_round_trips(v);
            }
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(20_000))]

        /// Any bit pattern: normal, subnormal, ±0, huge and tiny exponents, NaN and infinities.
        #[test]
        fn any_f64_is_written_as_ryu_writes_it_and_reads_back_exactly(bits in any::<u64>()) {
            same_as_ryu_and_round_trips(f64::from_bits(bits));
        }

        #[test]
        fn subnormals_read_back_exactly(mantissa in 1u64..(1 << 52), negative: bool) {
            let sign = if negative { 1 << 63 } else { 0 };
            same_as_ryu_and_round_trips(f64::from_bits(sign | mantissa));
        }

        #[test]
        fn rows_are_time_then_columns(
            time in any::<f64>(),
            reals in proptest::collection::vec(any::<f64>(), 0..6),
            integer in any::<i32>(),
            flag: bool,
        ) {
            let mut cells: Vec<Cell> = (0..reals.len())
                .map(|slot| Cell { kind: PortType::Real, slot })
                .collect();
            cells.insert(cells.len() / 2, Cell { kind: PortType::Integer, slot: 0 });
            cells.push(Cell { kind: PortType::Boolean, slot: 0 });
            let mut csv = CsvFile::new(Vec::new());
            csv.cells = cells;
            csv.row_room = CELL_ROOM * (csv.cells.len() + 1) + 1;
            csv.row(
                time,
                &Values {
                    reals: reals.clone(),
                    integers: vec![integer],
                    booleans: vec![flag],
                    strings: Vec::new(),
                },
            )
            .unwrap();
            let text = String::from_utf8(csv.into_inner().unwrap()).unwrap();
            let mut expected: Vec<String> = vec![ryu::Buffer::new().format(time).to_owned()];
            expected.extend(reals.iter().map(|&r| ryu::Buffer::new().format(r).to_owned()));
            expected.insert(1 + reals.len() / 2, integer.to_string());
            expected.push(if flag { "1" } else { "0" }.to_owned());
            prop_assert_eq!(text, expected.join(",") + "\n");
        }
    }

    #[test]
    fn the_header_quotes_names_and_doubles_quotes() {
        let cell = Cell {
            kind: PortType::Real,
            slot: 0,
        };
        let mut csv = CsvFile::new(Vec::new());
        csv.header([("plant.zs", cell), ("say \"hi\"", cell)])
            .unwrap();
        let text = String::from_utf8(csv.into_inner().unwrap()).unwrap();
        assert_eq!(text, "\"time\",\"plant.zs\",\"say \"\"hi\"\"\"\n");
    }

    #[test]
    fn many_rows_cross_blocks_and_a_long_header_fits() {
        let long = "x".repeat(3 * BLOCK);
        let cell = Cell {
            kind: PortType::Real,
            slot: 0,
        };
        let mut csv = CsvFile::new(Vec::new());
        csv.header([(long.as_str(), cell)]).unwrap();
        let mut expected = format!("\"time\",\"{long}\"\n");
        for n in 0..20_000 {
            let (t, x) = (n as f64 * 1e-3, (n as f64).sin() * 1e-3);
            csv.row(
                t,
                &Values {
                    reals: vec![x],
                    ..Values::default()
                },
            )
            .unwrap();
            let mut numbers = ryu::Buffer::new();
            expected.push_str(numbers.format(t));
            expected.push(',');
            expected.push_str(numbers.format(x));
            expected.push('\n');
        }
        let text = String::from_utf8(csv.into_inner().unwrap()).unwrap();
        assert_eq!(text, expected);
    }

    #[test]
    fn dropping_hands_on_the_rest() {
        let mut out = Vec::new();
        {
            let mut csv = CsvFile::new(&mut out);
            csv.row(0.5, &Values::default()).unwrap();
        }
        assert_eq!(out, b"0.5\n");
    }
}
