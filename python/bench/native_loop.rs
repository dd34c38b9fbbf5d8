//! The native Rust loops the Python package is measured against (python/bench/bench.py runs
//! them): what a Rust user writes with the core's API, on one thread.
//!
//! `native_loop batch SCENARIO.toml RTOL MEMBERS.f64 KEY,KEY,...`: one run per member to its end
//! time (the members' values column after column in MEMBERS.f64, native-endian f64), printing
//! the members per second and the sum of the members' x_c at their end (to check that the
//! Python batch computed the same numbers).
//!
//! `native_loop single SCENARIO.toml CALLS`: CALLS full runs of the scenario over its output grid
//! keeping every output record (what `simulate` does before it makes arrays), printing the
//! microseconds per run.

use avalanche_simsol::model::ParamId;
use avalanche_simsol::outputs::Record;
use avalanche_simsol::runner;
use avalanche_simsol::scenario::Scenario;
use avalanche_simsol::simulation::{Budget, Simulation};
use std::convert::Infallible;
use std::hint::black_box;
use std::path::Path;
use std::process::ExitCode;
use std::time::Instant;

fn batch(base: &Scenario, rtol: f64, members: &[f64], keys: &[&str]) -> Result<(), String> {
    let base = base.with("rtol", rtol).map_err(|e| e.0)?;
    let n = members.len() / keys.len().max(1);
    let ids: Vec<ParamId> =
        keys.iter().map(|k| base.inputs.spec(k).map(|s| s.id)).collect::<Result<_, _>>().map_err(|e| e.0)?;
    let start = Instant::now();
    let mut inputs = base.inputs.clone();
    let (mut sum, mut failed) = (0.0, 0);
    for i in 0..n {
        let member = ids.iter().enumerate().try_for_each(|(j, id)| inputs.set_id(*id, members[j * n + i]));
        let run = member.and_then(|()| inputs.build());
        let Ok(run) = run else {
            failed += 1;
            continue;
        };
        let mut sim = Simulation::new(run.params, run.options).map_err(|e| e.to_string())?;
        sim.set_horizon(run.t_end);
        let budget = Budget { max_steps: run.options.max_steps, ..Budget::default() };
        match sim.advance_to_within(run.t_end, &mut |_| {}, &budget) {
            Ok(()) => sum += Record::of(&sim).y[0],
            Err(_) => failed += 1,
        }
    }
    let s = start.elapsed().as_secs_f64();
    println!("members {n} failed {failed} seconds {s:.6} members_per_s {:.1} sum_x_c {sum:.17e}", n as f64 / s);
    Ok(())
}

fn single(s: &Scenario, calls: usize) -> Result<(), String> {
    let once = || {
        let mut records = Vec::new();
        runner::run_within(
            black_box(s),
            runner::Follow::Pile,
            &Budget { max_steps: s.options.max_steps, ..Budget::default() },
            |r| {
                records.push(*r);
                Ok::<(), Infallible>(())
            },
            |_| {},
        )
        .map(|summary| black_box((records, summary.events)))
        .map_err(|e| e.to_string())
    };
    once()?;
    let start = Instant::now();
    for _ in 0..calls {
        once()?;
    }
    println!("us_per_call {:.3}", start.elapsed().as_secs_f64() / calls as f64 * 1e6);
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().collect();
    let result = match args.get(1).map(String::as_str) {
        Some("batch") if args.len() == 6 => {
            Scenario::from_file(Path::new(&args[2])).map_err(|e| e.to_string()).and_then(|s| {
                let rtol: f64 = args[3].parse().map_err(|e| format!("RTOL: {e}"))?;
                let bytes = std::fs::read(&args[4]).map_err(|e| format!("{}: {e}", args[4]))?;
                let members: Vec<f64> =
                    bytes.chunks_exact(8).map(|b| f64::from_ne_bytes(b.try_into().unwrap_or([0; 8]))).collect();
                let keys: Vec<&str> = args[5].split(',').collect();
                batch(&s, rtol, &members, &keys)
            })
        }
        Some("single") if args.len() == 4 => Scenario::from_file(Path::new(&args[2]))
            .map_err(|e| e.to_string())
            .and_then(|s| single(&s, args[3].parse().map_err(|e| format!("CALLS: {e}"))?)),
        _ => {
            Err("usage: native_loop batch SCENARIO.toml RTOL MEMBERS.f64 KEY,KEY,... | single SCENARIO.toml CALLS"
                .into())
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
