//! The calling thread's CPU time: the clock every planning and benchmark figure of sslplan
//! is quoted in next to the monotonic clock, since it does not grow while other processes
//! take the cores of a shared machine.

/// CPU time consumed by the calling thread so far (s); `None` where the platform has no
/// such clock.
pub fn thread_cpu_time() -> Option<f64> {
    #[cfg(unix)]
    {
        let mut ts = libc::timespec {
            tv_sec: 0,
            tv_nsec: 0,
        };
        // SAFETY: clock_gettime writes one timespec into the valid pointer we pass.
        let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
        if rc == 0 {
            return Some(ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9);
        }
    }
    None
}

/// [`thread_cpu_time`] in nanoseconds, `None` without such a clock.
pub fn thread_cpu_ns() -> Option<u64> {
    thread_cpu_time().map(|s| (s * 1e9).round() as u64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thread_cpu_time_grows_with_work_and_not_with_sleep() {
        let Some(t0) = thread_cpu_time() else {
            return; // no such clock on this platform: nothing to check
        };
        // Busy work: the clock must advance.
        let mut x = 0u64;
        let mut t1 = t0;
        while t1 - t0 < 1e-3 {
            for i in 0..10_000u64 {
                x = x.wrapping_mul(6364136223846793005).wrapping_add(i);
            }
            t1 = thread_cpu_time().unwrap();
        }
        std::hint::black_box(x);
        assert!(t1 > t0);
        // Sleeping: it must advance by far less than the sleep.
        std::thread::sleep(std::time::Duration::from_millis(50));
        let t2 = thread_cpu_time().unwrap();
        assert!(
            t2 - t1 < 0.025,
            "slept 50 ms, CPU clock advanced {} s",
            t2 - t1
        );
    }
}
