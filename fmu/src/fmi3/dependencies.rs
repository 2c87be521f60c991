//! FMI 3.0 variable dependencies: which inputs each output depends on at the same instant.

use super::types::{Fmi3Instance, Fmi3ValueReference, MASK_GET};
use crate::cosimulation::{slice_mut, with_instance, Instance, Status};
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

/// FMI 3.0 fmi3GetNumberOfVariableDependencies: how many inputs output `vr` depends on.
///
/// # Safety
/// `instance` must be a live instance; `n_dependencies` writable.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(
    instance: Fmi3Instance,
    vr: Fmi3ValueReference,
    n_dependencies: *mut usize,
) -> Status {
    const F: &str = "fmi3GetNumberOfVariableDependencies";
    let body = |i: &mut Instance| {
        if n_dependencies.is_null() {
            return i.fail(F, "nDependencies is NULL");
        }
        match dependencies(i, vr) {
            Ok(d) => {
                // SAFETY: `n_dependencies` is not null (checked above) and, by this function's
                // contract, writable.
                unsafe { *n_dependencies = d.len() };
                Status::Ok
            }
            Err(why) => i.fail(F, &why.to_string()),
        }
    };
    // SAFETY: `instance` is null or a live instance, as with_instance requires (it checks for
    // null): by this function's contract the importer passes what fmi3InstantiateCoSimulation
    // returned, not yet freed, one call at a time.
    unsafe { with_instance(instance, F, MASK_GET, body) }
}

/// FMI 3.0 fmi3GetVariableDependencies: the inputs output `dependent` depends on, all of kind
/// fmi3Dependent.
///
/// # Safety
/// `instance` must be a live instance; the arrays must hold `n_dependencies` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetVariableDependencies(
    instance: Fmi3Instance,
    dependent: Fmi3ValueReference,
    element_indices_of_dependent: *mut usize,
    independents: *mut Fmi3ValueReference,
    element_indices_of_independents: *mut usize,
    dependency_kinds: *mut c_int,
    n_dependencies: usize,
) -> Status {
    const F: &str = "fmi3GetVariableDependencies";
    let body = |i: &mut Instance| {
        let deps = match dependencies(i, dependent) {
            Ok(d) => d,
            Err(why) => return i.fail(F, &why.to_string()),
        };
        if deps.len() != n_dependencies {
            return i.fail(
                F,
                &format!(
                    "nDependencies = {n_dependencies}, but the output has {}",
                    deps.len()
                ),
            );
        }
        // SAFETY: by this function's contract `element_indices_of_dependent` is null or holds
        // `n_dependencies` writable elements, which nothing else accesses during the call.
        let own = unsafe { slice_mut(element_indices_of_dependent, n_dependencies) };
        // SAFETY: as for the array above, by this function's contract, for `independents`.
        let inputs = unsafe { slice_mut(independents, n_dependencies) };
        // SAFETY: as for the arrays above, for `element_indices_of_independents`.
        let their = unsafe { slice_mut(element_indices_of_independents, n_dependencies) };
        // SAFETY: as for the arrays above, for `dependency_kinds`.
        let kinds = unsafe { slice_mut(dependency_kinds, n_dependencies) };
        let arrays = (own, inputs, their, kinds);
        let (Some(own), Some(inputs), Some(their), Some(kinds)) = arrays else {
            return i.fail(F, "an output array is NULL");
        };
        for (k, vr) in deps.into_iter().enumerate() {
            own[k] = 0;
            inputs[k] = vr;
            their[k] = 0;
            kinds[k] = FMI3_DEPENDENT;
        }
        Status::Ok
    };
    // SAFETY: `instance` is null or a live instance, as with_instance requires (it checks for
    // null): by this function's contract the importer passes what fmi3InstantiateCoSimulation
    // returned, not yet freed, one call at a time.
    unsafe { with_instance(instance, F, MASK_GET, body) }
}
