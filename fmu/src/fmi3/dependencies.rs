//! FMI 3.0 variable dependencies: which inputs each output depends on at the same instant.

use super::types::{Fmi3Instance, Fmi3ValueReference, MASK_GET};
use crate::cosimulation::{instance_calls, slice_mut, Instance, Status};
use crate::model::LookupError;
use std::ffi::c_int;

/// `fmi3DependencyKind` fmi3Dependent.
const FMI3_DEPENDENT: c_int = 5;

/// The inputs output `vr` depends on at the same instant, or why there are none to ask for.
fn dependencies(i: &Instance, vr: Fmi3ValueReference) -> Result<Vec<u32>, LookupError> {
    let info = &i.info;
    if let Some(elements) = info.array_elements(vr) {
        let mut inputs = Vec::new();
        for e in elements {
            for d in dependencies(i, info.variables[e].value_reference)? {
                if !inputs.contains(&d) {
                    inputs.push(d);
                }
            }
        }
        return Ok(inputs);
    }
    let v = info.output_of(vr)?;
    let mut inputs: Vec<u32> = v
        .depends_on
        .iter()
        .filter_map(|n| info.variables.iter().find(|d| d.name == *n))
        .map(|d| d.value_reference)
        .collect();
    // A clocked output also depends on its clock (as ModelStructure says).
    if let Some(clock) = info.clock.as_ref().filter(|c| c.clocked.contains(&v.name)) {
        inputs.push(clock.value_reference);
    }
    Ok(inputs)
}

/// Writes the dependencies of output `dependent` to the four arrays, which must each hold
/// `n_dependencies` elements: every one is an fmi3Dependent dependency on a whole input.
///
/// # Safety
/// Each array must be null or hold `n_dependencies` writable elements that nothing else
/// accesses during the call.
unsafe fn write_dependencies(
    i: &mut Instance,
    function: &str,
    dependent: Fmi3ValueReference,
    (own, inputs, their, kinds): (*mut usize, *mut Fmi3ValueReference, *mut usize, *mut c_int),
    n_dependencies: usize,
) -> Status {
    let deps = match dependencies(i, dependent) {
        Ok(d) => d,
        Err(why) => return i.fail(function, &why.to_string()),
    };
    if deps.len() != n_dependencies {
        return i.fail(
            function,
            &format!(
                "nDependencies = {n_dependencies}, but the output has {}",
                deps.len()
            ),
        );
    }
    // SAFETY: by this function's contract each array is null or holds `n_dependencies`
    // writable elements, which nothing else accesses during the call.
    let arrays = unsafe {
        (
            slice_mut(own, n_dependencies),
            slice_mut(inputs, n_dependencies),
            slice_mut(their, n_dependencies),
            slice_mut(kinds, n_dependencies),
        )
    };
    let (Some(own), Some(inputs), Some(their), Some(kinds)) = arrays else {
        return i.fail(function, "an output array is NULL");
    };
    for (k, vr) in deps.into_iter().enumerate() {
        own[k] = 0;
        inputs[k] = vr;
        their[k] = 0;
        kinds[k] = FMI3_DEPENDENT;
    }
    Status::Ok
}

instance_calls! { Fmi3Instance;
    /// FMI 3.0 fmi3GetNumberOfVariableDependencies: how many inputs output `vr` depends on.
    ///
    /// # Safety
    /// `instance` must be a live instance; `n_dependencies` writable.
    fn fmi3GetNumberOfVariableDependencies(vr: Fmi3ValueReference, n_dependencies: *mut usize) in MASK_GET, |i, function| {
        if n_dependencies.is_null() {
            return i.fail(function, "nDependencies is NULL");
        }
        match dependencies(i, vr) {
            Ok(d) => {
                // SAFETY: `n_dependencies` is not null (checked above) and, by this function's
                // contract, writable.
                unsafe { *n_dependencies = d.len() };
                Status::Ok
            }
            Err(why) => i.fail(function, &why.to_string()),
        }
    };

    /// FMI 3.0 fmi3GetVariableDependencies: the inputs output `dependent` depends on, all of
    /// kind fmi3Dependent.
    ///
    /// # Safety
    /// `instance` must be a live instance; the arrays must hold `n_dependencies` elements.
    fn fmi3GetVariableDependencies(
        dependent: Fmi3ValueReference,
        element_indices_of_dependent: *mut usize,
        independents: *mut Fmi3ValueReference,
        element_indices_of_independents: *mut usize,
        dependency_kinds: *mut c_int,
        n_dependencies: usize,
    ) in MASK_GET, |i, function| {
        let arrays = (
            element_indices_of_dependent,
            independents,
            element_indices_of_independents,
            dependency_kinds,
        );
        // SAFETY: by this function's contract each array is null or holds `n_dependencies`
        // writable elements, which nothing else accesses during the call.
        unsafe { write_dependencies(i, function, dependent, arrays, n_dependencies) }
    };
}
