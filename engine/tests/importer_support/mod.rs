//! Test FMUs "made by another tool": a C model compiled with the system's C compiler and zipped
//! with a handwritten modelDescription.xml, as a vendor would ship it.

// Test support: failing loudly is what a test helper should do.
#![allow(dead_code, clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::{Mutex, OnceLock};

use engine::importer::{LogMessage, MessageSink};
use zip::write::SimpleFileOptions;

pub const GUID: &str = "{8c4e810f-3df3-4a00-8276-176fa3c9f000}";

/// The model description of decay.c: x' = -k x + u, y = 2 x + 3 u + n.
pub const DECAY_XML: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="decay" guid="{8c4e810f-3df3-4a00-8276-176fa3c9f000}"
  description="x' = -k x + u, stepped exactly" generationTool="gcc and a text editor" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="decay" canHandleVariableCommunicationStepSize="true"
    canGetAndSetFMUstate="true" canSerializeFMUstate="true"/>
  <UnitDefinitions>
    <Unit name="1/s"><BaseUnit s="-1"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents"/>
    <Category name="logStatusError"/>
    <Category name="logStatusWarning"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="2" stepSize="0.01"/>
  <ModelVariables>
    <ScalarVariable name="x" valueReference="0" causality="output" variability="continuous" initial="exact" description="the decaying state">
      <Real start="1"/>
    </ScalarVariable>
    <ScalarVariable name="k" valueReference="2" causality="parameter" variability="fixed" description="decay rate">
      <Real start="1" unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="u" valueReference="3" causality="input" variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="y" valueReference="4" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="fail_time" valueReference="5" causality="parameter" variability="fixed">
      <Real start="1e300"/>
    </ScalarVariable>
    <ScalarVariable name="steps" valueReference="0" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="fail_mode" valueReference="1" causality="parameter" variability="fixed">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="n" valueReference="2" causality="input" variability="discrete">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="positive" valueReference="0" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="1" dependencies=""/>
      <Unknown index="4" dependencies="3 8"/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="9" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="4"/>
      <Unknown index="6"/>
      <Unknown index="9"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
"#;

/// A scratch folder under cargo's target tmp dir, removed when dropped.
pub struct Scratch(tempfile::TempDir);

impl std::ops::Deref for Scratch {
    type Target = Path;
    fn deref(&self) -> &Path {
        self.0.path()
    }
}

/// A fresh scratch folder whose name starts with `name`.
pub fn scratch(name: &str) -> Scratch {
    let dir = tempfile::Builder::new()
        .prefix(&format!("importer-{name}-"))
        .tempdir_in(env!("CARGO_TARGET_TMPDIR"))
        .unwrap();
    Scratch(dir)
}

/// Compiles decay.c with `defines` (e.g. `-DOMIT_CANCEL_STEP`) into a shared library, once per
/// process and set of defines. The file has a fixed name per set of defines, replaced
/// atomically, so runs neither pile up files nor see a half-written library.
pub fn library(defines: &[&str]) -> PathBuf {
    static BUILT: OnceLock<Mutex<Vec<(String, PathBuf)>>> = OnceLock::new();
    let key = defines.join(" ");
    let built = BUILT.get_or_init(|| Mutex::new(Vec::new()));
    let mut built = built.lock().unwrap();
    if let Some((_, path)) = built.iter().find(|(k, _)| *k == key) {
        return path.clone();
    }
    let suffix: String = defines
        .iter()
        .map(|d| d.trim_start_matches("-D"))
        .collect::<Vec<_>>()
        .join("-");
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("decay{suffix}.so"));
    let partial = out.with_extension(format!("so.{}", std::process::id()));
    // CARGO_MANIFEST_DIR is the crate of the test that includes this module (engine or master).
    let source = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../engine/tests/importer_support/decay.c"
    ));
    let status = Command::new(std::env::var("CC").unwrap_or_else(|_| "cc".to_owned()))
        .args(["-shared", "-fPIC", "-O1", "-Wall", "-Wextra"])
        .arg(format!("-DGUID=\"{GUID}\""))
        .args(defines)
        .arg("-o")
        .arg(&partial)
        .arg(source)
        .arg("-lm")
        .status()
        .unwrap();
    assert!(status.success(), "compiling {}", source.display());
    fs::rename(&partial, &out).unwrap();
    built.push((key, out.clone()));
    out
}

/// The pieces of an FMU archive; `write` zips them.
pub struct FmuFiles {
    pub xml: Option<String>,
    pub library: Option<PathBuf>,
    pub platform: &'static str,
    pub resources: Vec<(String, Vec<u8>)>,
}

impl FmuFiles {
    /// The decay FMU as it should be.
    pub fn decay() -> Self {
        Self {
            xml: Some(DECAY_XML.to_owned()),
            library: Some(library(&[])),
            platform: "linux64",
            resources: vec![("hello.txt".to_owned(), b"hello from resources\n".to_vec())],
        }
    }

    /// Writes the archive to `path`.
    pub fn write(&self, path: &Path) -> PathBuf {
        let file = fs::File::create(path).unwrap();
        let mut zip = zip::ZipWriter::new(file);
        let options = SimpleFileOptions::default();
        if let Some(xml) = &self.xml {
            zip.start_file("modelDescription.xml", options).unwrap();
            zip.write_all(xml.as_bytes()).unwrap();
        }
        if let Some(library) = &self.library {
            zip.add_directory(format!("binaries/{}/", self.platform), options)
                .unwrap();
            zip.start_file(format!("binaries/{}/decay.so", self.platform), options)
                .unwrap();
            zip.write_all(&fs::read(library).unwrap()).unwrap();
        }
        for (name, bytes) in &self.resources {
            zip.start_file(format!("resources/{name}"), options)
                .unwrap();
            zip.write_all(bytes).unwrap();
        }
        zip.finish().unwrap();
        path.to_path_buf()
    }

    /// Writes the same files unpacked into the folder `dir`.
    pub fn unpack_into(&self, dir: &Path) {
        fs::create_dir_all(dir.join("resources")).unwrap();
        if let Some(xml) = &self.xml {
            fs::write(dir.join("modelDescription.xml"), xml).unwrap();
        }
        if let Some(library) = &self.library {
            let bin = dir.join("binaries").join(self.platform);
            fs::create_dir_all(&bin).unwrap();
            fs::copy(library, bin.join("decay.so")).unwrap();
        }
        for (name, bytes) in &self.resources {
            fs::write(dir.join("resources").join(name), bytes).unwrap();
        }
    }
}

/// A sink that keeps every message, formatted.
#[derive(Default)]
pub struct Capture(pub Mutex<Vec<String>>);

impl MessageSink for Capture {
    fn log(&self, message: &LogMessage<'_>) {
        self.0.lock().unwrap().push(message.to_string());
    }
}

impl Capture {
    pub fn lines(&self) -> Vec<String> {
        self.0.lock().unwrap().clone()
    }
}

/// x(t) of the decay model for x(0) = x0, constant u and k.
pub fn exact(x0: f64, k: f64, u: f64, t: f64) -> f64 {
    u / k + (x0 - u / k) * (-k * t).exp()
}
