//! The calling thread's CPU time: the time the thread itself ran, without the time the system
//! ran anything else on its core. Beside a step's wall time it tells a slow step from one the
//! thread was preempted in.

/// The calling thread's CPU clock (s) from an arbitrary origin, where the platform has one
/// (`clock_gettime(CLOCK_THREAD_CPUTIME_ID)` on Linux); `None` elsewhere.
#[must_use]
pub fn thread_cpu_seconds() -> Option<f64> {
    #[cfg(target_os = "linux")]
    {
        let t = rustix::time::clock_gettime(rustix::time::ClockId::ThreadCPUTime);
        #[allow(clippy::cast_precision_loss)]
        Some(t.tv_sec as f64 + t.tv_nsec as f64 * 1e-9)
    }
    #[cfg(not(target_os = "linux"))]
    {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The clock advances with the thread's work and not while it sleeps.
    #[test]
    #[cfg(target_os = "linux")]
    fn counts_work_and_not_sleep() {
        let start = thread_cpu_seconds().unwrap_or_default();
        std::thread::sleep(std::time::Duration::from_millis(50));
        let slept = thread_cpu_seconds().unwrap_or_default() - start;
        let mut x = 1.0_f64;
        let busy_from = std::time::Instant::now();
        while busy_from.elapsed().as_millis() < 50 {
            x = std::hint::black_box(x * 1.000_000_1);
        }
        let worked = thread_cpu_seconds().unwrap_or_default() - start - slept;
        assert!(slept < 0.02, "slept 50 ms, the clock moved {slept} s");
        assert!(worked > 0.01, "worked 50 ms, the clock moved {worked} s");
    }
}
