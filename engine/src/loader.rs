//! The one way FMUs are opened, unpacked and instantiated, for every command: each archive is
//! unpacked once however many instances and runs use it (a sweep's thousand runs, the thesis's
//! eighteen), its validation warnings are reported once, and every instance is made with the
//! same options.

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, PoisonError};

use crate::importer::{Fmu, ImportError, InstanceOptions};
#[cfg(target_os = "linux")]
use crate::isolate::{self, HostCommand, Isolated};
use crate::participant::Participant;

/// Where the `fmu` kind gets its participants: the importer ([`Loader`]), or mocks in tests.
pub trait FmuLoader: Sync {
    /// An instance named `instance` of the FMU at `path`.
    fn load(&self, instance: &str, path: &Path) -> Result<Box<dyn Participant>, String>;

    /// The same instance in a child process ([`crate::isolate`]), each call waiting at most
    /// `call_timeout`. Loaders that cannot isolate (mocks) say so.
    fn load_isolated(
        &self,
        instance: &str,
        path: &Path,
        _call_timeout: Option<std::time::Duration>,
    ) -> Result<Box<dyn Participant>, String> {
        Err(format!(
            "`{instance}` ({}) cannot be isolated: this loader has no child process to put it in",
            path.display()
        ))
    }
}

/// Any function of (instance, path) is a loader, so tests can stand mocks in for FMUs.
impl<F> FmuLoader for F
where
    F: Fn(&str, &Path) -> Result<Box<dyn Participant>, String> + Sync,
{
    fn load(&self, instance: &str, path: &Path) -> Result<Box<dyn Participant>, String> {
        self(instance, path)
    }
}

/// Receives the validation warnings of each FMU opened (once per FMU, one line per rule).
pub type WarningSink = dyn Fn(&Path, &str) + Send + Sync;

/// The importer as an [`FmuLoader`], with a cache of opened FMUs shared by all threads.
pub struct Loader {
    options: InstanceOptions,
    /// Refuse every validation error (`--strict`), instead of only those that stop a run.
    strict: bool,
    /// Instance name -> the FMU to use instead of the path the file gives.
    overrides: Vec<(String, PathBuf)>,
    opened: Mutex<Vec<(PathBuf, Arc<Fmu>)>>,
    warn: Box<WarningSink>,
}

impl Default for Loader {
    fn default() -> Self {
        Self::new(InstanceOptions::default())
    }
}

impl std::fmt::Debug for Loader {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Loader")
            .field("options", &self.options)
            .field("overrides", &self.overrides)
            .finish_non_exhaustive()
    }
}

impl Loader {
    /// Instances made with `options`; warnings go to standard error.
    pub fn new(options: InstanceOptions) -> Self {
        Self {
            options,
            strict: false,
            overrides: Vec::new(),
            opened: Mutex::new(Vec::new()),
            warn: Box::new(|path, warning| {
                crate::eprintln_or_drop!("{warning} ({})", path.display());
            }),
        }
    }

    /// Sends each FMU's validation warnings to `warn` instead of standard error.
    pub fn with_warnings(mut self, warn: impl Fn(&Path, &str) + Send + Sync + 'static) -> Self {
        self.warn = Box::new(warn);
        self
    }

    /// Refuses FMUs whose model description breaks any rule, as `qcar validate` grades them
    /// (by default only findings that make a run impossible refuse; the rest are warnings).
    pub fn strict(mut self, strict: bool) -> Self {
        self.strict = strict;
        self
    }

    /// Uses the FMU at `path` for the instance `instance`, whatever the experiment says (the
    /// thesis's `--plant` and `--controller`).
    pub fn with_override(mut self, instance: &str, path: &Path) -> Self {
        self.overrides
            .push((instance.to_owned(), path.to_path_buf()));
        self
    }

    /// The FMU at `path`, opened (unpacked, read, validated) on first use.
    pub fn open(&self, path: &Path) -> Result<Arc<Fmu>, ImportError> {
        let mut opened = self.opened.lock().unwrap_or_else(PoisonError::into_inner);
        if let Some((_, fmu)) = opened.iter().find(|(p, _)| p == path) {
            return Ok(fmu.clone());
        }
        let fmu = Arc::new(Fmu::open(path)?.for_run(self.strict));
        for line in fmu.warning_lines() {
            (self.warn)(path, &line);
        }
        opened.push((path.to_path_buf(), fmu.clone()));
        Ok(fmu)
    }

    /// The path used for `instance`: its override, else `path`.
    pub fn path_for<'a>(&'a self, instance: &str, path: &'a Path) -> &'a Path {
        self.overrides
            .iter()
            .find(|(name, _)| name == instance)
            .map_or(path, |(_, p)| p.as_path())
    }
}

impl FmuLoader for Loader {
    fn load(&self, instance: &str, path: &Path) -> Result<Box<dyn Participant>, String> {
        let fmu = self
            .open(self.path_for(instance, path))
            .map_err(|e| e.to_string())?;
        let instance = fmu
            .instantiate_participant(instance, &self.options)
            .map_err(|e| e.to_string())?;
        Ok(instance)
    }

    /// Opens and validates the FMU here (its warnings shown once), then lets a child process
    /// instantiate the unpacked folder; the folder lives as long as the child.
    #[cfg(target_os = "linux")]
    fn load_isolated(
        &self,
        instance: &str,
        path: &Path,
        call_timeout: Option<std::time::Duration>,
    ) -> Result<Box<dyn Participant>, String> {
        let path = self.path_for(instance, path);
        let fmu = self.open(path).map_err(|e| e.to_string())?;
        fmu.check().map_err(|e| e.to_string())?;
        let host = HostCommand {
            program: isolate::host_program()?,
            build: isolate::host::build_request(fmu.root(), instance, &self.options, self.strict),
            fmu: path.display().to_string(),
            instance: instance.to_owned(),
            call_timeout,
            call_prefix: "fmi2",
        };
        let keep: Arc<dyn std::any::Any + Send + Sync> = fmu;
        Ok(Box::new(Isolated::spawn(host, Some(keep))?))
    }

    #[cfg(not(target_os = "linux"))]
    fn load_isolated(
        &self,
        _instance: &str,
        _path: &Path,
        _call_timeout: Option<std::time::Duration>,
    ) -> Result<Box<dyn Participant>, String> {
        Err(crate::isolate::UNSUPPORTED.to_owned())
    }
}
