//! Thread priorities for a busy machine: the control loop's thread at real-time priority
//! (`SCHED_FIFO`), helper threads (the field view's server) at a lower one (`nice`), so that
//! other programs on the computer (a browser drawing the view, a build) take the cores from
//! them and not from the loop.
//!
//! Each call changes the calling thread only (Linux keeps policy and nice value per thread)
//! and never panics: where the system refuses (no `CAP_SYS_NICE`, an `RLIMIT_RTPRIO` of 0,
//! another operating system) it returns a [`SchedError`] that says what to do, and the thread
//! keeps its priority.
//!
//! ```
//! use sslplan_ssl::sched;
//! // Lowering one's own priority is always allowed on Linux.
//! # #[cfg(target_os = "linux")]
//! sched::lower_priority(5).unwrap();
//! // An out-of-range real-time priority is refused before the system is asked.
//! assert!(sched::realtime(0).is_err());
//! ```

/// Lowest and highest `SCHED_FIFO` priority accepted (Linux's range; the message of
/// [`SchedError::Range`] names them).
pub const RT_PRIORITY_RANGE: (i32, i32) = (1, 99);

/// Why a priority could not be set.
#[derive(Debug, thiserror::Error)]
pub enum SchedError {
    /// The priority is out of range.
    #[error("real-time priority must be in 1..=99, got {0}")]
    Range(i32),
    /// The system refused.
    #[error("{what} refused by the system ({source}); running at normal priority (allow it with `sudo setcap cap_sys_nice+ep` on the program, or an rtprio limit in /etc/security/limits.conf)")]
    Refused {
        /// What was asked.
        what: String,
        /// The system's error.
        source: std::io::Error,
    },
    /// Not available on this operating system.
    #[error("{0} is only available on Linux; running at normal priority")]
    Unsupported(String),
}

/// Runs the calling thread under `SCHED_FIFO` at `priority` (1..=99): it runs whenever it is
/// ready, ahead of every normal thread of the machine.
pub fn realtime(priority: i32) -> Result<(), SchedError> {
    if !(RT_PRIORITY_RANGE.0..=RT_PRIORITY_RANGE.1).contains(&priority) {
        return Err(SchedError::Range(priority));
    }
    let what = format!("SCHED_FIFO priority {priority}");
    #[cfg(target_os = "linux")]
    {
        let param = libc::sched_param {
            sched_priority: priority,
        };
        // SAFETY: `param` is a valid sched_param; pid 0 is the calling thread.
        let r = unsafe { libc::sched_setscheduler(0, libc::SCHED_FIFO, &param) };
        refused_unless_zero(r, &what)
    }
    #[cfg(not(target_os = "linux"))]
    Err(SchedError::Unsupported(what))
}

/// Runs the calling thread under the normal policy with nice value `nice` (0..=19 lowers
/// it): threads that must not compete with the control loop. Also undoes a real-time
/// policy inherited from the thread that spawned it.
pub fn lower_priority(nice: i32) -> Result<(), SchedError> {
    let what = format!("nice {nice}");
    #[cfg(target_os = "linux")]
    {
        let param = libc::sched_param { sched_priority: 0 };
        // SAFETY: `param` is a valid sched_param; pid 0 is the calling thread.
        if unsafe { libc::sched_getscheduler(0) } != libc::SCHED_OTHER {
            // SAFETY: as above.
            let r = unsafe { libc::sched_setscheduler(0, libc::SCHED_OTHER, &param) };
            refused_unless_zero(r, &what)?;
        }
        // SAFETY: gettid has no preconditions; setpriority on a thread id sets that
        // thread's nice value (Linux).
        let r = unsafe {
            let tid = libc::gettid();
            libc::setpriority(libc::PRIO_PROCESS, tid as libc::id_t, nice)
        };
        refused_unless_zero(r, &what)
    }
    #[cfg(not(target_os = "linux"))]
    Err(SchedError::Unsupported(what))
}

/// A system call's result `r` (0 on success) as a result, with the OS error when refused.
#[cfg(target_os = "linux")]
fn refused_unless_zero(r: libc::c_int, what: &str) -> Result<(), SchedError> {
    if r == 0 {
        return Ok(());
    }
    // errno first, before anything else can touch it.
    let source = std::io::Error::last_os_error();
    Err(SchedError::Refused {
        what: what.to_owned(),
        source,
    })
}

/// The calling thread's scheduling, for reports: `"SCHED_FIFO 10"` or `"normal, nice 0"`.
pub fn describe() -> String {
    #[cfg(target_os = "linux")]
    {
        let mut param = libc::sched_param { sched_priority: 0 };
        // SAFETY: pid 0 is the calling thread; `param` is a valid out pointer.
        let policy = unsafe { libc::sched_getscheduler(0) };
        if policy == libc::SCHED_FIFO || policy == libc::SCHED_RR {
            unsafe { libc::sched_getparam(0, &mut param) };
            let name = if policy == libc::SCHED_FIFO {
                "SCHED_FIFO"
            } else {
                "SCHED_RR"
            };
            return format!("{name} {}", param.sched_priority);
        }
        // SAFETY: as in `lower_priority`.
        let nice = unsafe { libc::getpriority(libc::PRIO_PROCESS, libc::gettid() as libc::id_t) };
        format!("normal, nice {nice}")
    }
    #[cfg(not(target_os = "linux"))]
    "normal".to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Out-of-range priorities are refused without asking the system, with the range in
    /// the message.
    #[test]
    fn out_of_range_is_an_error_not_a_panic() {
        for p in [0, -1, 100, i32::MIN, i32::MAX] {
            let e = realtime(p).unwrap_err();
            assert!(matches!(e, SchedError::Range(q) if q == p), "{e}");
            assert!(e.to_string().contains("1..=99"), "{e}");
        }
    }

    /// A thread of its own lowers its priority and says so; the test thread is untouched.
    #[cfg(target_os = "linux")]
    #[test]
    fn lowering_changes_only_the_calling_thread() {
        let before = describe();
        let inside = std::thread::spawn(|| {
            lower_priority(7).unwrap();
            describe()
        })
        .join()
        .unwrap();
        assert_eq!(inside, "normal, nice 7");
        assert_eq!(describe(), before);
    }

    /// Real time, where the system allows it, shows in `describe`; where it refuses, the
    /// error names what was asked and the thread keeps its policy.
    #[cfg(target_os = "linux")]
    #[test]
    fn realtime_is_set_or_refused_cleanly() {
        let (r, d) = std::thread::spawn(|| (realtime(3), describe()))
            .join()
            .unwrap();
        match r {
            Ok(()) => assert_eq!(d, "SCHED_FIFO 3"),
            Err(e) => {
                assert!(e.to_string().contains("SCHED_FIFO priority 3"), "{e}");
                assert!(d.starts_with("normal"), "{d}");
            }
        }
    }
}
