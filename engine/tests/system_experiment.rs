//! Experiment files: a full example assembles and runs; each kind of error gives its message
//! with the file and the line of the offending entry.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test helpers outside #[test]

mod system_mocks;

use std::path::Path;

use engine::algorithm::{self, Method};
use engine::experiment::{ErrorKind, Experiment, ExperimentError, FmuSpec};
use engine::participant::{Direction, Participant, Port, PortType};
use system_mocks::{Collect, Mock, first_order, port};

const FILE: &str = "/experiments/test.toml";

/// A "plant" lag driven by the road, and a "controller" gain, both mocks standing in for FMUs.
fn load(spec: &FmuSpec) -> Result<Box<dyn Participant>, String> {
    match spec.name.as_str() {
        "plant" => {
            let mut plant = first_order("plant", 2.0, 2.0, 0.0);
            plant.ports.push(port("F", Direction::Input, 1, None));
            plant
                .ports
                .push(port("gain", Direction::Parameter, 7, None));
            plant.ports.push(Port {
                name: "mode".to_owned(),
                direction: Direction::Parameter,
                kind: PortType::Integer,
                reference: 8,
                feedthrough: None,
            });
            Ok(Box::new(plant))
        }
        "controller" => {
            let mut c = Mock::new(
                "controller",
                vec![
                    port("v", Direction::Input, 0, None),
                    port("F", Direction::Output, 100, Some(vec![0])),
                    Port {
                        name: "on".to_owned(),
                        direction: Direction::Output,
                        kind: PortType::Boolean,
                        reference: 5,
                        feedthrough: Some(vec![]),
                    },
                ],
            );
            c.output = Box::new(|_, inputs, _| -0.5 * inputs[0]);
            Ok(Box::new(c))
        }
        other => Err(format!("no mock named {other}")),
    }
}

const GOOD: &str = r#"# a comment
stop_time = 2.0
step = 0.1
algorithm = "gauss-seidel"
connections = [
    "road.zr -> plant.u",
    "plant.x -> controller.v",
    "controller.F -> plant.F",
]

[fmus.plant]
path = "plant.fmu"
start = { gain = 3.0, mode = 2 }

[fmus.controller]
path = "../fmus/controller.fmu"
step = 0.2

[roads.road]
kind = "steps"
steps = [{ time = 1.0, height = 0.1 }]

[output]
file = "out.csv"
interval = 0.5
variables = ["plant.x", "road.zr"]
"#;

#[test]
fn a_full_experiment_reads_assembles_and_runs() {
    let experiment = Experiment::parse(GOOD, Path::new(FILE)).unwrap();
    assert_eq!(experiment.method, Method::GaussSeidel);
    assert_eq!(experiment.start_time, 0.0);
    assert_eq!(experiment.fmus.len(), 2);
    let controller = experiment
        .fmus
        .iter()
        .find(|f| f.name == "controller")
        .unwrap();
    assert_eq!(
        controller.path,
        Path::new("/experiments/../fmus/controller.fmu")
    );
    assert_eq!(
        experiment.output_file.as_deref(),
        Some(Path::new("/experiments/out.csv"))
    );
    assert_eq!(experiment.output_interval, 5);
    assert_eq!(experiment.recorded(), ["plant.x", "road.zr"]);
    assert_eq!(experiment.rollback, None);
    let with_rollback = GOOD.replace("step = 0.1\n", "step = 0.1\nrollback_halvings = 3\n");
    let parsed = Experiment::parse(&with_rollback, Path::new(FILE)).unwrap();
    assert_eq!(parsed.rollback, Some(3));
    let mut assembled = experiment.assemble(load).unwrap();
    let names: Vec<&str> = assembled
        .system
        .participants()
        .iter()
        .map(|p| p.name())
        .collect();
    assert_eq!(names, ["controller", "plant", "road"]);
    assert_eq!(assembled.settings.multiples, [2, 1, 1]);
    let mut collect = Collect::default();
    algorithm::run(
        &mut assembled.system,
        &assembled.settings,
        &mut [&mut collect],
    )
    .unwrap();
    // The plant lag is driven by the road step from t = 1 s: before that it stays at 0.
    let x = collect.series("plant.x");
    assert_eq!(x.len(), 21);
    assert!(x[..=10].iter().all(|&v| v == 0.0));
    assert!(x[11] > 0.0);
}

fn error_of(text: &str) -> ExperimentError {
    match Experiment::parse(text, Path::new(FILE)) {
        Err(e) => e,
        Ok(experiment) => match experiment.assemble(load) {
            Err(e) => e,
            Ok(_) => panic!("expected an error for:\n{text}"),
        },
    }
}

/// `GOOD` with the line starting with `from` replaced by `to`.
fn edit(from: &str, to: &str) -> String {
    let mut found = false;
    let text: Vec<String> = GOOD
        .lines()
        .map(|l| {
            if !found && l.starts_with(from) {
                found = true;
                to.to_owned()
            } else {
                l.to_owned()
            }
        })
        .collect();
    assert!(found, "no line starts with {from}");
    text.join("\n") + "\n"
}

fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.contains(needle)).unwrap() + 1
}

fn expect(text: &str, kind: ErrorKind, needle: &str, words: &[&str]) {
    let error = error_of(text);
    let message = error.to_string();
    assert_eq!(error.kind, kind, "{message}");
    assert_eq!(error.line, line_of(text, needle), "{message}");
    assert!(
        message.starts_with(&format!("{FILE}:{}: ", error.line)),
        "{message}"
    );
    for word in words {
        assert!(message.contains(word), "`{word}` missing in: {message}");
    }
}

#[test]
fn a_syntax_error_names_its_line() {
    let text = edit("step = 0.1", "step = = 0.1");
    let error = error_of(&text);
    assert_eq!(error.kind, ErrorKind::Syntax, "{error}");
    assert_eq!(error.line, 3, "{error}");
}

#[test]
fn an_unknown_key_names_its_line_and_the_key() {
    let text = edit("step = 0.2", "stepp = 0.2");
    expect(&text, ErrorKind::UnknownKey, "stepp", &["stepp"]);
    let text = edit("interval = 0.5", "intervall = 0.5");
    expect(&text, ErrorKind::UnknownKey, "intervall", &["intervall"]);
}

#[test]
fn a_wrong_type_names_its_line() {
    let text = edit("path = \"plant.fmu\"", "path = 3");
    expect(&text, ErrorKind::WrongType, "path = 3", &["invalid type"]);
    let text = edit("start = {", "start = { gain = \"high\" }");
    expect(&text, ErrorKind::WrongType, "gain = \"high\"", &["gain"]);
}

#[test]
fn an_unknown_instance_names_the_connection_line() {
    let text = edit(
        "    \"plant.x -> controller.v\",",
        "    \"plant.x -> contoller.v\",",
    );
    expect(
        &text,
        ErrorKind::UnknownInstance,
        "contoller",
        &["contoller"],
    );
}

#[test]
fn an_unknown_variable_names_its_line() {
    let text = edit(
        "    \"plant.x -> controller.v\",",
        "    \"plant.xx -> controller.v\",",
    );
    expect(
        &text,
        ErrorKind::UnknownVariable,
        "plant.xx",
        &["xx", "plant"],
    );
    let text = edit("start = {", "start = { gian = 3.0 }");
    expect(&text, ErrorKind::UnknownVariable, "gian", &["gian"]);
    let text = edit("variables = ", "variables = [\"plant.y\"]");
    expect(&text, ErrorKind::UnknownVariable, "plant.y", &["`y`"]);
}

#[test]
fn wrong_causality_names_its_line() {
    // An input as a source.
    let text = edit(
        "    \"plant.x -> controller.v\",",
        "    \"plant.F -> controller.v\",",
    );
    expect(
        &text,
        ErrorKind::WrongCausality,
        "plant.F -> controller.v",
        &["plant.F", "not an output"],
    );
    // An output as a destination.
    let text = edit(
        "    \"controller.F -> plant.F\",",
        "    \"controller.F -> plant.x\",",
    );
    expect(
        &text,
        ErrorKind::WrongCausality,
        "controller.F -> plant.x",
        &["plant.x", "not an input"],
    );
}

#[test]
fn a_type_mismatch_names_its_line() {
    let text = edit(
        "    \"controller.F -> plant.F\",",
        "    \"controller.on -> plant.F\",",
    );
    expect(
        &text,
        ErrorKind::TypeMismatch,
        "controller.on",
        &["Boolean", "Real"],
    );
    let text = edit("start = {", "start = { mode = 2.5 }");
    expect(
        &text,
        ErrorKind::TypeMismatch,
        "mode = 2.5",
        &["plant.mode", "Integer"],
    );
}

#[test]
fn an_input_connected_twice_names_the_second_line() {
    let text = edit(
        "    \"controller.F -> plant.F\",",
        "    \"road.zr_dot -> plant.u\",",
    );
    expect(
        &text,
        ErrorKind::InputConnectedTwice,
        "road.zr_dot",
        &["plant.u", "twice"],
    );
}

#[test]
fn bad_values_name_their_line() {
    let text = edit("algorithm = ", "algorithm = \"newton\"");
    expect(&text, ErrorKind::InvalidValue, "newton", &["newton"]);
    let text = edit("step = 0.2", "step = 0.25");
    expect(
        &text,
        ErrorKind::InvalidValue,
        "step = 0.25",
        &["0.25", "multiple"],
    );
    let text = GOOD.replace(
        "kind = \"steps\"\nsteps = [{ time = 1.0, height = 0.1 }]",
        "kind = \"iso8608\"\nclass = \"Z\"\nspeed = 10.0\nseed = 1",
    );
    expect(
        &text,
        ErrorKind::InvalidValue,
        "[roads.road]",
        &["class `Z`"],
    );
    let error = error_of(&text);
    assert!(error.to_string().contains("class `Z`"), "{error}");
    let text = edit("    \"road.zr -> plant.u\",", "    \"road.zr plant.u\",");
    expect(
        &text,
        ErrorKind::InvalidValue,
        "road.zr plant.u",
        &["instance.output -> instance.input"],
    );
}

#[test]
fn a_failing_load_names_the_fmu_line() {
    let text = edit("[fmus.controller]", "[fmus.ctrl]");
    expect(
        &text,
        ErrorKind::Load,
        "[fmus.ctrl]",
        &["ctrl", "no mock named ctrl"],
    );
}

#[test]
fn every_road_kind_reads() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("profile.csv"), "x,z\n0,0\n10,0.1\n").unwrap();
    let text = r#"
stop_time = 1.0
step = 0.01
[roads.a]
kind = "ramp"
start = 0.1
duration = 0.5
height = 0.05
[roads.b]
kind = "bump"
start = 0.1
duration = 0.5
height = 0.05
[roads.c]
kind = "pothole"
start = 0.1
duration = 0.2
depth = 0.03
[roads.d]
kind = "csv"
file = "profile.csv"
by = "distance"
speed = 10.0
[roads.e]
kind = "iso8608"
class = "C"
speed = 20.0
seed = 3
count = 50
"#;
    let experiment = Experiment::parse(text, &dir.path().join("roads.toml")).unwrap();
    assert_eq!(experiment.roads.len(), 5);
    let d = &experiment.roads[3].profile;
    assert!((d.height(0.5) - 0.05).abs() < 1e-15);
    let error = Experiment::parse(
        &text.replace("kind = \"ramp\"", "kind = \"wave\""),
        Path::new(FILE),
    )
    .unwrap_err();
    assert_eq!(error.kind, ErrorKind::UnknownKey, "{error}");
    assert_eq!(error.line, 5, "{error}");
}

#[test]
fn the_example_experiments_read() {
    let folder = Path::new(env!("CARGO_MANIFEST_DIR")).join("../experiments");
    let mut count = 0;
    for entry in std::fs::read_dir(&folder).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let experiment = Experiment::read(&path).unwrap_or_else(|e| panic!("{e}"));
            assert!(experiment.stop_time > experiment.start_time);
            count += 1;
        }
    }
    assert!(count >= 3, "{count} examples in {}", folder.display());
}
