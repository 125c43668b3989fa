//! SSP 1.0 export: an experiment as a System Structure and Parameterization archive that other
//! tools (fmpy's `fmpy.ssp`, ecos, fmucontainer) can open and run.
//!
//! The archive holds `SystemStructure.ssd` (the components, their connectors, the connections,
//! the default experiment), the FMUs under `resources/`, one SSV parameter set per component that
//! has start values (`resources/<instance>.ssv`, bound to the component with a
//! `ParameterBinding`), and the road.
//!
//! The road is a built-in source of qcar, not an FMU, so no other tool can run it. It is exported
//! as what it is to the coupled FMUs: an input of the system. Every road output that feeds an
//! FMU becomes a system input connector named `<road>.<output>` (`road.zr`), connected to the
//! inputs it feeds, and its values at every communication point `start + n*step` of the run,
//! computed by the same road code qcar runs, are written to `resources/inputs.csv` (fmpy's input
//! format: a quoted header, time first, round-trip precision). A peer tool that feeds that file
//! to the system inputs gives the FMUs exactly the inputs qcar gives them. The step and the
//! algorithm, which SSP 1.0 cannot express, travel in a vendor annotation of the default
//! experiment.
//!
//! Multi-rate experiments are refused: SSP 1.0 has no per-component step.

mod archive;
mod described;
mod error;
mod inputs;
mod model;
mod ssd;
mod ssv;
mod xml;

use std::path::Path;

use crate::experiment::Experiment;

pub use archive::write_archive;
pub use described::Described;
pub use error::SspError;
pub use inputs::{INPUTS_FILE, sample_inputs};
pub use model::{
    Component, Connector, ConnectorKind, Parameter, ParameterValue, SspConnection, SspSystem,
    SystemInput,
};
pub use ssd::system_structure;
pub use ssv::parameter_set;

/// Reads nothing but the FMUs' model descriptions: the experiment is checked against their ports
/// (variables, causalities, types, connections) without loading any binary, then written to
/// `out` as an SSP archive. Returns what was written.
pub fn export(experiment: &Experiment, out: &Path) -> Result<SspSystem, SspError> {
    let system = SspSystem::from_experiment(experiment)?;
    write_archive(&system, out)?;
    Ok(system)
}

#[cfg(test)]
mod tests {
    use std::path::PathBuf;

    use super::*;
    use crate::algorithm::Method;
    use crate::participant::PortType;
    use crate::road::{Profile, Road, Step, ZR};

    fn connector(name: &str, kind: ConnectorKind, ty: PortType) -> Connector {
        Connector {
            name: name.to_owned(),
            kind,
            ty,
        }
    }

    /// A plant fed by a road that steps up 0.1 m at 5 ms, over 10 steps of 1 ms.
    fn system() -> SspSystem {
        let road = Road::new(
            "road",
            Profile::Steps {
                steps: vec![Step {
                    time: 0.005,
                    height: 0.1,
                }],
            },
        )
        .unwrap();
        SspSystem {
            name: "demo & co".to_owned(),
            start: 0.0,
            stop: 0.01,
            step: 1e-3,
            method: Method::Jacobi,
            components: vec![Component {
                name: "plant".to_owned(),
                fmu: PathBuf::from("/nowhere/QuarterCar.fmu"),
                source: "resources/QuarterCar.fmu".to_owned(),
                connectors: vec![
                    connector("zr", ConnectorKind::Input, PortType::Real),
                    connector("zs", ConnectorKind::Output, PortType::Real),
                    connector("in_contact", ConnectorKind::Output, PortType::Boolean),
                    connector("law", ConnectorKind::Parameter, PortType::Integer),
                ],
                parameters: vec![
                    Parameter {
                        name: "kb".to_owned(),
                        value: ParameterValue::Real(0.1 + 0.2),
                    },
                    Parameter {
                        name: "law".to_owned(),
                        value: ParameterValue::Integer(3),
                    },
                    Parameter {
                        name: "tire_liftoff".to_owned(),
                        value: ParameterValue::Boolean(false),
                    },
                ],
            }],
            inputs: vec![SystemInput {
                name: "road.zr".to_owned(),
                road,
                reference: ZR,
            }],
            connections: vec![SspConnection {
                start_element: None,
                start_connector: "road.zr".to_owned(),
                end_element: "plant".to_owned(),
                end_connector: "zr".to_owned(),
            }],
        }
    }

    #[test]
    fn the_ssd_names_connectors_connections_binding_and_experiment() {
        let ssd = system_structure(&system());
        for line in [
            r#"<ssd:System name="demo &amp; co">"#,
            r#"<ssd:Connector name="road.zr" kind="input"><ssc:Real/></ssd:Connector>"#,
            r#"<ssd:Component name="plant" type="application/x-fmu-sharedlibrary" source="resources/QuarterCar.fmu">"#,
            r#"<ssd:Connector name="in_contact" kind="output"><ssc:Boolean/></ssd:Connector>"#,
            r#"<ssd:Connector name="law" kind="parameter"><ssc:Integer/></ssd:Connector>"#,
            r#"<ssd:ParameterBinding type="application/x-ssp-parameter-set" source="resources/plant.ssv"/>"#,
            r#"<ssd:Connection startConnector="road.zr" endElement="plant" endConnector="zr"/>"#,
            r#"<ssd:DefaultExperiment startTime="0.0" stopTime="0.01">"#,
            r#"<qcar:Experiment xmlns:qcar="urn:qcar:experiment" step="0.001" algorithm="jacobi" inputs="resources/inputs.csv"/>"#,
        ] {
            assert!(
                ssd.lines().any(|l| l.trim() == line),
                "missing {line} in\n{ssd}"
            );
        }
        // Elements in the order the schema requires: System, then DefaultExperiment.
        let system_end = ssd.find("</ssd:System>").unwrap();
        assert!(ssd.find("<ssd:DefaultExperiment").unwrap() > system_end);
    }

    #[test]
    fn start_values_keep_their_type_and_every_bit() {
        let s = system();
        let ssv = parameter_set(&s, &s.components[0]);
        assert!(ssv.contains(r#"<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="demo &amp; co">"#));
        assert!(ssv.contains(r#"<ssv:Integer value="3"/>"#));
        assert!(ssv.contains(r#"<ssv:Boolean value="false"/>"#));
        let text = ssv
            .split("<ssv:Real value=\"")
            .nth(1)
            .and_then(|rest| rest.split('"').next())
            .unwrap();
        let back: f64 = text.parse().unwrap();
        assert_eq!(back.to_bits(), (0.1_f64 + 0.2).to_bits(), "{text}");
    }

    #[test]
    fn inputs_hold_the_road_at_every_communication_point() {
        let csv = sample_inputs(&system()).unwrap().unwrap();
        let mut lines = csv.lines();
        assert_eq!(lines.next(), Some(r#""time","road.zr""#));
        let rows: Vec<(f64, f64)> = lines
            .map(|l| {
                let (t, z) = l.split_once(',').unwrap();
                (t.parse().unwrap(), z.parse().unwrap())
            })
            .collect();
        assert_eq!(rows.len(), 11, "t = 0 to 10 ms, both ends");
        for (n, (t, z)) in rows.iter().enumerate() {
            assert_eq!(*t, n as f64 * 1e-3);
            let expected = if n >= 5 { 0.1 } else { 0.0 };
            assert_eq!(*z, expected, "road at step {n}");
        }
    }

    #[test]
    fn a_system_without_roads_has_no_inputs_file_and_no_system_connectors() {
        let mut s = system();
        s.inputs.clear();
        s.connections.clear();
        assert!(sample_inputs(&s).unwrap().is_none());
        let ssd = system_structure(&s);
        assert!(!ssd.contains("inputs=") && !ssd.contains("<ssd:Connections>"));
        assert_eq!(
            ssd.matches("<ssd:Connectors>").count(),
            1,
            "the component's only"
        );
    }
}
