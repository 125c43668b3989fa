//! The archives `cargo xtask fmu` writes: layout, documentation, extra platforms. What the
//! binaries themselves declare is read in binaries.rs.

use cross_tool_tests::fmus;
use std::io::Read;
use std::path::Path;

fn entries(fmu: &Path) -> Vec<String> {
    let file = std::fs::File::open(fmu).unwrap();
    let archive = zip::ZipArchive::new(file).unwrap();
    archive.file_names().map(str::to_owned).collect()
}

fn read_entry(fmu: &Path, name: &str) -> Vec<u8> {
    let mut archive = zip::ZipArchive::new(std::fs::File::open(fmu).unwrap()).unwrap();
    let mut bytes = Vec::new();
    archive
        .by_name(name)
        .unwrap()
        .read_to_end(&mut bytes)
        .unwrap();
    bytes
}

#[test]
fn each_archive_has_the_standard_layout_and_documents_every_variable() {
    let fmus = fmus();
    for (fmu, id) in [
        (fmus.plant.as_ref().unwrap(), "QuarterCar"),
        (&fmus.controller, "SuspensionController"),
        (&fmus.estimator, "RoadEstimator"),
    ] {
        let names = entries(fmu);
        for expected in [
            "modelDescription.xml",
            &format!("binaries/linux64/{id}.so"),
            &format!("binaries/win64/{id}.dll"),
            &format!("binaries/darwin64/{id}.dylib"),
            "documentation/index.html",
        ] {
            assert!(
                names.iter().any(|n| n == expected),
                "{id}: {expected} missing in {names:?}"
            );
        }
        let xml = String::from_utf8(read_entry(fmu, "modelDescription.xml")).unwrap();
        let md = fmi_export::modeldesc::read(&xml).unwrap();
        let html = String::from_utf8(read_entry(fmu, "documentation/index.html")).unwrap();
        for v in &md.model_variables {
            assert!(
                html.contains(&format!("<td>{}</td>", v.name)),
                "{id}: {} undocumented",
                v.name
            );
        }
    }
}

#[test]
fn extra_binaries_for_other_platforms_are_added_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let dll = dir.path().join("QuarterCar.dll");
    std::fs::write(&dll, b"MZ built elsewhere").unwrap();
    let dylib = dir.path().join("controller.dylib");
    std::fs::write(&dylib, b"built elsewhere").unwrap();
    let options = xtask::Options {
        out_dir: Some(dir.path().join("fmu")),
        extra_binaries: vec![
            format!("win64={}", dll.display()).parse().unwrap(),
            format!("SuspensionController:darwin64={}", dylib.display())
                .parse()
                .unwrap(),
        ],
        platforms: vec![xtask::Platform::Linux64],
        ..xtask::Options::default()
    };
    let written = xtask::build_fmus(&options).unwrap();
    let plant = written
        .iter()
        .find(|p| p.ends_with("QuarterCar.fmu"))
        .unwrap();
    let controller = written
        .iter()
        .find(|p| p.ends_with("SuspensionController.fmu"))
        .unwrap();
    assert_eq!(
        read_entry(plant, "binaries/win64/QuarterCar.dll"),
        b"MZ built elsewhere"
    );
    assert!(!entries(plant).iter().any(|n| n.contains("darwin64")));
    assert_eq!(
        read_entry(controller, "binaries/darwin64/SuspensionController.dylib"),
        b"built elsewhere"
    );
}

#[test]
fn an_extra_binary_replaces_the_built_one_of_its_platform() {
    let dir = tempfile::tempdir().unwrap();
    let so = dir.path().join("QuarterCar.so");
    std::fs::write(&so, b"built elsewhere").unwrap();
    let options = xtask::Options {
        out_dir: Some(dir.path().join("fmu")),
        platforms: vec![xtask::Platform::Linux64],
        extra_binaries: vec![format!("linux64={}", so.display()).parse().unwrap()],
        ..xtask::Options::default()
    };
    let written = xtask::build_fmus(&options).unwrap();
    let plant = written
        .iter()
        .find(|p| p.ends_with("QuarterCar.fmu"))
        .unwrap();
    let names = entries(plant);
    assert_eq!(
        names.iter().filter(|n| n.starts_with("binaries/")).count(),
        1,
        "{names:?}"
    );
    assert_eq!(
        read_entry(plant, "binaries/linux64/QuarterCar.so"),
        b"built elsewhere"
    );
}

#[test]
fn an_extra_binary_in_a_platform_tuple_folder_goes_into_the_fmi3_archive_only() {
    let dir = tempfile::tempdir().unwrap();
    let so = dir.path().join("q.so");
    std::fs::write(&so, b"built elsewhere for arm").unwrap();
    let options = xtask::Options {
        out_dir: Some(dir.path().join("fmu")),
        platforms: vec![xtask::Platform::Linux64],
        extra_binaries: vec![
            format!("QuarterCar:aarch64-linux={}", so.display())
                .parse()
                .unwrap(),
        ],
        ..xtask::Options::default()
    };
    let written = xtask::build_fmus(&options).unwrap();
    let names: Vec<String> = written
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    assert_eq!(
        names,
        [
            "QuarterCar.fmu",
            "SuspensionController.fmu",
            "RoadEstimator.fmu",
            "QuarterCar-fmi3.fmu",
            "SuspensionController-fmi3.fmu",
            "RoadEstimator-fmi3.fmu"
        ]
    );
    let fmi3 = &written[3];
    assert_eq!(
        read_entry(fmi3, "binaries/aarch64-linux/QuarterCar.so"),
        b"built elsewhere for arm"
    );
    let binaries: Vec<String> = entries(fmi3)
        .into_iter()
        .filter(|n| n.starts_with("binaries/"))
        .collect();
    assert_eq!(
        binaries,
        [
            "binaries/aarch64-linux/QuarterCar.so",
            "binaries/x86_64-linux/QuarterCar.so"
        ]
    );
    assert!(!entries(&written[0]).iter().any(|n| n.contains("aarch64")));
}

#[test]
fn fmi_3_alone_writes_the_three_fmi3_archives() {
    let dir = tempfile::tempdir().unwrap();
    let options = xtask::Options {
        out_dir: Some(dir.path().join("fmu")),
        platforms: vec![xtask::Platform::Linux64],
        fmi: vec![xtask::FmiVersion::Fmi3],
        ..xtask::Options::default()
    };
    let written = xtask::build_fmus(&options).unwrap();
    let names: Vec<String> = written
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    assert_eq!(
        names,
        [
            "QuarterCar-fmi3.fmu",
            "SuspensionController-fmi3.fmu",
            "RoadEstimator-fmi3.fmu"
        ]
    );
    let xml = String::from_utf8(read_entry(&written[1], "modelDescription.xml")).unwrap();
    assert!(xml.contains("fmiVersion=\"3.0\""), "{xml}");
    assert!(
        xml.contains("<CoSimulation modelIdentifier=\"SuspensionController\""),
        "{xml}"
    );
}
