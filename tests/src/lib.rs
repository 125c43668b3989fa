//! Helpers shared by the cross-tool tests: the FMUs packaged once per test run by the packager
//! itself, and the Python venv that runs fmpy and the other tools.

use anyhow::{Context, Result, bail};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

/// The packaged FMUs of this test run.
#[derive(Debug, Clone)]
pub struct Fmus {
    pub plant: Option<PathBuf>,
    pub controller: PathBuf,
    pub estimator: PathBuf,
    /// The FMI 3.0 versions of the same models (`QuarterCar-fmi3.fmu`, ...).
    pub plant3: PathBuf,
    pub controller3: PathBuf,
    pub estimator3: PathBuf,
}

/// Builds (release) and packages every FMU once per test process, into a folder of this process,
/// so no test ever reads a `.fmu` left by an earlier build.
pub fn fmus() -> &'static Fmus {
    static FMUS: OnceLock<Fmus> = OnceLock::new();
    FMUS.get_or_init(|| match package() {
        Ok(fmus) => fmus,
        Err(error) => panic!("packaging the FMUs failed: {error:#}"),
    })
}

fn package() -> Result<Fmus> {
    let out_dir = xtask::workspace_root()
        .join("target")
        .join("test-fmus")
        .join(std::process::id().to_string());
    let options = xtask::Options {
        out_dir: Some(out_dir),
        ..xtask::Options::default()
    };
    let paths = xtask::build_fmus(&options)?;
    let find = |name: &str| {
        paths
            .iter()
            .find(|p| p.file_stem().is_some_and(|s| s == name))
            .cloned()
    };
    Ok(Fmus {
        plant: find("QuarterCar"),
        controller: find("SuspensionController")
            .context("SuspensionController.fmu was not packaged")?,
        estimator: find("RoadEstimator").context("RoadEstimator.fmu was not packaged")?,
        plant3: find("QuarterCar-fmi3").context("QuarterCar-fmi3.fmu was not packaged")?,
        controller3: find("SuspensionController-fmi3")
            .context("SuspensionController-fmi3.fmu was not packaged")?,
        estimator3: find("RoadEstimator-fmi3")
            .context("RoadEstimator-fmi3.fmu was not packaged")?,
    })
}

/// The Python of the test venv: `$QCAR_PYTHON`, or `.venv/bin/python` at the workspace root
/// (what `.ci/run` creates).
pub fn python() -> Result<PathBuf> {
    if let Some(python) = std::env::var_os("QCAR_PYTHON") {
        return Ok(PathBuf::from(python));
    }
    let venv = xtask::workspace_root()
        .join(".venv")
        .join("bin")
        .join("python");
    if !venv.exists() {
        bail!(
            "the Python venv for the cross-tool tests is missing ({}): run `bash .ci/run`, or \
             `python3 -m venv .venv && .venv/bin/pip install -r tests/python/requirements.txt`",
            venv.display()
        );
    }
    Ok(venv)
}

/// A console script of the venv (`fmpy`, `fmutool`, ...).
pub fn venv_tool(name: &str) -> Result<PathBuf> {
    let python = python()?;
    let tool = python
        .parent()
        .map(|bin| bin.join(name))
        .unwrap_or_default();
    if !tool.exists() {
        bail!(
            "{name} is not installed in the test venv ({})",
            tool.display()
        );
    }
    Ok(tool)
}

/// Output of a finished command, failing with its stderr if it did not succeed.
pub fn run(command: &mut Command) -> Result<String> {
    let output = command
        .output()
        .with_context(|| format!("starting {command:?}"))?;
    let stdout = String::from_utf8_lossy(&output.stdout).into_owned();
    if !output.status.success() {
        bail!(
            "{command:?} failed ({}):\n{stdout}\n{}",
            output.status,
            String::from_utf8_lossy(&output.stderr)
        );
    }
    Ok(stdout)
}

/// A script of `tests/python/`.
pub fn script(name: &str) -> PathBuf {
    xtask::workspace_root()
        .join("tests")
        .join("python")
        .join(name)
}

/// Runs a Python script of `tests/python/` and parses the JSON it prints.
pub fn python_json(script_name: &str, args: &[&str]) -> Result<serde_json::Value> {
    let stdout = run(Command::new(python()?).arg(script(script_name)).args(args))?;
    let last = stdout
        .lines()
        .rev()
        .find(|l| !l.trim().is_empty())
        .unwrap_or_default();
    serde_json::from_str(last).with_context(|| format!("{script_name} printed no JSON: {stdout}"))
}

/// The `qcar` binary of this checkout, built (release) once per test process.
pub fn qcar() -> &'static Path {
    static QCAR: OnceLock<PathBuf> = OnceLock::new();
    QCAR.get_or_init(|| match build_qcar(None) {
        Ok(path) => path,
        Err(error) => panic!("{error:#}"),
    })
}

/// `qcar.exe` for 64-bit Windows (x86_64-pc-windows-gnu, linked by mingw-w64), built (release)
/// once per test process.
pub fn qcar_windows() -> &'static Path {
    static QCAR: OnceLock<PathBuf> = OnceLock::new();
    QCAR.get_or_init(|| {
        let built = system_tool(xtask::toolchain::MINGW_GCC, "gcc-mingw-w64-x86-64")
            .and_then(|_| build_qcar(Some(WINDOWS_TARGET)));
        match built {
            Ok(path) => path,
            Err(error) => panic!("{error:#}"),
        }
    })
}

/// The Rust target of the win64 binaries.
pub const WINDOWS_TARGET: &str = "x86_64-pc-windows-gnu";

fn build_qcar(target: Option<&str>) -> Result<PathBuf> {
    let mut command = Command::new(xtask::toolchain::cargo());
    command.current_dir(xtask::workspace_root()).args([
        "build",
        "--quiet",
        "--release",
        "--package",
        "master",
        "--bin",
        "qcar",
    ]);
    if let Some(target) = target {
        command.args(["--target", target]);
    }
    let status = command.status().context("running cargo build for qcar")?;
    if !status.success() {
        bail!(
            "building qcar{} failed ({status})",
            target.map(|t| format!(" for {t}")).unwrap_or_default()
        );
    }
    let dir = match target {
        Some(target) => xtask::target_dir().join(target).join("release"),
        None => xtask::target_dir().join("release"),
    };
    Ok(dir.join(if target == Some(WINDOWS_TARGET) {
        "qcar.exe"
    } else {
        "qcar"
    }))
}

/// A program of the system (on PATH) that a cross-tool test drives, or what to install.
pub fn system_tool(name: &str, debian_package: &str) -> Result<PathBuf> {
    xtask::toolchain::find_on_path(name).with_context(|| {
        format!(
            "{name} is not installed: `apt-get install {debian_package}` (bash .ci/run installs              it)"
        )
    })
}

/// A CSV written by qcar or fmpy: the header names and the rows as numbers.
pub fn read_csv(path: &Path) -> Result<(Vec<String>, Vec<Vec<f64>>)> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let mut lines = text.lines();
    let header = lines
        .next()
        .context("empty CSV")?
        .split(',')
        .map(|name| name.trim_matches('"').to_owned())
        .collect();
    let rows = lines
        .map(|line| {
            line.split(',')
                .map(|v| v.parse::<f64>().with_context(|| format!("{v:?} in {line}")))
                .collect()
        })
        .collect::<Result<_>>()?;
    Ok((header, rows))
}
