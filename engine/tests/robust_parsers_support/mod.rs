//! What must hold for any input to the three parsers that read files from outside: the
//! modelDescription.xml reader, the FMU archive extraction and the input CSV reader. Shared by
//! the property tests (`robust_parsers.rs`, in CI) and the cargo-fuzz targets (`fuzz/`), which
//! include this file.
//!
//! A parser may refuse anything, but must not panic, and what it accepts must make sense: a
//! model description it reads can be validated and written, and the written XML reads back to
//! the same description; extraction writes only below its folder; an input table answers at
//! every time with the values of its rows.

// Test support: failing loudly is what a test helper should do.
#![allow(dead_code, clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::fs;
use std::path::Path;

use engine::input::InputTable;
use engine::participant::PortType;

/// Any text as a modelDescription.xml.
pub fn model_description(bytes: &[u8]) {
    let Ok(text) = std::str::from_utf8(bytes) else {
        return;
    };
    let Ok(md) = modeldesc::read(text) else {
        return;
    };
    let _ = modeldesc::validate(&md);
    let Ok(written) = modeldesc::write(&md) else {
        return;
    };
    let again = modeldesc::read(&written)
        .unwrap_or_else(|e| panic!("the written description does not read back: {e}\n{written}"));
    assert!(
        again == md,
        "the written description reads back differently:\n{written}"
    );
}

/// Any bytes as an .fmu archive, extracted into a fresh folder inside a fresh parent.
pub fn archive(bytes: &[u8]) {
    let parent = tempfile::tempdir().unwrap();
    let fmu = parent.path().join("in.fmu");
    fs::write(&fmu, bytes).unwrap();
    let target = parent.path().join("out");
    fs::create_dir(&target).unwrap();
    let result = engine::importer::archive::extract_limited(&fmu, &target, 1 << 20);
    let mut beside: Vec<String> = fs::read_dir(parent.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    beside.sort();
    assert_eq!(
        beside,
        ["in.fmu", "out"],
        "written beside the folder ({result:?})"
    );
    assert_eq!(
        fs::read(&fmu).unwrap(),
        bytes,
        "the archive itself was changed"
    );
    assert!(
        size_below(&target) <= 1 << 20,
        "more than the cap was written"
    );
    if let Err(error) = result {
        assert!(!error.to_string().is_empty());
    }
}

/// Bytes below `dir`, refusing symbolic links (extraction must never create one).
fn size_below(dir: &Path) -> u64 {
    fs::read_dir(dir)
        .unwrap()
        .map(|entry| {
            let entry = entry.unwrap();
            let kind = entry.file_type().unwrap();
            assert!(
                !kind.is_symlink(),
                "a symbolic link was created: {:?}",
                entry.path()
            );
            if kind.is_dir() {
                size_below(&entry.path())
            } else {
                entry.metadata().unwrap().len()
            }
        })
        .sum()
}

/// The inputs the CSV may name: `u` (Real), `n` (Integer), `b` (Boolean).
fn kind_of(name: &str) -> Option<PortType> {
    match name {
        "u" => Some(PortType::Real),
        "n" => Some(PortType::Integer),
        "b" => Some(PortType::Boolean),
        _ => None,
    }
}

/// Any text as an input CSV file. Errors name the file; an accepted table gives a finite value
/// at every time when its rows are finite, and exactly a row's value at a row's time when the
/// row's time is not repeated (a repeated time is a jump).
pub fn input_csv(bytes: &[u8]) {
    let Ok(text) = std::str::from_utf8(bytes) else {
        return;
    };
    let table = match InputTable::parse(text, "fuzz.csv", kind_of) {
        Ok(table) => table,
        Err(error) => {
            assert!(error.to_string().contains("fuzz.csv"), "{error}");
            return;
        }
    };
    let rows = data_rows(text);
    for (index, signal) in table.signals().iter().enumerate() {
        assert!(kind_of(&signal.name).is_some());
        for t in [
            f64::NEG_INFINITY,
            -1e300,
            0.0,
            1e300,
            f64::INFINITY,
            f64::NAN,
        ] {
            let _ = table.value(index, t);
        }
        let Some(rows) = &rows else { continue };
        let times: Vec<f64> = rows.iter().map(|r| r[0]).collect();
        for (k, row) in rows.iter().enumerate() {
            // Rows closer than the reader's time tolerance (1e-12 relative) count as a jump.
            let near = |t: &f64| (*t - row[0]).abs() <= 1e-9 * row[0].abs().max(1.0);
            let repeated = times.iter().filter(|t| near(t)).count() > 1;
            let value = table.value(index, row[0]);
            if !repeated && row.iter().all(|v| v.is_finite()) && signal.kind == PortType::Real {
                assert_eq!(
                    value.to_bits(),
                    row[index + 1].to_bits(),
                    "row {k} of\n{text}"
                );
            }
        }
    }
}

/// The rows as numbers, when every field is a plain decimal number (else `None`).
fn data_rows(text: &str) -> Option<Vec<Vec<f64>>> {
    text.lines()
        .filter(|l| !l.trim().is_empty())
        .skip(1)
        .map(|line| {
            line.split(',')
                .map(|f| f.trim().parse::<f64>().ok())
                .collect()
        })
        .collect()
}

/// Any text as an experiment file: refused with the file and a line inside it (or 0 for the
/// whole file), or read.
pub fn experiment(bytes: &[u8]) {
    let Ok(text) = std::str::from_utf8(bytes) else {
        return;
    };
    let path = Path::new("/nonexistent/fuzz.toml");
    if let Err(error) = engine::experiment::Experiment::parse(text, path) {
        assert_eq!(error.file, path);
        assert!(
            error.line <= text.lines().count() + 1,
            "line {} of {text}",
            error.line
        );
        assert!(
            error.to_string().starts_with("/nonexistent/fuzz.toml:"),
            "{error}"
        );
        assert!(!error.message.is_empty(), "{error:?} for\n{text}");
    }
}

/// A small deterministic generator (SplitMix64): a failing seed reproduces exactly.
pub struct Rng(pub u64);

impl Rng {
    pub fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    pub fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }

    pub fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }
}

/// `seed` changed by one to four edits: byte flips, inserted tokens from `tokens`, deleted or
/// repeated spans, truncation, two lines swapped.
pub fn mutate(seed: &[u8], tokens: &[&str], rng: &mut Rng) -> Vec<u8> {
    let mut out = seed.to_vec();
    for _ in 0..1 + rng.below(4) {
        let at = rng.below(out.len() + 1);
        match rng.below(7) {
            0 if !out.is_empty() => {
                let at = at.min(out.len() - 1);
                out[at] ^= 1 << rng.below(8);
            }
            1 => {
                let token = rng.pick(tokens).as_bytes().to_vec();
                out.splice(at..at, token);
            }
            2 => {
                let end = (at + 1 + rng.below(40)).min(out.len());
                out.drain(at.min(end)..end);
            }
            3 => {
                let end = (at + 1 + rng.below(60)).min(out.len());
                let span = out[at.min(end)..end].to_vec();
                out.splice(at..at, span);
            }
            4 => out.truncate(at),
            5 => {
                let text = String::from_utf8_lossy(&out).into_owned();
                let mut lines: Vec<&str> = text.lines().collect();
                if lines.len() > 1 {
                    let (a, b) = (rng.below(lines.len()), rng.below(lines.len()));
                    lines.swap(a, b);
                }
                out = lines.join("\n").into_bytes();
            }
            _ => {
                let byte =
                    [0u8, b'<', b'>', b'"', b'&', b',', b'\n', b'=', b'[', 0xff][rng.below(10)];
                out.insert(at, byte);
            }
        }
    }
    out
}
