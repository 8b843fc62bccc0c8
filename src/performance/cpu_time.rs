//! The CPU time this process has used: user plus system seconds of all its threads
//! (`getrusage(RUSAGE_SELF)`), so that the cost of work done in the process (`verify::run`)
//! is the difference of two readings, whatever the number of threads and the other load of
//! the machine.

/// User plus system CPU seconds of this process so far, all threads; `None` if the system
/// call fails.
pub fn process_cpu_seconds() -> Option<f64> {
    let mut usage = std::mem::MaybeUninit::<libc::rusage>::zeroed();
    // SAFETY: `usage` points to writable memory of the size of `rusage`, which `getrusage`
    // fills on success (return 0); it is read only then.
    let usage = unsafe {
        if libc::getrusage(libc::RUSAGE_SELF, usage.as_mut_ptr()) != 0 {
            return None;
        }
        usage.assume_init()
    };
    let seconds = |t: libc::timeval| t.tv_sec as f64 + t.tv_usec as f64 * 1e-6;
    Some(seconds(usage.ru_utime) + seconds(usage.ru_stime))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cpu_time_is_a_positive_count_that_never_goes_back() {
        let first = process_cpu_seconds().expect("getrusage");
        let second = process_cpu_seconds().expect("getrusage");
        assert!(first.is_finite() && first > 0.0, "{first}");
        assert!(second >= first, "{first} then {second}");
    }
}
