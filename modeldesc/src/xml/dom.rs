//! A small element tree built from quick-xml events.
//!
//! A tree rather than serde: the typed layer needs to say which element an unknown attribute is
//! on and on which line, accept children in any order, and keep the inside of every vendor
//! `<Tool>` byte for byte, none of which a derived deserializer can do.

use quick_xml::Reader;
use quick_xml::events::attributes::AttrError;
use quick_xml::events::{BytesStart, Event};

use crate::error::read::{ReadError, ReadErrorKind, line_of};

/// The element whose content is vendor territory, kept raw instead of parsed.
pub(crate) const OPAQUE: &str = "Tool";

/// One element: its name, attributes (unescaped), child elements and where it starts.
#[derive(Debug, Default)]
pub(crate) struct Element {
    pub name: String,
    pub attributes: Vec<(String, String)>,
    pub children: Vec<Element>,
    pub line: usize,
    /// For `<Tool>` elements only: the raw XML between the start and end tags.
    pub raw: Option<String>,
    /// Whether non-whitespace text (or CDATA, or an entity) appeared directly inside.
    pub has_text: bool,
}

/// Parses a whole document into its root element.
pub(crate) fn parse(xml: &str) -> Result<Element, ReadError> {
    let xml = xml.strip_prefix('\u{feff}').unwrap_or(xml);
    let mut reader = Reader::from_str(xml);
    let mut stack: Vec<Element> = Vec::new();
    let mut root: Option<Element> = None;
    let mut lines = Lines::new(xml);
    loop {
        let line = lines.at(reader.buffer_position());
        let event = reader
            .read_event()
            .map_err(|e| malformed(xml, &reader, &e))?;
        match event {
            Event::Start(start) => {
                let mut element = element(&reader, &start, line)?;
                if element.name == OPAQUE {
                    let span = reader
                        .read_to_end(start.name())
                        .map_err(|e| malformed(xml, &reader, &e))?;
                    element.raw = Some(slice(xml, span.start, span.end).to_owned());
                    attach(&mut stack, &mut root, element, line)?;
                } else {
                    stack.push(element);
                }
            }
            Event::Empty(start) => {
                let mut element = element(&reader, &start, line)?;
                if element.name == OPAQUE {
                    element.raw = Some(String::new());
                }
                attach(&mut stack, &mut root, element, line)?;
            }
            Event::End(_) => {
                if let Some(done) = stack.pop() {
                    attach(&mut stack, &mut root, done, line)?;
                }
            }
            Event::Text(text) => {
                if !text.iter().all(u8::is_ascii_whitespace) {
                    mark_text(&mut stack, line)?;
                }
            }
            Event::CData(_) | Event::GeneralRef(_) => mark_text(&mut stack, line)?,
            Event::Eof => break,
            Event::Comment(_) | Event::Decl(_) | Event::PI(_) | Event::DocType(_) => {}
        }
    }
    finish(xml, stack, root)
}

fn finish(xml: &str, stack: Vec<Element>, root: Option<Element>) -> Result<Element, ReadError> {
    let end = line_of(xml, u64::MAX);
    if let Some(open) = stack.last() {
        let message = format!("<{}> (line {}) is never closed", open.name, open.line);
        return Err(ReadError::new(end, ReadErrorKind::Malformed(message)));
    }
    root.ok_or_else(|| ReadError::new(end, ReadErrorKind::Malformed("no root element".into())))
}

fn element(
    reader: &Reader<&[u8]>,
    start: &BytesStart<'_>,
    line: usize,
) -> Result<Element, ReadError> {
    let name = String::from_utf8_lossy(start.name().as_ref()).into_owned();
    let mut attributes = Vec::new();
    for attribute in start.attributes() {
        let attribute = attribute.map_err(|e| {
            let message = match e {
                AttrError::Duplicated(at, _) => {
                    format!("<{name}> repeats the attribute \"{}\"", key_at(start, at))
                }
                other => format!("in <{name}>: {other}"),
            };
            ReadError::new(line, ReadErrorKind::Malformed(message))
        })?;
        let key = String::from_utf8_lossy(attribute.key.as_ref()).into_owned();
        let value = attribute
            .decode_and_unescape_value(reader.decoder())
            .map_err(|e| {
                let message = format!("in <{name}> attribute \"{key}\": {e}");
                ReadError::new(line, ReadErrorKind::Malformed(message))
            })?;
        attributes.push((key, value.into_owned()));
    }
    Ok(Element {
        name,
        attributes,
        line,
        ..Element::default()
    })
}

fn attach(
    stack: &mut [Element],
    root: &mut Option<Element>,
    element: Element,
    line: usize,
) -> Result<(), ReadError> {
    if let Some(parent) = stack.last_mut() {
        parent.children.push(element);
        return Ok(());
    }
    if root.is_some() {
        let message = format!("a second root element <{}>", element.name);
        return Err(ReadError::new(line, ReadErrorKind::Malformed(message)));
    }
    *root = Some(element);
    Ok(())
}

fn mark_text(stack: &mut [Element], line: usize) -> Result<(), ReadError> {
    match stack.last_mut() {
        Some(parent) => {
            parent.has_text = true;
            Ok(())
        }
        None => Err(ReadError::new(
            line,
            ReadErrorKind::Malformed("text outside the root".into()),
        )),
    }
}

fn malformed(xml: &str, reader: &Reader<&[u8]>, error: &quick_xml::Error) -> ReadError {
    ReadError::new(
        line_of(xml, reader.error_position()),
        ReadErrorKind::Malformed(error.to_string()),
    )
}

fn slice(xml: &str, start: u64, end: u64) -> &str {
    let start = usize::try_from(start).unwrap_or(usize::MAX);
    let end = usize::try_from(end).unwrap_or(usize::MAX);
    xml.get(start..end).unwrap_or_default()
}

/// The attribute name starting at this offset of a start tag, for quick-xml's offset-only
/// duplicate-attribute error.
fn key_at(start: &BytesStart<'_>, at: usize) -> String {
    let tail = start.get(at..).unwrap_or_default();
    let end = tail
        .iter()
        .position(|b| *b == b'=' || b.is_ascii_whitespace())
        .unwrap_or(tail.len());
    String::from_utf8_lossy(tail.get(..end).unwrap_or_default()).into_owned()
}

/// Line numbers for offsets that only grow, counted incrementally so that numbering every
/// element stays linear in the document's length.
struct Lines<'x> {
    xml: &'x str,
    offset: usize,
    line: usize,
}

impl<'x> Lines<'x> {
    fn new(xml: &'x str) -> Self {
        Self {
            xml,
            offset: 0,
            line: 1,
        }
    }

    fn at(&mut self, offset: u64) -> usize {
        let target = usize::try_from(offset)
            .unwrap_or(usize::MAX)
            .min(self.xml.len());
        if target < self.offset {
            return line_of(self.xml, offset);
        }
        let skipped = self
            .xml
            .as_bytes()
            .get(self.offset..target)
            .unwrap_or_default();
        self.line += skipped.iter().filter(|b| **b == b'\n').count();
        self.offset = target;
        self.line
    }
}
