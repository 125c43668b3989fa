//! `qcar run` on other tools' system files, written by hand here: SSP 1.0 with connection
//! transformations, unit conversion, SSV parameters of every type (inline and in their own
//! file), a nested system, and an OSP system structure; and what qcar refuses, by element and
//! line. The FMU is the Modelica Association's Reference FMU `Feedthrough` (FMI 2.0), whose
//! outputs are its inputs at the same instant, so every expected value is the transformation
//! of the start value, computed by hand.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn qcar(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_qcar"))
        .args(args)
        .output()
        .unwrap()
}

fn feedthrough() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/data/reference-fmus/fmi2/Feedthrough.fmu")
}

/// The last row of a results CSV, by column (strings unquoted).
fn last_row(csv: &Path) -> BTreeMap<String, String> {
    let text = std::fs::read_to_string(csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<String> = split(lines.next().unwrap());
    let last = split(lines.last().unwrap());
    header.into_iter().zip(last).collect()
}

fn split(line: &str) -> Vec<String> {
    line.split(',')
        .map(|f| f.trim_matches('"').to_owned())
        .collect()
}

fn run_ok(system: &Path, extra: &[&str]) -> (BTreeMap<String, String>, String) {
    let csv = system.with_extension("out.csv");
    let mut args = vec![
        "run",
        system.to_str().unwrap(),
        "--output-file",
        csv.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let out = qcar(&args);
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(
        out.status.success(),
        "qcar run {}: {stderr}",
        system.display()
    );
    (last_row(&csv), stderr)
}

const SSD_HEAD: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
    xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="chain">"#;

/// Component `a` (its inputs set by SSV parameters) feeds `b`, nested in the system `sub`
/// through `sub`'s connectors, through: a linear transformation then km/h -> m/s on the Real,
/// an Integer mapping, a Boolean mapping, and the String as it is.
fn chain_ssd(fmu: &Path) -> String {
    let fmu = fmu.display();
    format!(
        r#"{SSD_HEAD}
  <ssd:System name="root">
    <ssd:Elements>
      <ssd:Component name="a" type="application/x-fmu-sharedlibrary" source="file:{fmu}">
        <ssd:Connectors>
          <ssd:Connector name="Float64_continuous_output" kind="output"><ssc:Real unit="km/h"/></ssd:Connector>
        </ssd:Connectors>
        <ssd:ParameterBindings>
          <ssd:ParameterBinding>
            <ssd:ParameterValues>
              <ssv:ParameterSet version="1.0" name="inline">
                <ssv:Parameters>
                  <ssv:Parameter name="Float64_continuous_input"><ssv:Real value="10"/></ssv:Parameter>
                  <ssv:Parameter name="Boolean_input"><ssv:Boolean value="true"/></ssv:Parameter>
                </ssv:Parameters>
              </ssv:ParameterSet>
            </ssd:ParameterValues>
          </ssd:ParameterBinding>
          <ssd:ParameterBinding source="a.ssv"/>
        </ssd:ParameterBindings>
      </ssd:Component>
      <ssd:System name="sub">
        <ssd:Connectors>
          <ssd:Connector name="speed" kind="input"><ssc:Real unit="m/s"/></ssd:Connector>
          <ssd:Connector name="count" kind="input"><ssc:Integer/></ssd:Connector>
          <ssd:Connector name="flag" kind="input"><ssc:Boolean/></ssd:Connector>
          <ssd:Connector name="text" kind="input"><ssc:String/></ssd:Connector>
          <ssd:Connector name="option" kind="input"><ssc:Enumeration name="Option"/></ssd:Connector>
        </ssd:Connectors>
        <ssd:Elements>
          <ssd:Component name="b" source="file:{fmu}"/>
        </ssd:Elements>
        <ssd:Connections>
          <ssd:Connection startConnector="speed" endElement="b" endConnector="Float64_continuous_input"/>
          <ssd:Connection startConnector="count" endElement="b" endConnector="Int32_input"/>
          <ssd:Connection startConnector="flag" endElement="b" endConnector="Boolean_input"/>
          <ssd:Connection startConnector="text" endElement="b" endConnector="String_input"/>
          <ssd:Connection startConnector="option" endElement="b" endConnector="Enumeration_input"/>
        </ssd:Connections>
      </ssd:System>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="a" startConnector="Float64_continuous_output" endElement="sub" endConnector="speed">
        <ssc:LinearTransformation factor="2" offset="1"/>
      </ssd:Connection>
      <ssd:Connection startElement="a" startConnector="Int32_output" endElement="sub" endConnector="count">
        <ssc:IntegerMappingTransformation><ssc:MapEntry source="3" target="5"/></ssc:IntegerMappingTransformation>
      </ssd:Connection>
      <ssd:Connection startElement="a" startConnector="Boolean_output" endElement="sub" endConnector="flag">
        <ssc:BooleanMappingTransformation><ssc:MapEntry source="true" target="false"/></ssc:BooleanMappingTransformation>
      </ssd:Connection>
      <ssd:Connection startElement="a" startConnector="String_output" endElement="sub" endConnector="text"/>
      <ssd:Connection startElement="a" startConnector="Enumeration_output" endElement="sub" endConnector="option">
        <ssc:EnumerationMappingTransformation><ssc:MapEntry source="Option 2" target="Option 1"/></ssc:EnumerationMappingTransformation>
      </ssd:Connection>
    </ssd:Connections>
  </ssd:System>
  <ssd:Units>
    <ssc:Unit name="km/h"><ssc:BaseUnit m="1" s="-1" factor="0.2777777777777778"/></ssc:Unit>
    <ssc:Unit name="m/s"><ssc:BaseUnit m="1" s="-1"/></ssc:Unit>
  </ssd:Units>
  <ssd:DefaultExperiment startTime="0" stopTime="0.5">
    <ssd:Annotations>
      <ssc:Annotation type="com.opensimulationplatform">
        <osp:Algorithm xmlns:osp="http://opensimulationplatform.com/SSP/OSPAnnotations"><osp:FixedStepAlgorithm baseStepSize="0.1"/></osp:Algorithm>
      </ssc:Annotation>
    </ssd:Annotations>
  </ssd:DefaultExperiment>
</ssd:SystemStructureDescription>
"#
    )
}

const A_SSV: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="a">
  <ssv:Parameters>
    <ssv:Parameter name="Int32_input"><ssv:Integer value="3"/></ssv:Parameter>
    <ssv:Parameter name="String_input"><ssv:String value="Euler"/></ssv:Parameter>
    <ssv:Parameter name="Enumeration_input"><ssv:Enumeration value="Option 2"/></ssv:Parameter>
  </ssv:Parameters>
</ssv:ParameterSet>
"#;

fn write_chain(dir: &Path) -> PathBuf {
    let ssd = dir.join("chain.ssd");
    std::fs::write(&ssd, chain_ssd(&feedthrough())).unwrap();
    std::fs::write(dir.join("a.ssv"), A_SSV).unwrap();
    ssd
}

#[test]
fn an_ssp_system_runs_with_transformations_units_parameters_and_nesting() {
    let dir = tempfile::tempdir().unwrap();
    let ssd = write_chain(dir.path());
    let (row, stderr) = run_ok(&ssd, &[]);
    assert_eq!(
        row["time"], "0.5",
        "the default experiment's stop time: {stderr}"
    );
    // 10 km/h through "2 x + 1" is 21 km/h, in m/s 21 / 3.6.
    let speed: f64 = row["sub.b.Float64_continuous_output"].parse().unwrap();
    assert!((speed - 21.0 / 3.6).abs() < 1e-12, "{speed}");
    assert_eq!(row["a.Float64_continuous_output"], "10.0");
    assert_eq!(row["a.Int32_output"], "3");
    assert_eq!(row["sub.b.Int32_output"], "5", "3 mapped to 5");
    assert_eq!(row["a.Boolean_output"], "1");
    assert_eq!(row["sub.b.Boolean_output"], "0", "true mapped to false");
    assert_eq!(
        row["sub.b.String_output"], "Euler",
        "a String parameter passed on"
    );
    assert_eq!(
        row["a.Enumeration_output"], "2",
        "the enumeration item `Option 2`"
    );
    assert_eq!(
        row["sub.b.Enumeration_output"], "1",
        "`Option 2` mapped to `Option 1`"
    );
}

#[test]
fn the_command_line_overrides_the_file_and_an_ssp_archive_runs_like_its_folder() {
    let dir = tempfile::tempdir().unwrap();
    let ssd = write_chain(dir.path());
    let (row, _) = run_ok(
        &ssd,
        &[
            "--stop-time",
            "0.3",
            "--step",
            "0.05",
            "--algorithm",
            "gauss-seidel",
        ],
    );
    assert_eq!(row["time"], "0.3");
    // The same system as a folder holding SystemStructure.ssd.
    let folder = dir.path().join("chain_folder");
    std::fs::create_dir(&folder).unwrap();
    std::fs::copy(&ssd, folder.join("SystemStructure.ssd")).unwrap();
    std::fs::copy(dir.path().join("a.ssv"), folder.join("a.ssv")).unwrap();
    let (from_folder, _) = run_ok(&folder, &[]);
    let (from_file, _) = run_ok(&ssd, &[]);
    assert_eq!(from_folder, from_file);
    // And as an archive of that folder.
    let archive = dir.path().join("chain.ssp");
    let mut zip = zip::ZipWriter::new(std::fs::File::create(&archive).unwrap());
    for name in ["SystemStructure.ssd", "a.ssv"] {
        zip.start_file(name, zip::write::SimpleFileOptions::default())
            .unwrap();
        std::io::Write::write_all(&mut zip, &std::fs::read(folder.join(name)).unwrap()).unwrap();
    }
    zip.finish().unwrap();
    let (from_archive, _) = run_ok(&archive, &[]);
    assert_eq!(from_archive, from_file);
}

fn refused(system: &Path, extra: &[&str]) -> String {
    let mut args = vec!["run", system.to_str().unwrap()];
    args.extend_from_slice(extra);
    let out = qcar(&args);
    assert!(
        !out.status.success(),
        "{} should be refused",
        system.display()
    );
    String::from_utf8_lossy(&out.stderr).into_owned()
}

#[test]
fn what_qcar_cannot_do_is_refused_by_element_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = feedthrough();
    let with = |body: &str| {
        format!(
            "{SSD_HEAD}\n  <ssd:System name=\"root\">\n{body}\n  </ssd:System>\n  <ssd:DefaultExperiment stopTime=\"1\"/>\n</ssd:SystemStructureDescription>\n"
        )
    };
    let cases = [
        (
            "dictionary.ssd",
            with(
                "    <ssd:SignalDictionaries><ssd:SignalDictionary name=\"d\"/></ssd:SignalDictionaries>",
            ),
            ":6:",
            "signal dictionaries",
        ),
        (
            "nested.ssd",
            with(
                "    <ssd:Elements>\n      <ssd:Component name=\"x\" type=\"application/x-ssp-package\" source=\"x.ssp\"/>\n    </ssd:Elements>",
            ),
            ":7:",
            "application/x-ssp-package",
        ),
        (
            "mapping.ssd",
            with(&format!(
                "    <ssd:Elements>\n      <ssd:Component name=\"a\" source=\"file:{}\">\n        <ssd:ParameterBindings><ssd:ParameterBinding source=\"a.ssv\">\n          <ssd:ParameterMapping/>\n        </ssd:ParameterBinding></ssd:ParameterBindings>\n      </ssd:Component>\n    </ssd:Elements>",
                fmu.display()
            )),
            ":9:",
            "parameter mappings",
        ),
        (
            "units.ssd",
            with(&format!(
                "    <ssd:Elements>\n      <ssd:Component name=\"a\" source=\"file:{0}\"><ssd:Connectors><ssd:Connector name=\"Float64_continuous_output\" kind=\"output\"><ssc:Real unit=\"m\"/></ssd:Connector></ssd:Connectors></ssd:Component>\n      <ssd:Component name=\"b\" source=\"file:{0}\"><ssd:Connectors><ssd:Connector name=\"Float64_continuous_input\" kind=\"input\"><ssc:Real unit=\"s\"/></ssd:Connector></ssd:Connectors></ssd:Component>\n    </ssd:Elements>\n    <ssd:Connections>\n      <ssd:Connection startElement=\"a\" startConnector=\"Float64_continuous_output\" endElement=\"b\" endConnector=\"Float64_continuous_input\"/>\n    </ssd:Connections>\n  </ssd:System>\n  <ssd:Units><ssc:Unit name=\"m\"><ssc:BaseUnit m=\"1\"/></ssc:Unit><ssc:Unit name=\"s\"><ssc:BaseUnit s=\"1\"/></ssc:Unit></ssd:Units>\n  <ssd:System name=\"unused\">",
                fmu.display()
            )),
            ":11:",
            "different dimensions",
        ),
    ];
    for (name, text, line, what) in cases {
        let path = dir.path().join(name);
        std::fs::write(&path, text).unwrap();
        let stderr = refused(&path, &["--step", "0.1"]);
        assert!(
            stderr.contains(&format!("{name}{line}")),
            "{name}: {stderr}"
        );
        assert!(stderr.contains(what), "{name}: {stderr}");
    }
}

fn osp(dir: &Path, connection: &str) -> PathBuf {
    let fmu = feedthrough();
    let text = format!(
        r#"<?xml version="1.0" encoding="utf-8"?>
<OspSystemStructure xmlns="http://opensimulationplatform.com/MSMI/OSPSystemStructure" version="0.1">
  <StartTime>0.0</StartTime>
  <BaseStepSize>0.1</BaseStepSize>
  <Algorithm>fixedStep</Algorithm>
  <Simulators>
    <Simulator name="a" source="{0}" stepSize="0.2">
      <InitialValues>
        <InitialValue variable="Float64_continuous_input"><Real value="4.5"/></InitialValue>
        <InitialValue variable="String_input"><String value="Euler"/></InitialValue>
      </InitialValues>
    </Simulator>
    <Simulator name="b" source="{0}"/>
  </Simulators>
  <Connections>
{connection}
  </Connections>
</OspSystemStructure>
"#,
        fmu.display()
    );
    let path = dir.join("OspSystemStructure.xml");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn an_osp_system_runs_oriented_by_the_model_descriptions() {
    let dir = tempfile::tempdir().unwrap();
    // Written input first, with a causality attribute that disagrees with the FMU.
    let path = osp(
        dir.path(),
        r#"    <VariableConnection>
      <Variable simulator="b" name="Float64_continuous_input" causality="output"/>
      <Variable simulator="a" name="Float64_continuous_output"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="a" name="String_output"/>
      <Variable simulator="b" name="String_input"/>
    </VariableConnection>"#,
    );
    let (row, stderr) = run_ok(&path, &["--stop-time", "1"]);
    assert!(stderr.contains("oriented by the FMU"), "{stderr}");
    assert!(
        stderr.contains("OspSystemStructure.xml:17"),
        "the line of the Variable: {stderr}"
    );
    assert_eq!(row["time"], "1.0");
    assert_eq!(row["b.Float64_continuous_output"], "4.5");
    assert_eq!(row["b.String_output"], "Euler");
}

#[test]
fn an_osp_system_without_a_stop_time_or_with_what_qcar_lacks_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let plain = osp(dir.path(), "");
    let stderr = refused(&plain, &[]);
    assert!(stderr.contains("--stop-time"), "{stderr}");
    let group = osp(
        dir.path(),
        r#"    <VariableGroupConnection>
      <VariableGroup simulator="a" name="port"/>
      <VariableGroup simulator="b" name="port"/>
    </VariableGroupConnection>"#,
    );
    let stderr = refused(&group, &["--stop-time", "1"]);
    assert!(stderr.contains("OspSystemStructure.xml:16"), "{stderr}");
    assert!(stderr.contains("VariableGroupConnection"), "{stderr}");
}
