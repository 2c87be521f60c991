//! Slices and strings from the raw pointers of C arguments.

use std::ffi::{c_char, CStr};

/// A slice from a C array, checking the pointer when the length is not zero.
///
/// # Safety
/// When `len` is not zero, a non-null `pointer` must point to `len` initialised, aligned
/// elements that stay valid and unchanged for `'a`.
pub unsafe fn slice<'a, T>(pointer: *const T, len: usize) -> Option<&'a [T]> {
    if len == 0 {
        Some(&[])
    } else if pointer.is_null() {
        None
    } else {
        // SAFETY: `pointer` is not null and, by this function's contract, points to `len`
        // initialised, aligned elements valid and unchanged for `'a`.
        Some(unsafe { std::slice::from_raw_parts(pointer, len) })
    }
}

/// A mutable slice from a C array, checking the pointer when the length is not zero.
///
/// # Safety
/// When `len` is not zero, a non-null `pointer` must point to `len` initialised, aligned,
/// writable elements that nothing else accesses for `'a`.
pub unsafe fn slice_mut<'a, T>(pointer: *mut T, len: usize) -> Option<&'a mut [T]> {
    if len == 0 {
        Some(&mut [])
    } else if pointer.is_null() {
        None
    } else {
        // SAFETY: `pointer` is not null and, by this function's contract, points to `len`
        // initialised, aligned, writable elements nothing else accesses for `'a`.
        Some(unsafe { std::slice::from_raw_parts_mut(pointer, len) })
    }
}

/// A C string as an owned `String` (invalid UTF-8 replaced), or None for null.
///
/// # Safety
/// `s` must be null or point to a NUL-terminated string, valid for the call.
pub unsafe fn text(s: *const c_char) -> Option<String> {
    // SAFETY: `s` is not null (checked first) and, by this function's contract, NUL-terminated
    // and valid for the call.
    (!s.is_null()).then(|| unsafe { CStr::from_ptr(s) }.to_string_lossy().into_owned())
}
