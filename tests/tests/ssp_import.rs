//! `qcar run X.ssp` on the archive `qcar export-ssp` writes gives the TOML run bit for bit:
//! the same FMUs, start values, connections, step and algorithm read back from the SSD and its
//! SSV files, and the road as the system input sampled into `resources/inputs.csv` (a table
//! participant named `road`, so the results name it `road.zr` as the TOML run does).

mod ssp_support;

use ssp_support::{Columns, qcar, scratch, write_experiment_with};

fn same_run_through_ssp(algorithm: &str, nonlinear: bool) {
    let dir = scratch(&format!("ssp_import_{algorithm}_{nonlinear}"));
    let toml = write_experiment_with(dir.path(), algorithm, nonlinear);
    let ssp = dir.path().join("system.ssp");
    let path = |p: &std::path::Path| p.to_string_lossy().into_owned();
    qcar(&["export-ssp", &path(&toml), &path(&ssp)]);
    let (from_toml, from_ssp) = (dir.path().join("toml.csv"), dir.path().join("ssp.csv"));
    qcar(&["run", &path(&toml), "--output-file", &path(&from_toml)]);
    qcar(&["run", &path(&ssp), "--output-file", &path(&from_ssp)]);
    let (ours, theirs) = (Columns::read_csv(&from_toml), Columns::read_csv(&from_ssp));
    assert!(ours.columns.len() > 3, "{:?}", ours.columns.keys());
    assert!(
        theirs.columns.contains_key("road.zr"),
        "the sampled road is `road.zr`"
    );
    for (name, column) in &ours.columns {
        // The archive carries the road only as the input it is to the FMUs (`road.zr`); the
        // road's other outputs feed nothing and are not exported.
        if name.starts_with("road.") && !theirs.columns.contains_key(name) {
            continue;
        }
        let read_back = theirs.get(name);
        assert_eq!(read_back.len(), column.len(), "{name}");
        let differing = column
            .iter()
            .zip(read_back)
            .filter(|(a, b)| a.to_bits() != b.to_bits())
            .count();
        assert_eq!(differing, 0, "{name} ({algorithm}, nonlinear {nonlinear})");
    }
}

#[test]
fn an_exported_ssp_runs_as_its_toml_experiment_bit_for_bit_gauss_seidel() {
    same_run_through_ssp("gauss-seidel", true);
}

#[test]
fn an_exported_ssp_runs_as_its_toml_experiment_bit_for_bit_jacobi_linear() {
    same_run_through_ssp("jacobi", false);
}
