//! The decoded DCPLib captures of `shared/dcp/`: one entry per datagram.

use std::path::PathBuf;

/// One datagram of a capture.
#[derive(Debug, Clone)]
pub struct Entry {
    pub index: usize,
    /// Seconds since the first datagram.
    pub time: f64,
    pub from_port: u16,
    pub to_port: u16,
    pub length: usize,
    /// The PDU type name the decoder printed.
    pub kind: String,
    /// The whole description line.
    pub text: String,
    pub bytes: Vec<u8>,
}

/// The folder of the captures: `$QCAR_SHARED/dcp`, else `../shared/dcp` beside the workspace.
pub fn folder() -> PathBuf {
    if let Some(shared) = std::env::var_os("QCAR_SHARED") {
        return PathBuf::from(shared).join("dcp");
    }
    let workspace = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    for candidate in [
        workspace.join("../shared/dcp"),
        PathBuf::from("/work/shared/dcp"),
    ] {
        if candidate.is_dir() {
            return candidate;
        }
    }
    workspace.join("../shared/dcp")
}

fn port(endpoint: &str) -> u16 {
    endpoint
        .rsplit(':')
        .next()
        .and_then(|p| p.parse().ok())
        .unwrap_or(0)
}

pub fn read_trace(file: &str) -> Vec<Entry> {
    let path = folder().join(file);
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    let mut entries: Vec<Entry> = Vec::new();
    for line in text.lines() {
        let line = line.trim();
        if let Some(hex) = line.strip_prefix("hex:") {
            let bytes = hex
                .split_whitespace()
                .map(|b| u8::from_str_radix(b, 16).unwrap_or_else(|_| panic!("bad hex {b}")))
                .collect();
            if let Some(last) = entries.last_mut() {
                last.bytes = bytes;
            }
        } else if let Some(rest) = line.strip_prefix('#') {
            let words: Vec<&str> = rest.split_whitespace().collect();
            // #0000 t= 0.000000 A -> B [dir...] len=24 KIND fields...
            let index = words[0].parse().unwrap_or(0);
            let time = words[2].parse().unwrap_or(0.0);
            let from_port = port(words[3]);
            let to_port = port(words[5]);
            let len_at = words
                .iter()
                .position(|w| w.starts_with("len="))
                .unwrap_or(0);
            let length = words[len_at]
                .trim_start_matches("len=")
                .parse()
                .unwrap_or(0);
            let kind = words.get(len_at + 1).copied().unwrap_or("").to_owned();
            entries.push(Entry {
                index,
                time,
                from_port,
                to_port,
                length,
                kind,
                text: line.to_owned(),
                bytes: Vec::new(),
            });
        }
    }
    entries
}
