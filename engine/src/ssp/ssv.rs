//! One SSV parameter set per component: the experiment's start values in their variables' types.

use modeldesc::lexical::format_f64;

use super::model::{Component, ParameterValue, SspSystem};
use super::xml::{Lines, attributes};

const SSV: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";

/// The SSV text of `component`'s start values. Every set is named after the system, so a tool
/// that applies parameter sets by name (ecos) applies all of them with one name.
pub fn parameter_set(system: &SspSystem, component: &Component) -> String {
    let mut doc = Lines::new();
    doc.line(
        0,
        &format!(
            "<ssv:ParameterSet{}>",
            attributes(&[
                ("xmlns:ssv", SSV),
                ("version", "1.0"),
                ("name", &system.name)
            ])
        ),
    );
    doc.line(1, "<ssv:Parameters>");
    for p in &component.parameters {
        let (tag, value) = match &p.value {
            ParameterValue::Real(v) => ("Real", format_f64(*v)),
            ParameterValue::Integer(v) => ("Integer", v.to_string()),
            ParameterValue::Boolean(v) => ("Boolean", v.to_string()),
            ParameterValue::String(v) => ("String", v.clone()),
        };
        doc.line(
            2,
            &format!("<ssv:Parameter{}>", attributes(&[("name", &p.name)])),
        );
        doc.line(
            3,
            &format!("<ssv:{tag}{}/>", attributes(&[("value", &value)])),
        );
        doc.line(2, "</ssv:Parameter>");
    }
    doc.line(1, "</ssv:Parameters>");
    doc.line(0, "</ssv:ParameterSet>");
    doc.finish()
}
