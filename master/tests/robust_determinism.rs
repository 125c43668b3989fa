//! Determinism: the same experiment run twice writes byte-identical CSV, and a coupled run
//! resumed from serialized FMU states (in new instances of freshly unpacked FMUs) continues
//! with exactly the bytes of the uninterrupted run.

// Helpers of a test file fail loudly, like the tests themselves.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

use engine::importer::{Fmu, FmuInstance, InstanceOptions};
use engine::participant::{Participant, Snapshot};

/// QuarterCar.fmu and SuspensionController.fmu, packaged (debug builds) once per process.
fn fmus() -> &'static (PathBuf, PathBuf) {
    static FMUS: OnceLock<(PathBuf, PathBuf)> = OnceLock::new();
    FMUS.get_or_init(|| {
        let out_dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
            .join(format!("robust-fmus-{}", std::process::id()));
        let options = xtask::Options {
            release: false,
            out_dir: Some(out_dir),
            // The FMI 2.0 archives are all these tests run; the FMI 3.0 ones would only cost
            // build time.
            fmi: vec![xtask::FmiVersion::Fmi2],
            ..xtask::Options::default()
        };
        let paths = xtask::build_fmus(&options).expect("packaging the FMUs");
        let find = |stem: &str| {
            paths
                .iter()
                .find(|p| p.file_stem().is_some_and(|s| s == stem))
                .cloned()
                .unwrap()
        };
        (find("QuarterCar"), find("SuspensionController"))
    })
}

fn experiment(dir: &Path) -> PathBuf {
    let (plant, controller) = fmus();
    let text = format!(
        r#"stop_time = 3.0
step = 1e-3
connections = [
    "road.zr -> plant.zr",
    "plant.susp_deflection -> controller.susp_deflection",
    "plant.zs_dot -> controller.zs_dot",
    "plant.tire_deflection -> controller.tire_deflection",
    "plant.zu_dot -> controller.zu_dot",
    "plant.zs -> controller.zs",
    "controller.F -> plant.F",
]
[fmus.plant]
path = "{}"
[fmus.plant.start]
tire_liftoff = true
spring_lift = true
[fmus.controller]
path = "{}"
[fmus.controller.start]
law = 3
kb = -15000.0
[roads.road]
kind = "steps"
steps = [{{ time = 0.5, height = 0.1 }}, {{ time = 1.5, height = -0.15 }}]
[output]
interval = 1e-3
"#,
        plant.display(),
        controller.display()
    );
    let path = dir.join("skyhook.toml");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn the_same_experiment_twice_gives_byte_identical_csv() {
    let dir = tempfile::tempdir_in(env!("CARGO_TARGET_TMPDIR")).unwrap();
    let toml = experiment(dir.path());
    let run = |name: &str| {
        let csv = dir.path().join(name);
        let out = Command::new(env!("CARGO_BIN_EXE_qcar"))
            .arg("run")
            .arg(&toml)
            .arg("--output-file")
            .arg(&csv)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        std::fs::read(csv).unwrap()
    };
    let (first, second) = (run("a.csv"), run("b.csv"));
    let rows = first.iter().filter(|b| **b == b'\n').count();
    assert_eq!(rows, 1 + 3001, "header and one row per ms");
    assert!(first == second, "the two runs differ");
}

/// The plant and the controller, coupled as in the experiment above (Gauss-Seidel: the road
/// and the controller's last force drive the plant, the plant's new outputs the controller).
struct Coupled {
    plant: FmuInstance,
    controller: FmuInstance,
    /// Plant output reference -> controller input reference.
    sensors: Vec<(u32, u32)>,
    plant_zr: u32,
    plant_f: u32,
    controller_f: u32,
    recorded: Vec<u32>,
}

fn reference(p: &dyn Participant, name: &str) -> u32 {
    p.ports()
        .iter()
        .find(|port| port.name == name)
        .unwrap()
        .reference
}

impl Coupled {
    /// New instances of freshly unpacked FMUs; initialized unless `restore` gives their states.
    fn new(restore: Option<&(Snapshot, Snapshot)>) -> Self {
        let (plant_fmu, controller_fmu) = fmus();
        let options = InstanceOptions::default();
        let mut plant = Fmu::open(plant_fmu)
            .unwrap()
            .instantiate("plant", &options)
            .unwrap();
        let mut controller = Fmu::open(controller_fmu)
            .unwrap()
            .instantiate("controller", &options)
            .unwrap();
        let booleans = |p: &FmuInstance, names: &[&str]| -> Vec<u32> {
            names.iter().map(|n| reference(p, n)).collect()
        };
        let switches = booleans(&plant, &["tire_liftoff", "spring_lift"]);
        plant.set_boolean(&switches, &[true, true]).unwrap();
        controller
            .set_integer(&[reference(&controller, "law")], &[3])
            .unwrap();
        controller
            .set_real(&[reference(&controller, "kb")], &[-15000.0])
            .unwrap();
        plant.initialize(0.0, Some(3.0)).unwrap();
        controller.initialize(0.0, Some(3.0)).unwrap();
        if let Some((p, c)) = restore {
            plant.restore_state(p).unwrap();
            controller.restore_state(c).unwrap();
        }
        let names = [
            "susp_deflection",
            "zs_dot",
            "tire_deflection",
            "zu_dot",
            "zs",
        ];
        let sensors = names
            .iter()
            .map(|n| (reference(&plant, n), reference(&controller, n)))
            .collect();
        let recorded = ["zs", "zu", "zs_ddot", "tire_force", "susp_deflection"]
            .iter()
            .map(|n| reference(&plant, n))
            .collect();
        Coupled {
            plant_zr: reference(&plant, "zr"),
            plant_f: reference(&plant, "F"),
            controller_f: reference(&controller, "F"),
            plant,
            controller,
            sensors,
            recorded,
        }
    }

    /// Steps `from..to` (1 ms each), one text row per step with every value round-trip exact.
    fn run(&mut self, from: usize, to: usize, rows: &mut String) {
        let h = 1e-3;
        for n in from..to {
            let t = n as f64 * h;
            let zr = if t >= 0.5 { 0.1 } else { 0.0 } + if t >= 1.5 { -0.15 } else { 0.0 };
            let mut force = [0.0];
            self.controller
                .get_real(&[self.controller_f], &mut force)
                .unwrap();
            self.plant
                .set_real(&[self.plant_zr, self.plant_f], &[zr, force[0]])
                .unwrap();
            self.plant.do_step(t, h).unwrap();
            for (from, to) in &self.sensors {
                let mut value = [0.0];
                self.plant.get_real(&[*from], &mut value).unwrap();
                self.controller.set_real(&[*to], &value).unwrap();
            }
            self.controller.do_step(t, h).unwrap();
            let mut values = vec![0.0; self.recorded.len()];
            self.plant.get_real(&self.recorded, &mut values).unwrap();
            let line: Vec<String> = values.iter().map(|v| format!("{v:?}")).collect();
            rows.push_str(&format!("{:?},{}\n", (n + 1) as f64 * h, line.join(",")));
        }
    }
}

#[test]
fn a_run_resumed_from_serialized_states_continues_byte_for_byte() {
    let (steps, half) = (2000, 1000);
    let mut whole = String::new();
    Coupled::new(None).run(0, steps, &mut whole);

    let mut resumed = String::new();
    let states = {
        let mut first = Coupled::new(None);
        first.run(0, half, &mut resumed);
        (
            first.plant.save_state().unwrap(),
            first.controller.save_state().unwrap(),
        )
    };
    // The first instances and their unpacked folders are gone; only the bytes remain.
    Coupled::new(Some(&states)).run(half, steps, &mut resumed);
    assert_eq!(whole.lines().count(), steps);
    assert!(whole.lines().nth(700).unwrap() != whole.lines().nth(300).unwrap());
    assert!(whole == resumed, "the resumed run differs");
}
