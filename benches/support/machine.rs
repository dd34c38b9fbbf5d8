//! The machine a measurement ran on, for the line every benchmark and the study print first.

/// CPU model (from /proc/cpuinfo), logical cores available, OS and architecture.
pub fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .map(|l| l.split(':').nth(1).unwrap_or("").trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let cores = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(0);
    format!("{cpu}, {cores} logical cores available, {} {}", std::env::consts::OS, std::env::consts::ARCH)
}
