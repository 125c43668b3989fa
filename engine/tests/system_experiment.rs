//! Experiment files: a full example assembles and runs; each kind of error gives its message
//! with the file and the line of the offending entry.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test helpers outside #[test]

mod system_mocks;

use std::path::Path;

use engine::algorithm::{self, Method};
use engine::experiment::kinds::fmu::FmuSpec;
use engine::experiment::kinds::road::RoadSpec;
use engine::experiment::{Environment, ErrorKind, Experiment, ExperimentError};
use engine::participant::{Direction, Participant, Port, PortType};
use system_mocks::{Collect, Mock, first_order, port};

const FILE: &str = "/experiments/test.toml";

/// A "plant" lag driven by the road, and a "controller" gain, both mocks standing in for FMUs.
fn load(name: &str, _path: &Path) -> Result<Box<dyn Participant>, String> {
    match name {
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
    let fmus: Vec<&FmuSpec> = experiment
        .participants
        .iter()
        .filter_map(|p| p.spec_as::<FmuSpec>())
        .collect();
    assert_eq!(fmus.len(), 2);
    let controller = experiment.participant("controller").unwrap();
    assert_eq!(controller.kind, "fmu");
    assert_eq!(
        controller.spec_as::<FmuSpec>().unwrap().path,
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
    let mut assembled = experiment.assemble(&Environment::new(&load)).unwrap();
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
        Ok(experiment) => match experiment.assemble(&Environment::new(&load)) {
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
    // A string is a start value (an enumeration item or a String), just not for a Real.
    let text = edit("start = {", "start = { gain = \"high\" }");
    expect(
        &text,
        ErrorKind::TypeMismatch,
        "gain = \"high\"",
        &["gain", "Real"],
    );
    let text = edit("start = {", "start = { gain = [3.0] }");
    expect(
        &text,
        ErrorKind::WrongType,
        "gain = [3.0]",
        &["gain", "array"],
    );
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
    let roads: Vec<&RoadSpec> = experiment
        .participants
        .iter()
        .filter_map(|p| p.spec_as::<RoadSpec>())
        .collect();
    assert_eq!(roads.len(), 5);
    let d = &roads[3].profile;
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
        // `fleet_*.toml` are `qcar fleet` study files (K vehicles, a road, GNSS levels), from
        // which the fleet writes one experiment per run: not experiments themselves.
        let study = path
            .file_name()
            .is_some_and(|n| n.to_string_lossy().starts_with("fleet_"));
        if path.extension().is_some_and(|e| e == "toml") && !study {
            let experiment = Experiment::read(&path).unwrap_or_else(|e| panic!("{e}"));
            assert!(experiment.stop_time > experiment.start_time);
            count += 1;
        }
    }
    assert!(count >= 3, "{count} examples in {}", folder.display());
}

/// GOOD written with `[participants.NAME]` tables: the same participants, the same run.
const GOOD_AS_PARTICIPANTS: &str = r#"# a comment
stop_time = 2.0
step = 0.1
algorithm = "gauss-seidel"
connections = [
    "road.zr -> plant.u",
    "plant.x -> controller.v",
    "controller.F -> plant.F",
]

[participants.plant]
kind = "fmu"
path = "plant.fmu"
start = { gain = 3.0, mode = 2 }

[participants.controller]
kind = "fmu"
path = "../fmus/controller.fmu"
step = 0.2

[participants.road]
kind = "road"
profile = { kind = "steps", steps = [{ time = 1.0, height = 0.1 }] }

[output]
file = "out.csv"
interval = 0.5
variables = ["plant.x", "road.zr"]
"#;

fn run_collect(experiment: &Experiment) -> Collect {
    let mut assembled = experiment.assemble(&Environment::new(&load)).unwrap();
    let mut collect = Collect::default();
    algorithm::run(
        &mut assembled.system,
        &assembled.settings,
        &mut [&mut collect],
    )
    .unwrap();
    collect
}

#[test]
fn participants_tables_are_the_same_as_fmus_and_roads_tables() {
    let old = Experiment::parse(GOOD, Path::new(FILE)).unwrap();
    let new = Experiment::parse(GOOD_AS_PARTICIPANTS, Path::new(FILE)).unwrap();
    let describe = |e: &Experiment| {
        let entries = e.participants.iter();
        // Lines differ: `kind` takes one.
        let start = |p: &engine::experiment::Entry| {
            let values = p
                .start
                .iter()
                .map(|(name, value)| (name.value.clone(), value.clone()));
            values.collect::<Vec<_>>()
        };
        let described = entries.map(|p| (p.name.clone(), p.kind, p.step, start(p)));
        described.collect::<Vec<_>>()
    };
    // Order: fmus, roads, participants, each by name; here all are participants.
    let mut old_entries = describe(&old);
    old_entries.sort_by(|a, b| a.0.cmp(&b.0));
    assert_eq!(old_entries, describe(&new));
    let profile = |e: &Experiment| {
        let road = e.participant("road").unwrap();
        road.spec_as::<RoadSpec>().unwrap().profile.clone()
    };
    assert_eq!(profile(&old), profile(&new));
    assert_eq!(run_collect(&old).rows, run_collect(&new).rows);
}

#[test]
fn a_participant_needs_a_known_kind() {
    let text = GOOD_AS_PARTICIPANTS.replace("kind = \"road\"", "kind = \"raod\"");
    expect(
        &text,
        ErrorKind::InvalidValue,
        "kind = \"raod\"",
        &["raod", "fmu, road, table"],
    );
    let text = GOOD_AS_PARTICIPANTS.replace("kind = \"road\"\n", "");
    expect(
        &text,
        ErrorKind::WrongType,
        "[participants.road]",
        &["kind"],
    );
    let text = GOOD_AS_PARTICIPANTS.replace("step = 0.2", "step = 0.25");
    expect(&text, ErrorKind::InvalidValue, "step = 0.25", &["multiple"]);
    let text = GOOD_AS_PARTICIPANTS.replace("path = \"plant.fmu\"", "pth = \"plant.fmu\"");
    expect(&text, ErrorKind::UnknownKey, "pth = ", &["pth"]);
    let text = GOOD_AS_PARTICIPANTS.replace("kind = \"steps\"", "kind = \"stairs\"");
    expect(&text, ErrorKind::UnknownKey, "stairs", &["stairs"]);
}

/// A kind of the application's own: one read function, one line in the registry.
mod gain_kind {
    use std::any::Any;
    use std::sync::Arc;

    use engine::experiment::{Environment, ParticipantSpec, SpecError, SpecTable};
    use engine::participant::Participant;
    use serde::Deserialize;

    #[derive(Debug, Deserialize)]
    #[serde(deny_unknown_fields)]
    pub struct Gain {
        pub k: f64,
    }

    pub fn read(table: &mut SpecTable) -> Result<Arc<dyn ParticipantSpec>, SpecError> {
        Ok(Arc::new(table.parse::<Gain>()?))
    }

    impl ParticipantSpec for Gain {
        fn build(&self, name: &str, _: &Environment) -> Result<Box<dyn Participant>, String> {
            Ok(Box::new(super::system_mocks::gain(name, self.k)))
        }

        fn as_any(&self) -> &dyn Any {
            self
        }
    }
}

#[test]
fn an_application_registers_a_kind_of_its_own() {
    use engine::experiment::Registry;
    let text = "stop_time = 0.3\nstep = 0.1\nconnections = [\"road.zr -> double.u\"]\n\
                [participants.double]\nkind = \"gain\"\nk = 2.0\n\
                [participants.road]\nkind = \"road\"\n\
                profile = { kind = \"ramp\", start = 0.0, duration = 1.0, height = 1.0 }\n";
    let error = Experiment::parse(text, Path::new(FILE)).unwrap_err();
    assert_eq!(
        (error.kind, error.line),
        (ErrorKind::InvalidValue, 5),
        "{error}"
    );
    let registry = Registry::standard().with("gain", gain_kind::read);
    let experiment = Experiment::parse_with(text, Path::new(FILE), &registry).unwrap();
    let y = run_collect(&experiment).series("double.y");
    // y = 2 zr(t) with zr the ramp t (road time is start + steps, so exact at 0.1 * n).
    let expected: Vec<f64> = (0..4).map(|n| 2.0 * (0.1 * f64::from(n))).collect();
    for (y, e) in y.iter().zip(&expected) {
        assert!((y - e).abs() < 1e-15, "{y:?} vs {expected:?}");
    }
    let bad = text.replace("k = 2.0", "k = \"two\"");
    let error = Experiment::parse_with(&bad, Path::new(FILE), &registry).unwrap_err();
    assert_eq!(
        (error.kind, error.line),
        (ErrorKind::WrongType, 6),
        "{error}"
    );
}

#[test]
fn start_values_name_enumeration_items_and_set_strings() {
    use engine::experiment::{StartValue, set_start_value};
    use engine::participant::EnumerationItem;
    let mut mock = Mock::new(
        "controller",
        vec![
            Port {
                name: "law".to_owned(),
                direction: Direction::Parameter,
                kind: PortType::Integer,
                reference: 0,
                feedthrough: None,
            },
            Port {
                name: "solver".to_owned(),
                direction: Direction::Parameter,
                kind: PortType::String,
                reference: 1,
                feedthrough: None,
            },
        ],
    );
    let item = |name: &str, value| EnumerationItem {
        name: name.to_owned(),
        value,
    };
    mock.enumeration = Some((0, vec![item("passive", 1), item("skyhook", 3)]));
    let text = |t: &str| StartValue::Text(t.to_owned());
    let word = |t: &str| StartValue::Word(t.to_owned());
    set_start_value(&mut mock, 0, "c.law", &text("skyhook")).unwrap();
    set_start_value(&mut mock, 0, "c.law", &word("passive")).unwrap();
    set_start_value(&mut mock, 0, "c.law", &word("7")).unwrap();
    set_start_value(&mut mock, 1, "c.solver", &text("Euler")).unwrap();
    assert_eq!(
        mock.set_values,
        [
            (0, "3".to_owned()),
            (0, "1".to_owned()),
            (0, "7".to_owned()),
            (1, "Euler".to_owned())
        ]
    );
    let error = set_start_value(&mut mock, 0, "c.law", &text("skyhok")).unwrap_err();
    let message = error.to_string();
    assert!(
        message.contains("skyhok") && message.contains("passive = 1, skyhook = 3"),
        "{message}"
    );
    // A quoted number is text: for an enumeration it must be an item's name.
    assert!(set_start_value(&mut mock, 0, "c.law", &text("3")).is_err());
    assert!(set_start_value(&mut mock, 1, "c.solver", &StartValue::Real(1.0)).is_err());
}
