//! The cluster recipes of `qcar sweep`: the Slurm script parses (`bash -n`), runs its array
//! tasks and its merge job as Slurm would start them (the variables set by hand, the real
//! `qcar` and FMUs), and submits the array and the dependent merge (with a stand-in `sbatch`
//! that records what it is asked); the Kubernetes manifests are valid against a subset of the
//! batch/v1 Job schema and run the completion index as the shard.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test helpers outside #[test]

mod thesis_support;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

fn sbatch_script() -> PathBuf {
    workspace().join("deploy/slurm/sweep.sbatch")
}

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("sweep-deploy-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn ok(output: Output) -> String {
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    let stdout = String::from_utf8_lossy(&output.stdout).into_owned();
    assert!(output.status.success(), "failed: {stdout}\n{stderr}");
    stdout + &stderr
}

/// A 1 s skyhook run of the real FMUs over an ISO 8608 road.
fn experiment(dir: &Path) -> PathBuf {
    let fmus = thesis_support::fmus();
    let text = format!(
        r#"stop_time = 1.0
step = 1e-3
connections = ["road.zr -> plant.zr", "plant.zs_dot -> controller.zs_dot", "controller.F -> plant.F"]
[fmus.plant]
path = '{}'
[fmus.controller]
path = '{}'
[fmus.controller.start]
law = 3
[roads.road]
kind = "iso8608"
class = "C"
speed = 20.0
seed = 7
"#,
        fmus.plant.display(),
        fmus.controller.display()
    );
    let file = dir.join("study.toml");
    std::fs::write(&file, text).unwrap();
    file
}

#[test]
fn the_slurm_script_parses() {
    let output = Command::new("bash")
        .arg("-n")
        .arg(sbatch_script())
        .output()
        .unwrap();
    ok(output);
}

/// The script as Slurm starts it: `bash sweep.sbatch` with the study's settings and `extra`.
fn slurm(dir: &Path, experiment: &Path, extra: &[(&str, &str)]) -> Command {
    let mut command = Command::new("bash");
    command
        .arg(sbatch_script())
        .env("QCAR", env!("CARGO_BIN_EXE_qcar"))
        .env("EXPERIMENT", experiment)
        .env("VARY", "controller.kb=-15000:-1000:5 road.class=B,C")
        .env("OUTPUT", dir.join("study"))
        .env("SHARDS", "3")
        .env_remove("SLURM_ARRAY_TASK_ID")
        .env_remove("SLURM_ARRAY_TASK_COUNT")
        .env_remove("QCAR_SWEEP_MERGE");
    for (k, v) in extra {
        command.env(k, v);
    }
    command
}

#[test]
fn the_array_tasks_and_the_merge_job_give_the_unsharded_table() {
    let dir = scratch("tasks");
    let file = experiment(&dir);
    for task in ["0", "1", "2"] {
        let vars = [
            ("SLURM_ARRAY_TASK_ID", task),
            ("SLURM_ARRAY_TASK_COUNT", "3"),
            ("SLURM_CPUS_PER_TASK", "1"),
        ];
        let said = ok(slurm(&dir, &file, &vars).output().unwrap());
        assert!(said.contains(&format!("shard {task}/3")), "{said}");
    }
    ok(slurm(&dir, &file, &[("QCAR_SWEEP_MERGE", "1")])
        .output()
        .unwrap());
    let whole = dir.join("whole");
    ok(Command::new(env!("CARGO_BIN_EXE_qcar"))
        .args(["sweep", file.to_str().unwrap()])
        .args([
            "--vary",
            "controller.kb=-15000:-1000:5",
            "--vary",
            "road.class=B,C",
        ])
        .arg("--output")
        .arg(&whole)
        .output()
        .unwrap());
    let merged = std::fs::read_to_string(dir.join("study/merged/runs.csv")).unwrap();
    assert_eq!(
        merged,
        std::fs::read_to_string(whole.join("runs.csv")).unwrap()
    );
    assert_eq!(merged.lines().count(), 1 + 10);
}

#[test]
fn on_a_login_node_the_script_submits_the_array_then_the_merge_after_it() {
    let dir = scratch("submit");
    // A stand-in for sbatch: records its arguments and the merge flag, answers a job id.
    let bin = dir.join("bin");
    std::fs::create_dir_all(&bin).unwrap();
    let log = dir.join("sbatch.log");
    let stub = format!(
        "#!/usr/bin/env bash\necho \"$* merge=${{QCAR_SWEEP_MERGE:-}}\" >> '{}'\necho 4242\n",
        log.display()
    );
    let sbatch = bin.join("sbatch");
    std::fs::write(&sbatch, stub).unwrap();
    Command::new("chmod")
        .arg("+x")
        .arg(&sbatch)
        .status()
        .unwrap();
    let path = format!(
        "{}:{}",
        bin.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let said = ok(
        slurm(&dir, Path::new("study.toml"), &[("PATH", path.as_str())])
            .output()
            .unwrap(),
    );
    assert!(said.contains("array job 4242 (3 shards)"), "{said}");
    let calls = std::fs::read_to_string(&log).unwrap();
    let calls: Vec<&str> = calls.lines().collect();
    assert_eq!(calls.len(), 2, "{calls:?}");
    assert!(
        calls[0].contains("--array=0-2") && calls[0].ends_with("merge="),
        "{}",
        calls[0]
    );
    assert!(
        calls[1].contains("--dependency=afterany:4242"),
        "{}",
        calls[1]
    );
    assert!(
        calls[1].contains("--export=ALL,QCAR_SWEEP_MERGE=1"),
        "{}",
        calls[1]
    );
}

fn manifest(name: &str) -> serde_json::Value {
    let text = std::fs::read_to_string(workspace().join("deploy/kubernetes").join(name)).unwrap();
    serde_yaml::from_str(&text).unwrap()
}

fn job_schema() -> jsonschema::Validator {
    let text = include_str!("sweep_deploy/job-schema.json");
    let schema: serde_json::Value = serde_json::from_str(text).unwrap();
    jsonschema::validator_for(&schema).unwrap()
}

fn schema_errors(job: &serde_json::Value) -> Vec<String> {
    job_schema()
        .iter_errors(job)
        .map(|e| format!("{} at {}", e, e.instance_path()))
        .collect()
}

#[test]
fn the_kubernetes_jobs_are_valid_batch_v1_jobs() {
    for name in ["sweep-job.yaml", "sweep-merge-job.yaml"] {
        let errors = schema_errors(&manifest(name));
        assert!(errors.is_empty(), "{name}: {errors:?}");
    }
    // The subset is closed and typed: a misspelt key and a wrong type are caught.
    let mut bad = manifest("sweep-job.yaml");
    bad["spec"]["completionsMode"] = "Indexed".into();
    bad["spec"]["parallelism"] = "8".into();
    bad["spec"]["template"]["spec"]["restartPolicy"] = "Always".into();
    assert_eq!(schema_errors(&bad).len(), 3, "{:?}", schema_errors(&bad));
}

#[test]
fn the_indexed_job_runs_its_completion_index_as_the_shard() {
    let job = manifest("sweep-job.yaml");
    let spec = &job["spec"];
    assert_eq!(spec["completionMode"], "Indexed");
    assert_eq!(spec["completions"], spec["parallelism"]);
    let container = &spec["template"]["spec"]["containers"][0];
    let env = container["env"].as_array().unwrap();
    let var = |name: &str| env.iter().find(|e| e["name"] == name).unwrap();
    // The index Kubernetes gives every pod of an Indexed Job, as an annotation.
    assert_eq!(
        var("SHARD")["valueFrom"]["fieldRef"]["fieldPath"],
        "metadata.annotations['batch.kubernetes.io/job-completion-index']"
    );
    assert_eq!(
        var("SHARDS")["value"].as_str().unwrap(),
        spec["completions"].to_string()
    );
    let args: Vec<&str> = container["args"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| a.as_str().unwrap())
        .collect();
    let after = |flag: &str| args[args.iter().position(|a| *a == flag).unwrap() + 1];
    assert_eq!(args[0], "sweep");
    assert_eq!(after("--shard"), "$(SHARD)/$(SHARDS)");
    assert!(after("--output").ends_with("shard-$(SHARD)"));
    // Every experiment the manifests name ships in the image (deploy/Containerfile copies
    // experiments/).
    assert!(workspace().join(args[1]).is_file(), "{}", args[1]);
}
