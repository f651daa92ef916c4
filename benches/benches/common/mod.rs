//! What the hexapod benches share: the clock. By default criterion's wall clock; with
//! `MICROKIN_BENCH_CLOCK=cpu`, the benchmark thread's own CPU time
//! (`CLOCK_THREAD_CPUTIME_ID`), which leaves out the time the thread waits for a core.
//! On a machine shared with other jobs (load above the core count) wall-clock medians grow
//! with the load; CPU-time medians stay close to an idle machine's (they keep the cache
//! and frequency effects of the other jobs). docs/benchmarks.md says which clock each row used.

use std::time::Duration;

use criterion::measurement::{Measurement, ValueFormatter, WallTime};

/// The benchmark thread's CPU time.
pub(crate) struct ThreadCpuTime {
    /// Only its formatter is used (durations print the same way).
    wall: WallTime,
}

fn thread_cpu_time() -> Duration {
    let t = rustix::time::clock_gettime(rustix::time::ClockId::ThreadCPUTime);
    Duration::new(
        u64::try_from(t.tv_sec).unwrap_or(0),
        u32::try_from(t.tv_nsec).unwrap_or(0),
    )
}

impl Measurement for ThreadCpuTime {
    type Intermediate = Duration;
    type Value = Duration;

    fn start(&self) -> Duration {
        thread_cpu_time()
    }
    fn end(&self, start: Duration) -> Duration {
        thread_cpu_time().saturating_sub(start)
    }
    fn add(&self, a: &Duration, b: &Duration) -> Duration {
        *a + *b
    }
    fn zero(&self) -> Duration {
        Duration::ZERO
    }
    fn to_f64(&self, value: &Duration) -> f64 {
        value.as_nanos() as f64
    }
    fn formatter(&self) -> &dyn ValueFormatter {
        self.wall.formatter()
    }
}

/// Whether `MICROKIN_BENCH_CLOCK=cpu` asks for the thread's CPU time.
pub(crate) fn cpu_clock() -> bool {
    std::env::var("MICROKIN_BENCH_CLOCK").is_ok_and(|v| v == "cpu")
}

/// `fn main` running `bench` (generic over the measurement) with criterion configured from
/// the command line, on the clock [`cpu_clock`] chooses.
macro_rules! bench_main {
    ($bench:ident) => {
        fn main() {
            if common::cpu_clock() {
                let mut c = criterion::Criterion::default()
                    .with_measurement(common::ThreadCpuTime::new())
                    .configure_from_args();
                $bench(&mut c);
                c.final_summary();
            } else {
                let mut c = criterion::Criterion::default().configure_from_args();
                $bench(&mut c);
                c.final_summary();
            }
        }
    };
}

impl ThreadCpuTime {
    /// The CPU-time clock.
    pub(crate) const fn new() -> Self {
        Self { wall: WallTime }
    }
}

impl Default for ThreadCpuTime {
    fn default() -> Self {
        Self::new()
    }
}
