//! The streamed CSV: header, quoting, round-trip precision, output interval, 0/1 booleans, and
//! results kept up to the failing step when a participant fails mid-run.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test helpers outside #[test]

mod system_mocks;

use engine::algorithm::{self, Method, Settings};
use engine::participant::{Direction, Participant, ParticipantError, Port, PortType, StepOutcome};
use engine::results::CsvWriter;
use engine::system::System;
use system_mocks::{Collect, first_order};

/// A participant with one output of each type: a real with awkward digits, the step count as an
/// integer, and whether the count is odd.
struct Typed {
    ports: Vec<Port>,
    count: i32,
}

impl Typed {
    fn new() -> Self {
        let port = |name: &str, kind, reference| Port {
            name: name.to_owned(),
            direction: Direction::Output,
            kind,
            reference,
            feedthrough: Some(vec![]),
        };
        Self {
            ports: vec![
                port("real", PortType::Real, 0),
                port("count", PortType::Integer, 0),
                port("odd", PortType::Boolean, 0),
            ],
            count: 0,
        }
    }
}

impl Participant for Typed {
    fn name(&self) -> &str {
        "typed"
    }
    fn ports(&self) -> &[Port] {
        &self.ports
    }
    fn initialize(&mut self, _: f64, _: Option<f64>) -> Result<(), ParticipantError> {
        Ok(())
    }
    fn set_real(&mut self, _: &[u32], _: &[f64]) -> Result<(), ParticipantError> {
        Ok(())
    }
    fn get_real(&mut self, _: &[u32], values: &mut [f64]) -> Result<(), ParticipantError> {
        values[0] = std::f64::consts::PI * 1e-7 * f64::from(self.count) + 1.0 / 3.0;
        Ok(())
    }
    fn set_integer(&mut self, _: &[u32], _: &[i32]) -> Result<(), ParticipantError> {
        Ok(())
    }
    fn get_integer(&mut self, _: &[u32], values: &mut [i32]) -> Result<(), ParticipantError> {
        values[0] = self.count;
        Ok(())
    }
    fn set_boolean(&mut self, _: &[u32], _: &[bool]) -> Result<(), ParticipantError> {
        Ok(())
    }
    fn get_boolean(&mut self, _: &[u32], values: &mut [bool]) -> Result<(), ParticipantError> {
        values[0] = self.count % 2 == 1;
        Ok(())
    }
    fn do_step(&mut self, _: f64, _: f64) -> Result<StepOutcome, ParticipantError> {
        self.count += 1;
        Ok(StepOutcome::Completed)
    }
    fn terminate(&mut self) -> Result<(), ParticipantError> {
        Ok(())
    }
}

fn csv_of(system: &mut System, settings: &Settings, selection: &[&str], interval: u64) -> String {
    let selection = selection.iter().map(|s| (*s).to_owned()).collect();
    let mut writer = CsvWriter::new(Vec::new(), "memory".to_owned(), selection, interval);
    algorithm::run(system, settings, &mut [&mut writer]).unwrap();
    String::from_utf8(writer.into_inner().unwrap()).unwrap()
}

#[test]
fn header_is_quoted_time_first_and_types_are_written_as_numbers() {
    let mut system = System::new();
    system.add(Box::new(Typed::new())).unwrap();
    let settings = Settings::fixed(Method::GaussSeidel, 0.0, 0.3, 0.1);
    let text = csv_of(&mut system, &settings, &[], 1);
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], r#""time","typed.real","typed.count","typed.odd""#);
    assert_eq!(lines.len(), 5);
    for (n, line) in lines[1..].iter().enumerate() {
        let fields: Vec<&str> = line.split(',').collect();
        assert_eq!(fields.len(), 4);
        assert_eq!(fields[2], n.to_string());
        assert_eq!(fields[3], if n % 2 == 1 { "1" } else { "0" });
    }
}

#[test]
fn reals_round_trip_exactly_and_the_interval_decimates() {
    let mut system = System::new();
    system
        .add(Box::new(first_order("a", 0.7, 1.3, 1.0 / 3.0)))
        .unwrap();
    system
        .add(Box::new(first_order("b", 2.1, -0.9, 0.1)))
        .unwrap();
    system.connect_names("a.x", "b.u").unwrap();
    system.connect_names("b.x", "a.u").unwrap();
    let settings = Settings::fixed(Method::GaussSeidel, 0.0, 1.0, 0.1);
    let mut collect = Collect::default();
    algorithm::run(&mut system, &settings, &mut [&mut collect]).unwrap();
    let expected_b = collect.series("b.x");

    let mut system = System::new();
    system
        .add(Box::new(first_order("a", 0.7, 1.3, 1.0 / 3.0)))
        .unwrap();
    system
        .add(Box::new(first_order("b", 2.1, -0.9, 0.1)))
        .unwrap();
    system.connect_names("a.x", "b.u").unwrap();
    system.connect_names("b.x", "a.u").unwrap();
    let text = csv_of(&mut system, &settings, &["b.x"], 4);
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], r#""time","b.x""#);
    // Points 0, 4 and 8 of 0..=10, and the last point, as fmpy writes it.
    assert_eq!(lines.len(), 5);
    for (row, n) in lines[1..].iter().zip([0usize, 4, 8, 10]) {
        let (time, value) = row.split_once(',').unwrap();
        assert_eq!(time.parse::<f64>().unwrap(), n as f64 * 0.1);
        assert_eq!(
            value.parse::<f64>().unwrap().to_bits(),
            expected_b[n].to_bits()
        );
    }
}

#[test]
fn recording_an_unknown_output_is_an_error() {
    let mut system = System::new();
    system
        .add(Box::new(first_order("a", 1.0, 1.0, 0.0)))
        .unwrap();
    let mut writer = CsvWriter::new(Vec::new(), "memory".to_owned(), vec!["a.y".to_owned()], 1);
    let settings = Settings::fixed(Method::GaussSeidel, 0.0, 1.0, 0.1);
    let error = algorithm::run(&mut system, &settings, &mut [&mut writer]).unwrap_err();
    assert!(error.to_string().contains("cannot record `a.y`"), "{error}");
}

/// The run fails at t = 0.5 s in `do_step`: the file must hold the header and every point
/// up to 0.5 s (observed before the failing step), and the error must say who, what and when.
#[test]
fn results_are_flushed_up_to_the_failing_step() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("out.csv");
    let mut lag = first_order("lag", 1.0, 1.0, 1.0);
    lag.fail_at = Some(0.5);
    let mut system = System::new();
    system.add(Box::new(lag)).unwrap();
    let mut writer = CsvWriter::create(&path, Vec::new(), 1).unwrap();
    let settings = Settings::fixed(Method::Jacobi, 0.0, 100.0, 0.1);
    let error = algorithm::run(&mut system, &settings, &mut [&mut writer]).unwrap_err();
    let message = error.to_string();
    // The participant's own message names who, which call and when: it is not repeated.
    assert_eq!(
        message,
        "lag: fmi2DoStep failed at t = 0.5 s with status fmi2Error: mock failure"
    );
    // Not dropped yet: the rows must be on disk because the run flushed them.
    let text = std::fs::read_to_string(&path).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 1 + 6, "{text}");
    assert!(lines[6].starts_with("0.5,"), "{text}");
    let x5: f64 = lines[6].split(',').nth(1).unwrap().parse().unwrap();
    assert!(
        (x5 - (-0.5f64).exp()).abs() < 1e-15,
        "a free lag decays as exp(-t)"
    );
    drop(writer);
}
