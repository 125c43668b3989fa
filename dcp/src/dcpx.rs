//! The DCP slave description (`.dcpx`): what a slave offers (operating modes, time resolutions,
//! heartbeat, its UDP endpoints, its variables), read from and written to XML as DCPLib writes
//! it. Only what a master and a slave of this crate use is kept; other elements are skipped on
//! reading.

use std::fmt::Write as _;

use quick_xml::Reader;
use quick_xml::escape::escape;
use quick_xml::events::{BytesStart, Event};
use thiserror::Error;

use crate::constants::DataType;

/// A 128-bit slave UUID, its bytes in text order (as STC_register carries it).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Uuid(pub [u8; 16]);

impl Uuid {
    /// Reads `7c1b6a52-3f0e-4d8a-9b21-5e4c8f0a1d36` (braces and hyphens optional).
    pub fn parse(text: &str) -> Option<Uuid> {
        let hex: Vec<u8> = text
            .trim()
            .trim_start_matches('{')
            .trim_end_matches('}')
            .bytes()
            .filter(|&b| b != b'-')
            .collect();
        if hex.len() != 32 {
            return None;
        }
        let mut out = [0u8; 16];
        for (i, pair) in hex.chunks_exact(2).enumerate() {
            let text = std::str::from_utf8(pair).ok()?;
            out[i] = u8::from_str_radix(text, 16).ok()?;
        }
        Some(Uuid(out))
    }
}

impl std::fmt::Display for Uuid {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        for (i, b) in self.0.iter().enumerate() {
            if matches!(i, 4 | 6 | 8 | 10) {
                f.write_str("-")?;
            }
            write!(f, "{b:02x}")?;
        }
        Ok(())
    }
}

/// A time resolution: one tick is numerator/denominator seconds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Resolution {
    pub numerator: u32,
    pub denominator: u32,
    pub fixed: bool,
    pub recommended: bool,
}

impl Resolution {
    /// The tick in s.
    pub fn seconds(&self) -> f64 {
        f64::from(self.numerator) / f64::from(self.denominator)
    }
}

/// Whether a variable is read or written by the master.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Input,
    Output,
}

/// One variable of the slave.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    pub name: String,
    pub value_reference: u64,
    pub description: Option<String>,
    pub causality: Causality,
    pub data_type: DataType,
    /// The start value as the dcpx writes it (text).
    pub start: Option<String>,
    pub unit: Option<String>,
}

/// What the slave description says.
#[derive(Debug, Clone, PartialEq)]
pub struct SlaveDescription {
    pub name: String,
    pub uuid: Uuid,
    pub description: Option<String>,
    pub soft_real_time: bool,
    pub hard_real_time: bool,
    pub non_real_time: bool,
    pub resolutions: Vec<Resolution>,
    /// MaximumPeriodicInterval (numerator, denominator) in s, if the slave has a heartbeat.
    pub heartbeat: Option<(u32, u32)>,
    pub max_pdu_size: u32,
    /// The control endpoint (host, port).
    pub control: Option<(String, u16)>,
    /// The host and port range for DAT_input_output.
    pub data_host: Option<String>,
    pub data_ports: (u16, u16),
    pub can_accept_config_pdus: bool,
    pub can_handle_reset: bool,
    pub can_handle_variable_steps: bool,
    pub can_monitor_heartbeat: bool,
    pub variables: Vec<Variable>,
}

impl Default for SlaveDescription {
    fn default() -> Self {
        Self {
            name: String::new(),
            uuid: Uuid::default(),
            description: None,
            soft_real_time: false,
            hard_real_time: false,
            non_real_time: false,
            resolutions: Vec::new(),
            heartbeat: None,
            max_pdu_size: 65507,
            control: None,
            data_host: None,
            data_ports: (2048, 65535),
            can_accept_config_pdus: true,
            can_handle_reset: false,
            can_handle_variable_steps: false,
            can_monitor_heartbeat: false,
            variables: Vec::new(),
        }
    }
}

/// A dcpx that cannot be read.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("line {line}: {message}")]
pub struct DcpxError {
    pub line: usize,
    pub message: String,
}

impl SlaveDescription {
    pub fn variable(&self, vr: u64) -> Option<&Variable> {
        self.variables.iter().find(|v| v.value_reference == vr)
    }

    /// The resolution whose tick equals `step` s (to 1e-12 relative), if the slave has one.
    pub fn resolution_for(&self, step: f64) -> Option<Resolution> {
        self.resolutions
            .iter()
            .copied()
            .find(|r| ((r.seconds() - step) / step).abs() < 1e-12)
    }

    /// Reads a dcpx document.
    pub fn read(text: &str) -> Result<SlaveDescription, DcpxError> {
        let mut reader = Reader::from_str(text);
        reader.config_mut().trim_text(true);
        let mut desc = SlaveDescription::default();
        let mut seen_root = false;
        let mut stack: Vec<String> = Vec::new();
        loop {
            let event = reader.read_event();
            // The line where the element (or the error) ends.
            let at = (reader.buffer_position() as usize).min(text.len());
            let line = || 1 + text[..at].matches('\n').count();
            let event = event.map_err(|e| DcpxError {
                line: line(),
                message: format!("malformed XML: {e}"),
            })?;
            let (element, empty) = match &event {
                Event::Start(e) => (e, false),
                Event::Empty(e) => (e, true),
                Event::End(_) => {
                    stack.pop();
                    continue;
                }
                Event::Eof => break,
                _ => continue,
            };
            let name = String::from_utf8_lossy(element.name().as_ref()).into_owned();
            let attrs = attributes(element).map_err(|message| DcpxError {
                line: line(),
                message,
            })?;
            desc.apply(&stack, &name, &attrs)
                .map_err(|message| DcpxError {
                    line: line(),
                    message,
                })?;
            seen_root |= name == "dcpSlaveDescription";
            if !empty {
                stack.push(name);
            }
        }
        if !seen_root {
            return Err(DcpxError {
                line: 1,
                message: "no <dcpSlaveDescription> element: not a DCP slave description".into(),
            });
        }
        Ok(desc)
    }

    /// Takes what element `name` (inside `stack`) says.
    fn apply(&mut self, stack: &[String], name: &str, a: &Attrs) -> Result<(), String> {
        let parent = stack.last().map(String::as_str).unwrap_or("");
        match (parent, name) {
            (_, "dcpSlaveDescription") => {
                let major = a.get("dcpMajorVersion").unwrap_or("1");
                if major != "1" {
                    return Err(format!("dcpMajorVersion {major} is not DCP 1"));
                }
                self.name = a.get("dcpSlaveName").unwrap_or_default().to_owned();
                let uuid = a.required("uuid", name)?;
                self.uuid =
                    Uuid::parse(uuid).ok_or_else(|| format!("uuid {uuid:?} is not a UUID"))?;
                self.description = a.get("description").map(str::to_owned);
            }
            ("OpMode", "SoftRealTime") => self.soft_real_time = true,
            ("OpMode", "HardRealTime") => self.hard_real_time = true,
            ("OpMode", "NonRealTime") => self.non_real_time = true,
            ("TimeRes", "Resolution") => self.resolutions.push(Resolution {
                numerator: a.number("numerator", 1)?,
                denominator: a.number("denominator", 1000)?,
                fixed: a.boolean("fixed", true)?,
                recommended: a.boolean("recommended", false)?,
            }),
            ("Heartbeat", "MaximumPeriodicInterval") => {
                self.heartbeat = Some((a.number("numerator", 1)?, a.number("denominator", 1)?));
            }
            ("TransportProtocols", "UDP_IPv4") => {
                self.max_pdu_size = a.number("maxPduSize", 65507)?;
            }
            ("UDP_IPv4", "Control") => {
                let host = a.get("host").unwrap_or("127.0.0.1").to_owned();
                self.control = Some((host, a.number("port", 0)?));
            }
            ("UDP_IPv4", "DAT_input_output") => {
                self.data_host = a.get("host").map(str::to_owned);
            }
            ("DAT_input_output", "AvailablePortRange") => {
                self.data_ports = (a.number("from", 2048)?, a.number("to", 65535)?);
            }
            (_, "CapabilityFlags") => {
                self.can_accept_config_pdus = a.boolean("canAcceptConfigPdus", false)?;
                self.can_handle_reset = a.boolean("canHandleReset", false)?;
                self.can_handle_variable_steps = a.boolean("canHandleVariableSteps", false)?;
                self.can_monitor_heartbeat = a.boolean("canMonitorHeartbeat", false)?;
            }
            ("Variables", "Variable") => self.variables.push(Variable {
                name: a.required("name", name)?.to_owned(),
                value_reference: a.number("valueReference", u64::MAX)?,
                description: a.get("description").map(str::to_owned),
                causality: Causality::Input,
                data_type: DataType::Float64,
                start: None,
                unit: None,
            }),
            ("Variable", causality @ ("Input" | "Output")) => {
                if let Some(v) = self.variables.last_mut() {
                    v.causality = match causality {
                        "Input" => Causality::Input,
                        _ => Causality::Output,
                    };
                }
            }
            ("Input" | "Output", element) if stack.iter().any(|s| s == "Variable") => {
                let Some(data_type) = DataType::from_element(element) else {
                    return Ok(());
                };
                if let Some(v) = self.variables.last_mut() {
                    v.data_type = data_type;
                    v.start = a.get("start").map(|s| s.trim().to_owned());
                    v.unit = a.get("unit").map(str::to_owned);
                }
            }
            _ => {}
        }
        if name == "Variable"
            && self
                .variables
                .last()
                .is_some_and(|v| v.value_reference == u64::MAX)
        {
            return Err("<Variable> is missing the required attribute \"valueReference\"".into());
        }
        Ok(())
    }

    /// Writes the description as a dcpx document, laid out as DCPLib writes them.
    pub fn write(&self) -> String {
        let mut x = String::new();
        let _ = self.write_into(&mut x);
        x
    }

    fn write_into(&self, x: &mut String) -> std::fmt::Result {
        writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#)?;
        write!(
            x,
            r#"<dcpSlaveDescription dcpMajorVersion="1" dcpMinorVersion="0" dcpSlaveName="{}" uuid="{}""#,
            escape(self.name.as_str()),
            self.uuid
        )?;
        if let Some(d) = &self.description {
            write!(x, r#" description="{}""#, escape(d.as_str()))?;
        }
        writeln!(x, r#" variableNamingConvention="flat">"#)?;
        writeln!(x, "\t<OpMode>")?;
        if self.hard_real_time {
            writeln!(x, "\t\t<HardRealTime/>")?;
        }
        if self.soft_real_time {
            writeln!(x, "\t\t<SoftRealTime/>")?;
        }
        if self.non_real_time {
            writeln!(x, "\t\t<NonRealTime/>")?;
        }
        writeln!(x, "\t</OpMode>")?;
        writeln!(x, "\t<TimeRes>")?;
        for r in &self.resolutions {
            writeln!(
                x,
                r#"		<Resolution numerator="{}" denominator="{}" fixed="{}" recommended="{}"/>"#,
                r.numerator, r.denominator, r.fixed, r.recommended
            )?;
        }
        writeln!(x, "\t</TimeRes>")?;
        if let Some((n, d)) = self.heartbeat {
            writeln!(x, "\t<Heartbeat>")?;
            writeln!(
                x,
                r#"		<MaximumPeriodicInterval numerator="{n}" denominator="{d}"/>"#
            )?;
            writeln!(x, "\t</Heartbeat>")?;
        }
        writeln!(x, "\t<TransportProtocols>")?;
        writeln!(x, r#"		<UDP_IPv4 maxPduSize="{}">"#, self.max_pdu_size)?;
        if let Some((host, port)) = &self.control {
            writeln!(
                x,
                r#"			<Control host="{}" port="{port}"/>"#,
                escape(host.as_str())
            )?;
        }
        let host = self.data_host.as_deref().unwrap_or("127.0.0.1");
        writeln!(x, r#"			<DAT_input_output host="{}">"#, escape(host))?;
        writeln!(
            x,
            r#"				<AvailablePortRange from="{}" to="{}"/>"#,
            self.data_ports.0, self.data_ports.1
        )?;
        writeln!(x, "\t\t\t</DAT_input_output>")?;
        writeln!(x, "\t\t</UDP_IPv4>")?;
        writeln!(x, "\t</TransportProtocols>")?;
        writeln!(
            x,
            r#"	<CapabilityFlags canAcceptConfigPdus="{}" canHandleReset="{}" canHandleVariableSteps="{}" canMonitorHeartbeat="{}"/>"#,
            self.can_accept_config_pdus,
            self.can_handle_reset,
            self.can_handle_variable_steps,
            self.can_monitor_heartbeat
        )?;
        writeln!(x, "\t<Variables>")?;
        for v in &self.variables {
            write_variable(x, v)?;
        }
        writeln!(x, "\t</Variables>")?;
        writeln!(x, "</dcpSlaveDescription>")
    }
}

fn write_variable(x: &mut String, v: &Variable) -> std::fmt::Result {
    write!(
        x,
        r#"		<Variable name="{}" valueReference="{}""#,
        escape(v.name.as_str()),
        v.value_reference
    )?;
    if let Some(d) = &v.description {
        write!(x, r#" description="{}""#, escape(d.as_str()))?;
    }
    writeln!(x, ">")?;
    let role = match v.causality {
        Causality::Input => "Input",
        Causality::Output => "Output",
    };
    writeln!(x, "\t\t\t<{role}>")?;
    write!(x, "\t\t\t\t<{}", v.data_type.element())?;
    if let Some(unit) = &v.unit {
        write!(x, r#" unit="{}""#, escape(unit.as_str()))?;
    }
    if let Some(start) = &v.start {
        write!(x, r#" start="{}""#, escape(start.as_str()))?;
    }
    writeln!(x, "/>")?;
    writeln!(x, "\t\t\t</{role}>")?;
    writeln!(x, "\t\t</Variable>")
}

/// The attributes of one element, unescaped.
struct Attrs(Vec<(String, String)>);

fn attributes(element: &BytesStart<'_>) -> Result<Attrs, String> {
    let mut out = Vec::new();
    for attr in element.attributes() {
        let attr = attr.map_err(|e| format!("malformed attribute: {e}"))?;
        let key = String::from_utf8_lossy(attr.key.as_ref()).into_owned();
        let value = attr
            .unescape_value()
            .map_err(|e| format!("attribute {key:?}: {e}"))?
            .into_owned();
        out.push((key, value));
    }
    Ok(Attrs(out))
}

impl Attrs {
    fn get(&self, key: &str) -> Option<&str> {
        self.0
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    }

    fn required(&self, key: &str, element: &str) -> Result<&str, String> {
        self.get(key)
            .ok_or_else(|| format!("<{element}> is missing the required attribute {key:?}"))
    }

    fn number<T: std::str::FromStr>(&self, key: &str, default: T) -> Result<T, String> {
        match self.get(key) {
            None => Ok(default),
            Some(text) => text
                .trim()
                .parse()
                .map_err(|_| format!("attribute {key:?} = {text:?} is not a valid number")),
        }
    }

    fn boolean(&self, key: &str, default: bool) -> Result<bool, String> {
        match self.get(key).map(str::trim) {
            None => Ok(default),
            Some("true" | "1") => Ok(true),
            Some("false" | "0") => Ok(false),
            Some(text) => Err(format!("attribute {key:?} = {text:?} is not true or false")),
        }
    }
}
