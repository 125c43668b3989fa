//! `OspSystemStructure.xml`, the Open Simulation Platform's system format (libcosim and its
//! demos: quarter truck, dp-ship): simulators (FMUs, each with an optional step size and
//! initial values), scalar variable connections, the start time, the base step and the
//! algorithm.
//!
//! The file has no stop time (`--stop-time`). Functions, signal and variable-group
//! connections are refused with their element and line. A connection's two variables are
//! oriented by the FMUs' own model descriptions (the output feeds the input), whatever order
//! the file writes them in; a `causality` attribute that disagrees is a warning.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use roxmltree::Node;

use super::error::SystemFileError;
use super::flat::{Component, Flat, Link};
use super::ssv::ParameterValue;
use super::xml::{self, Xml, child, children, elements, text};
use crate::algorithm::Method;
use crate::experiment::StartValue;
use crate::importer::Fmu;
use crate::loader::Loader;
use crate::transform::Transform;

/// Reads the OSP file at `path`.
pub(super) fn read(
    path: &Path,
    loader: &Loader,
    warnings: &mut Vec<String>,
) -> Result<Flat, SystemFileError> {
    let source = xml::read_text(path, "OSP system structure")?;
    let doc = xml::parse(path, &source)?;
    let xml = Xml::new(path, &doc);
    let root = doc.root_element();
    if root.tag_name().name() != "OspSystemStructure" {
        return Err(xml.error(root, "not an OspSystemStructure"));
    }
    let folder = path.parent().map_or_else(PathBuf::new, Path::to_path_buf);
    let mut flat = Flat {
        file: path.to_path_buf(),
        method: Some(Method::Jacobi),
        ..Flat::default()
    };
    let mut fmus = Vec::new();
    for e in elements(root) {
        match e.tag_name().name() {
            "StartTime" => flat.start = Some(xml.parse_number(e, "StartTime", text(e))?),
            "BaseStepSize" => flat.step = Some(xml.parse_number(e, "BaseStepSize", text(e))?),
            "Algorithm" if !text(e).eq_ignore_ascii_case("fixedStep") => {
                return Err(xml.error(
                    e,
                    format!(
                        "algorithm {:?}: qcar runs the fixed-step algorithm only",
                        text(e)
                    ),
                ));
            }
            "Simulators" => {
                for s in children(e, "Simulator") {
                    let (component, fmu) = simulator(&xml, s, &folder, loader)?;
                    flat.components.push(component);
                    fmus.push(fmu);
                }
            }
            "Functions" if elements(e).next().is_some() => {
                return Err(xml.error(
                    e,
                    "OSP functions (LinearTransformation, Sum, VectorSum) are not supported",
                ));
            }
            _ => {}
        }
    }
    if let Some(connections) = child(root, "Connections") {
        for c in elements(connections) {
            match c.tag_name().name() {
                "VariableConnection" => {
                    flat.links
                        .push(connection(&xml, c, &flat.components, &fmus, warnings)?)
                }
                other => {
                    return Err(xml.error(
                        c,
                        format!(
                            "<{other}> is not supported: qcar reads scalar VariableConnections"
                        ),
                    ));
                }
            }
        }
    }
    Ok(flat)
}

fn simulator(
    xml: &Xml,
    s: Node,
    folder: &Path,
    loader: &Loader,
) -> Result<(Component, Arc<Fmu>), SystemFileError> {
    let name = xml.required(s, "name")?;
    let source = xml.required(s, "source")?;
    let relative = source.strip_prefix("file:").unwrap_or(source);
    if relative.contains("://") {
        return Err(xml.error(
            s,
            format!("source {source:?}: qcar reads FMU files relative to the OSP file only"),
        ));
    }
    let path = folder.join(relative);
    let fmu = loader
        .open(&path)
        .map_err(|e| xml.error(s, format!("simulator `{name}`: {e}")))?;
    let mut starts = Vec::new();
    if let Some(list) = child(s, "InitialValues") {
        for v in children(list, "InitialValue") {
            let variable = xml.required(v, "variable")?;
            let Some(typed) = elements(v).next() else {
                return Err(xml.error(v, format!("initial value of `{variable}` has no value")));
            };
            starts.push(ParameterValue {
                name: variable.to_owned(),
                value: initial(xml, typed, variable)?,
                line: xml.line(v),
            });
        }
    }
    let component = Component {
        name: name.to_owned(),
        source: path,
        line: xml.line(s),
        starts,
        step: xml.number(s, "stepSize")?,
    };
    Ok((component, fmu))
}

fn initial(xml: &Xml, typed: Node, variable: &str) -> Result<StartValue, SystemFileError> {
    let value = xml.required(typed, "value")?;
    Ok(match typed.tag_name().name() {
        "Real" => StartValue::Real(xml.parse_number(typed, "value", value)?),
        "Integer" => {
            StartValue::Integer(value.trim().parse().map_err(|_| {
                xml.error(typed, format!("`{variable}`: {value:?} is not an integer"))
            })?)
        }
        "Boolean" => StartValue::Boolean(xml.parse_boolean(typed, "value", value)?),
        "String" => StartValue::Text(value.to_owned()),
        other => {
            return Err(xml.error(
                typed,
                format!("`{variable}`: <{other}> is not an initial value type"),
            ));
        }
    })
}

/// The two variables of a VariableConnection, output first.
fn connection(
    xml: &Xml,
    c: Node,
    components: &[Component],
    fmus: &[Arc<Fmu>],
    warnings: &mut Vec<String>,
) -> Result<Link, SystemFileError> {
    let ends: Vec<Node> = children(c, "Variable").collect();
    let [a, b] = ends.as_slice() else {
        return Err(xml.error(c, "a VariableConnection has two <Variable> elements"));
    };
    let mut causality = |v: &Node| -> Result<(String, Option<bool>), SystemFileError> {
        let simulator = xml.required(*v, "simulator")?;
        let name = xml.required(*v, "name")?;
        let index = components
            .iter()
            .position(|s| s.name == simulator)
            .ok_or_else(|| xml.error(*v, format!("no simulator `{simulator}`")))?;
        let port = fmus[index].ports().into_iter().find(|p| p.name == name);
        let Some(port) = port else {
            return Err(xml.error(
                *v,
                format!("simulator `{simulator}` has no variable `{name}`"),
            ));
        };
        let is_output = match port.direction {
            crate::participant::Direction::Output => Some(true),
            crate::participant::Direction::Input => Some(false),
            _ => None,
        };
        if let (Some(written), Some(out)) = (v.attribute("causality"), is_output)
            && (written == "output") != out
        {
            warnings.push(format!(
                "{}:{}: `{simulator}.{name}` is written as {written}, but its FMU declares it {}: oriented by the FMU",
                xml.file.display(),
                xml.line(*v),
                if out { "an output" } else { "an input" }
            ));
        }
        Ok((format!("{simulator}.{name}"), is_output))
    };
    let (first, first_out) = causality(a)?;
    let (second, second_out) = causality(b)?;
    let (from, to) = match (first_out, second_out) {
        (Some(true), Some(false)) => (first, second),
        (Some(false), Some(true)) => (second, first),
        _ => {
            return Err(xml.error(
                c,
                format!("`{first}` and `{second}` are not an output and an input"),
            ));
        }
    };
    Ok(Link {
        from,
        to,
        transform: Transform::Identity,
        line: xml.line(c),
        items: None,
    })
}
