//! The rayon pools evaluations run on: one default pool (size set by
//! `set_threads`, default all cores) and one cached pool per explicit
//! `threads=` count. Results never depend on the pool size.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use rayon::ThreadPool;
use std::collections::HashMap;
use std::sync::{Arc, Mutex, PoisonError};

/// Largest accepted thread count.
const MAX_THREADS: usize = 1024;

struct Pools {
    default: usize,
    by_size: HashMap<usize, Arc<ThreadPool>>,
}

static POOLS: Mutex<Option<Pools>> = Mutex::new(None);

fn cores() -> usize {
    std::thread::available_parallelism().map_or(1, std::num::NonZero::get)
}

fn check(n: usize) -> PyResult<usize> {
    if n > MAX_THREADS {
        return Err(PyValueError::new_err(format!(
            "threads = {n}: at most {MAX_THREADS} (0 = all cores)"
        )));
    }
    Ok(if n == 0 { cores() } else { n })
}

/// The pool for `threads` (None: the default size).
pub fn pool(threads: Option<usize>) -> PyResult<Arc<ThreadPool>> {
    let mut g = POOLS.lock().unwrap_or_else(PoisonError::into_inner);
    let pools = g.get_or_insert_with(|| Pools {
        default: cores(),
        by_size: HashMap::new(),
    });
    let n = match threads {
        Some(t) => check(t)?,
        None => pools.default,
    };
    if let Some(p) = pools.by_size.get(&n) {
        return Ok(p.clone());
    }
    let p = rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .thread_name(|i| format!("proctex-{i}"))
        .build()
        .map_err(|e| PyValueError::new_err(format!("cannot start {n} threads: {e}")))?;
    let p = Arc::new(p);
    pools.by_size.insert(n, p.clone());
    Ok(p)
}

/// Sets the default number of evaluation threads (0 = all cores) and
/// returns the previous one.
#[pyfunction]
pub fn set_threads(threads: usize) -> PyResult<usize> {
    let n = check(threads)?;
    let mut g = POOLS.lock().unwrap_or_else(PoisonError::into_inner);
    let pools = g.get_or_insert_with(|| Pools {
        default: cores(),
        by_size: HashMap::new(),
    });
    let prev = pools.default;
    pools.default = n;
    // Keep at most the default pool and a few others alive.
    if pools.by_size.len() > 8 {
        pools.by_size.retain(|&k, _| k == n);
    }
    Ok(prev)
}

/// The default number of evaluation threads.
#[pyfunction]
pub fn get_threads() -> usize {
    let g = POOLS.lock().unwrap_or_else(PoisonError::into_inner);
    g.as_ref().map_or_else(cores, |p| p.default)
}
