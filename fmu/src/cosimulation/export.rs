//! The `extern "C"` wrappers both versions export: each runs one body on a live instance
//! through [`super::with_instance`], so the null check, the state mask, the panic guard and
//! their safety argument are written once.

/// Exports `extern "C"` functions whose first argument is the instance handle: each checks the
/// instance's state against its mask and runs its body on the instance, with `function` bound
/// to the exported name (for the log). The caller writes each function's documentation,
/// `# Safety` section included.
///
/// `instance_calls! { handle: Type; /// docs  fn name(args) in MASK, |i, function| body; ... }`
macro_rules! instance_calls {
    ($handle_type:ty; $(
        $(#[$attribute:meta])*
        fn $name:ident($($arg:ident: $arg_type:ty),* $(,)?) in $mask:expr, |$i:tt, $function:tt| $body:expr;
    )*) => {$(
        $(#[$attribute])*
        #[no_mangle]
        pub unsafe extern "C" fn $name(
            instance: $handle_type,
            $($arg: $arg_type),*
        ) -> $crate::cosimulation::Status {
            let body = |$i: &mut $crate::cosimulation::Instance| {
                let $function: &str = stringify!($name);
                $body
            };
            // SAFETY: `instance` is null or a live instance, as with_instance requires (it checks
            // for null): by this function's contract the importer passes what its version's
            // Instantiate returned, not yet freed, one call at a time.
            unsafe { $crate::cosimulation::with_instance(instance, stringify!($name), $mask, body) }
        }
    )*};
}

/// Exports the six FMU-state functions of one version (get, set, free, serialized size,
/// serialize, deserialize) over [`super::Instance`]'s, under that version's names and C types;
/// all six are legal in every state but Fatal (`$mask`).
macro_rules! fmu_state_functions {
    (
        version: $version:literal,
        handle: $handle_type:ty,
        state: $state_type:ty,
        byte: $byte_type:ty,
        mask: $mask:expr,
        get: $get:ident,
        set: $set:ident,
        free: $free:ident,
        size: $size:ident,
        serialize: $serialize:ident,
        deserialize: $deserialize:ident $(,)?
    ) => {
        $crate::cosimulation::instance_calls! { $handle_type;
            #[doc = concat!($version, " ", stringify!($get), ": saves the instance's state in `*state` (a new one, or over ours).")]
            ///
            /// # Safety
            /// `instance` must be a live instance; `state` must point to NULL or to a state of
            /// this library.
            fn $get(state: *mut $state_type) in $mask, |i, function| {
                // SAFETY: by this function's contract `state` is null (get_fmu_state checks) or
                // points to NULL or to a state of this library.
                unsafe { i.get_fmu_state(function, state) }
            };

            #[doc = concat!($version, " ", stringify!($set), ": restores a state got with ", stringify!($get), ".")]
            ///
            /// # Safety
            /// `instance` must be a live instance; `state` must be a state of this library.
            fn $set(state: $state_type) in $mask, |i, function| {
                // SAFETY: by this function's contract `state` is a state of this library (null
                // is checked by set_fmu_state).
                unsafe { i.set_fmu_state(function, state) }
            };

            #[doc = concat!($version, " ", stringify!($free), ": frees `*state` and sets it to NULL.")]
            ///
            /// # Safety
            /// `instance` must be a live instance; `state` must point to NULL or to a state of
            /// this library.
            fn $free(state: *mut $state_type) in $mask, |i, function| {
                // SAFETY: by this function's contract `state` is null (free_fmu_state checks) or
                // points to NULL or to a state of this library.
                unsafe { i.free_fmu_state(function, state) }
            };

            #[doc = concat!($version, " ", stringify!($size), ": the number of bytes `state` serializes to.")]
            ///
            /// # Safety
            /// `instance` must be a live instance; `state` a state of this library; `size`
            /// writable.
            fn $size(state: $state_type, size: *mut usize) in $mask, |i, function| {
                // SAFETY: by this function's contract `state` is a state of this library and
                // `size` writable (null is checked by serialized_size for both).
                unsafe { i.serialized_size(function, state, size) }
            };

            #[doc = concat!($version, " ", stringify!($serialize), ": writes `state`'s bytes to `bytes`.")]
            ///
            /// # Safety
            /// `instance` must be a live instance; `state` a state of this library; `bytes` must
            /// hold `size` bytes.
            fn $serialize(state: $state_type, bytes: *mut $byte_type, size: usize) in $mask, |i, function| {
                // SAFETY: by this function's contract `state` is a state of this library and
                // `bytes` holds `size` writable bytes (null is checked by serialize_state for
                // both); a byte of either version is one u8.
                unsafe { i.serialize_state(function, state, bytes.cast::<u8>(), size) }
            };

            #[doc = concat!($version, " ", stringify!($deserialize), ": makes a state from serialized bytes, into `*state`.")]
            ///
            /// # Safety
            /// `instance` must be a live instance; `bytes` must hold `size` bytes; `state` must
            /// point to NULL or to a state of this library.
            fn $deserialize(bytes: *const $byte_type, size: usize, state: *mut $state_type) in $mask, |i, function| {
                // SAFETY: by this function's contract `bytes` holds `size` bytes and `state`
                // points to NULL or to a state of this library (null is checked by
                // deserialize_state for both).
                unsafe { i.deserialize_state(function, bytes.cast::<u8>(), size, state) }
            };
        }
    };
}

pub(crate) use fmu_state_functions;
pub(crate) use instance_calls;
