//! Stopping a run from outside: Ctrl-C (SIGINT), SIGTERM (what batch schedulers send before
//! they kill a job) and SIGHUP (a closed terminal) all set one flag; the run then finishes
//! its chunk, writes its checkpoint and summary, and the command exits with status 130
//! ([`INTERRUPTED`]), whichever of the three signals it was.

use std::process::ExitCode;
use std::sync::atomic::AtomicBool;
use std::sync::{Arc, OnceLock};

/// Exit status of a run or study stopped by SIGINT, SIGTERM or SIGHUP (128 + SIGINT).
pub const INTERRUPTED: u8 = 130;

/// The flag the three signals set (the handler is installed on the first call).
pub fn interrupt_flag() -> Arc<AtomicBool> {
    static FLAG: OnceLock<Arc<AtomicBool>> = OnceLock::new();
    Arc::clone(FLAG.get_or_init(|| {
        let flag = Arc::new(AtomicBool::new(false));
        let set = Arc::clone(&flag);
        // The `termination` feature makes the handler cover SIGTERM and SIGHUP too.
        let _ = ctrlc::set_handler(move || set.store(true, std::sync::atomic::Ordering::Relaxed));
        flag
    }))
}

/// The exit code of a run that was or was not interrupted.
pub fn exit_code(interrupted: bool) -> ExitCode {
    if interrupted {
        ExitCode::from(INTERRUPTED)
    } else {
        ExitCode::SUCCESS
    }
}
