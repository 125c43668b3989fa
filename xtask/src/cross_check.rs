//! `cargo xtask cross-check --out DIR`: the FMUs in the folder layout of the Modelica
//! Association's FMI cross-check, ready to submit:
//! `DIR/fmus/2.0/cs/<platform>/qcar/<version>/<Model>/` with `<Model>.fmu`, `<Model>_in.csv`,
//! `<Model>_ref.csv`, `<Model>_ref.opt`, `ReadMe.txt` and `<Model>_cc.sh`/`_cc.bat`, the scripts
//! that reproduce the reference with `qcar simulate`.
//!
//! The references are computed here, once, by this machine's qcar with the linux64 binaries;
//! every platform's folder gets the same archive (which holds all three binaries) and the same
//! files. The scenario is the thesis's road step (0.1 m at 1 s) for the passive car, and the
//! skyhook controller (its default law) fed with the car's response, so the two references
//! chain as the coupled experiment does.

mod files;

use anyhow::{Context, Result, bail};
use std::path::{Path, PathBuf};
use std::process::Command;

use crate::platform::Platform;

/// The tool name of the cross-check folders.
pub const TOOL: &str = "qcar";

/// The cross-check's times: 5 s at 10 ms keeps each reference at 501 rows (fmpy's cross-check
/// warns above 1,000).
pub const START_TIME: f64 = 0.0;
pub const STOP_TIME: f64 = 5.0;
pub const STEP_SIZE: f64 = 0.01;
/// Written to `_ref.opt` and passed to fmi2SetupExperiment; the FMUs step exactly and do not
/// use it.
pub const REL_TOL: f64 = 1e-6;

/// One FMU of the cross-check and what drives it.
#[derive(Debug, Clone)]
pub struct Model {
    /// The model identifier: the folder and file names.
    pub name: &'static str,
    pub fmu: PathBuf,
    /// Outputs written to `_ref.csv`.
    pub outputs: &'static [&'static str],
}

/// The plant's outputs in its reference; the controller's inputs are among them.
pub const PLANT_OUTPUTS: [&str; 8] = [
    "zs",
    "zu",
    "zs_dot",
    "zu_dot",
    "zs_ddot",
    "susp_deflection",
    "tire_deflection",
    "tire_force",
];

/// The controller's inputs, taken from the plant's reference.
pub const CONTROLLER_INPUTS: [&str; 6] = [
    "susp_deflection",
    "zs_dot",
    "tire_deflection",
    "zu_dot",
    "zs",
    "zs_ddot",
];

pub const CONTROLLER_OUTPUTS: [&str; 2] = ["F", "F_demand"];

/// What to write.
#[derive(Debug, Clone)]
pub struct Request {
    pub out: PathBuf,
    pub plant: PathBuf,
    pub controller: PathBuf,
    /// The `qcar` that computes the references.
    pub qcar: PathBuf,
    pub platforms: Vec<Platform>,
}

/// Writes the folders of every model and platform; returns the model folders written.
pub fn write(request: &Request) -> Result<Vec<PathBuf>> {
    let version = env!("CARGO_PKG_VERSION");
    let work = request.out.join("reference-run");
    std::fs::create_dir_all(&work).with_context(|| format!("creating {}", work.display()))?;
    let plant = Model {
        name: "QuarterCar",
        fmu: request.plant.clone(),
        outputs: &PLANT_OUTPUTS,
    };
    let controller = Model {
        name: "SuspensionController",
        fmu: request.controller.clone(),
        outputs: &CONTROLLER_OUTPUTS,
    };
    let plant_dir = reference_run(&plant, &work, &files::road_step_input(), &request.qcar)?;
    let plant_ref = plant_dir.join(format!("{}_ref.csv", plant.name));
    let controller_input = files::select_columns(&plant_ref, &CONTROLLER_INPUTS)?;
    let controller_dir = reference_run(&controller, &work, &controller_input, &request.qcar)?;
    let mut written = Vec::new();
    for &platform in &request.platforms {
        for (model, source) in [(&plant, &plant_dir), (&controller, &controller_dir)] {
            let dir = request
                .out
                .join("fmus/2.0/cs")
                .join(platform.folder())
                .join(TOOL)
                .join(version)
                .join(model.name);
            copy_folder(source, &dir)?;
            std::fs::write(
                dir.join("ReadMe.txt"),
                files::readme(model, platform, version),
            )
            .with_context(|| format!("writing {}/ReadMe.txt", dir.display()))?;
            written.push(dir);
        }
    }
    std::fs::remove_dir_all(&work).with_context(|| format!("removing {}", work.display()))?;
    Ok(written)
}

/// Computes one model's reference in `work/<Model>/` by running its `_cc.sh` command line.
fn reference_run(model: &Model, work: &Path, input_csv: &str, qcar: &Path) -> Result<PathBuf> {
    let dir = work.join(model.name);
    std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
    let copy = dir.join(format!("{}.fmu", model.name));
    std::fs::copy(&model.fmu, &copy)
        .with_context(|| format!("copying {} to {}", model.fmu.display(), copy.display()))?;
    let write = |suffix: &str, text: &str| {
        let path = dir.join(format!("{}{suffix}", model.name));
        std::fs::write(&path, text).with_context(|| format!("writing {}", path.display()))
    };
    write("_in.csv", input_csv)?;
    write("_ref.opt", &files::options())?;
    write("_cc.sh", &files::cc_sh(model))?;
    make_executable(&dir.join(format!("{}_cc.sh", model.name)))?;
    write("_cc.bat", &files::cc_bat(model))?;
    let output = Command::new(qcar)
        .current_dir(&dir)
        .args(files::simulate_args(model))
        .output()
        .with_context(|| format!("running {}", qcar.display()))?;
    if !output.status.success() {
        bail!(
            "qcar simulate {} failed ({}): {}",
            model.name,
            output.status,
            String::from_utf8_lossy(&output.stderr)
        );
    }
    Ok(dir)
}

#[cfg(unix)]
fn make_executable(path: &Path) -> Result<()> {
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(path, std::fs::Permissions::from_mode(0o755))
        .with_context(|| format!("making {} executable", path.display()))
}

#[cfg(not(unix))]
fn make_executable(_path: &Path) -> Result<()> {
    Ok(())
}

fn copy_folder(from: &Path, to: &Path) -> Result<()> {
    std::fs::create_dir_all(to).with_context(|| format!("creating {}", to.display()))?;
    for entry in std::fs::read_dir(from).with_context(|| format!("reading {}", from.display()))? {
        let entry = entry?;
        let target = to.join(entry.file_name());
        std::fs::copy(entry.path(), &target)
            .with_context(|| format!("copying to {}", target.display()))?;
    }
    Ok(())
}
