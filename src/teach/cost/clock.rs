//! The clocks the timed runs read. On one thread, the CPU time of the thread that runs
//! them: time the machine gives to its other work while the render waits is not counted,
//! so that a busy machine stretches the runs far less than it stretches the wall clock.
//! On more threads (or where the thread's clock cannot be read), wall-clock time.

use std::time::{Duration, Instant};

use serde::Serialize;

/// Which clock the timed runs read.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Clock {
    /// The CPU time of the one thread that runs the render (`CLOCK_THREAD_CPUTIME_ID`).
    ThreadCpu,
    /// Wall-clock time.
    Wall,
}

impl Clock {
    /// The clock for runs on `threads` threads: the thread's CPU time for one, when this
    /// system has it; else the wall clock.
    #[must_use]
    pub fn for_threads(threads: usize) -> Self {
        if threads == 1 && thread_cpu().is_some() {
            Self::ThreadCpu
        } else {
            Self::Wall
        }
    }

    /// The clock's name, as the table prints it.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::ThreadCpu => "CPU time of the timing thread",
            Self::Wall => "wall-clock time",
        }
    }

    /// A stopwatch started now, on this clock (for the thread's CPU time: of the calling
    /// thread, which must be the one that reads it).
    #[must_use]
    pub fn start(self) -> Stopwatch {
        Stopwatch {
            clock: self,
            wall: Instant::now(),
            cpu: thread_cpu().unwrap_or_default(),
        }
    }
}

/// A started [`Clock`].
#[derive(Clone, Copy, Debug)]
pub struct Stopwatch {
    clock: Clock,
    wall: Instant,
    cpu: Duration,
}

impl Stopwatch {
    /// The seconds since the stopwatch was started, on its clock.
    #[must_use]
    pub fn seconds(&self) -> f64 {
        match (self.clock, thread_cpu()) {
            (Clock::ThreadCpu, Some(now)) => now.saturating_sub(self.cpu).as_secs_f64(),
            _ => self.wall.elapsed().as_secs_f64(),
        }
    }
}

/// The CPU time the calling thread has used, if the system can say.
#[cfg(unix)]
fn thread_cpu() -> Option<Duration> {
    let t = rustix::time::clock_gettime(rustix::time::ClockId::ThreadCPUTime);
    let secs = u64::try_from(t.tv_sec).ok()?;
    let nanos = u32::try_from(t.tv_nsec).ok()?;
    Some(Duration::new(secs, nanos))
}

/// The CPU time the calling thread has used: not available here.
#[cfg(not(unix))]
fn thread_cpu() -> Option<Duration> {
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_thread_clock_counts_work_and_not_sleep() {
        let clock = Clock::for_threads(1);
        assert_eq!(Clock::for_threads(2), Clock::Wall);
        let watch = clock.start();
        std::thread::sleep(Duration::from_millis(60));
        let slept = watch.seconds();
        let mut x = 0u64;
        let busy = Instant::now();
        while busy.elapsed() < Duration::from_millis(60) {
            x = std::hint::black_box(x.wrapping_add(1));
        }
        let worked = watch.seconds() - slept;
        assert!(worked > 0.0 && worked.is_finite(), "{worked}");
        if clock == Clock::ThreadCpu {
            // Sleeping costs the thread next to no CPU time; the busy loop costs some.
            assert!(slept < 0.03, "{slept}");
        } else {
            assert!(slept >= 0.06, "{slept}");
        }
    }
}
