//! Ctrl-C and SIGTERM for the long-running commands (`run`, `sweep`): the first signal cancels
//! the run in progress through its [`RunControl`] (the command then ends cleanly: a recording is
//! discarded, a sweep keeps its finished runs), a second one exits at once. The handler is
//! installed once per process; [`watch`] names the run it cancels.

use std::sync::atomic::Ordering;
use std::sync::{Arc, Mutex};
use voltwake_sim::runner::RunControl;

struct Watched {
    control: Arc<RunControl>,
    message: &'static str,
}

static CURRENT: Mutex<Option<Watched>> = Mutex::new(None);

fn install() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // ctrlc's `termination` feature: SIGINT, SIGTERM and SIGHUP
        let _ = ctrlc::set_handler(|| {
            let guard = CURRENT.lock().unwrap_or_else(|p| p.into_inner());
            match guard.as_ref() {
                Some(w) if !w.control.cancel.load(Ordering::Relaxed) => {
                    eprintln!("\ninterrupt: {}; Ctrl-C again to exit now", w.message);
                    w.control.cancel.store(true, Ordering::Relaxed);
                }
                _ => std::process::exit(130),
            }
        });
    });
}

/// Cancel `control` on the next signal, printing `message`.
pub fn watch(control: Arc<RunControl>, message: &'static str) {
    install();
    *CURRENT.lock().unwrap_or_else(|p| p.into_inner()) = Some(Watched { control, message });
}

/// Stop watching (a signal now exits at once).
pub fn unwatch() {
    *CURRENT.lock().unwrap_or_else(|p| p.into_inner()) = None;
}
