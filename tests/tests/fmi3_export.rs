//! The FMI 3.0 FMUs (`QuarterCar-fmi3.fmu`, `SuspensionController-fmi3.fmu`,
//! `RoadEstimator-fmi3.fmu`) against their FMI 2.0 twins, through two importers that share no
//! code with ours: fmpy validates each and simulates both versions with the same inputs, and
//! every output sample is equal bit for bit; and qcar's own FMI 3 importer runs the thesis's
//! 18 experiments and the road-estimation experiment with them, writing byte for byte the CSV
//! files the FMI 2.0 FMUs give.

use cross_tool_tests::{fmus, python_json, qcar};
use serde_json::Value;
use std::path::Path;
use std::process::Command;

/// fmpy's validation and its two simulations (FMI 2 and FMI 3) of one model.
fn fmpy_pair(fmi2: &Path, fmi3: &Path, stop: &str, step: &str, settings: &[&str]) -> Value {
    let mut args = vec![fmi2.to_str().unwrap(), fmi3.to_str().unwrap(), stop, step];
    args.extend_from_slice(settings);
    python_json("fmi3_export.py", &args).unwrap()
}

/// The range [min, max] of `output` in the FMI 3 run.
fn range(out: &Value, output: &str) -> (f64, f64) {
    let pair = &out["ranges"][output];
    (pair[0].as_f64().unwrap(), pair[1].as_f64().unwrap())
}

/// The problems are none, both runs have `rows` rows of the same outputs, and no bit differs.
fn assert_twins(what: &str, out: &Value, rows: u64) {
    assert_eq!(
        out["problems"],
        serde_json::json!([]),
        "{what}: fmpy validate"
    );
    assert_eq!(out["fmi_version"], "3.0", "{what}");
    assert_eq!(out["rows"], serde_json::json!([rows, rows]), "{what}");
    let outputs = out["outputs"].as_array().unwrap();
    assert_eq!(outputs[0], outputs[1], "{what}: the same outputs");
    assert!(!outputs[0].as_array().unwrap().is_empty(), "{what}");
    assert_eq!(out["differences"], serde_json::json!([]), "{what}");
    println!(
        "{what}: {rows} rows x {} outputs equal bit for bit",
        outputs[0].as_array().unwrap().len()
    );
}

#[test]
fn fmpy_validates_the_fmi3_plant_and_simulates_it_as_the_fmi2_one_bit_for_bit() {
    let fmus = fmus();
    // Nonlinear car over the 0.1 m step up and down (the wheel lifts off at the down step),
    // with an actuator force on in between.
    let out = fmpy_pair(
        fmus.plant.as_deref().unwrap(),
        &fmus.plant3,
        "3",
        "0.001",
        &[
            "tire_liftoff=true",
            "spring_lift=true",
            "zr@1=0.1",
            "zr@2=0",
            "F@1.5=800",
            "F@2.5=0",
        ],
    );
    assert_twins("QuarterCar", &out, 3001);
    // The run went through the nonlinear modes: the wheel left the road at the down step.
    assert_eq!(range(&out, "in_contact"), (0.0, 1.0));
    assert!(
        range(&out, "zs_ddot").1 > 5.0,
        "{:?}",
        range(&out, "zs_ddot")
    );
}

#[test]
fn fmpy_validates_the_fmi3_controller_and_simulates_it_as_the_fmi2_one_bit_for_bit() {
    let fmus = fmus();
    // The LQR law (an Enumeration, set through fmi3SetInt64) with an actuator lag, on stepped
    // measurements.
    let out = fmpy_pair(
        &fmus.controller,
        &fmus.controller3,
        "2",
        "0.001",
        &[
            "law=7",
            "zs_dot@0.5=0.2",
            "susp_deflection@0.7=0.01",
            "zu_dot@1.2=-0.3",
            "tire_deflection@1.5=0.004",
        ],
    );
    assert_twins("SuspensionController", &out, 2001);
    let (low, high) = range(&out, "F");
    assert!(high - low > 100.0, "the LQR force moved: [{low}, {high}] N");
}

#[test]
fn fmpy_validates_the_fmi3_estimator_and_simulates_it_as_the_fmi2_one_bit_for_bit() {
    let fmus = fmus();
    let out = fmpy_pair(
        &fmus.estimator,
        &fmus.estimator3,
        "2",
        "0.001",
        &[
            "road_class=4",
            "zs_ddot@0.3=1.5",
            "zu_ddot@0.6=-4",
            "susp_deflection@0.9=0.01",
            "zs_ddot@1.4=0",
        ],
    );
    assert_twins("RoadEstimator", &out, 2001);
    let (low, high) = range(&out, "zr_hat");
    assert!(
        high - low > 1e-4,
        "the road estimate moved: [{low}, {high}] m"
    );
}

/// Every file of `dir` by name, with its bytes.
fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "csv"))
        .map(|p| {
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            (name, std::fs::read(&p).unwrap())
        })
        .collect();
    out.sort();
    out
}

fn run_qcar(args: &[&std::ffi::OsStr]) {
    let output = Command::new(qcar()).args(args).output().unwrap();
    assert!(
        output.status.success(),
        "qcar {args:?}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
}

#[test]
fn the_thesis_experiments_with_the_fmi3_fmus_write_the_fmi2_csv_files_byte_for_byte() {
    let fmus = fmus();
    let dir = tempfile::tempdir().unwrap();
    let run = |plant: &Path, controller: &Path, out: &str| {
        let out = dir.path().join(out);
        run_qcar(&[
            "thesis".as_ref(),
            "--plant".as_ref(),
            plant.as_os_str(),
            "--controller".as_ref(),
            controller.as_os_str(),
            "--output-dir".as_ref(),
            out.as_os_str(),
        ]);
        files(&out)
    };
    let fmi2 = run(fmus.plant.as_deref().unwrap(), &fmus.controller, "fmi2");
    let fmi3 = run(&fmus.plant3, &fmus.controller3, "fmi3");
    // 18 runs and the summary.
    assert_eq!(
        fmi2.len(),
        19,
        "{:?}",
        fmi2.iter().map(|f| &f.0).collect::<Vec<_>>()
    );
    let names2: Vec<&String> = fmi2.iter().map(|f| &f.0).collect();
    let names3: Vec<&String> = fmi3.iter().map(|f| &f.0).collect();
    assert_eq!(names2, names3);
    let mut bytes = 0;
    for ((name, a), (_, b)) in fmi2.iter().zip(&fmi3) {
        assert!(a.len() > 100, "{name} is nearly empty");
        assert!(a == b, "{name}: the FMI 3 run differs from the FMI 2 run");
        bytes += a.len();
    }
    println!("{} CSV files, {bytes} bytes, equal", fmi2.len());
}

#[test]
fn the_road_estimation_experiment_with_the_fmi3_fmus_writes_the_fmi2_csv_byte_for_byte() {
    let fmus = fmus();
    let dir = tempfile::tempdir().unwrap();
    let template = xtask::workspace_root().join("experiments/estimate_iso_c.toml");
    let text = std::fs::read_to_string(&template).unwrap();
    let run = |plant: &Path, estimator: &Path, name: &str| {
        let experiment = text
            .replace(
                "\"../target/fmu/QuarterCar.fmu\"",
                &format!("{:?}", plant.to_str().unwrap()),
            )
            .replace(
                "\"../target/fmu/RoadEstimator.fmu\"",
                &format!("{:?}", estimator.to_str().unwrap()),
            );
        assert_ne!(experiment, text, "the experiment names the FMUs it runs");
        let toml = dir.path().join(format!("{name}.toml"));
        std::fs::write(&toml, experiment).unwrap();
        let csv = dir.path().join(format!("{name}.csv"));
        run_qcar(&[
            "run".as_ref(),
            toml.as_os_str(),
            "--output-file".as_ref(),
            csv.as_os_str(),
        ]);
        std::fs::read(csv).unwrap()
    };
    let fmi2 = run(fmus.plant.as_deref().unwrap(), &fmus.estimator, "fmi2");
    let fmi3 = run(&fmus.plant3, &fmus.estimator3, "fmi3");
    let header = String::from_utf8_lossy(&fmi2[..fmi2.iter().position(|b| *b == b'\n').unwrap()])
        .into_owned();
    assert!(header.contains("estimator.zr_hat"), "{header}");
    assert!(fmi2 == fmi3, "the FMI 3 run differs from the FMI 2 run");
    println!("{} bytes equal", fmi2.len());
}

/// fmpy's FMU3Slave drives the FMI 3 plant through the call sequence of `fmpy_plant.rs`
/// (`call_sequence.py` with FMU2Slave on the FMI 2 plant, same inputs): the plain run equals the
/// FMI 2 one bit for bit; the runs resumed from fmi3GetFMUState/fmi3SetFMUState, from a
/// serialized state in a second instance, and after fmi3Reset equal the plain run; fmi3DoStep
/// never reports an event, termination or early return and always reaches the step's end; and
/// the directional derivatives are the physics' partials at rest in contact (physics.md):
/// d zs''/dF = 1/ms, d zu''/dF = -1/mu, d zu''/dzr = kt/mu, d Ft/dzr = kt.
#[test]
fn fmpy_drives_the_fmi3_plant_through_the_whole_call_sequence_as_the_fmi2_one() {
    let fmus = fmus();
    let fmi2 = fmus.plant.as_deref().unwrap().to_str().unwrap();
    let fmi3 = fmus.plant3.to_str().unwrap();
    let settings = [
        "3000",
        "0.001",
        "tire_liftoff=true",
        "spring_lift=true",
        "@1000:zr=0.1",
        "@2000:zr=0",
        "@1500:F=800",
    ];
    let watch = [
        "--watch",
        "zs",
        "zu",
        "zs_ddot",
        "tire_force",
        "airborne_time",
    ];
    let mut args2 = vec![fmi2];
    args2.extend_from_slice(&settings);
    args2.extend_from_slice(&watch);
    let reference = python_json("call_sequence.py", &args2).unwrap();
    let mut args3 = vec![fmi3];
    args3.extend_from_slice(&settings);
    args3.extend_from_slice(&["--jacobian", "zs_ddot,zu_ddot,tire_force", "zr,F"]);
    args3.extend_from_slice(&watch);
    let out = python_json("fmi3_call_sequence.py", &args3).unwrap();
    assert_eq!(out["plain"].as_array().unwrap().len(), 3000);
    assert!(
        out["plain"] == reference["plain"],
        "the FMI 3 run differs from the FMI 2 run"
    );
    for key in ["resumed", "restored", "deserialized", "after_reset"] {
        assert!(out[key] == out["plain"], "{key} differs from the plain run");
    }
    let airborne = out["plain"][2999][4].as_f64().unwrap();
    assert!(airborne > 0.0, "the wheel left the road at the down step");
    assert_eq!(out["do_step"]["flags"], false);
    assert_eq!(out["do_step"]["last_time_is_step_end"], true);
    assert_eq!(out["version"], "3.0");
    let p = fmu_plant::model::Params::default();
    let j = &out["jacobian"];
    let close = |key: &str, want: f64| {
        let got = j[key].as_f64().unwrap();
        assert!(
            (got - want).abs() <= 1e-12 * want.abs().max(1.0),
            "{key}: {got} vs {want}"
        );
    };
    close("dzs_ddot/dF", 1.0 / p.vehicle.ms);
    close("dzu_ddot/dF", -1.0 / p.vehicle.mu);
    close("dzu_ddot/dzr", p.vehicle.kt / p.vehicle.mu);
    close("dzs_ddot/dzr", 0.0);
    close("dtire_force/dzr", p.vehicle.kt);
    close("dtire_force/dF", 0.0);
}
