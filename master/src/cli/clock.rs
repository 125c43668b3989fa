//! The CPU time the run summaries report beside the wall time: on a shared machine the wall
//! time also measures the neighbours, and the benchmarks compare CPU times.

use std::time::Duration;

/// CPU time (user + system) used by this process so far, where the system tells.
#[cfg(unix)]
pub fn process_cpu_time() -> Option<Duration> {
    use nix::time::{ClockId, clock_gettime};
    let t = clock_gettime(ClockId::CLOCK_PROCESS_CPUTIME_ID).ok()?;
    Some(Duration::new(
        u64::try_from(t.tv_sec()).ok()?,
        u32::try_from(t.tv_nsec()).ok()?,
    ))
}

#[cfg(not(unix))]
pub fn process_cpu_time() -> Option<Duration> {
    None
}

/// Runs `f` and returns its result with the CPU time it took, where the system tells.
pub fn cpu_time_of<T>(f: impl FnOnce() -> T) -> (T, Option<Duration>) {
    let before = process_cpu_time();
    let value = f();
    let spent = before
        .zip(process_cpu_time())
        .map(|(a, b)| b.saturating_sub(a));
    (value, spent)
}

/// ` and 0.012345 s CPU time` for a summary line, or nothing where it is unknown. Six decimals:
/// the benchmarks read it back.
pub fn cpu_suffix(spent: Option<Duration>) -> String {
    spent.map_or(String::new(), |d| {
        format!(" and {:.6} s CPU time", d.as_secs_f64())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn busy_work_takes_cpu_time_and_it_is_reported_in_seconds() {
        let (sum, spent) = cpu_time_of(|| (0..2_000_000u64).map(std::hint::black_box).sum::<u64>());
        assert_eq!(sum, 1_999_999 * 2_000_000 / 2);
        let spent = spent.expect("unix has a process CPU clock");
        assert!(spent > Duration::ZERO);
        let suffix = cpu_suffix(Some(spent));
        assert!(
            suffix.starts_with(" and ") && suffix.ends_with(" s CPU time"),
            "{suffix}"
        );
        assert_eq!(cpu_suffix(None), "");
    }
}
