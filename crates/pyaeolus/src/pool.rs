//! The worker threads of this process.
//!
//! Threads do not survive `fork()`. Gymnasium's async vector env builds one environment in
//! the parent (for its spaces) and then forks its workers: a child that found the parent's
//! pool would wait forever for threads that are not there. So each process builds its own
//! pool on first use, and a forked child, seeing another process id, builds a fresh one.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, PoisonError};

use pyo3::prelude::*;
use rayon::ThreadPool;

/// Threads of the pool to build; 0: one per core.
static THREADS: AtomicUsize = AtomicUsize::new(0);

/// The pool and the process that built it. Taken only while holding the GIL, so no fork
/// (which needs the GIL in a Python program) can happen while it is locked.
static POOL: Mutex<Option<(u32, Arc<ThreadPool>)>> = Mutex::new(None);

fn pool() -> PyResult<Arc<ThreadPool>> {
    let pid = std::process::id();
    let mut slot = POOL.lock().unwrap_or_else(PoisonError::into_inner);
    if let Some((owner, pool)) = slot.as_ref() {
        if *owner == pid {
            return Ok(pool.clone());
        }
    }
    // A parent's pool after a fork: its threads are gone, so it is forgotten, not dropped
    // (dropping would signal threads that do not exist).
    if let Some(stale) = slot.take() {
        std::mem::forget(stale);
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(THREADS.load(Ordering::Relaxed))
        .build()
        .map(Arc::new)
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
    *slot = Some((pid, pool.clone()));
    Ok(pool)
}

/// Runs `f` on this process's pool with the GIL released.
pub fn run<R: Send>(py: Python<'_>, f: impl FnOnce() -> R + Send) -> PyResult<R> {
    let pool = pool()?;
    Ok(py.detach(|| pool.install(f)))
}

/// Sets the number of threads (0: one per core) of the pools built from now on, and
/// replaces this process's pool.
pub fn set_threads(threads: usize) {
    THREADS.store(threads, Ordering::Relaxed);
    let mut slot = POOL.lock().unwrap_or_else(PoisonError::into_inner);
    *slot = None;
}
