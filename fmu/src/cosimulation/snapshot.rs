//! FMU states: the snapshots GetFMUstate hands out, their serialisation, and the FMU-state
//! functions shared by both versions.

use super::ffi::{slice, slice_mut};
use super::instance::Instance;
use super::machine::Machine;
use super::state::Status;
use crate::model::{restore_state, ModelError, Running, Value, Values};
use std::ffi::c_void;
use std::ptr::null_mut;

/// What GetFMUstate hands out; `tag` tells our states from foreign pointers.
pub struct Snapshot {
    tag: u64,
    guid: String,
    machine: Machine,
    running: Option<Box<dyn Running>>,
    serialized: Option<Vec<u8>>,
}

const SNAPSHOT_TAG: u64 = 0x4553_4346_4d55_5354;

/// Taking, sealing and opening snapshots of an instance.
impl Instance {
    fn snapshot(&self) -> Snapshot {
        Snapshot {
            tag: SNAPSHOT_TAG,
            guid: self.guid.clone(),
            machine: self.machine.clone(),
            running: self.running.as_ref().map(|r| r.boxed_clone()),
            serialized: None,
        }
    }

    fn serialize(snapshot: &Snapshot) -> Vec<u8> {
        esc_core::snapshot::seal(&serde_json::json!({
            "guid": snapshot.guid,
            "machine": snapshot.machine,
            "running": snapshot.running.as_ref().map(|r| r.save()),
        }))
    }

    fn deserialize(&mut self, bytes: &[u8]) -> Result<Snapshot, ModelError> {
        #[derive(serde::Deserialize)]
        struct Saved {
            guid: String,
            machine: Machine,
            running: Option<Vec<u8>>,
        }
        let saved: Saved = restore_state(bytes)?;
        if saved.guid != self.guid {
            return Err(ModelError::OtherFmu {
                found: saved.guid,
                expected: self.guid.clone(),
            });
        }
        let types_match = saved.machine.data.len() == self.info.variables.len()
            && saved
                .machine
                .data
                .iter()
                .zip(&self.info.variables)
                .all(|(value, v)| value_base(*value) == v.kind.base());
        if !types_match {
            return Err(ModelError::ForeignState(
                "its values do not fit this model's variables".into(),
            ));
        }
        let mut machine = saved.machine;
        let running = match saved.running {
            None => None,
            Some(dynamic) => {
                let mut running = (self.info.build)(&Values {
                    variables: &self.info.variables,
                    data: &mut machine.data,
                })?;
                running.restore(&dynamic)?;
                Some(running)
            }
        };
        Ok(Snapshot {
            tag: SNAPSHOT_TAG,
            guid: saved.guid,
            machine,
            running,
            serialized: Some(bytes.to_vec()),
        })
    }
}

fn value_base(value: Value) -> crate::model::BaseType {
    use crate::model::BaseType;
    match value {
        Value::Real(_) => BaseType::Real,
        Value::Integer(_) => BaseType::Integer,
        Value::Boolean(_) => BaseType::Boolean,
    }
}

/// `state` as one of our FMU states, or None when it is null or has not our tag.
///
/// # Safety
/// `state` must be null or valid to read and write as a [`Snapshot`], unused elsewhere for
/// `'a` (in practice: a state this library handed out and has not freed). The tag check only
/// catches some wrong pointers; it cannot make a foreign one safe to read.
unsafe fn own_snapshot<'a>(state: *mut c_void) -> Option<&'a mut Snapshot> {
    // SAFETY: by this function's contract `state` is null (as_mut gives None) or valid to
    // borrow exclusively as a Snapshot for `'a`.
    let snapshot = unsafe { (state as *mut Snapshot).as_mut() }?;
    (snapshot.tag == SNAPSHOT_TAG).then_some(snapshot)
}

/// Stores `snapshot` at `*state`: over the state already there, or as a new one.
///
/// # Safety
/// `state` must be non-null, readable and writable, and `*state` null or a state as
/// [`own_snapshot`] requires.
unsafe fn store(state: *mut *mut c_void, snapshot: Snapshot) {
    // SAFETY: by this function's contract `state` is readable and `*state` is null or a state
    // fit for own_snapshot.
    match unsafe { own_snapshot(*state) } {
        Some(existing) => *existing = snapshot,
        None => {
            // SAFETY: by this function's contract `state` is writable.
            unsafe { *state = Box::into_raw(Box::new(snapshot)) as *mut c_void }
        }
    }
}

fn serialized(snapshot: &mut Snapshot) -> &[u8] {
    if snapshot.serialized.is_none() {
        snapshot.serialized = Some(Instance::serialize(snapshot));
    }
    snapshot.serialized.as_deref().expect("set above")
}

/// The FMU-state functions, the same in both versions.
impl Instance {
    /// # Safety
    /// `state` must be null or point to null or to a state of this library.
    pub unsafe fn get_fmu_state(&mut self, function: &str, state: *mut *mut c_void) -> Status {
        if state.is_null() {
            return self.fail(function, "FMUstate is NULL");
        }
        // SAFETY: `state` is not null (checked above) and, by this function's contract, points
        // to null or to a state of this library.
        unsafe { store(state, self.snapshot()) };
        Status::Ok
    }

    /// # Safety
    /// `state` must be null or a pointer this library may read as a state.
    pub unsafe fn set_fmu_state(&mut self, function: &str, state: *mut c_void) -> Status {
        // SAFETY: by this function's contract `state` is null or readable as a state.
        let Some(snapshot) = (unsafe { own_snapshot(state) }) else {
            return self.fail(function, "FMUstate is NULL or not a state of this library");
        };
        if snapshot.guid != self.guid {
            return self.fail(function, "the state belongs to another model");
        }
        self.machine = snapshot.machine.clone();
        self.running = snapshot.running.as_ref().map(|r| r.boxed_clone());
        self.outputs_fresh = false;
        Status::Ok
    }

    /// # Safety
    /// `state` must be null or point to null or to a state of this library.
    pub unsafe fn free_fmu_state(&mut self, function: &str, state: *mut *mut c_void) -> Status {
        // SAFETY: `state` is not null (checked first) and, by this function's contract,
        // readable.
        if state.is_null() || unsafe { (*state).is_null() } {
            return Status::Ok;
        }
        // SAFETY: `state` is readable (above) and `*state`, by this function's contract, a
        // state of this library.
        if unsafe { own_snapshot(*state) }.is_none() {
            return self.fail(function, "not a state of this library");
        }
        // SAFETY: by this function's contract `*state` is a state of this library: a
        // Box<Snapshot> that store leaked with Box::into_raw and no one has freed. It is freed
        // once here, and `*state` nulled next.
        drop(unsafe { Box::from_raw(*state as *mut Snapshot) });
        // SAFETY: `state` is not null and, by this function's contract, writable.
        unsafe { *state = null_mut() };
        Status::Ok
    }

    /// # Safety
    /// `state` as for [`Instance::set_fmu_state`]; `size` null or writable.
    pub unsafe fn serialized_size(&mut self, function: &str, state: *mut c_void, size: *mut usize) -> Status {
        // SAFETY: by this function's contract `state` is null or readable as a state.
        let snapshot = unsafe { own_snapshot(state) };
        let (Some(snapshot), false) = (snapshot, size.is_null()) else {
            return self.fail(function, "FMUstate or size is NULL or foreign");
        };
        // SAFETY: `size` is not null (checked above) and, by this function's contract, writable.
        unsafe { *size = serialized(snapshot).len() };
        Status::Ok
    }

    /// # Safety
    /// `state` as for [`Instance::set_fmu_state`]; `bytes` null or holding `size` bytes.
    pub unsafe fn serialize_state(
        &mut self,
        function: &str,
        state: *mut c_void,
        bytes: *mut u8,
        size: usize,
    ) -> Status {
        // SAFETY: by this function's contract `state` is null or readable as a state.
        let snapshot = unsafe { own_snapshot(state) };
        // SAFETY: by this function's contract `bytes` is null or holds `size` writable bytes.
        let out = unsafe { slice_mut(bytes, size) };
        let (Some(snapshot), Some(out)) = (snapshot, out) else {
            return self.fail(function, "FMUstate or serializedState is NULL or foreign");
        };
        let data = serialized(snapshot);
        if data.len() != size {
            return self.fail(
                function,
                &format!(
                    "size = {size}, but the state takes {} bytes (SerializedFMUstateSize)",
                    data.len()
                ),
            );
        }
        out.copy_from_slice(data);
        Status::Ok
    }

    /// # Safety
    /// `bytes` null or holding `size` bytes; `state` as for [`Instance::get_fmu_state`].
    pub unsafe fn deserialize_state(
        &mut self,
        function: &str,
        bytes: *const u8,
        size: usize,
        state: *mut *mut c_void,
    ) -> Status {
        // SAFETY: by this function's contract `bytes` is null or holds `size` bytes.
        let data = unsafe { slice(bytes, size) };
        let (Some(data), false) = (data, state.is_null()) else {
            return self.fail(function, "serializedState or FMUstate is NULL");
        };
        match self.deserialize(data) {
            Ok(snapshot) => {
                // SAFETY: `state` is not null (checked above) and, by this function's contract,
                // points to null or to a state of this library.
                unsafe { store(state, snapshot) };
                Status::Ok
            }
            Err(reason) => self.fail(function, &format!("rejected: {reason}")),
        }
    }
}
