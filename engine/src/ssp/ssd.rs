//! `SystemStructure.ssd`, valid against the SSP 1.0 schema.

use modeldesc::lexical::format_f64;

use crate::algorithm::Method;
use crate::participant::PortType;

use super::inputs::INPUTS_FILE;
use super::model::{Component, Connector, SspConnection, SspSystem};
use super::xml::{Lines, attributes};

const SSC: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";
const SSD: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
const SSV: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";
/// The namespace of qcar's annotation of the default experiment.
pub const QCAR_NAMESPACE: &str = "urn:qcar:experiment";
/// The annotation's type.
pub const QCAR_ANNOTATION: &str = "org.qcar.experiment";

/// Where a component's parameter set goes in the archive.
pub fn parameter_file(component: &Component) -> String {
    format!("resources/{}.ssv", component.name)
}

/// The SSD text of `system`.
pub fn system_structure(system: &SspSystem) -> String {
    let mut doc = Lines::new();
    let tool = format!("qcar {}", env!("CARGO_PKG_VERSION"));
    doc.line(
        0,
        &format!(
            "<ssd:SystemStructureDescription{}>",
            attributes(&[
                ("xmlns:ssc", SSC),
                ("xmlns:ssd", SSD),
                ("xmlns:ssv", SSV),
                ("version", "1.0"),
                ("name", &system.name),
                ("generationTool", &tool),
            ])
        ),
    );
    doc.line(
        1,
        &format!("<ssd:System{}>", attributes(&[("name", &system.name)])),
    );
    if !system.inputs.is_empty() {
        doc.line(2, "<ssd:Connectors>");
        for input in &system.inputs {
            connector(&mut doc, 3, &input.name, "input", PortType::Real);
        }
        doc.line(2, "</ssd:Connectors>");
    }
    doc.line(2, "<ssd:Elements>");
    for c in &system.components {
        component(&mut doc, c);
    }
    doc.line(2, "</ssd:Elements>");
    if !system.connections.is_empty() {
        doc.line(2, "<ssd:Connections>");
        for c in &system.connections {
            connection(&mut doc, c);
        }
        doc.line(2, "</ssd:Connections>");
    }
    doc.line(1, "</ssd:System>");
    default_experiment(&mut doc, system);
    doc.line(0, "</ssd:SystemStructureDescription>");
    doc.finish()
}

fn type_element(ty: PortType) -> &'static str {
    match ty {
        PortType::Real => "<ssc:Real/>",
        PortType::Integer => "<ssc:Integer/>",
        PortType::Boolean => "<ssc:Boolean/>",
        PortType::String => "<ssc:String/>",
    }
}

fn connector(doc: &mut Lines, depth: usize, name: &str, kind: &str, ty: PortType) {
    doc.line(
        depth,
        &format!(
            "<ssd:Connector{}>{}</ssd:Connector>",
            attributes(&[("name", name), ("kind", kind)]),
            type_element(ty)
        ),
    );
}

fn component(doc: &mut Lines, c: &Component) {
    doc.line(
        3,
        &format!(
            "<ssd:Component{}>",
            attributes(&[
                ("name", &c.name),
                ("type", "application/x-fmu-sharedlibrary"),
                ("source", &c.source),
            ])
        ),
    );
    if !c.connectors.is_empty() {
        doc.line(4, "<ssd:Connectors>");
        for Connector { name, kind, ty } in &c.connectors {
            connector(doc, 5, name, kind.as_str(), *ty);
        }
        doc.line(4, "</ssd:Connectors>");
    }
    if !c.parameters.is_empty() {
        doc.line(4, "<ssd:ParameterBindings>");
        doc.line(
            5,
            &format!(
                "<ssd:ParameterBinding{}/>",
                attributes(&[
                    ("type", "application/x-ssp-parameter-set"),
                    ("source", &parameter_file(c)),
                ])
            ),
        );
        doc.line(4, "</ssd:ParameterBindings>");
    }
    doc.line(3, "</ssd:Component>");
}

fn connection(doc: &mut Lines, c: &SspConnection) {
    let mut pairs: Vec<(&str, &str)> = Vec::new();
    if let Some(element) = &c.start_element {
        pairs.push(("startElement", element));
    }
    pairs.push(("startConnector", &c.start_connector));
    pairs.push(("endElement", &c.end_element));
    pairs.push(("endConnector", &c.end_connector));
    doc.line(3, &format!("<ssd:Connection{}/>", attributes(&pairs)));
}

/// Start and stop, and in qcar's annotation what SSP 1.0 cannot say: the communication step,
/// the algorithm and where the sampled system inputs are.
fn default_experiment(doc: &mut Lines, system: &SspSystem) {
    let start = format_f64(system.start);
    let stop = format_f64(system.stop);
    doc.line(
        1,
        &format!(
            "<ssd:DefaultExperiment{}>",
            attributes(&[("startTime", &start), ("stopTime", &stop)])
        ),
    );
    doc.line(2, "<ssd:Annotations>");
    doc.line(
        3,
        &format!(
            "<ssc:Annotation{}>",
            attributes(&[("type", QCAR_ANNOTATION)])
        ),
    );
    let step = format_f64(system.step);
    let algorithm = match system.method {
        Method::GaussSeidel => "gauss-seidel",
        Method::Jacobi => "jacobi",
    };
    let mut pairs = vec![
        ("xmlns:qcar", QCAR_NAMESPACE),
        ("step", step.as_str()),
        ("algorithm", algorithm),
    ];
    if !system.inputs.is_empty() {
        pairs.push(("inputs", INPUTS_FILE));
    }
    doc.line(4, &format!("<qcar:Experiment{}/>", attributes(&pairs)));
    doc.line(3, "</ssc:Annotation>");
    doc.line(2, "</ssd:Annotations>");
    doc.line(1, "</ssd:DefaultExperiment>");
}
