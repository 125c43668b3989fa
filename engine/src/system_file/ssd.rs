//! `SystemStructure.ssd` (SSP 1.0): components, their connectors and parameter bindings,
//! nested systems (flattened to `sub.component`), connections with their transformations, the
//! units, and the default experiment with the step annotations of qcar and of OSP (libcosim).
//!
//! Refused, each with its element and line: components that are not FMUs (nested SSP
//! references), Model Exchange components, signal dictionaries, parameter mappings, and an
//! OSP algorithm other than the fixed-step one.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use modeldesc::BaseUnit;
use roxmltree::Node;

use super::error::SystemFileError;
use super::flat::{Component, Flat, SampledInputs};
use super::fmu_units::Descriptions;
use super::ssv::{self, ParameterValue};
use super::units::base_unit;
use super::wiring::{self, Edge, Key, Units};
use super::xml::{self, Xml, child, children, elements};
use crate::algorithm::Method;
use crate::loader::Loader;
use crate::transform::Transform;

/// The annotation type qcar's export writes (and reads back).
const QCAR_ANNOTATION: &str = "org.qcar.experiment";
/// libcosim's annotation type.
const OSP_ANNOTATION: &str = "com.opensimulationplatform";

/// Reads the SSD at `path` (relative paths in it are relative to its folder).
pub(super) fn read(
    path: &Path,
    loader: &Loader,
    warnings: &mut Vec<String>,
) -> Result<Flat, SystemFileError> {
    let text = xml::read_text(path, "system structure")?;
    let doc = xml::parse(path, &text)?;
    let xml = Xml::new(path, &doc);
    let root = doc.root_element();
    if root.tag_name().name() != "SystemStructureDescription" {
        return Err(xml.error(
            root,
            format!(
                "<{}> is not an SSP SystemStructureDescription",
                root.tag_name().name()
            ),
        ));
    }
    if let Some(version) = root.attribute("version")
        && !version.starts_with("1.")
    {
        warnings.push(format!(
            "{}: SSP version {version}: read as SSP 1.0",
            path.display()
        ));
    }
    let folder = path.parent().map_or_else(PathBuf::new, Path::to_path_buf);
    let mut reader = Reader {
        xml: &xml,
        folder,
        flat: Flat {
            file: path.to_path_buf(),
            ..Flat::default()
        },
        edges: Vec::new(),
        declared: HashMap::new(),
        definitions: units(&xml, root)?,
        system_parameters: Vec::new(),
        root_inputs: Vec::new(),
    };
    let system = child(root, "System")
        .ok_or_else(|| xml.error(root, "the SystemStructureDescription has no <System>"))?;
    reader.system(system, "")?;
    reader.default_experiment(root)?;
    reader.bind_system_parameters()?;
    reader.finish(loader, warnings)
}

/// The SSD's `ssd:Units`, by name.
fn units(xml: &Xml, root: Node) -> Result<HashMap<String, BaseUnit>, SystemFileError> {
    let mut out = HashMap::new();
    for list in children(root, "Units") {
        for unit in children(list, "Unit") {
            let name = xml.required(unit, "name")?;
            if let Some(base) = child(unit, "BaseUnit") {
                let base = base_unit(base).map_err(|m| xml.error(base, m))?;
                out.insert(name.to_owned(), base);
            }
        }
    }
    Ok(out)
}

struct Reader<'x, 'a> {
    xml: &'x Xml<'a>,
    folder: PathBuf,
    flat: Flat,
    edges: Vec<Edge>,
    /// The unit each connector declares.
    declared: HashMap<Key, String>,
    definitions: HashMap<String, BaseUnit>,
    /// Bindings on systems: (the system's path, parameter as named there, value).
    system_parameters: Vec<(String, ParameterValue)>,
    /// The root system's input connectors.
    root_inputs: Vec<(String, usize)>,
}

fn join(path: &str, name: &str) -> String {
    if path.is_empty() {
        name.to_owned()
    } else {
        format!("{path}.{name}")
    }
}

impl Reader<'_, '_> {
    fn system(&mut self, system: Node, path: &str) -> Result<(), SystemFileError> {
        let xml = self.xml;
        for e in elements(system) {
            match e.tag_name().name() {
                "SignalDictionaries" => {
                    return Err(xml.error(
                        e,
                        "signal dictionaries are not supported: connect the signals directly",
                    ));
                }
                "Connectors" => self.connectors(e, Key::System(path.to_owned(), String::new()))?,
                "ParameterBindings" => {
                    for p in self.bindings(e)? {
                        self.system_parameters.push((path.to_owned(), p));
                    }
                }
                _ => {}
            }
        }
        if path.is_empty()
            && let Some(list) = child(system, "Connectors")
        {
            for c in children(list, "Connector") {
                if c.attribute("kind") == Some("input") {
                    self.root_inputs
                        .push((xml.required(c, "name")?.to_owned(), xml.line(c)));
                }
            }
        }
        let mut subsystems = Vec::new();
        if let Some(list) = child(system, "Elements") {
            for e in elements(list) {
                match e.tag_name().name() {
                    "Component" => self.component(e, path)?,
                    "System" => {
                        let name = xml.required(e, "name")?;
                        subsystems.push(name.to_owned());
                        self.system(e, &join(path, name))?;
                    }
                    "SignalDictionaryReference" => {
                        return Err(xml.error(e, "signal dictionary references are not supported"));
                    }
                    other => {
                        return Err(
                            xml.error(e, format!("<{other}> is not an element qcar can run"))
                        );
                    }
                }
            }
        }
        if let Some(list) = child(system, "Connections") {
            for c in children(list, "Connection") {
                self.connection(c, path, &subsystems)?;
            }
        }
        Ok(())
    }

    /// Records the units of the connectors of `owner` (the key's connector name is replaced).
    fn connectors(&mut self, list: Node, owner: Key) -> Result<(), SystemFileError> {
        for c in children(list, "Connector") {
            let name = self.xml.required(c, "name")?.to_owned();
            let unit = elements(c).find_map(|t| t.attribute("unit"));
            if let Some(unit) = unit {
                let key = match &owner {
                    Key::System(p, _) => Key::System(p.clone(), name),
                    Key::Component(n, _) => Key::Component(n.clone(), name),
                };
                self.declared.insert(key, unit.to_owned());
            }
        }
        Ok(())
    }

    fn component(&mut self, node: Node, path: &str) -> Result<(), SystemFileError> {
        let xml = self.xml;
        let name = join(path, xml.required(node, "name")?);
        match node.attribute("type") {
            None | Some("application/x-fmu-sharedlibrary") => {}
            Some(other) => {
                return Err(xml.error(
                    node,
                    format!("component `{name}` is of type {other}: qcar runs FMU components (application/x-fmu-sharedlibrary) only"),
                ));
            }
        }
        if node.attribute("implementation") == Some("ModelExchange") {
            return Err(xml.error(
                node,
                format!(
                    "component `{name}` asks for Model Exchange: qcar imports FMI 2.0 Co-Simulation"
                ),
            ));
        }
        let source = self.source(node, xml.required(node, "source")?)?;
        let mut starts = Vec::new();
        let mut step = None;
        for e in elements(node) {
            match e.tag_name().name() {
                "Connectors" => self.connectors(e, Key::Component(name.clone(), String::new()))?,
                "ParameterBindings" => starts.extend(self.bindings(e)?),
                "Annotations" => step = step_size_hint(xml, e)?.or(step),
                _ => {}
            }
        }
        self.flat.components.push(Component {
            name,
            source,
            line: xml.line(node),
            starts,
            step,
        });
        Ok(())
    }

    /// A `source` URI relative to the SSD (or `file:`), as a path.
    fn source(&self, node: Node, uri: &str) -> Result<PathBuf, SystemFileError> {
        let relative = uri.strip_prefix("file:").unwrap_or(uri);
        if relative.contains("://") || relative.starts_with('#') {
            return Err(self.xml.error(
                node,
                format!(
                    "source {uri:?}: qcar reads files relative to the SSD (or file: URIs) only"
                ),
            ));
        }
        Ok(self.folder.join(relative))
    }

    fn bindings(&self, list: Node) -> Result<Vec<ParameterValue>, SystemFileError> {
        let xml = self.xml;
        let mut out = Vec::new();
        for binding in children(list, "ParameterBinding") {
            if let Some(mapping) = child(binding, "ParameterMapping") {
                return Err(xml.error(
                    mapping,
                    "parameter mappings are not supported: name the parameters as the FMU does",
                ));
            }
            if let Some(kind) = binding.attribute("type")
                && kind != "application/x-ssp-parameter-set"
            {
                return Err(xml.error(
                    binding,
                    format!("parameter binding of type {kind}: qcar reads SSV parameter sets only"),
                ));
            }
            let prefix = binding.attribute("prefix").unwrap_or("");
            let mut values = match binding.attribute("source") {
                Some(source) => self.external_ssv(binding, source)?,
                None => {
                    match child(binding, "ParameterValues").and_then(|v| child(v, "ParameterSet")) {
                        Some(set) => ssv::parameters(xml, set)?,
                        None => Vec::new(),
                    }
                }
            };
            for v in &mut values {
                v.name = format!("{prefix}{}", v.name);
            }
            out.extend(values);
        }
        Ok(out)
    }

    fn external_ssv(
        &self,
        binding: Node,
        source: &str,
    ) -> Result<Vec<ParameterValue>, SystemFileError> {
        let path = self.source(binding, source)?;
        let text = std::fs::read_to_string(&path).map_err(|e| {
            self.xml.error(
                binding,
                format!("cannot read the parameter set {}: {e}", path.display()),
            )
        })?;
        let doc = xml::parse(&path, &text)?;
        let xml = Xml::new(&path, &doc);
        let root = doc.root_element();
        if root.tag_name().name() != "ParameterSet" {
            return Err(xml.error(root, "not an SSV ParameterSet"));
        }
        ssv::parameters(&xml, root)
    }

    fn connection(
        &mut self,
        c: Node,
        path: &str,
        subsystems: &[String],
    ) -> Result<(), SystemFileError> {
        let xml = self.xml;
        let end = |element: Option<&str>, connector: &str| match element {
            None => Key::System(path.to_owned(), connector.to_owned()),
            Some(e) if subsystems.iter().any(|s| s == e) => {
                Key::System(join(path, e), connector.to_owned())
            }
            Some(e) => Key::Component(join(path, e), connector.to_owned()),
        };
        let from = end(
            c.attribute("startElement"),
            xml.required(c, "startConnector")?,
        );
        let to = end(c.attribute("endElement"), xml.required(c, "endConnector")?);
        let suppress = xml.boolean(c, "suppressUnitConversion")?.unwrap_or(false);
        let found = elements(c).find(|e| e.tag_name().name().ends_with("Transformation"));
        let (transform, items) = match found {
            Some(t) if t.tag_name().name() == "EnumerationMappingTransformation" => {
                (Transform::Identity, Some(item_names(xml, t)?))
            }
            Some(t) => (transformation(xml, t)?, None),
            None => (Transform::Identity, None),
        };
        self.edges.push(Edge {
            from,
            to,
            transform,
            convert_units: !suppress,
            items,
            line: xml.line(c),
        });
        Ok(())
    }

    fn default_experiment(&mut self, root: Node) -> Result<(), SystemFileError> {
        let xml = self.xml;
        let Some(experiment) = child(root, "DefaultExperiment") else {
            return Ok(());
        };
        self.flat.start = xml.number(experiment, "startTime")?;
        self.flat.stop = xml.number(experiment, "stopTime")?;
        for annotation in experiment
            .descendants()
            .filter(|n| n.tag_name().name() == "Annotation")
        {
            match annotation.attribute("type") {
                Some(QCAR_ANNOTATION) => self.qcar_annotation(annotation)?,
                Some(OSP_ANNOTATION) => self.osp_annotation(annotation)?,
                _ => {}
            }
        }
        Ok(())
    }

    fn qcar_annotation(&mut self, annotation: Node) -> Result<(), SystemFileError> {
        let xml = self.xml;
        let Some(e) = child(annotation, "Experiment") else {
            return Ok(());
        };
        self.flat.step = xml.number(e, "step")?.or(self.flat.step);
        self.flat.method = match e.attribute("algorithm") {
            None => self.flat.method,
            Some("gauss-seidel") => Some(Method::GaussSeidel),
            Some("jacobi") => Some(Method::Jacobi),
            Some(other) => {
                return Err(xml.error(
                    e,
                    format!("algorithm {other:?}: qcar has gauss-seidel and jacobi"),
                ));
            }
        };
        if let Some(inputs) = e.attribute("inputs") {
            self.flat.inputs = Some(SampledInputs {
                file: self.source(e, inputs)?,
                line: xml.line(e),
            });
        }
        Ok(())
    }

    fn osp_annotation(&mut self, annotation: Node) -> Result<(), SystemFileError> {
        let xml = self.xml;
        let Some(algorithm) = child(annotation, "Algorithm") else {
            return Ok(());
        };
        for a in elements(algorithm) {
            if a.tag_name().name() != "FixedStepAlgorithm" {
                return Err(xml.error(
                    a,
                    format!(
                        "OSP algorithm <{}>: qcar runs the fixed-step algorithm only",
                        a.tag_name().name()
                    ),
                ));
            }
            let step = xml
                .number(a, "baseStepSize")?
                .or(xml.number(a, "stepSize")?);
            self.flat.step = step.or(self.flat.step);
            if self.flat.method.is_none() {
                // libcosim's fixed-step algorithm steps every simulator in parallel from the
                // values of the last point: Jacobi.
                self.flat.method = Some(Method::Jacobi);
            }
        }
        Ok(())
    }

    /// Bindings on systems name `element.parameter` relative to the system: each goes to the
    /// component whose flattened name is the longest prefix of its full name.
    fn bind_system_parameters(&mut self) -> Result<(), SystemFileError> {
        for (path, p) in std::mem::take(&mut self.system_parameters) {
            let full = join(&path, &p.name);
            let target = self
                .flat
                .components
                .iter_mut()
                .filter(|c| full.starts_with(&format!("{}.", c.name)))
                .max_by_key(|c| c.name.len());
            let Some(component) = target else {
                return Err(SystemFileError {
                    file: self.flat.file.clone(),
                    line: p.line,
                    message: format!("parameter `{full}` names no component of the system"),
                });
            };
            let variable = full[component.name.len() + 1..].to_owned();
            component.starts.push(ParameterValue {
                name: variable,
                ..p
            });
        }
        Ok(())
    }

    fn finish(
        mut self,
        loader: &Loader,
        warnings: &mut Vec<String>,
    ) -> Result<Flat, SystemFileError> {
        let sampled = self.flat.inputs.is_some();
        if !sampled {
            for (input, line) in &self.root_inputs {
                warnings.push(format!(
                    "{}:{line}: system input `{input}` is fed by nothing: what it connects to keeps its start value",
                    self.flat.file.display()
                ));
            }
        }
        let units = ConnectorUnits {
            declared: &self.declared,
            definitions: &self.definitions,
            sources: self
                .flat
                .components
                .iter()
                .map(|c| (c.name.clone(), c.source.clone()))
                .collect(),
            fmus: Descriptions { loader },
        };
        let links = wiring::resolve(&self.edges, &units, sampled).map_err(|(line, message)| {
            SystemFileError {
                file: self.flat.file.clone(),
                line,
                message,
            }
        })?;
        self.flat.links = links;
        Ok(self.flat)
    }
}

/// Where a connector's unit comes from: the SSD, else the FMU.
struct ConnectorUnits<'r> {
    declared: &'r HashMap<Key, String>,
    definitions: &'r HashMap<String, BaseUnit>,
    sources: HashMap<String, PathBuf>,
    fmus: Descriptions<'r>,
}

impl Units for ConnectorUnits<'_> {
    fn item_value(&self, key: &Key, item: &str) -> Option<i32> {
        let Key::Component(component, variable) = key else {
            return None;
        };
        self.fmus
            .item_value(self.sources.get(component)?, variable, item)
    }

    fn unit(&self, key: &Key) -> Option<(String, BaseUnit)> {
        if let Some(name) = self.declared.get(key)
            && let Some(base) = self.definitions.get(name)
        {
            return Some((name.clone(), base.clone()));
        }
        let Key::Component(component, variable) = key else {
            return None;
        };
        let (name, base) = self.fmus.unit(self.sources.get(component)?, variable)?;
        match self.declared.get(key) {
            // The SSD names a unit it does not define: the FMU's definition of that name.
            Some(declared) if *declared != name => None,
            _ => Some((name, base)),
        }
    }
}

/// `<ssc:LinearTransformation>` and the mapping transformations.
fn transformation(xml: &Xml, t: Node) -> Result<Transform, SystemFileError> {
    let entries = |parse: &dyn Fn(Node, &str) -> Result<i64, SystemFileError>| -> Result<Vec<(i64, i64)>, SystemFileError> {
        children(t, "MapEntry")
            .map(|e| Ok((parse(e, xml.required(e, "source")?)?, parse(e, xml.required(e, "target")?)?)))
            .collect()
    };
    Ok(match t.tag_name().name() {
        "LinearTransformation" => Transform::Linear {
            factor: xml.number(t, "factor")?.unwrap_or(1.0),
            offset: xml.number(t, "offset")?.unwrap_or(0.0),
        },
        "IntegerMappingTransformation" => {
            let int = |e: Node, text: &str| {
                text.trim()
                    .parse::<i32>()
                    .map(i64::from)
                    .map_err(|_| xml.error(e, format!("{text:?} is not an integer")))
            };
            Transform::Integer(
                entries(&int)?
                    .into_iter()
                    .map(|(a, b)| (a as i32, b as i32))
                    .collect(),
            )
        }
        "BooleanMappingTransformation" => {
            let boolean =
                |e: Node, text: &str| xml.parse_boolean(e, "map entry", text).map(i64::from);
            Transform::Boolean(
                entries(&boolean)?
                    .into_iter()
                    .map(|(a, b)| (a != 0, b != 0))
                    .collect(),
            )
        }
        other => {
            return Err(xml.error(t, format!("<{other}> is not supported (qcar has the linear, Integer, Boolean and Enumeration mapping transformations)")));
        }
    })
}

/// The `MapEntry`s of an `ssc:EnumerationMappingTransformation`: item names.
fn item_names(xml: &Xml, t: Node) -> Result<Vec<(String, String)>, SystemFileError> {
    children(t, "MapEntry")
        .map(|e| {
            Ok((
                xml.required(e, "source")?.to_owned(),
                xml.required(e, "target")?.to_owned(),
            ))
        })
        .collect()
}

/// libcosim's `osp:StepSizeHint value` on a component.
fn step_size_hint(xml: &Xml, annotations: Node) -> Result<Option<f64>, SystemFileError> {
    for a in children(annotations, "Annotation") {
        if a.attribute("type") == Some(OSP_ANNOTATION)
            && let Some(hint) = child(a, "StepSizeHint")
        {
            return xml.number(hint, "value");
        }
    }
    Ok(None)
}
