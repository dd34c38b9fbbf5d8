//! Benchmark of the node's publishing path (`Streams`, with a history of the node's default size):
//! a long run published over TCP loopback to a subscriber session in the same process (two
//! sessions, so every message crosses the network stack). Reports states per second sustained
//! with reliable, blocking delivery and no loss, and the latency from publish to receipt (p50,
//! p99), at full speed and at a paced rate.
//!
//! With `--history`: the history queryable instead. A run of `--history-states` states is kept
//! (a history of that size), then its memory is reported (resident set before and after, and the
//! peak while one query asks for the whole range); then `--big` queries for the first 10⁵ states
//! each and `--small` queries for 1000 states each are sent at once, and the time each takes to
//! complete (its last reply) is reported, with the states per second the history served.
//!
//! `cargo run --release -p avalanche-node --bin node-bench -- [--states N] [--paced-rate R] [--encoding json|cbor]`
//! `cargo run --release -p avalanche-node --bin node-bench -- --history [--history-states N] [--big N] [--small N]`

use avalanche_node::config::Keys;
use avalanche_node::history;
use avalanche_node::no_unwind;
use avalanche_node::node::{Congestion, Settings, Streams, steps_of};
use avalanche_node::payload::Format;
use avalanche_simsol::outputs::Record;
use avalanche_simsol::runner;
use avalanche_simsol::scenario::Scenario;
use clap::Parser;
use std::io::Write;
use std::process::ExitCode;
use std::sync::atomic::AtomicBool;
use std::sync::{Arc, Mutex, PoisonError};
use std::time::{Duration, Instant};
use zenoh::sample::Sample;
use zenoh::{Config, Session, Wait};

#[derive(Parser)]
#[command(name = "node-bench", about = "Throughput and latency of avalanche-node's publishing path on loopback")]
struct Args {
    /// States of the full-speed run.
    #[arg(long, default_value_t = 1_000_000)]
    states: u64,
    /// States per second of the paced (latency) run.
    #[arg(long, default_value_t = 10_000.0)]
    paced_rate: f64,
    /// States of the paced run.
    #[arg(long, default_value_t = 50_000)]
    paced_states: u64,
    #[arg(long, value_enum, default_value = "json")]
    encoding: Format,
    /// Benchmark the history queryable instead of the publishing path.
    #[arg(long)]
    history: bool,
    /// States the history holds (the run's length) for `--history`.
    #[arg(long, default_value_t = 1_000_000)]
    history_states: u64,
    /// Queries for 10⁵ states each, sent at once with the small ones.
    #[arg(long, default_value_t = 20)]
    big: u64,
    /// Queries for 1000 states each.
    #[arg(long, default_value_t = 500)]
    small: u64,
    /// Timeout of every query [s].
    #[arg(long, default_value_t = 60.0)]
    query_timeout: f64,
}

/// Fig. 4's avalanche over 100 time units, sampled `states` times.
fn scenario(states: u64) -> Result<Scenario, String> {
    let dt = 100.0 / (states.max(2) - 1) as f64;
    Scenario::from_toml(
        &format!(
            "[dimensionless]\neps_x = 0.5\neps_xy = 1.0\nxi = 10.0\nzeta_deg = 40.0\nphi_deg = 35.0\ndelta_front_deg = 35.0\ndelta_rear_deg = 25.0\n[run]\nt_end = 100.0\noutput_dt = {dt:e}\n"
        ),
        "bench",
    )
    .map_err(|e| e.to_string())
}

fn session(mode_json: &str) -> Result<Session, String> {
    let mut c = Config::default();
    for (k, v) in [("mode", "\"peer\""), ("scouting/multicast/enabled", "false")] {
        c.insert_json5(k, v).map_err(|e| e.to_string())?;
    }
    let (k, v) = mode_json.split_once('=').ok_or("endpoint setting")?;
    c.insert_json5(k, v).map_err(|e| e.to_string())?;
    if k == "connect/endpoints" {
        c.insert_json5("listen/endpoints", "[]").map_err(|e| e.to_string())?;
    }
    zenoh::open(c).wait().map_err(|e| e.to_string())
}

#[derive(serde::Deserialize)]
struct Seq {
    seq: u64,
}

struct Received {
    /// (seq, instant of receipt), in order of receipt.
    at: Vec<(u64, Instant)>,
    bad: u64,
}

struct Figures {
    states: u64,
    rate: f64,
    p50_us: f64,
    p99_us: f64,
    max_us: f64,
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    sorted[((sorted.len() - 1) as f64 * p).round() as usize]
}

/// Publishes a whole run of `s` and measures it; `rate = None` is as fast as possible.
fn measure(
    publisher: &Session,
    subscriber: &Session,
    s: &Scenario,
    format: Format,
    rate: Option<f64>,
    tag: &str,
) -> Result<Figures, String> {
    let keys = Keys::new("bench", tag)?;
    let steps = steps_of(s);
    let received = Arc::new(Mutex::new(Received { at: Vec::with_capacity(steps as usize), bad: 0 }));
    let r = received.clone();
    let sub = subscriber
        .declare_subscriber(keys.state.clone())
        .callback(move |sample: Sample| {
            no_unwind("the bench subscriber", || {
                let now = Instant::now();
                let bytes = sample.payload().to_bytes();
                let seq = match format {
                    Format::Json => serde_json::from_slice::<Seq>(&bytes).ok(),
                    Format::Cbor => ciborium::from_reader::<Seq, _>(&bytes[..]).ok(),
                };
                let mut g = r.lock().unwrap_or_else(PoisonError::into_inner);
                match seq {
                    Some(Seq { seq }) => g.at.push((seq, now)),
                    None => g.bad += 1,
                }
            })
        })
        .wait()
        .map_err(|e| e.to_string())?;
    let settings = Settings { format, congestion: Congestion::Block, history: history::DEFAULT_CAPACITY };
    let never = Arc::new(AtomicBool::new(false));
    let mut streams = Streams::declare(publisher, &keys, tag, s, steps, settings, never.clone())?;
    streams.wait_for_subscriber(&never)?;
    let mut sent: Vec<Instant> = Vec::with_capacity(steps as usize);
    let start = Instant::now();
    runner::run(
        s,
        |rec: &Record| -> Result<(), String> {
            if let Some(rate) = rate {
                let due = start + Duration::from_secs_f64(sent.len() as f64 / rate);
                while Instant::now() < due {
                    std::hint::spin_loop();
                }
            }
            sent.push(Instant::now());
            streams.publish_state(rec)
        },
        |_| {},
    )
    .map_err(|e| e.to_string())?;
    let deadline = Instant::now() + Duration::from_secs(120);
    loop {
        let n = received.lock().unwrap_or_else(PoisonError::into_inner).at.len() as u64;
        if n >= steps {
            break;
        }
        if Instant::now() > deadline {
            return Err(format!("{tag}: only {n} of {steps} states arrived within 120 s"));
        }
        std::thread::sleep(Duration::from_millis(1));
    }
    drop(sub);
    let g = received.lock().unwrap_or_else(PoisonError::into_inner);
    if g.bad > 0 {
        return Err(format!("{tag}: {} payloads did not decode", g.bad));
    }
    if let Some((i, (seq, _))) = g.at.iter().enumerate().find(|(i, (seq, _))| *seq != *i as u64) {
        return Err(format!("{tag}: loss or reordering: receipt {i} carried seq {seq}"));
    }
    let elapsed = g.at.last().map_or(Duration::ZERO, |(_, t)| *t - start);
    let mut lat: Vec<f64> = g.at.iter().map(|(seq, t)| (*t - sent[*seq as usize]).as_secs_f64() * 1e6).collect();
    lat.sort_by(f64::total_cmp);
    Ok(Figures {
        states: steps,
        rate: steps as f64 / elapsed.as_secs_f64(),
        p50_us: percentile(&lat, 0.5),
        p99_us: percentile(&lat, 0.99),
        max_us: *lat.last().unwrap_or(&0.0),
    })
}

fn report(what: &str, f: &Figures) {
    println!(
        "{what}: {} states, {:.0} states/s received, no loss, in order; latency p50 {:.1} us, p99 {:.1} us, max {:.1} us",
        f.states, f.rate, f.p50_us, f.p99_us, f.max_us
    );
}

fn bench(a: &Args) -> Result<(), String> {
    let port =
        std::net::TcpListener::bind("127.0.0.1:0").and_then(|l| l.local_addr()).map_err(|e| e.to_string())?.port();
    let subscriber = session(&format!("listen/endpoints=[\"tcp/127.0.0.1:{port}\"]"))?;
    let publisher = session(&format!("connect/endpoints=[\"tcp/127.0.0.1:{port}\"]"))?;

    let s = scenario(a.states)?;
    let t = Instant::now();
    let mut n = 0u64;
    let summary = runner::run(
        &s,
        |_: &Record| -> Result<(), String> {
            n += 1;
            Ok(())
        },
        |_| {},
    )
    .map_err(|e| e.to_string())?;
    let solve = t.elapsed().as_secs_f64();
    let (rec, mut buf) = (summary.last, Vec::new());
    let t = Instant::now();
    for seq in 0..n {
        a.encoding
            .encode_into(&avalanche_node::payload::StateMessage { scenario: "bench", seq, record: &rec }, &mut buf)?;
    }
    let encode = t.elapsed().as_secs_f64();
    println!("encoding {:?}, {} bytes per state message", a.encoding, buf.len());
    println!("solver alone: {:.0} states/s; encoding alone: {:.0} states/s", n as f64 / solve, n as f64 / encode);

    // Warm-up (connection, allocations), then the measured runs.
    measure(&publisher, &subscriber, &scenario(10_000)?, a.encoding, None, "warmup")?;
    report("full speed", &measure(&publisher, &subscriber, &s, a.encoding, None, "full")?);
    let paced = scenario(a.paced_states)?;
    report(
        &format!("paced at {:.0} states/s", a.paced_rate),
        &measure(&publisher, &subscriber, &paced, a.encoding, Some(a.paced_rate), "paced")?,
    );
    publisher.close().wait().map_err(|e| e.to_string())?;
    subscriber.close().wait().map_err(|e| e.to_string())?;
    Ok(())
}

/// A line of `/proc/self/status` in MB (`VmRSS`, `VmHWM`).
fn proc_mb(field: &str) -> f64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    let kb = status
        .lines()
        .find_map(|l| l.strip_prefix(field).and_then(|r| r.trim_start_matches(':').trim().strip_suffix("kB")))
        .and_then(|n| n.trim().parse::<f64>().ok());
    kb.map_or(f64::NAN, |kb| kb / 1024.0)
}

/// The resident set's largest value while `f` runs, sampled every 5 ms [MB].
fn peak_rss_during<T>(f: impl FnOnce() -> T) -> (T, f64) {
    let stop = Arc::new(AtomicBool::new(false));
    let s = stop.clone();
    let sampler = std::thread::spawn(move || {
        let mut peak = proc_mb("VmRSS");
        while !s.load(std::sync::atomic::Ordering::Relaxed) {
            peak = peak.max(proc_mb("VmRSS"));
            std::thread::sleep(Duration::from_millis(5));
        }
        peak.max(proc_mb("VmRSS"))
    });
    let out = f();
    stop.store(true, std::sync::atomic::Ordering::Relaxed);
    (out, sampler.join().unwrap_or(f64::NAN))
}

/// One query's outcome: replies received, and when its last reply came (its callback was dropped).
struct Done {
    states: u64,
    errors: u64,
    took: Option<Duration>,
}

/// Counts the replies of one query and records its completion when Zenoh drops it.
struct Counter {
    start: Instant,
    done: Arc<Mutex<Done>>,
}

impl Drop for Counter {
    fn drop(&mut self) {
        self.done.lock().unwrap_or_else(PoisonError::into_inner).took = Some(self.start.elapsed());
    }
}

/// Sends a history query for `seq=from..to` whose replies are counted, not kept.
fn query(session: &Session, keys: &Keys, from: u64, to: u64, timeout: Duration) -> Result<Arc<Mutex<Done>>, String> {
    let done = Arc::new(Mutex::new(Done { states: 0, errors: 0, took: None }));
    let counter = Counter { start: Instant::now(), done: done.clone() };
    session
        .get(format!("{}/history/*?seq={from}..{to}", keys.base))
        .consolidation(zenoh::query::ConsolidationMode::None)
        .timeout(timeout)
        .callback(move |r: zenoh::query::Reply| {
            let mut d = counter.done.lock().unwrap_or_else(PoisonError::into_inner);
            match r.result() {
                Ok(_) => d.states += 1,
                Err(_) => d.errors += 1,
            }
        })
        .wait()
        .map_err(|e| e.to_string())?;
    Ok(done)
}

/// Waits until every query has completed (or timed out, which completes it too).
fn wait_all(done: &[Arc<Mutex<Done>>], timeout: Duration) -> Result<(), String> {
    let deadline = Instant::now() + timeout + Duration::from_secs(30);
    while done.iter().any(|d| d.lock().unwrap_or_else(PoisonError::into_inner).took.is_none()) {
        if Instant::now() > deadline {
            return Err("queries still open 30 s after their timeout".into());
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    Ok(())
}

fn summary(what: &str, done: &[Arc<Mutex<Done>>], want: u64, timeout: Duration) {
    let mut complete = 0;
    let mut took: Vec<f64> = Vec::new();
    for d in done {
        let d = d.lock().unwrap_or_else(PoisonError::into_inner);
        let t = d.took.unwrap_or(timeout);
        if d.states == want && d.errors == 0 && t < timeout {
            complete += 1;
        }
        took.push(t.as_secs_f64());
    }
    took.sort_by(f64::total_cmp);
    println!(
        "{what}: {complete} of {} complete within {:.0} s; completion p50 {:.2} s, p99 {:.2} s, max {:.2} s",
        done.len(),
        timeout.as_secs_f64(),
        percentile(&took, 0.5),
        percentile(&took, 0.99),
        took.last().unwrap_or(&0.0)
    );
}

fn history_bench(a: &Args) -> Result<(), String> {
    let port =
        std::net::TcpListener::bind("127.0.0.1:0").and_then(|l| l.local_addr()).map_err(|e| e.to_string())?.port();
    let querier = session(&format!("listen/endpoints=[\"tcp/127.0.0.1:{port}\"]"))?;
    let node = session(&format!("connect/endpoints=[\"tcp/127.0.0.1:{port}\"]"))?;
    let s = scenario(a.history_states)?;
    let steps = steps_of(&s);
    let keys = Keys::new("bench", "history")?;
    let settings = Settings { format: a.encoding, congestion: Congestion::Block, history: steps };
    let never = Arc::new(AtomicBool::new(false));
    let rss_before = proc_mb("VmRSS");
    let mut streams = Streams::declare(&node, &keys, "history", &s, steps, settings, never)?;
    runner::run(&s, |rec: &Record| -> Result<(), String> { streams.publish_state(rec) }, |_| {})
        .map_err(|e| e.to_string())?;
    std::thread::sleep(Duration::from_millis(500));
    let rss_held = proc_mb("VmRSS");
    let timeout = Duration::from_secs_f64(a.query_timeout);
    let (full, peak) = peak_rss_during(|| -> Result<Arc<Mutex<Done>>, String> {
        let d = query(&querier, &keys, 0, steps, timeout)?;
        wait_all(std::slice::from_ref(&d), timeout)?;
        Ok(d)
    });
    let full = full?;
    let full = full.lock().unwrap_or_else(PoisonError::into_inner);
    println!(
        "history of {steps} states ({:?}): resident {rss_before:.0} MB before, {rss_held:.0} MB holding them \
         ({:.0} bytes per state), peak {peak:.0} MB while one query took all of them ({} replies in {:.1} s: {:.0} \
         states/s)",
        a.encoding,
        (rss_held - rss_before) * 1024.0 * 1024.0 / steps as f64,
        full.states,
        full.took.unwrap_or_default().as_secs_f64(),
        full.states as f64 / full.took.unwrap_or_default().as_secs_f64()
    );
    drop(full);

    let big_len = 100_000.min(steps);
    let small_len = 1000.min(steps);
    let start = Instant::now();
    let mut big = Vec::new();
    for _ in 0..a.big {
        big.push(query(&querier, &keys, 0, big_len, timeout)?);
    }
    let mut small = Vec::new();
    for k in 0..a.small {
        let from = (k * 7919 * small_len) % (steps - small_len + 1);
        small.push(query(&querier, &keys, from, from + small_len, timeout)?);
    }
    wait_all(&big, timeout)?;
    wait_all(&small, timeout)?;
    let elapsed = start.elapsed().as_secs_f64();
    let served: u64 = big.iter().chain(&small).map(|d| d.lock().unwrap_or_else(PoisonError::into_inner).states).sum();
    println!(
        "{} queries of {big_len} states and {} of {small_len} sent at once: {served} states served in {elapsed:.1} s \
         ({:.0} states/s)",
        a.big,
        a.small,
        served as f64 / elapsed
    );
    summary(&format!("  queries of {small_len} states"), &small, small_len, timeout);
    summary(&format!("  queries of {big_len} states"), &big, big_len, timeout);
    drop(streams);
    node.close().wait().map_err(|e| e.to_string())?;
    querier.close().wait().map_err(|e| e.to_string())?;
    Ok(())
}

fn main() -> ExitCode {
    let a = Args::parse();
    match if a.history { history_bench(&a) } else { bench(&a) } {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            let _ = writeln!(std::io::stderr(), "node-bench: error: {e}");
            ExitCode::FAILURE
        }
    }
}
