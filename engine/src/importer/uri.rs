//! The `file:///` URI of the resources folder that fmi2Instantiate receives.
//!
//! FMUs parse this URI themselves, often naively, so it is written in the one form every FMU
//! accepts: `file:///` followed by the absolute path with `/` separators, each byte outside the
//! RFC 3986 unreserved set percent-encoded (a space becomes `%20`).

use std::path::{Component, Path};

/// The `file:///` URI of `path`, which should be absolute.
pub fn file_uri(path: &Path) -> String {
    let mut uri = String::from("file://");
    let mut wrote_segment = false;
    for component in path.components() {
        let segment = match component {
            Component::Prefix(prefix) => prefix.as_os_str().to_string_lossy().into_owned(),
            Component::RootDir => continue,
            Component::CurDir => continue,
            Component::ParentDir => "..".to_owned(),
            Component::Normal(part) => part.to_string_lossy().into_owned(),
        };
        uri.push('/');
        encode_into(&segment, &mut uri);
        wrote_segment = true;
    }
    if !wrote_segment {
        uri.push('/');
    }
    uri
}

fn encode_into(segment: &str, uri: &mut String) {
    for byte in segment.bytes() {
        if byte.is_ascii_alphanumeric() || matches!(byte, b'-' | b'.' | b'_' | b'~' | b':') {
            uri.push(char::from(byte));
        } else {
            uri.push('%');
            uri.push(hex_digit(byte >> 4));
            uri.push(hex_digit(byte & 0x0f));
        }
    }
}

fn hex_digit(nibble: u8) -> char {
    char::from(b"0123456789ABCDEF"[usize::from(nibble & 0x0f)])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spaces_and_non_ascii_are_percent_encoded() {
        assert_eq!(
            file_uri(Path::new("/tmp/my fmu/resources")),
            "file:///tmp/my%20fmu/resources"
        );
        assert_eq!(file_uri(Path::new("/a/é#?%")), "file:///a/%C3%A9%23%3F%25");
        assert_eq!(file_uri(Path::new("/")), "file:///");
    }
}
