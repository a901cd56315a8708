//! Running one child process (an `nrr solve`): its output, exit status, wall time, CPU time
//! and peak memory, with a hard time limit.

use crate::error::BenchError;
use std::io::Read;
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// How often [`run_child`] samples the child's resident-size high-water mark.
pub const SAMPLE_EVERY: Duration = Duration::from_millis(20);

/// What a finished child process left behind.
#[derive(Debug, Clone, PartialEq)]
pub struct ChildOutcome {
    /// Its exit code, `None` when a signal ended it.
    pub exit_code: Option<i32>,
    /// The signal that ended it, if one did.
    pub signal: Option<i32>,
    /// Whether the time limit passed and the child was killed.
    pub timed_out: bool,
    /// Everything it wrote to standard output.
    pub stdout: Vec<u8>,
    /// Everything it wrote to standard error.
    pub stderr: Vec<u8>,
    /// Wall-clock seconds from spawning to exit.
    pub wall_s: f64,
    /// User + system CPU seconds, where the platform reports them.
    pub cpu_s: Option<f64>,
    /// Peak resident set size of the child's own program in KiB: its `VmHWM` (Linux), read
    /// from `/proc` right after the start and then every [`SAMPLE_EVERY`] until it exits.
    /// Exact unless the peak falls in the last interval before exit; `None` where `/proc` has
    /// no such line or the child ended before the first sample.
    pub peak_rss_kib: Option<u64>,
    /// `ru_maxrss` of `wait4` in KiB: never below the true peak, but on Linux it also counts
    /// the resident size of the parent image the child was started from before `exec` (the
    /// `nrr bench` process, some MiB), so it is only an upper bound for small runs.
    pub maxrss_kib: Option<u64>,
}

impl ChildOutcome {
    /// Whether it exited with status 0.
    pub fn success(&self) -> bool {
        self.exit_code == Some(0) && !self.timed_out
    }

    /// How it ended, for error messages.
    pub fn describe(&self) -> String {
        if self.timed_out {
            return "killed after its time limit".into();
        }
        match (self.exit_code, self.signal) {
            (Some(code), _) => format!("exited with status {code}"),
            (None, Some(sig)) => format!("ended by signal {sig}"),
            (None, None) => "ended".into(),
        }
    }
}

/// How the child ended, from the wait call.
struct Waited {
    exit_code: Option<i32>,
    signal: Option<i32>,
    cpu_s: Option<f64>,
    maxrss_kib: Option<u64>,
}

fn read_all(mut r: impl Read) -> Vec<u8> {
    let mut buf = Vec::new();
    let _ = r.read_to_end(&mut buf);
    buf
}

/// Runs `command` to completion with standard input closed and both output streams captured.
/// When it is still running after `limit` it is killed (`SIGKILL`, Unix only) and
/// [`ChildOutcome::timed_out`] is set. Once `cancel` is set, the child is sent one `SIGTERM`
/// (Unix only) and then waited for as before. On Linux the child also gets `SIGTERM` when the
/// thread that started it dies (e.g. `nrr bench` killed with `SIGKILL`), so that no orphaned
/// run goes on using the machine.
pub fn run_child(
    mut command: Command,
    limit: Duration,
    cancel: Option<&AtomicBool>,
) -> Result<ChildOutcome, BenchError> {
    command
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    imp::end_with_parent(&mut command);
    let start = Instant::now();
    let mut child = command
        .spawn()
        .map_err(|e| BenchError::Process(format!("starting {command:?}: {e}")))?;
    let stdout = child.stdout.take().expect("stdout is piped");
    let stderr = child.stderr.take().expect("stderr is piped");
    let pid = child.id();
    let (done_tx, done_rx) = mpsc::channel::<()>();

    std::thread::scope(|scope| {
        let out = scope.spawn(move || read_all(stdout));
        let err = scope.spawn(move || read_all(stderr));
        // The watchdog samples the child's memory and kills it at the limit. It is stopped
        // after the child has exited but before it is reaped, so it never touches a reused
        // process id.
        let watchdog = scope.spawn(move || {
            let deadline = start + limit;
            let mut peak: Option<u64> = None;
            let mut cancelled = false;
            loop {
                if let Some(kib) = imp::high_water_kib(pid) {
                    peak = Some(peak.map_or(kib, |p| p.max(kib)));
                }
                let now = Instant::now();
                if now >= deadline {
                    imp::kill(pid);
                    return (true, peak);
                }
                if !cancelled && cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
                    imp::terminate(pid);
                    cancelled = true;
                }
                match done_rx.recv_timeout(SAMPLE_EVERY.min(deadline - now)) {
                    Err(mpsc::RecvTimeoutError::Timeout) => continue,
                    _ => return (false, peak),
                }
            }
        });
        let (mut timed_out, mut peak_rss_kib) = (false, None);
        let waited = imp::wait(&mut child, || {
            let _ = done_tx.send(());
            (timed_out, peak_rss_kib) = watchdog.join().unwrap_or((false, None));
        });
        let wall_s = start.elapsed().as_secs_f64();
        let stdout = out.join().unwrap_or_default();
        let stderr = err.join().unwrap_or_default();
        let waited =
            waited.map_err(|e| BenchError::Process(format!("waiting for {command:?}: {e}")))?;
        Ok(ChildOutcome {
            exit_code: waited.exit_code,
            signal: waited.signal,
            timed_out,
            stdout,
            stderr,
            wall_s,
            cpu_s: waited.cpu_s,
            peak_rss_kib,
            maxrss_kib: waited.maxrss_kib,
        })
    })
}

#[cfg(unix)]
mod imp {
    use super::Waited;
    use std::io;
    use std::process::Child;

    pub(super) fn kill(pid: u32) {
        // SAFETY: plain system call; the child has not been reaped yet (see `wait`), so the id
        // still names it.
        unsafe {
            libc::kill(pid as libc::pid_t, libc::SIGKILL);
        }
    }

    /// Asks the child to stop (`SIGTERM`); same safety argument as [`kill`].
    pub(super) fn terminate(pid: u32) {
        // SAFETY: as in `kill`.
        unsafe {
            libc::kill(pid as libc::pid_t, libc::SIGTERM);
        }
    }

    /// Linux: the child gets `SIGTERM` when the thread that spawned it dies.
    pub(super) fn end_with_parent(command: &mut std::process::Command) {
        #[cfg(target_os = "linux")]
        {
            use std::os::unix::process::CommandExt as _;
            // SAFETY: the closure runs in the forked child before `exec` and only makes one
            // async-signal-safe system call.
            unsafe {
                command.pre_exec(|| {
                    if libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGTERM) == -1 {
                        return Err(std::io::Error::last_os_error());
                    }
                    Ok(())
                });
            }
        }
        #[cfg(not(target_os = "linux"))]
        let _ = command;
    }

    fn seconds(t: libc::timeval) -> f64 {
        t.tv_sec as f64 + t.tv_usec as f64 * 1e-6
    }

    /// Waits until the child has exited (leaving it unreaped), calls `before_reap`, then reaps
    /// it with `wait4` to read its resource usage.
    pub(super) fn wait(child: &mut Child, before_reap: impl FnOnce()) -> io::Result<Waited> {
        let pid = child.id() as libc::pid_t;
        loop {
            // SAFETY: `info` is a valid out-pointer; WNOWAIT leaves the child waitable.
            let mut info: libc::siginfo_t = unsafe { std::mem::zeroed() };
            let r = unsafe {
                libc::waitid(
                    libc::P_PID,
                    pid as libc::id_t,
                    &mut info,
                    libc::WEXITED | libc::WNOWAIT,
                )
            };
            if r == 0 {
                break;
            }
            let e = io::Error::last_os_error();
            if e.kind() != io::ErrorKind::Interrupted {
                return Err(e);
            }
        }
        before_reap();
        let mut status: libc::c_int = 0;
        // SAFETY: an all-zero rusage is a valid value; both pointers are valid out-pointers.
        let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
        loop {
            let r = unsafe { libc::wait4(pid, &mut status, 0, &mut usage) };
            if r == pid {
                break;
            }
            let e = io::Error::last_os_error();
            if e.kind() != io::ErrorKind::Interrupted {
                return Err(e);
            }
        }
        // ru_maxrss is in KiB on Linux and the BSDs, in bytes on macOS.
        let maxrss = usage.ru_maxrss.max(0) as u64;
        let peak = if cfg!(target_os = "macos") {
            maxrss / 1024
        } else {
            maxrss
        };
        Ok(Waited {
            exit_code: libc::WIFEXITED(status).then(|| libc::WEXITSTATUS(status)),
            signal: libc::WIFSIGNALED(status).then(|| libc::WTERMSIG(status)),
            cpu_s: Some(seconds(usage.ru_utime) + seconds(usage.ru_stime)),
            maxrss_kib: Some(peak),
        })
    }

    /// `VmHWM` of a running (or not yet reaped) process in KiB, from `/proc/PID/status`.
    #[cfg(target_os = "linux")]
    pub(super) fn high_water_kib(pid: u32) -> Option<u64> {
        let status = std::fs::read_to_string(format!("/proc/{pid}/status")).ok()?;
        let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
        line.split_whitespace().nth(1)?.parse().ok()
    }

    #[cfg(not(target_os = "linux"))]
    pub(super) fn high_water_kib(_pid: u32) -> Option<u64> {
        None
    }
}

#[cfg(not(unix))]
mod imp {
    use super::Waited;
    use std::io;
    use std::process::Child;

    pub(super) fn kill(_pid: u32) {}

    pub(super) fn terminate(_pid: u32) {}

    pub(super) fn end_with_parent(_command: &mut std::process::Command) {}

    pub(super) fn high_water_kib(_pid: u32) -> Option<u64> {
        None
    }

    pub(super) fn wait(child: &mut Child, before_reap: impl FnOnce()) -> io::Result<Waited> {
        let status = child.wait()?;
        before_reap();
        Ok(Waited {
            exit_code: status.code(),
            signal: None,
            cpu_s: None,
            maxrss_kib: None,
        })
    }
}

#[cfg(all(test, unix))]
mod tests {
    use super::*;

    fn sh(script: &str) -> Command {
        let mut c = Command::new("sh");
        c.args(["-c", script]);
        c
    }

    #[test]
    fn captures_output_status_and_usage() {
        let out = run_child(
            sh("echo out; echo err >&2; exit 3"),
            Duration::from_secs(30),
            None,
        )
        .unwrap();
        assert_eq!(out.stdout, b"out\n");
        assert_eq!(out.stderr, b"err\n");
        assert_eq!(out.exit_code, Some(3));
        assert!(!out.success() && !out.timed_out);
        assert!(out.maxrss_kib.unwrap() > 0);
        assert!(out.cpu_s.is_some());
    }

    #[test]
    fn measures_the_child_memory() {
        // A child that touches ~64 MiB reports at least that much.
        let script = "x=$(head -c 67108864 /dev/zero | tr '\\0' 'a'); echo ${#x}";
        let out = run_child(sh(script), Duration::from_secs(60), None).unwrap();
        assert!(out.success(), "{}", out.describe());
        assert!(out.maxrss_kib.unwrap() >= 64 * 1024, "{:?}", out.maxrss_kib);
        #[cfg(target_os = "linux")]
        {
            let peak = out.peak_rss_kib.expect("sampled");
            assert!(peak >= 64 * 1024, "{peak}");
            // The kernel's RSS counters are cached per CPU, so a sample can run a little ahead
            // of the exit-time `ru_maxrss` (seen once on a loaded machine): allow 2 MiB.
            let maxrss = out.maxrss_kib.unwrap();
            assert!(
                peak <= maxrss + 2048,
                "sampled {peak} KiB, ru_maxrss {maxrss} KiB"
            );
        }
    }

    #[test]
    fn kills_after_the_limit() {
        let out = run_child(sh("exec sleep 30"), Duration::from_millis(200), None).unwrap();
        assert!(out.timed_out);
        assert_eq!(out.signal, Some(libc::SIGKILL));
        assert!(out.wall_s < 10.0);
        assert!(!out.success());
    }

    #[test]
    fn a_cancel_sends_sigterm_and_waits_for_the_child() {
        let cancel = AtomicBool::new(false);
        let out = std::thread::scope(|scope| {
            let run = scope.spawn(|| {
                // The child handles SIGTERM itself and still gets to print and exit.
                let script = "trap 'echo stopped; exit 0' TERM; sleep 30 >/dev/null 2>&1 & wait";
                run_child(sh(script), Duration::from_secs(60), Some(&cancel))
            });
            std::thread::sleep(Duration::from_millis(300));
            cancel.store(true, Ordering::Relaxed);
            run.join().unwrap().unwrap()
        });
        assert!(!out.timed_out);
        assert_eq!(out.stdout, b"stopped\n");
        assert!(out.success());
        assert!(out.wall_s < 20.0, "{}", out.wall_s);
    }

    #[cfg(target_os = "linux")]
    #[test]
    fn the_child_gets_sigterm_when_its_starting_thread_dies() {
        // A thread starts a long child and then dies without waiting for it (as a killed
        // `nrr bench` would).
        let pid = std::thread::spawn(|| {
            let mut command = sh("exec sleep 30");
            imp::end_with_parent(&mut command);
            let child = command.spawn().unwrap();
            let pid = child.id() as i32;
            std::mem::forget(child);
            pid
        })
        .join()
        .unwrap();
        // The child got SIGTERM and ended: reap it and read how.
        let mut status = 0;
        // SAFETY: a plain wait for our own child.
        let r = unsafe { libc::waitpid(pid, &mut status, 0) };
        assert_eq!(r, pid);
        assert!(libc::WIFSIGNALED(status), "status {status}");
        assert_eq!(libc::WTERMSIG(status), libc::SIGTERM);
    }
}
