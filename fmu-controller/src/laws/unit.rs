//! What a control law is made of, so that each law is one module: its parameters (a struct
//! with its defaults, its checks and its FMU variables), its formula and its enumeration item.
//! The registry in [`super`] puts the laws together; nothing here knows any particular law.

use crate::error::ConfigError;
use crate::measurements::{Measurements, PREVIEW_SAMPLES, PreviewInputs};
use fmi_export::{ModelResult, Variable};

/// A control law, given the parameters `P` of every law (a law may build on another's, as the
/// hybrid blends the skyhook's and the groundhook's).
pub trait ControlLaw<P>: Copy {
    /// The name of the law's item in the `ControlLaw` enumeration.
    const NAME: &'static str;
    /// What the item says about the law.
    const DESCRIPTION: &'static str;

    /// Checks the parameters, naming the first one that is wrong.
    fn check(&self) -> Result<(), ConfigError> {
        Ok(())
    }

    /// The actuator force the law demands at this sample, N (+F on the body).
    fn force(&self, sample: &Sample<'_, P>) -> f64;
}

/// The law's parameters as FMU variables, bound to a model `M` that holds them.
pub trait Parameters<M: 'static> {
    const VARIABLES: &'static [Variable<M>] = &[];
}

/// The parameters of law `L` among those of every law.
pub trait Has<L> {
    fn get(&self) -> &L;
    fn get_mut(&mut self) -> &mut L;
}

/// A model that holds the parameters of law `L`, as the law's FMU variables read and set them.
pub trait Tunes<L> {
    fn law(&self) -> &L;
    /// Changes the parameters of `L`; a running controller takes the whole parameter set or
    /// refuses it, and then nothing changes.
    fn tune(&mut self, change: impl FnOnce(&mut L)) -> ModelResult<()>;
}

/// What a law is given at a sample.
pub struct Sample<'a, P> {
    /// Every law's parameters.
    pub laws: &'a P,
    pub measurements: &'a Measurements,
    /// The PID's output before the force limit, when the PID law runs: the PID has memory,
    /// which the controller keeps and advances.
    pub pid_output: Option<f64>,
    /// The gains the LQR designed, when the LQR law runs (designed once per parameter set).
    pub lqr_gains: Option<[f64; 4]>,
    /// The road ahead and the confidence in it (read by the preview law only).
    pub preview: &'a PreviewInputs,
    /// The preview gains designed, N/m, when the preview law runs (with `lqr_gains`, its state
    /// feedback).
    pub preview_gains: Option<&'a [f64; PREVIEW_SAMPLES]>,
}

/// The [`Access`](fmi_export::variables::Access) of a field of a law's parameters (a path in
/// the law's struct), for its [`Parameters`]: read as set, changed through [`Tunes::tune`].
macro_rules! tuned {
    ($($path:ident).+) => {
        fmi_export::variables::Access::read_write(
            |model| Ok(model.law().$($path).+),
            |model, value| model.tune(|law| law.$($path).+ = value),
        )
    };
}

pub(crate) use tuned;
