//! `qcar run experiments/fmi2_fmi3_coupling.toml`: FMI 2.0 and FMI 3.0 Reference FMUs coupled
//! across versions. Against independent expectations: Dahlquist's explicit Euler solution
//! (x_n = x_(n-1) - 0.1 x_(n-1) from x_0 = 1, both versions), Stair's count (1 + whole seconds),
//! and Feedthrough's copy at the same instant: a Real into a Float64 input comes back bit for
//! bit, into a Float32 input rounded to the nearest f32, an Integer into an Int8 input and an
//! Int32 into an Integer input unchanged.

use std::collections::HashMap;
use std::process::Command;

use cross_tool_tests::qcar;

#[test]
fn fmi2_and_fmi3_fmus_exchange_values_of_every_shared_type() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("coupled.csv");
    let experiment = xtask::workspace_root().join("experiments/fmi2_fmi3_coupling.toml");
    let output = Command::new(qcar())
        .arg("run")
        .arg(&experiment)
        .arg("--output-file")
        .arg(&out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(0), "{stderr}");
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    let names: Vec<&str> = lines
        .next()
        .unwrap()
        .split(',')
        .map(|n| n.trim_matches('"'))
        .collect();
    let rows: Vec<HashMap<&str, &str>> = lines
        .map(|line| names.iter().copied().zip(line.split(',')).collect())
        .collect();
    assert_eq!(rows.len(), 51, "t = 0 s to 5 s in steps of 0.1 s");
    let real = |row: &HashMap<&str, &str>, name: &str| -> f64 { row[name].parse().unwrap() };
    let int = |row: &HashMap<&str, &str>, name: &str| -> i64 { row[name].parse().unwrap() };
    let mut x = 1.0f64;
    for (n, row) in rows.iter().enumerate() {
        if n > 0 {
            x += 0.1 * -x;
        }
        for source in ["dahlquist2.x", "dahlquist3.x"] {
            let got = real(row, source);
            assert!(
                (got - x).abs() <= 1e-12 * x,
                "{source} at n = {n}: {got} against {x}"
            );
        }
        let fmi2_x = real(row, "dahlquist2.x");
        assert_eq!(
            real(row, "feed3.Float64_continuous_output"),
            fmi2_x,
            "n = {n}"
        );
        #[allow(clippy::cast_possible_truncation)]
        let rounded = f64::from(fmi2_x as f32);
        assert_eq!(
            real(row, "feed3.Float32_continuous_output"),
            rounded,
            "n = {n}"
        );
        assert_eq!(
            real(row, "feed2.Float64_continuous_output"),
            real(row, "dahlquist3.x"),
            "n = {n}"
        );
        let count = 1 + n as i64 / 10;
        assert_eq!(int(row, "stair2.counter"), count, "n = {n}");
        assert_eq!(int(row, "stair3.counter"), count, "n = {n}");
        assert_eq!(int(row, "feed3.Int8_output"), count, "n = {n}");
        assert_eq!(int(row, "feed2.Int32_output"), count, "n = {n}");
    }
}
