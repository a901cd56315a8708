//! Stop requests: Ctrl-C at a terminal and the `SIGTERM` that schedulers (Slurm, Kubernetes,
//! `timeout`) send. The first one asks the running command to stop and report what it has; a
//! second one, of any of these signals, ends the process at once.

use anyhow::Context;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

/// Installs the handlers and returns the flag that the first `SIGINT`, `SIGTERM` or `SIGQUIT`
/// sets. Once it is set, the next such signal exits the process with status 128 + the signal
/// number (130 for `SIGINT`, 143 for `SIGTERM`), as a shell reports a process the signal ended.
pub fn stop_flag() -> anyhow::Result<Arc<AtomicBool>> {
    let flag = Arc::new(AtomicBool::new(false));
    for &signal in signal_hook::consts::TERM_SIGNALS {
        // Registered first, so it reads the flag before the second handler sets it: the first
        // signal only sets the flag, any later one exits.
        signal_hook::flag::register_conditional_shutdown(signal, 128 + signal, flag.clone())
            .with_context(|| format!("installing the handler of signal {signal}"))?;
        signal_hook::flag::register(signal, flag.clone())
            .with_context(|| format!("installing the handler of signal {signal}"))?;
    }
    Ok(flag)
}
