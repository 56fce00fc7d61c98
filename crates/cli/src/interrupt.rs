//! Ctrl-C, SIGTERM and SIGHUP: the first asks the command to stop at its next step, finish
//! its recording and print what it did (with `"interrupted": true`); a second one ends the
//! process at once (its recording then keeps its last checkpoint, at most a second old).

use std::sync::atomic::{AtomicBool, Ordering};

static STOP: AtomicBool = AtomicBool::new(false);

/// The flag a simulating command polls every step, with the handler installed.
pub fn stop_flag() -> &'static AtomicBool {
    // Installing twice fails harmlessly (one command per process).
    let _ = ctrlc::set_handler(|| {
        if STOP.swap(true, Ordering::SeqCst) {
            std::process::exit(130);
        }
    });
    &STOP
}
