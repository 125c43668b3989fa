//! Reading vendor annotations: `<Tool>` elements, their content kept verbatim.

use super::error::ReadError;
use crate::types::annotation::Tool;
use crate::xml::access::Attrs;
use crate::xml::dom::{Element, OPAQUE};

/// The `<Tool>` children of VendorAnnotations or Annotations. Anything else in there is a
/// vendor's business and is skipped rather than rejected.
pub(super) fn tools(element: &Element) -> Result<Vec<Tool>, ReadError> {
    let mut tools = Vec::new();
    for tool in element.children.iter().filter(|child| child.name == OPAQUE) {
        let mut a = Attrs::new(tool);
        let name = a.required("name")?;
        a.finish()?;
        tools.push(Tool {
            name,
            content: tool.raw.clone().unwrap_or_default(),
        });
    }
    Ok(tools)
}
