//! Our FMUs as other tools judge them: `fmpy validate` and `fmutool -check` report no problem.

use cross_tool_tests::{fmus, run, venv_tool};
use std::path::PathBuf;
use std::process::Command;

fn packaged() -> Vec<PathBuf> {
    let fmus = fmus();
    fmus.plant
        .iter()
        .cloned()
        .chain([fmus.controller.clone(), fmus.estimator.clone()])
        .collect()
}

#[test]
fn fmpy_validate_finds_no_problem() {
    for fmu in packaged() {
        let out = run(Command::new(venv_tool("fmpy").unwrap())
            .arg("validate")
            .arg(&fmu))
        .unwrap();
        assert!(
            out.contains("No problems found"),
            "{}: {out}",
            fmu.display()
        );
    }
}

#[test]
fn fmu_manipulation_toolbox_check_finds_no_problem() {
    for fmu in packaged() {
        let output = Command::new(venv_tool("fmutool").unwrap())
            .arg("-input")
            .arg(&fmu)
            .arg("-check")
            .output()
            .unwrap();
        let text = format!(
            "{}{}",
            String::from_utf8_lossy(&output.stdout),
            String::from_utf8_lossy(&output.stderr)
        );
        assert!(output.status.success(), "{}: {text}", fmu.display());
        assert!(
            text.contains("seems to be compliant with FMI-2.0"),
            "{}: {text}",
            fmu.display()
        );
        assert!(
            text.contains("No semantic error"),
            "{}: {text}",
            fmu.display()
        );
        assert!(!text.contains("ERROR"), "{}: {text}", fmu.display());
    }
}
