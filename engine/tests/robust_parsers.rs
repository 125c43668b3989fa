//! Property tests of the parsers that read files from outside (the same checks the fuzz targets
//! in `fuzz/` run for hours): thousands of mutated and generated inputs per parser, none may
//! panic, each refusal names its file, and what is accepted makes sense.

// Helpers of a test file fail loudly, like the tests themselves.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod importer_support;
mod robust_parsers_support;

use std::io::Write;
use std::path::Path;

use engine::experiment::{ErrorKind, Experiment};
use importer_support::{DECAY_XML, FmuFiles};
use robust_parsers_support as check;
use robust_parsers_support::{Rng, mutate};
use zip::write::SimpleFileOptions;

const XML_TOKENS: &[&str] = &[
    "<ScalarVariable name=\"k\" valueReference=\"2\" causality=\"input\"><Real/></ScalarVariable>",
    "<Unknown index=\"0\"/>",
    "<Unknown index=\"99\" dependencies=\"1 x\"/>",
    " start=\"1e999\"",
    " derivative=\"-1\"",
    " valueReference=\"4294967296\"",
    "<![CDATA[",
    "]]>",
    "&amp;",
    "&#0;",
    "&bogus;",
    "<!--",
    "-->",
    "<?xml version=\"1.0\"?>",
    "</fmiModelDescription>",
    "\u{FEFF}",
    " initial=\"exact\"",
    " variability=\"constant\"",
    "<Integer min=\"3\" max=\"1\"/>",
    "<Enumeration declaredType=\"missing\"/>",
    " fmiVersion=\"3.0\"",
    "<Boolean start=\"maybe\"/>",
];

#[test]
fn mutated_model_descriptions_are_read_validated_and_written_back_or_refused() {
    let mut rng = Rng(1);
    let seed = DECAY_XML.as_bytes();
    check::model_description(seed);
    for _ in 0..4000 {
        check::model_description(&mutate(seed, XML_TOKENS, &mut rng));
    }
}

/// A zip with the decay FMU's files and `extra` entries (name, contents, as a symbolic link).
fn zip_bytes(extra: &[(String, Vec<u8>, bool)]) -> Vec<u8> {
    let mut zip = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let options = SimpleFileOptions::default();
    zip.start_file("modelDescription.xml", options).unwrap();
    zip.write_all(DECAY_XML.as_bytes()).unwrap();
    for (name, bytes, link) in extra {
        // The zip writer refuses a name given twice; such an entry is left out.
        if *link {
            let _ = zip.add_symlink(name.as_str(), "../../etc", options);
        } else if zip.start_file(name.as_str(), options).is_ok() {
            zip.write_all(bytes).unwrap();
        }
    }
    zip.finish().unwrap().into_inner()
}

#[test]
fn archives_with_hostile_names_or_damaged_bytes_never_write_outside_their_folder() {
    let mut rng = Rng(2);
    let parts = [
        "..",
        ".",
        "/",
        "\\",
        "a",
        "C:",
        "\0",
        "binaries",
        "resources",
        "",
        "x.so",
    ];
    for _ in 0..300 {
        let entries: Vec<(String, Vec<u8>, bool)> = (0..1 + rng.below(3))
            .map(|_| {
                let name: String = (0..1 + rng.below(5))
                    .map(|_| *rng.pick(&parts))
                    .collect::<Vec<_>>()
                    .join(if rng.below(2) == 0 { "/" } else { "" });
                (name, vec![b'x'; rng.below(100)], rng.below(8) == 0)
            })
            .collect();
        check::archive(&zip_bytes(&entries));
    }
    let dir = tempfile::tempdir().unwrap();
    let good = std::fs::read(FmuFiles::decay().write(&dir.path().join("good.fmu"))).unwrap();
    check::archive(&good);
    let small = zip_bytes(&[("resources/a.txt".into(), b"hello".to_vec(), false)]);
    for _ in 0..300 {
        check::archive(&mutate(
            &small,
            &["PK\x03\x04", "PK\x01\x02", "PK\x05\x06", "\0\0\0\0"],
            &mut rng,
        ));
    }
    // A zip bomb: a big entry of zeros, far above the 1 MiB cap the check extracts with.
    let bomb = zip_bytes(&[("resources/zeros".into(), vec![0; 8 << 20], false)]);
    assert!(bomb.len() < 100_000);
    check::archive(&bomb);
}

#[test]
fn generated_and_mutated_input_tables_answer_with_their_rows_or_name_the_file() {
    let mut rng = Rng(3);
    let numbers = [
        "0", "1", "-1", "0.5", "1e308", "-1e308", "1e-320", "NaN", "inf", "x", "", " 2 ", "1e3",
    ];
    let headers = [
        "time,u",
        "time,u,n",
        "time,u,n,b",
        "\"time\",\"u\"",
        "time,v",
        "time",
        "time,u,u",
    ];
    let seed = b"time,u,n,b\n0,1,2,true\n0.5,2,3,0\n0.5,4,3,1\n1,-2,7,false\n";
    check::input_csv(seed);
    for _ in 0..4000 {
        let columns = 1 + rng.below(4);
        let mut text = rng.pick(&headers).to_string();
        text.push('\n');
        let mut time = 0.0;
        for _ in 0..rng.below(8) {
            time += [0.0, 0.1, 1.0, 1e-13][rng.below(4)];
            let mut fields = vec![format!("{time}")];
            fields.extend((1..columns).map(|_| rng.pick(&numbers).to_string()));
            text.push_str(&fields.join(","));
            text.push('\n');
        }
        check::input_csv(text.as_bytes());
        check::input_csv(&mutate(
            seed,
            &[",", "\n", "1e308", "-", "\"", "time"],
            &mut rng,
        ));
    }
}

fn experiments() -> Vec<(String, String)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../experiments");
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .map(|p| {
            (
                p.display().to_string(),
                std::fs::read_to_string(&p).unwrap(),
            )
        })
        .collect();
    files.sort();
    files
}

#[test]
fn mutated_experiment_files_are_refused_with_the_file_and_a_line() {
    let mut rng = Rng(4);
    let seeds = experiments();
    let tokens = [
        "=",
        "[",
        "]",
        "\"",
        "stop_time = -1\n",
        "[fmus.x]\n",
        "step = \"fast\"\n",
        "colour = 3\n",
        "#",
    ];
    for _ in 0..1500 {
        let (_, text) = rng.pick(&seeds);
        check::experiment(&mutate(text.as_bytes(), &tokens, &mut rng));
    }
}

#[test]
fn an_unknown_key_or_a_wrong_type_names_the_file_the_line_and_the_key() {
    let path = Path::new("/somewhere/exp.toml");
    let base = "stop_time = 1.0\nstep = 0.01\n[roads.road]\nkind = \"steps\"\n\
                steps = [{ time = 0.5, height = 0.1 }]\n[output]\ninterval = 0.01\n";
    assert!(Experiment::parse(base, path).is_ok());
    let lines: Vec<&str> = base.lines().collect();
    for at in [1, 2, 4, 7] {
        let mut edited = lines.clone();
        edited.insert(at, "colour = \"red\"");
        let error = Experiment::parse(&edited.join("\n"), path).unwrap_err();
        assert_eq!(
            (error.kind, error.line),
            (ErrorKind::UnknownKey, at + 1),
            "{error}"
        );
        assert!(
            error.to_string().starts_with("/somewhere/exp.toml:"),
            "{error}"
        );
        assert!(error.message.contains("colour"), "{error}");
    }
    for (line, wrong) in [
        (0, "stop_time = \"soon\""),
        (1, "step = [1]"),
        (6, "interval = true"),
    ] {
        let mut edited = lines.clone();
        edited[line] = wrong;
        let error = Experiment::parse(&edited.join("\n"), path).unwrap_err();
        assert_eq!(error.line, line + 1, "{wrong}: {error}");
        let key = wrong.split(' ').next().unwrap();
        assert!(error.message.contains(key), "{wrong}: {error}");
    }
}

#[test]
fn a_missing_file_names_the_experiment_line_and_the_missing_file() {
    let text = "stop_time = 1.0\nstep = 0.01\n[roads.road]\nkind = \"csv\"\n\
                file = \"no-such-profile.csv\"\nby = \"time\"\n";
    let error = Experiment::parse(text, Path::new("/somewhere/exp.toml")).unwrap_err();
    assert_eq!(error.kind, ErrorKind::Load, "{error}");
    assert!((3..=5).contains(&error.line), "{error}");
    assert!(error.message.contains("no-such-profile.csv"), "{error}");
    let error = Experiment::read(Path::new("/somewhere/missing.toml")).unwrap_err();
    assert_eq!(error.kind, ErrorKind::Io, "{error}");
    assert!(
        error.to_string().starts_with("/somewhere/missing.toml:"),
        "{error}"
    );
}

#[test]
fn the_faults_these_tests_found_stay_fixed() {
    use engine::input::InputTable;
    use engine::participant::PortType;
    // Interpolating between values of opposite sign near the largest f64 gave NaN.
    let text = "time,u\n0,1e308\n1,-1e308\n";
    let table = InputTable::parse(text, "t.csv", |_| Some(PortType::Real)).unwrap();
    assert_eq!(table.value(0, 0.0), 1e308);
    assert_eq!(table.value(0, 0.5), 0.0);
    assert_eq!(table.value(0, 1.0), -1e308);
    // A control character in a comment was an error without a message.
    let error = Experiment::parse("# a\u{0}b\nstop_time = 1.0\n", Path::new("x.toml")).unwrap_err();
    assert_eq!(error.to_string(), "x.toml:1: unexpected character '\\0'");
}
