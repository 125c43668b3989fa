//! A heap value whose address is handed to foreign code.
//!
//! A `Box` claims exclusive access to its contents, and moving it re-asserts that claim, which
//! is at odds with an FMU that keeps the pointer and reads through it later. A `ForeignBox`
//! holds only a raw pointer, so moving it claims nothing; Rust reads the value only through
//! shared references, and frees it on drop (after the FMU is gone, by field order).

use std::ptr::NonNull;

pub struct ForeignBox<T>(NonNull<T>);

impl<T> ForeignBox<T> {
    pub fn new(value: T) -> Self {
        Self(NonNull::from(Box::leak(Box::new(value))))
    }

    /// The address to give to foreign code; valid until `self` is dropped.
    pub fn as_ptr(&self) -> *const T {
        self.0.as_ptr()
    }
}

impl<T> Drop for ForeignBox<T> {
    fn drop(&mut self) {
        // SAFETY: the pointer came from `Box::leak` in `new` and is freed only here, once.
        drop(unsafe { Box::from_raw(self.0.as_ptr()) });
    }
}
