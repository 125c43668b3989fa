//! fmpy's SSP simulation runs the `.ssp` that `qcar export-ssp` writes for the coupled plant +
//! skyhook controller, and reproduces `qcar run` of the same experiment.
//!
//! fmpy.ssp (0.3.32) is a Jacobi master: each component's inputs are the outputs read after the
//! previous step (see tests/python/ssp_fmpy.py for what it does and how the script feeds it), so
//! it is compared with `qcar run` set to `algorithm = "jacobi"`: same binaries, same inputs, same
//! call order per FMU, so the results agree bit for bit (the bar is 1e-9 relative). Against
//! qcar's Gauss-Seidel, which feeds the controller's force of the same instant, the agreement is
//! only the FMI cross-check band's, reported here.

mod ssp_support;

use cross_tool_tests::python_json;
use ssp_support::{
    Agreement, Columns, STEP, STOP, agreement, qcar, scratch, write_experiment,
    write_experiment_with,
};

const WATCH: [&str; 6] = [
    "plant.zs",
    "plant.zu",
    "plant.zs_ddot",
    "plant.tire_force",
    "plant.airborne_time",
    "controller.F",
];

/// fmpy's rows are recorded after each step, so its row k is qcar's row k + 1.
fn fmpy_run(ssp: &std::path::Path) -> Columns {
    let ssp = ssp.to_string_lossy().into_owned();
    let (step, stop) = (STEP.to_string(), STOP.to_string());
    let mut args = vec![ssp.as_str(), step.as_str(), stop.as_str(), "--watch"];
    args.extend_from_slice(&WATCH);
    Columns::from_json(&python_json("ssp_fmpy.py", &args).unwrap())
}

fn report(label: &str, name: &str, a: &Agreement) {
    eprintln!(
        "{label} {name}: max abs {:.3e}, max rel {:.3e}, {} samples differ, band: {} of {} \
         outside ({:.2} %, width {:.4e})",
        a.max_abs,
        a.max_rel,
        a.differing,
        a.band.outside,
        a.band.judged,
        100.0 * a.band.fraction_outside(),
        a.band.width
    );
}

#[test]
fn fmpy_runs_the_exported_ssp_like_qcar_jacobi_bit_for_bit() {
    let dir = scratch("ssp_fmpy");
    let jacobi = write_experiment(dir.path(), "jacobi");
    let gauss_seidel = write_experiment(dir.path(), "gauss-seidel");
    let ssp = dir.path().join("skyhook.ssp");
    let path = |p: &std::path::Path| p.to_string_lossy().into_owned();
    qcar(&["export-ssp", &path(&jacobi), &path(&ssp)]);
    let (qj, qgs) = (dir.path().join("jacobi.csv"), dir.path().join("gs.csv"));
    qcar(&["run", &path(&jacobi), "--output-file", &path(&qj)]);
    qcar(&["run", &path(&gauss_seidel), "--output-file", &path(&qgs)]);
    let ours = Columns::read_csv(&qj);
    let ours_gs = Columns::read_csv(&qgs);
    let theirs = fmpy_run(&ssp);

    let steps = (STOP / STEP).round() as usize;
    let fmpy_time = theirs.get("time");
    assert_eq!(fmpy_time.len(), steps, "one fmpy row per step");
    assert_eq!(ours.get("time").len(), steps + 1, "qcar records t = 0 too");
    // fmpy accumulates its time; it stays within rounding of n*h.
    for (n, t) in fmpy_time.iter().enumerate() {
        assert!(
            (t - n as f64 * STEP).abs() < 1e-9,
            "fmpy time {t} at step {n}"
        );
    }
    let time = &ours.get("time")[1..];
    for name in WATCH {
        let same = agreement(time, &ours.get(name)[1..], theirs.get(name));
        report("fmpy.ssp vs qcar jacobi", name, &same);
        assert!(
            same.max_rel <= 1e-9,
            "{name}: fmpy.ssp and qcar (Jacobi) differ by {:e} relative",
            same.max_rel
        );
        assert!(same.band.passed());
        let other = agreement(time, &ours_gs.get(name)[1..], theirs.get(name));
        report("fmpy.ssp vs qcar gauss-seidel", name, &other);
        assert!(
            other.band.passed(),
            "{name}: Gauss-Seidel and Jacobi at 1 ms should agree within the cross-check band"
        );
    }
    let airborne = ours.get("plant.airborne_time");
    assert!(
        airborne.last().copied().unwrap_or_default() > 0.0,
        "the wheel leaves the road at the down-step: the comparison covers the nonlinear modes"
    );
}

/// The linear plant takes `false` start values: fmpy would set any Boolean text as true (its
/// `value != 0.0` on a string), which the script corrects; the linear tire then pulls the wheel
/// down at the down-step (a negative tire force) instead of letting it fly.
#[test]
fn fmpy_runs_the_linear_plant_with_false_booleans_like_qcar_jacobi() {
    let dir = scratch("ssp_fmpy_linear");
    let jacobi = write_experiment_with(dir.path(), "jacobi", false);
    let ssp = dir.path().join("linear.ssp");
    let path = |p: &std::path::Path| p.to_string_lossy().into_owned();
    qcar(&["export-ssp", &path(&jacobi), &path(&ssp)]);
    let results = dir.path().join("jacobi.csv");
    qcar(&["run", &path(&jacobi), "--output-file", &path(&results)]);
    let ours = Columns::read_csv(&results);
    let theirs = fmpy_run(&ssp);
    let time = &ours.get("time")[1..];
    for name in WATCH {
        let same = agreement(time, &ours.get(name)[1..], theirs.get(name));
        report("fmpy.ssp vs qcar jacobi, linear plant", name, &same);
        assert!(same.max_rel <= 1e-9, "{name} differs on the linear plant");
    }
    let tire = ours.get("plant.tire_force");
    assert!(
        tire.iter().any(|&f| f < 0.0),
        "the linear tire pulls at the down-step, so tire_liftoff really was false"
    );
    assert_eq!(ours.get("plant.airborne_time").last().copied(), Some(0.0));
}

#[test]
fn the_archive_holds_the_road_qcar_feeds_at_every_communication_point() {
    let dir = scratch("ssp_inputs");
    let jacobi = write_experiment(dir.path(), "jacobi");
    let ssp = dir.path().join("skyhook.ssp");
    let path = |p: &std::path::Path| p.to_string_lossy().into_owned();
    qcar(&["export-ssp", &path(&jacobi), &path(&ssp)]);
    let run = dir.path().join("run.csv");
    qcar(&["run", &path(&jacobi), "--output-file", &path(&run)]);
    let recorded = Columns::read_csv(&run);
    let inputs = ssp_support::archive_inputs(&ssp);
    let inputs_path = dir.path().join("inputs.csv");
    std::fs::write(&inputs_path, inputs).unwrap();
    let sampled = Columns::read_csv(&inputs_path);
    assert_eq!(sampled.get("time"), recorded.get("time"));
    assert_eq!(sampled.get("road.zr"), recorded.get("road.zr"));
    // The step road itself: 0 before 1 s, 0.1 m up to 25 s, 0 after.
    for (t, z) in sampled.get("time").iter().zip(sampled.get("road.zr")) {
        let expected = if (1.0..25.0).contains(t) { 0.1 } else { 0.0 };
        assert!((z - expected).abs() < 1e-12, "road {z} at {t}");
    }
}

#[test]
fn a_multi_rate_experiment_is_refused_with_the_reason() {
    let dir = scratch("ssp_multirate");
    let jacobi = write_experiment(dir.path(), "jacobi");
    let text = std::fs::read_to_string(&jacobi)
        .unwrap()
        .replace("[fmus.controller]\n", "[fmus.controller]\nstep = 2e-3\n");
    std::fs::write(&jacobi, text).unwrap();
    let experiment = engine::experiment::Experiment::read(&jacobi).unwrap();
    let error = engine::ssp::export(&experiment, &dir.path().join("x.ssp")).unwrap_err();
    let message = error.to_string();
    assert!(
        message.contains("controller") && message.contains("per-component step"),
        "{message}"
    );
    assert!(!dir.path().join("x.ssp").exists(), "nothing is written");
}
