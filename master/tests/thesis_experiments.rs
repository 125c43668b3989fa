//! The thesis experiment files say what the report says they do: default vehicle, 1 ms,
//! 50 s, the road steps of their height, the plant variant and controller of their name.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test helpers outside #[test]

use std::path::Path;

use engine::experiment::Experiment;
use master::cli::thesis::{RUNS, RunDef, experiment};
use toml::Value;

/// The workspace's `experiments/`, spelled as `qcar thesis` spells it (without `master/..`).
fn folder() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .join("experiments")
}

fn table<'a>(value: &'a Value, path: &[&str]) -> Option<&'a Value> {
    path.iter().try_fold(value, |v, key| v.get(key))
}

/// The skyhook gain a run's id names, N s/m.
fn kb_of(def: &RunDef) -> Option<f64> {
    if def.id == "thesis_4_4_skyhook_nonlinear" {
        return Some(-15000.0);
    }
    let digits = def.id.split("_kb").nth(1)?;
    Some(-digits.parse::<f64>().unwrap())
}

#[test]
fn every_thesis_file_on_disk_is_a_run_and_reads_as_qcar_run_reads_it() {
    let mut on_disk: Vec<String> = std::fs::read_dir(folder())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with("thesis_") && n.ends_with(".toml"))
        .collect();
    on_disk.sort();
    let mut known: Vec<String> = RUNS.iter().map(|r| r.file.to_owned()).collect();
    known.sort();
    assert_eq!(on_disk, known);
    for def in RUNS {
        let read = Experiment::read(&folder().join(def.file)).unwrap();
        let embedded = experiment(def).unwrap();
        assert_eq!(format!("{read:?}"), format!("{embedded:?}"), "{}", def.id);
        assert_eq!(
            (read.start_time, read.stop_time, read.step),
            (0.0, 50.0, 1e-3)
        );
    }
}

#[test]
fn each_run_has_its_road_plant_and_controller() {
    for def in RUNS {
        let text: Value = toml::from_str(def.text).unwrap();
        let id = def.id;
        let steps = table(&text, &["roads", "road", "steps"])
            .unwrap()
            .as_array()
            .unwrap();
        let step = |i: usize, key: &str| steps[i].get(key).unwrap().as_float().unwrap();
        assert_eq!(steps.len(), 2, "{id}");
        assert_eq!(
            (step(0, "time"), step(0, "height")),
            (1.0, def.height),
            "{id}"
        );
        assert_eq!(
            (step(1, "time"), step(1, "height")),
            (25.0, -def.height),
            "{id}"
        );

        // Default vehicle: only the plant variant is set.
        let start = table(&text, &["fmus", "plant", "start"])
            .unwrap()
            .as_table()
            .unwrap();
        let mut keys: Vec<&str> = start.keys().map(String::as_str).collect();
        keys.sort();
        assert_eq!(keys, ["spring_lift", "tire_liftoff"], "{id}");
        let nonlinear = !id.contains("_linear");
        for key in keys {
            assert_eq!(start[key].as_bool(), Some(nonlinear), "{id}: {key}");
        }

        let law = table(&text, &["fmus", "controller", "start", "law"]).map(|v| v.as_integer());
        let kb = table(&text, &["fmus", "controller", "start", "kb"]).and_then(Value::as_float);
        let drives_f = def.text.contains("\"controller.F -> plant.F\"");
        if id.contains("passive") {
            assert!(law.is_none() && !drives_f, "{id}");
        } else if id.contains("full_active") {
            assert_eq!(law, Some(Some(2)), "{id}");
            assert!(drives_f && kb.is_none(), "{id}");
            // Default gains: none of k1..k4 is set.
            let controller = table(&text, &["fmus", "controller", "start"]).unwrap();
            assert!(
                ["k1", "k2", "k3", "k4"]
                    .iter()
                    .all(|k| controller.get(k).is_none())
            );
        } else {
            assert_eq!(law, Some(Some(3)), "{id}");
            assert!(drives_f, "{id}");
            assert_eq!(kb, kb_of(def), "{id}");
        }
    }
}
