//! Opening FMU archives: untrusted entries refused, broken archives named, nothing left behind.

// Helpers of a test file fail loudly, like the tests themselves.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod importer_support;

use std::fs;
use std::io::Write;
use std::path::Path;

use engine::importer::{Fmu, ImportError};
use importer_support::{DECAY_XML, FmuFiles, scratch};
use zip::write::SimpleFileOptions;

fn archive_with(path: &Path, entries: &[(&str, &[u8])]) {
    let mut zip = zip::ZipWriter::new(fs::File::create(path).unwrap());
    for (name, bytes) in entries {
        zip.start_file(*name, SimpleFileOptions::default()).unwrap();
        zip.write_all(bytes).unwrap();
    }
    zip.finish().unwrap();
}

/// Every file below `dir`, recursively.
fn files_below(dir: &Path) -> Vec<String> {
    let mut found = Vec::new();
    for entry in fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            found.extend(files_below(&path));
        } else {
            found.push(path.display().to_string());
        }
    }
    found
}

#[test]
fn entries_escaping_the_folder_are_refused_by_name_and_nothing_is_written_outside() {
    let dir = scratch("zip-slip");
    let target = dir.join("a/b/out");
    fs::create_dir_all(&target).unwrap();
    let fmu = dir.join("evil.fmu");
    for (evil, reason) in [
        ("../evil", "`..`"),
        ("resources/../../evil", "`..`"),
        ("/abs", "absolute"),
        ("a\\b", "backslash"),
        ("C:/evil", "drive"),
    ] {
        // The bad entry comes after a good one: still nothing at all is written.
        archive_with(&fmu, &[("resources/ok.txt", b"fine"), (evil, b"gotcha")]);
        let error = engine::importer::archive::extract(&fmu, &target).unwrap_err();
        assert!(
            matches!(error, ImportError::UnsafeEntry { ref entry, .. } if entry == evil),
            "{error}"
        );
        let message = error.to_string();
        assert!(message.contains(&format!("{evil:?}")), "{message}");
        assert!(message.contains(reason), "{message}");
        assert_eq!(
            fs::read_dir(&target).unwrap().count(),
            0,
            "{evil}: the target stays empty"
        );
        // The same through Fmu::open, which unpacks into a fresh temporary folder.
        let error = Fmu::open(&fmu).unwrap_err();
        assert!(matches!(error, ImportError::UnsafeEntry { .. }), "{error}");
    }
    // Below the scratch folder there is only the archive: nothing landed beside the target.
    assert_eq!(files_below(&dir), [fmu.display().to_string()]);
    assert!(!std::env::temp_dir().join("evil").exists());
    assert!(!Path::new("/abs").exists());
}

#[test]
fn symbolic_link_entries_are_refused() {
    let dir = scratch("symlink");
    let fmu = dir.join("link.fmu");
    let mut zip = zip::ZipWriter::new(fs::File::create(&fmu).unwrap());
    zip.start_file("modelDescription.xml", SimpleFileOptions::default())
        .unwrap();
    zip.write_all(DECAY_XML.as_bytes()).unwrap();
    zip.add_symlink(
        "resources/passwd",
        "/etc/passwd",
        SimpleFileOptions::default(),
    )
    .unwrap();
    zip.finish().unwrap();
    let error = Fmu::open(&fmu).unwrap_err().to_string();
    assert!(
        error.contains("\"resources/passwd\"") && error.contains("symbolic link"),
        "{error}"
    );
}

#[test]
fn a_file_that_is_not_a_zip_is_named() {
    let dir = scratch("not-zip");
    let fmu = dir.join("text.fmu");
    fs::write(&fmu, "just some text").unwrap();
    let error = Fmu::open(&fmu).unwrap_err();
    assert!(matches!(error, ImportError::NotZip { .. }));
    assert_eq!(
        error.to_string(),
        format!(
            "{} is not a zip archive (an FMU is a zip file)",
            fmu.display()
        )
    );
}

#[test]
fn a_truncated_zip_is_named() {
    let dir = scratch("truncated");
    let whole = FmuFiles::decay().write(&dir.join("whole.fmu"));
    let bytes = fs::read(&whole).unwrap();
    let fmu = dir.join("half.fmu");
    fs::write(&fmu, &bytes[..bytes.len() / 2]).unwrap();
    let error = Fmu::open(&fmu).unwrap_err();
    assert!(matches!(error, ImportError::Corrupt { .. }), "{error}");
    assert!(
        error
            .to_string()
            .starts_with(&format!("{} is truncated or damaged", fmu.display()))
    );
}

#[test]
fn a_damaged_entry_is_named() {
    let dir = scratch("crc");
    let whole = FmuFiles::decay().write(&dir.join("whole.fmu"));
    let mut bytes = fs::read(&whole).unwrap();
    // Flip bytes inside the first entry's (stored or deflated) data, after its local header.
    let start = 30 + "modelDescription.xml".len() + 20;
    for byte in &mut bytes[start..start + 8] {
        *byte ^= 0x55;
    }
    let fmu = dir.join("damaged.fmu");
    fs::write(&fmu, &bytes).unwrap();
    let error = Fmu::open(&fmu).unwrap_err();
    assert!(matches!(error, ImportError::Corrupt { .. }), "{error}");
}

#[test]
fn an_archive_without_model_description_is_named() {
    let dir = scratch("no-md");
    let mut files = FmuFiles::decay();
    files.xml = None;
    let fmu = files.write(&dir.join("nomd.fmu"));
    let error = Fmu::open(&fmu).unwrap_err();
    assert_eq!(
        error.to_string(),
        format!(
            "{}: no modelDescription.xml at the top level of the FMU",
            fmu.display()
        )
    );
}

#[test]
fn the_extraction_folder_is_removed_when_the_fmu_is_dropped() {
    let dir = scratch("cleanup");
    let fmu = Fmu::open(&FmuFiles::decay().write(&dir.join("decay.fmu"))).unwrap();
    let root = fmu.root().to_path_buf();
    assert!(root.join("modelDescription.xml").is_file());
    assert!(root.join("resources/hello.txt").is_file());
    assert_eq!(fmu.platforms(), ["linux64"]);
    drop(fmu);
    assert!(!root.exists());
}

#[test]
fn an_unpacked_folder_is_used_in_place_and_kept() {
    let scratch = scratch("folder");
    let dir = scratch.join("an fmu folder");
    FmuFiles::decay().unpack_into(&dir);
    let fmu = Fmu::open(&dir).unwrap();
    assert_eq!(fmu.root(), dir);
    assert_eq!(fmu.description().model_name, "decay");
    drop(fmu);
    assert!(dir.join("modelDescription.xml").is_file());
}

#[test]
fn an_archive_that_unpacks_past_the_cap_is_stopped() {
    let dir = scratch("bomb");
    let fmu = dir.join("bomb.fmu");
    let mut zip = zip::ZipWriter::new(fs::File::create(&fmu).unwrap());
    let deflated =
        SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    zip.start_file("resources/zeros", deflated).unwrap();
    zip.write_all(&vec![0u8; 4 << 20]).unwrap();
    zip.finish().unwrap();
    assert!(fs::metadata(&fmu).unwrap().len() < 64 << 10);
    let target = dir.join("out");
    fs::create_dir(&target).unwrap();
    let error = engine::importer::archive::extract_limited(&fmu, &target, 1 << 20).unwrap_err();
    assert!(
        matches!(error, ImportError::TooLarge { limit: 1048576, .. }),
        "{error}"
    );
    assert!(fs::metadata(target.join("resources/zeros")).unwrap().len() <= 1 << 20);
}

#[test]
fn an_entry_given_twice_is_refused() {
    let dir = scratch("duplicate");
    let fmu = dir.join("twice.fmu");
    archive_with(
        &fmu,
        &[
            ("modelDescription.xml", DECAY_XML.as_bytes()),
            ("resources/x", b"first"),
            ("resources/./x", b"second"),
        ],
    );
    let error = Fmu::open(&fmu).unwrap_err().to_string();
    assert!(
        error.contains("\"resources/./x\"") && error.contains("more than once"),
        "{error}"
    );
}

#[test]
fn a_byte_order_mark_is_accepted_and_a_broken_description_is_named_with_its_line() {
    let dir = scratch("bom");
    let mut files = FmuFiles::decay();
    files.xml = files.xml.map(|xml| format!("\u{feff}{xml}"));
    let fmu = Fmu::open(&files.write(&dir.join("bom.fmu"))).unwrap();
    assert_eq!(fmu.description().model_name, "decay");

    files.xml = Some(DECAY_XML.replace("<ModelVariables>", "<ModelVariables><Oops/>"));
    let path = files.write(&dir.join("broken.fmu"));
    let error = Fmu::open(&path).unwrap_err();
    assert!(
        matches!(error, ImportError::ModelDescription { .. }),
        "{error}"
    );
    let message = error.to_string();
    assert!(
        message.starts_with(&format!("{}/modelDescription.xml: line ", path.display())),
        "{message}"
    );
    assert!(message.contains("Oops"), "{message}");
}
