//! What can be wrong with a modelDescription.xml, with the line it was found on.

/// A modelDescription.xml that could not be read; the line is 1-based.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("line {line}: {kind}")]
pub struct ReadError {
    pub line: usize,
    pub kind: ReadErrorKind,
}

/// The fault itself, naming the element, attribute or value at fault.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ReadErrorKind {
    #[error("malformed XML: {0}")]
    Malformed(String),
    #[error("the root element is <{0}>, expected <fmiModelDescription>")]
    WrongRoot(String),
    #[error("<{element}> has an unknown attribute \"{attribute}\"")]
    UnknownAttribute { element: String, attribute: String },
    #[error("<{element}> has an unknown child element <{child}>")]
    UnknownElement { element: String, child: String },
    #[error("<{element}> is missing the required attribute \"{attribute}\"")]
    MissingAttribute { element: String, attribute: String },
    #[error("<{element}> is missing the required element <{child}>")]
    MissingElement { element: String, child: String },
    #[error(
        "<{element}> attribute \"{attribute}\" has the invalid value \"{value}\" \
         (expected {expected})"
    )]
    InvalidValue {
        element: String,
        attribute: String,
        value: String,
        expected: String,
    },
    #[error("<{child}> appears more than once in <{element}>")]
    DuplicateElement { element: String, child: String },
    #[error(
        "<{element}> \"{name}\" must contain exactly one type element ({allowed}), found {found}"
    )]
    TypeElement {
        element: String,
        name: String,
        allowed: String,
        found: usize,
    },
    #[error("<{element}> must not contain text")]
    UnexpectedText { element: String },
}

impl ReadError {
    pub(crate) fn new(line: usize, kind: ReadErrorKind) -> Self {
        Self { line, kind }
    }
}

/// The 1-based line that a byte offset of the document falls on.
pub(crate) fn line_of(xml: &str, offset: u64) -> usize {
    let end = usize::try_from(offset).unwrap_or(usize::MAX).min(xml.len());
    xml.as_bytes()[..end]
        .iter()
        .filter(|b| **b == b'\n')
        .count()
        + 1
}
