//! The one lock helper every thread of the node shares.

use std::sync::Mutex;

/// Locks, recovering the data of a poisoned lock (a panic elsewhere must not stop the loop).
pub fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|p| p.into_inner())
}
