//! documentation/index.html: what the model is and every variable with its unit and meaning,
//! written from the same description as modelDescription.xml.

use anyhow::Result;
use fmi_export::modeldesc::{ModelDescription, ScalarVariable, VariableKind};
use fmi_export::{Model, describe};

use crate::version::FmiVersion;

/// The documentation page of `M`.
pub fn page<M: Model>() -> Result<String> {
    render::<M>(FmiVersion::Fmi2)
}

/// The documentation page of the FMI 3.0 FMU of `M`: the same variables, under FMI 3's type
/// names (Float64, Int32) and capabilities.
pub fn page_fmi3<M: Model>() -> Result<String> {
    render::<M>(FmiVersion::Fmi3)
}

fn render<M: Model>(version: FmiVersion) -> Result<String> {
    let md = describe::<M>()?;
    let mut html = String::new();
    html.push_str(&format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{name}</title>\n\
         <style>body{{font-family:sans-serif;max-width:60em;margin:2em auto}}\
         table{{border-collapse:collapse}}td,th{{border:1px solid #ccc;padding:.2em .5em;text-align:left}}</style>\n\
         </head>\n<body>\n<h1>{name}</h1>\n<p>{description}</p>\n",
        name = escape(&md.model_name),
        description = escape(md.description.as_deref().unwrap_or("")),
    ));
    html.push_str(&capabilities(&md, version));
    html.push_str("<h2>Variables</h2>\n<table>\n<tr><th>name</th><th>causality</th><th>variability</th><th>type</th><th>start</th><th>unit</th><th>description</th></tr>\n");
    for v in &md.model_variables {
        html.push_str(&row(v, version));
    }
    let standard = match version {
        FmiVersion::Fmi2 => "FMI 2.0",
        FmiVersion::Fmi3 => "FMI 3.0",
    };
    html.push_str(&format!(
        "</table>\n<h2>More</h2>\n<p>The model, its equations and the experiments are documented in the \
         project's README and in <code>shared/physics.md</code>; the FMU follows {standard} for \
         Co-Simulation (<a href=\"https://fmi-standard.org\">fmi-standard.org</a>).</p>\n</body>\n</html>\n",
    ));
    Ok(html)
}

fn capabilities(md: &ModelDescription, version: FmiVersion) -> String {
    let Some(cs) = &md.co_simulation else {
        return String::new();
    };
    if version == FmiVersion::Fmi3 {
        return format!(
            "<h2>Co-Simulation</h2>\n<ul>\n<li>modelIdentifier: {}</li>\n<li>instantiationToken: {}</li>\n\
             <li>variable communication step size: {}</li>\n<li>event mode: false</li>\n\
             <li>FMU state get/set and serialization: {}</li>\n<li>directional derivatives: {}</li>\n</ul>\n",
            escape(&cs.model_identifier),
            escape(&md.guid),
            cs.can_handle_variable_communication_step_size,
            cs.can_get_and_set_fmu_state && cs.can_serialize_fmu_state,
            cs.provides_directional_derivative
        );
    }
    format!(
        "<h2>Co-Simulation</h2>\n<ul>\n<li>modelIdentifier: {}</li>\n<li>GUID: {}</li>\n\
         <li>variable communication step size: {}</li>\n<li>input interpolation: {}</li>\n\
         <li>FMU state get/set and serialization: {}</li>\n<li>directional derivatives: {}</li>\n</ul>\n",
        escape(&cs.model_identifier),
        escape(&md.guid),
        cs.can_handle_variable_communication_step_size,
        cs.can_interpolate_inputs,
        cs.can_get_and_set_fmu_state && cs.can_serialize_fmu_state,
        cs.provides_directional_derivative
    )
}

fn row(v: &ScalarVariable, version: FmiVersion) -> String {
    let (real, integer) = match version {
        FmiVersion::Fmi2 => ("Real", "Integer"),
        FmiVersion::Fmi3 => ("Float64", "Int32"),
    };
    let (kind, start, unit) = match &v.kind {
        VariableKind::Real(r) => (real, r.start.map(|s| s.to_string()), r.unit.clone()),
        VariableKind::Integer(i) => (integer, i.start.map(|s| s.to_string()), None),
        VariableKind::Boolean(b) => ("Boolean", b.start.map(|s| s.to_string()), None),
        VariableKind::String(s) => ("String", s.start.clone(), None),
        VariableKind::Enumeration(e) => (
            "Enumeration",
            e.start.map(|s| s.to_string()),
            Some(e.declared_type.clone()),
        ),
    };
    format!(
        "<tr><td>{}</td><td>{}</td><td>{}</td><td>{kind}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
        escape(&v.name),
        v.effective_causality(),
        v.effective_variability(),
        escape(&start.unwrap_or_default()),
        escape(&unit.unwrap_or_default()),
        escape(v.description.as_deref().unwrap_or(""))
    )
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}
