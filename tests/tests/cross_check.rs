//! `cargo xtask cross-check`'s folders pass the FMI cross-check as fmpy runs it: every folder
//! meets the repository rules, and fmpy's simulation of the linux64 ones lies inside the
//! cross-check band around the reference qcar computed, at every sample.

use cross_tool_tests::{fmus, python_json, qcar};
use xtask::Platform;
use xtask::cross_check::{Request, TOOL, write};

#[test]
fn fmpy_reproduces_the_cross_check_references() {
    let fmus = fmus();
    let out = tempfile::tempdir().unwrap();
    let written = write(&Request {
        out: out.path().to_path_buf(),
        plant: fmus.plant.clone().unwrap(),
        controller: fmus.controller.clone(),
        qcar: qcar().to_path_buf(),
        platforms: Platform::ALL.to_vec(),
    })
    .unwrap();
    assert_eq!(written.len(), 6, "two models on three platforms");
    let version = env!("CARGO_PKG_VERSION");
    for platform in Platform::ALL {
        // Both models have inputs, so both folders have an _in.csv.
        for model in ["QuarterCar", "SuspensionController"] {
            let dir = out
                .path()
                .join(format!("fmus/2.0/cs/{platform}/{TOOL}/{version}/{model}"));
            for file in [
                format!("{model}.fmu"),
                format!("{model}_ref.csv"),
                format!("{model}_ref.opt"),
                "ReadMe.txt".to_owned(),
                format!("{model}_cc.sh"),
                format!("{model}_cc.bat"),
                format!("{model}_in.csv"),
            ] {
                assert!(
                    dir.join(&file).is_file(),
                    "{}/{file} missing",
                    dir.display()
                );
            }
        }
    }
    let report = python_json(
        "cross_check_fmpy.py",
        &[out.path().to_str().unwrap(), "linux64"],
    )
    .unwrap();
    println!("{report:#}");
    let folders = report.as_object().unwrap();
    assert_eq!(folders.len(), 6, "{report}");
    for (folder, entry) in folders {
        assert_eq!(
            entry["problems"].as_array().unwrap().len(),
            0,
            "{folder}: {}",
            entry["problems"]
        );
        if folder.contains("/linux64/") {
            assert!(
                entry["band_problem"].is_null(),
                "{folder}: {}",
                entry["band_problem"]
            );
            assert_eq!(
                entry["outside_band"].as_f64().unwrap(),
                0.0,
                "{folder}: fmpy's result leaves the cross-check band: {entry}"
            );
            assert_eq!(entry["stop_time"].as_f64().unwrap(), 5.0, "{folder}");
        }
    }
}
