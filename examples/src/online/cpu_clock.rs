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

    /// The clock stands still while the thread sleeps, advances while it works, and never
    /// faster than the wall clock.
    #[test]
    #[cfg(target_os = "linux")]
    fn counts_work_and_not_sleep() {
        let clock = || thread_cpu_seconds().unwrap_or(f64::NAN);
        let start = clock();
        std::thread::sleep(std::time::Duration::from_millis(50));
        let slept = clock() - start;
        assert!(slept < 0.02, "slept 50 ms, the clock moved {slept} s");
        // Work until the clock has moved 20 ms (a minute of wall clock at most, however
        // loaded the machine).
        let (wall, from) = (std::time::Instant::now(), clock());
        let mut x = 1.0_f64;
        while clock() - from < 0.02 && wall.elapsed().as_secs() < 60 {
            x = std::hint::black_box(x * 1.000_000_1);
        }
        let worked = clock() - from;
        assert!(
            worked >= 0.02,
            "worked a minute, the clock moved {worked} s"
        );
        assert!(
            worked <= wall.elapsed().as_secs_f64() + 1e-3,
            "{worked} s of CPU time"
        );
    }
}
