//! Vendor annotations: the one element whose content the standard leaves to the tools.

/// `<Tool name="..">` of VendorAnnotations or Annotations. The content is the raw XML between
/// the start and end tags, kept verbatim so a read-then-write loses nothing a vendor put there.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Tool {
    pub name: String,
    pub content: String,
}
