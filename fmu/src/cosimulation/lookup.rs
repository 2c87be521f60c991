//! Value references to table indices for the getters and setters of both versions: a
//! reference that names no variable the call can use is logged and refused with Error.

use super::ffi::slice;
use super::instance::Instance;
use super::state::Status;
use crate::model::{LookupError, ModelInfo};

impl Instance {
    /// The table indices of `vrs`, each found by `find` (whose error is logged on Error).
    pub fn lookup(
        &self,
        function: &str,
        vrs: &[u32],
        find: impl Fn(&ModelInfo, u32) -> Result<usize, LookupError>,
    ) -> Result<Vec<usize>, Status> {
        vrs.iter()
            .map(|&vr| find(&self.info, vr).map_err(|why| self.fail(function, &why.to_string())))
            .collect()
    }

    /// Logs that the value-reference or value array is NULL, in the version's words.
    pub fn arrays_missing(&self, function: &str) -> Status {
        let (references, values) = self.version.array_names();
        self.fail(function, &format!("{references} or {values} is NULL"))
    }

    /// Ok for no value references, else Error: no variable is of the function's type, and
    /// `missing` says so for the first one.
    ///
    /// # Safety
    /// `vr` must be null or hold `nvr` elements.
    pub unsafe fn none_of(
        &self,
        function: &str,
        vr: *const u32,
        nvr: usize,
        missing: impl Fn(u32) -> LookupError,
    ) -> Status {
        // SAFETY: by this function's contract `vr` is null or holds `nvr` elements.
        match unsafe { slice(vr, nvr) } {
            Some([]) => Status::Ok,
            Some([first, ..]) => self.fail(function, &missing(*first).to_string()),
            None => {
                let (references, _) = self.version.array_names();
                self.fail(function, &format!("{references} is NULL"))
            }
        }
    }
}
