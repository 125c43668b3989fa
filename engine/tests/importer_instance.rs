//! Driving a third-party FMU through the importer: values, steps, statuses, logging, state.

// Helpers of a test file fail loudly, like the tests themselves.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod importer_support;

use std::sync::Arc;

use engine::importer::{Fmu, ImportError, InstanceOptions};
use engine::participant::{Direction, Participant, ParticipantError, PortType, StepOutcome};
use importer_support::{Capture, FmuFiles, GUID, exact, library, scratch};

// Value references of decay.c.
const X: u32 = 0;
const K: u32 = 2;
const U: u32 = 3;
const Y: u32 = 4;
const FAIL_TIME: u32 = 5;
const STEPS: u32 = 0;
const FAIL_MODE: u32 = 1;
const N: u32 = 2;
const POSITIVE: u32 = 0;

fn open(name: &str, files: &FmuFiles) -> Fmu {
    let dir = scratch(name);
    Fmu::open(&files.write(&dir.join("decay.fmu"))).unwrap()
}

fn options(capture: &Arc<Capture>) -> InstanceOptions {
    InstanceOptions {
        logging_on: true,
        sink: capture.clone(),
        ..InstanceOptions::default()
    }
}

#[test]
fn the_model_description_is_valid_and_ports_carry_feedthrough() {
    let fmu = open("ports", &FmuFiles::decay());
    assert!(fmu.problems().is_empty(), "{:?}", fmu.problems());
    let ports = fmu.ports();
    let names: Vec<&str> = ports.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "x",
            "k",
            "u",
            "y",
            "fail_time",
            "steps",
            "fail_mode",
            "n",
            "positive"
        ]
    );
    let port = |name: &str| ports.iter().find(|p| p.name == name).unwrap();
    assert_eq!(port("u").direction, Direction::Input);
    assert_eq!(port("k").direction, Direction::Parameter);
    assert_eq!(
        (port("n").kind, port("n").reference),
        (PortType::Integer, N)
    );
    assert_eq!(port("positive").kind, PortType::Boolean);
    // y depends on u (port 2) and n (port 7); x on nothing.
    assert_eq!(port("y").feedthrough, Some(vec![2, 7]));
    assert_eq!(port("x").feedthrough, Some(vec![]));
    assert_eq!(port("u").feedthrough, None);
}

#[test]
fn stepping_follows_the_exact_solution_with_feedthrough_and_discrete_outputs() {
    let fmu = open("exact", &FmuFiles::decay());
    let capture = Arc::new(Capture::default());
    let mut plant = fmu.instantiate("plant", &options(&capture)).unwrap();
    let k = 2.5;
    plant.set_real(&[K], &[k]).unwrap();
    plant.initialize(0.0, Some(1.0)).unwrap();
    let h = 0.01;
    let mut x_expected = 1.0;
    for n in 0..100u32 {
        let t = f64::from(n) * h;
        // u jumps to 4 at t = 0.5, n = 3 from then on.
        let (u, count) = if t >= 0.5 { (4.0, 3) } else { (0.0, 0) };
        plant.set_real(&[U], &[u]).unwrap();
        plant.set_integer(&[N], &[count]).unwrap();
        let mut values = [0.0; 2];
        plant.get_real(&[X, Y], &mut values).unwrap();
        assert!((values[0] - x_expected).abs() < 1e-13, "x at {t}");
        assert!((values[1] - (2.0 * x_expected + 3.0 * u + f64::from(count))).abs() < 1e-12);
        assert_eq!(plant.do_step(t, h).unwrap(), StepOutcome::Completed);
        x_expected = exact(x_expected, k, u, h);
    }
    // Closed form over the whole run: decay to 0.5 s, then towards u/k = 1.6.
    let x_half = exact(1.0, k, 0.0, 0.5);
    let x_end = exact(x_half, k, 4.0, 0.5);
    let mut x = [0.0];
    plant.get_real(&[X], &mut x).unwrap();
    assert!((x[0] - x_end).abs() < 1e-12, "{} vs {x_end}", x[0]);
    let mut steps = [0];
    plant.get_integer(&[STEPS], &mut steps).unwrap();
    assert_eq!(steps, [100]);
    let mut positive = [false];
    plant.get_boolean(&[POSITIVE], &mut positive).unwrap();
    assert_eq!(positive, [true]);
    plant.terminate().unwrap();
}

#[test]
fn messages_are_routed_with_instance_name_and_category_and_resources_are_found() {
    let scratch = scratch("logging");
    let dir = scratch.join("with space");
    FmuFiles::decay().unpack_into(&dir);
    let fmu = Fmu::open(&dir).unwrap();
    let capture = Arc::new(Capture::default());
    let _plant = fmu.instantiate("front left", &options(&capture)).unwrap();
    assert_eq!(
        capture.lines(),
        ["[front left] fmi2OK (logEvents): resource says: hello from resources"]
    );
}

#[test]
fn unknown_references_and_mismatched_lengths_are_refused_before_the_fmu() {
    let fmu = open("refs", &FmuFiles::decay());
    let mut plant = fmu.instantiate("p", &InstanceOptions::default()).unwrap();
    let error = plant.set_real(&[99], &[1.0]).unwrap_err();
    assert!(matches!(
        error,
        ParticipantError::UnknownReference {
            reference: 99,
            kind: PortType::Real,
            ..
        }
    ));
    let error = plant.get_real(&[X, Y], &mut [0.0]).unwrap_err();
    assert_eq!(
        error.to_string(),
        "p: fmi2GetReal: 2 value references but 1 values"
    );
    plant.initialize(0.0, None).unwrap();
    assert_eq!(plant.do_step(0.0, 0.1).unwrap(), StepOutcome::Completed);
}

fn failing(mode: i32, name: &str) -> (engine::importer::FmuInstance, Arc<Capture>) {
    let fmu = open(name, &FmuFiles::decay());
    let capture = Arc::new(Capture::default());
    let mut plant = fmu.instantiate("plant", &options(&capture)).unwrap();
    plant.set_integer(&[FAIL_MODE], &[mode]).unwrap();
    plant.set_real(&[FAIL_TIME], &[0.25]).unwrap();
    plant.initialize(0.0, None).unwrap();
    for n in 0..5 {
        assert_eq!(
            plant.do_step(f64::from(n) * 0.05, 0.05).unwrap(),
            StepOutcome::Completed
        );
    }
    (plant, capture)
}

#[test]
fn fmi2_error_names_instance_call_time_status_and_what_the_fmu_said() {
    let (mut plant, _capture) = failing(1, "error");
    let error = plant.do_step(0.25, 0.05).unwrap_err();
    match &error {
        ParticipantError::Call {
            participant,
            call,
            time,
            status,
            detail,
        } => {
            assert_eq!(
                (participant.as_str(), *call, *time),
                ("plant", "fmi2DoStep", 0.25)
            );
            assert_eq!(status, "fmi2Error");
            assert_eq!(
                detail,
                "fmi2Error (logStatusError): failing on purpose at t = 0.25"
            );
        }
        other => panic!("{other}"),
    }
    assert_eq!(
        error.to_string(),
        "plant: fmi2DoStep failed at t = 0.25 s with status fmi2Error: \
         fmi2Error (logStatusError): failing on purpose at t = 0.25"
    );
    // After fmi2Error the FMU is not asked for values any more, and terminate is skipped.
    assert!(matches!(
        plant.get_real(&[X], &mut [0.0]),
        Err(ParticipantError::Other { .. })
    ));
    plant.terminate().unwrap();
}

#[test]
fn fmi2_discard_ends_the_step_cleanly() {
    let (mut plant, capture) = failing(2, "discard");
    assert_eq!(plant.do_step(0.25, 0.05).unwrap(), StepOutcome::Discarded);
    let lines = capture.lines();
    assert!(
        lines
            .iter()
            .any(|l| l == "[plant] fmi2Discard (logStatusError): failing on purpose at t = 0.25"),
        "{lines:?}"
    );
    // The state is still the one after the last good step, and may be read.
    let mut x = [0.0];
    plant.get_real(&[X], &mut x).unwrap();
    assert!((x[0] - (-0.25f64).exp()).abs() < 1e-13);
    plant.terminate().unwrap();
}

#[test]
fn after_fmi2_fatal_only_free_instance_is_called() {
    let (mut plant, _capture) = failing(3, "fatal");
    let error = plant.do_step(0.25, 0.05).unwrap_err();
    assert!(
        error.to_string().contains("with status fmi2Fatal"),
        "{error}"
    );
    let error = plant.get_real(&[X], &mut [0.0]).unwrap_err();
    assert_eq!(
        error.to_string(),
        "plant: fmi2GetReal not called: the instance is unusable after fmi2Fatal"
    );
    assert!(plant.do_step(0.3, 0.05).is_err());
    assert!(plant.reset().is_err());
    plant.terminate().unwrap();
    // Dropping calls fmi2FreeInstance (a crash or a leak checker would show otherwise).
}

#[test]
fn instantiate_returning_null_reports_the_fmu_messages() {
    let mut files = FmuFiles::decay();
    files.xml = files.xml.map(|xml| xml.replace(GUID, "{not-the-guid}"));
    let fmu = open("null", &files);
    let capture = Arc::new(Capture::default());
    let error = fmu.instantiate("plant", &options(&capture)).unwrap_err();
    assert!(matches!(error, ImportError::Instantiate { .. }));
    assert_eq!(
        error.to_string(),
        format!(
            "decay: fmi2Instantiate returned NULL for instance \"plant\"; the FMU logged: \
             fmi2Error (logStatusError): wrong GUID {{not-the-guid}}, expected {GUID}"
        )
    );
}

#[test]
fn a_missing_binary_names_the_expected_path_and_the_platforms_found() {
    let mut files = FmuFiles::decay();
    files.platform = "win64";
    let fmu = open("nobinary", &files);
    let error = fmu
        .instantiate("p", &InstanceOptions::default())
        .unwrap_err()
        .to_string();
    assert!(error.ends_with("no binary for this platform: expected binaries/linux64/decay.so; platforms found: win64"), "{error}");
}

#[test]
fn a_binary_lacking_a_required_function_is_named() {
    let mut files = FmuFiles::decay();
    files.library = Some(library(&["-DOMIT_CANCEL_STEP"]));
    let fmu = open("nofunction", &files);
    let error = fmu
        .instantiate("p", &InstanceOptions::default())
        .unwrap_err();
    assert!(
        matches!(
            error,
            ImportError::MissingFunction {
                function: "fmi2CancelStep",
                ..
            }
        ),
        "{error}"
    );
    assert!(
        error.to_string().ends_with(
            ".fmu/binaries/linux64/decay.so: the required function fmi2CancelStep is missing"
        ),
        "the binary is named inside the user's .fmu, not the extraction folder: {error}"
    );
}

#[test]
fn saved_states_restore_the_run_exactly() {
    let fmu = open("state", &FmuFiles::decay());
    let mut plant = fmu.instantiate("p", &InstanceOptions::default()).unwrap();
    assert!(plant.can_save_state());
    plant.initialize(0.0, None).unwrap();
    plant.do_step(0.0, 0.1).unwrap();
    let snapshot = plant.save_state().unwrap();
    let mut before = [0.0];
    plant.get_real(&[X], &mut before).unwrap();
    plant.do_step(0.1, 0.3).unwrap();
    plant.restore_state(&snapshot).unwrap();
    let mut after = [0.0];
    plant.get_real(&[X], &mut after).unwrap();
    assert_eq!(before, after);
    assert_eq!(before[0], (-0.1f64).exp());
    let error = plant
        .restore_state(&engine::participant::Snapshot(vec![1, 2, 3]))
        .unwrap_err();
    assert!(
        error.to_string().contains("fmi2DeSerializeFMUstate"),
        "{error}"
    );
}

#[test]
fn instances_are_independent_and_run_on_other_threads() {
    let fmu = Arc::new(open("threads", &FmuFiles::decay()));
    let handles: Vec<_> = [0.5, 1.0, 2.0]
        .into_iter()
        .map(|k| {
            let mut plant = fmu
                .instantiate(&format!("k{k}"), &InstanceOptions::default())
                .unwrap();
            std::thread::spawn(move || {
                plant.set_real(&[K], &[k]).unwrap();
                plant.initialize(0.0, None).unwrap();
                for n in 0..1000 {
                    plant.do_step(f64::from(n) * 1e-3, 1e-3).unwrap();
                }
                let mut x = [0.0];
                plant.get_real(&[X], &mut x).unwrap();
                (k, x[0])
            })
        })
        .collect();
    for handle in handles {
        let (k, x) = handle.join().unwrap();
        assert!((x - (-k).exp()).abs() < 1e-12, "k = {k}: {x}");
    }
}

#[test]
fn optional_functions_are_resolved_only_when_a_capability_flag_declares_them() {
    let mut files = FmuFiles::decay();
    files.library = Some(library(&["-DOMIT_GET_FMU_STATE"]));
    let fmu = open("optional-declared", &files);
    let error = fmu
        .instantiate("p", &InstanceOptions::default())
        .unwrap_err();
    assert!(
        error.to_string().ends_with(
            "decay.so: the required function fmi2GetFMUstate is missing \
             (canGetAndSetFMUstate=\"true\")"
        ),
        "{error}"
    );
    files.xml = files
        .xml
        .map(|xml| xml.replace("canGetAndSetFMUstate=\"true\"", ""));
    let fmu = open("optional-undeclared", &files);
    let mut plant = fmu.instantiate("p", &InstanceOptions::default()).unwrap();
    assert!(!plant.can_save_state());
    assert!(plant.save_state().is_err());
    plant.initialize(0.0, None).unwrap();
    assert_eq!(plant.do_step(0.0, 0.1).unwrap(), StepOutcome::Completed);
}

#[test]
fn an_instance_keeps_the_unpacked_fmu_until_it_is_dropped() {
    let fmu = open("lifetime", &FmuFiles::decay());
    let root = fmu.root().to_path_buf();
    let mut plant = fmu.instantiate("p", &InstanceOptions::default()).unwrap();
    drop(fmu);
    assert!(root.join("resources/hello.txt").is_file());
    plant.initialize(0.0, None).unwrap();
    plant.do_step(0.0, 0.5).unwrap();
    let mut x = [0.0];
    plant.get_real(&[X], &mut x).unwrap();
    assert!((x[0] - (-0.5f64).exp()).abs() < 1e-15);
    drop(plant);
    assert!(!root.exists());
}

#[test]
fn fmi2_warning_is_logged_and_the_step_is_taken() {
    let (mut plant, capture) = failing(4, "warning");
    assert_eq!(plant.do_step(0.25, 0.05).unwrap(), StepOutcome::Completed);
    let lines = capture.lines();
    assert_eq!(
        lines[lines.len() - 2..],
        [
            "[plant] fmi2Warning (logStatusWarning): warning on purpose at t = 0.25",
            "[plant] fmi2Warning (qcar): fmi2DoStep returned fmi2Warning at t = 0.25 s",
        ]
    );
    let mut x = [0.0];
    plant.get_real(&[X], &mut x).unwrap();
    assert!((x[0] - (-0.3f64).exp()).abs() < 1e-14);
}

#[test]
fn inputs_set_before_initialize_reach_the_fmu_in_initialization_mode() {
    let fmu = open("early-inputs", &FmuFiles::decay());
    let capture = Arc::new(Capture::default());
    let mut plant = fmu.instantiate("p", &options(&capture)).unwrap();
    // The FMU refuses inputs in the instantiated state; the importer holds them back.
    plant.set_real(&[K, U], &[2.0, 4.0]).unwrap();
    plant.set_real(&[U], &[5.0]).unwrap();
    plant.set_integer(&[N], &[3]).unwrap();
    plant.initialize(0.0, None).unwrap();
    let mut y = [0.0];
    plant.get_real(&[Y], &mut y).unwrap();
    assert_eq!(y[0], 2.0 * 1.0 + 3.0 * 5.0 + 3.0);
    plant.do_step(0.0, 0.1).unwrap();
    let mut x = [0.0];
    plant.get_real(&[X], &mut x).unwrap();
    assert!((x[0] - exact(1.0, 2.0, 5.0, 0.1)).abs() < 1e-15);
    assert!(
        capture
            .lines()
            .iter()
            .all(|l| !l.contains("instantiated state")),
        "{:?}",
        capture.lines()
    );
}

#[test]
fn an_fmu_instantiable_once_per_process_gets_one_instance_at_a_time() {
    let mut files = FmuFiles::decay();
    files.xml = files.xml.map(|xml| {
        xml.replace(
            "<CoSimulation modelIdentifier=\"decay\"",
            "<CoSimulation modelIdentifier=\"decay\" canBeInstantiatedOnlyOncePerProcess=\"true\"",
        )
        .replace(GUID, "{once-per-process}")
    });
    let fmu = open("once", &files);
    let first = fmu.instantiate("a", &InstanceOptions::default());
    // The GUID in the binary differs, so fmi2Instantiate refuses; the slot is still given back,
    // so the next attempt gets as far as fmi2Instantiate again.
    assert!(matches!(first, Err(ImportError::Instantiate { .. })));
    let again = fmu.instantiate("a", &InstanceOptions::default());
    assert!(matches!(again, Err(ImportError::Instantiate { .. })));
    let mut files = FmuFiles::decay();
    files.xml = files.xml.map(|xml| {
        xml.replace(
            "<CoSimulation modelIdentifier=\"decay\"",
            "<CoSimulation modelIdentifier=\"decay\" canBeInstantiatedOnlyOncePerProcess=\"true\"",
        )
    });
    let fmu = open("once-ok", &files);
    let first = fmu.instantiate("a", &InstanceOptions::default()).unwrap();
    let error = fmu
        .instantiate("b", &InstanceOptions::default())
        .unwrap_err();
    assert!(
        matches!(error, ImportError::OncePerProcess { .. }),
        "{error}"
    );
    drop(first);
    fmu.instantiate("c", &InstanceOptions::default()).unwrap();
}
