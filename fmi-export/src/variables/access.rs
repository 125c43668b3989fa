//! Where a variable's value lives in the model: the one binding the export layer reads and
//! writes it through.

use crate::error::ModelResult;

/// How the export layer reads and writes one value of type `T` in a model `M`.
///
/// Both are plain function pointers, so a table of them is a `const`: write them as closures
/// that capture nothing (`|m| Ok(m.params.ms)`), or with [`field!`](crate::field) for a plain
/// field. A variable nobody may set (an output, a calculated parameter) has no setter.
pub struct Access<M, T> {
    /// The current value.
    pub get: fn(&M) -> ModelResult<T>,
    /// Takes a value the export layer has already checked (settable now, finite, in range); the
    /// model may still refuse it (a parameter set that does not validate).
    pub set: Option<fn(&mut M, T) -> ModelResult<()>>,
}

impl<M, T> Access<M, T> {
    /// A value that is read only: an output or a calculated parameter.
    pub const fn read(get: fn(&M) -> ModelResult<T>) -> Self {
        Access { get, set: None }
    }

    /// A value that is read and set: a parameter or an input.
    pub const fn read_write(
        get: fn(&M) -> ModelResult<T>,
        set: fn(&mut M, T) -> ModelResult<()>,
    ) -> Self {
        Access {
            get,
            set: Some(set),
        }
    }
}

// By hand: derived impls would demand `M: Clone`, but only pointers are copied.
impl<M, T> Clone for Access<M, T> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<M, T> Copy for Access<M, T> {}

impl<M, T> std::fmt::Debug for Access<M, T> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let access = if self.set.is_some() {
            "read_write"
        } else {
            "read"
        };
        f.write_str(access)
    }
}

/// The [`Access`] of a plain field of the model (a path of field names from the model value):
/// read as it is, set by assignment, never refused.
///
/// `fmi_export::field!(params.vehicle.ms)` reads and writes `model.params.vehicle.ms`.
#[macro_export]
macro_rules! field {
    ($($path:ident).+) => {
        $crate::variables::Access::read_write(
            |model| Ok(model.$($path).+),
            |model, value| {
                model.$($path).+ = value;
                Ok(())
            },
        )
    };
}
