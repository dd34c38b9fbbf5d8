//! Speed of the flow field (`cargo bench --bench field`), each number with its baseline measured
//! in the same run:
//! - field evaluation: points per second on one core (`Snapshot::eval_many` on a block that
//!   stays in cache), against one solve of the Fig. 4 case;
//! - peak maps: a 1000 × 1000-cell set (depth, speed, pressure) of the Fig. 4 case, all cores,
//!   and its ratio to one solve;
//! - probes and sections: what four probes and two sections add to a run that writes the default
//!   CSV: the run kept as its pieces, the located summaries, and the field at every output time
//!   (the probes' own CSV text is output like the run's, and costs as many numbers as it has).

use avalanche_simsol::field::Units;
use avalanche_simsol::field::history::{Scan, Timeline, Work};
use avalanche_simsol::field::map::{self, Frame, Grid};
use avalanche_simsol::field::section::SectionHistory;
use avalanche_simsol::outputs::{self, OUTPUTS, Record};
use avalanche_simsol::runner;
use avalanche_simsol::scenario::Scenario;
use avalanche_simsol::simulation::{Budget, Simulation};
use std::hint::black_box;
use std::time::Instant;

fn fig4() -> Scenario {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/examples/fig04_eps_xy_1.toml")).unwrap();
    Scenario::from_toml(&text, "fig04").unwrap()
}

/// Median seconds of `f` over batches of about 20 ms (at least one call each), 11 batches.
fn median(mut f: impl FnMut()) -> f64 {
    let t0 = Instant::now();
    let mut n = 0u32;
    while t0.elapsed().as_secs_f64() < 0.02 {
        f();
        n += 1;
    }
    let mut s: Vec<f64> = (0..11)
        .map(|_| {
            let t = Instant::now();
            for _ in 0..n {
                f();
            }
            t.elapsed().as_secs_f64() / n as f64
        })
        .collect();
    s.sort_by(f64::total_cmp);
    s[s.len() / 2]
}

fn solve(s: &Scenario) -> Timeline {
    let mut sim = Simulation::new(s.params, s.options).unwrap();
    sim.set_horizon(s.t_end);
    Timeline::record(&mut sim, s.t_end, &Budget::default()).unwrap()
}

/// What `avalanche-simsol run` does: the run and its physical CSV, into memory.
fn run_csv(s: &Scenario) -> usize {
    let cols: Vec<_> = OUTPUTS.iter().filter(|o| o.group != outputs::Group::Dimensionless).collect();
    let mut out = String::new();
    runner::run(
        s,
        |r: &Record| -> Result<(), ()> {
            for o in &cols {
                out.push_str(&outputs::csv_value((o.value)(r)));
                out.push(',');
            }
            out.push('\n');
            Ok(())
        },
        |_| {},
    )
    .unwrap();
    out.len()
}

fn main() {
    let s = fig4();
    let units = Units::new(s.params.scales, 200.0);
    let t_solve = median(|| {
        black_box(solve(black_box(&s)));
    });
    println!("one solve of the Fig. 4 case (dopri5, rtol 1e-8, trajectory kept): {:.1} us", t_solve * 1e6);

    // Field evaluation.
    let tl = solve(&s);
    let snap = tl.snapshot(5.0);
    let n = 4096;
    let x: Vec<f64> = (0..n).map(|i| -2.0 + 8.0 * i as f64 / n as f64).collect();
    let y: Vec<f64> = (0..n).map(|i| -1.6 + 3.2 * ((i * 7919) % n) as f64 / n as f64).collect();
    let (mut h, mut u, mut v) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let t_eval = median(|| {
        snap.eval_many(black_box(&x), black_box(&y), &mut h, &mut u, &mut v);
        black_box(&h);
    });
    let pps = n as f64 / t_eval;
    println!(
        "field evaluation (eval_many, one core): {:.0} million points/s ({:.2} ns/point; one solve = {:.0} points)",
        pps / 1e6,
        t_eval / n as f64 * 1e9,
        t_solve * pps
    );

    // Peak maps.
    let scan = Scan::new(&tl, units.eps_xy()).unwrap();
    let frame = Frame::default();
    let ext = map::footprint_extent(&scan, &units, &frame);
    let cell = (ext.xmax - ext.xmin).max(ext.ymax - ext.ymin) / 999.0;
    let grid = Grid::new(1000, 1000, ext.xmin, (ext.ymin + ext.ymax) / 2.0 - 500.0 * cell, cell).unwrap();
    let t0 = Instant::now();
    let maps = map::peak_maps(&scan, &grid, &frame, &units);
    let t_first = t0.elapsed().as_secs_f64();
    black_box(&maps);
    let mut times: Vec<f64> = (0..3)
        .map(|_| {
            let t = Instant::now();
            let scan = Scan::new(&tl, units.eps_xy()).unwrap();
            black_box(map::peak_maps(&scan, &grid, &frame, &units));
            t.elapsed().as_secs_f64()
        })
        .collect();
    times.sort_by(f64::total_cmp);
    let covered = maps.depth.iter().filter(|&&d| d > 0.0).count();
    println!(
        "peak maps 1000 x 1000 (depth, speed, pressure; {} samples; {covered} cells ever covered; {} threads): \
         {:.3} s (first {:.3} s) = {:.0} solves",
        scan.times().len(),
        std::thread::available_parallelism().map_or(1, |t| t.get()),
        times[1],
        t_first,
        times[1] / t_solve
    );

    // Probes and sections against the run with its CSV (what `avalanche-simsol run` does).
    let t_run = median(|| {
        black_box(run_csv(black_box(&s)));
    });
    let probes = [(1.0, 0.0), (3.0, 0.2), (5.0, -0.5), (0.0, 0.0)];
    let sections = [2.0, 4.0];
    let times: Vec<f64> = runner::output_times(s.t_end, s.output_dt).collect();
    // The work probes and sections add: the run kept as its pieces instead of only stepped,
    // the sampled run, the located summaries, and the field at every output time (as numbers).
    let t_record = median(|| {
        black_box(solve(black_box(&s)));
    });
    let t_plain = median(|| {
        let mut sim = Simulation::new(s.params, s.options).unwrap();
        sim.set_horizon(s.t_end);
        for &t in &times {
            sim.advance_to(t).unwrap();
            black_box(sim.state());
        }
    });
    let t_located = median(|| {
        let scan = Scan::new(&tl, units.eps_xy()).unwrap();
        let mut work = Work::default();
        for &(px, py) in &probes {
            black_box(scan.analyse(px, py, &mut work));
        }
        for &xs in &sections {
            black_box(SectionHistory::new(&scan, xs, &mut work));
        }
    });
    let scan = Scan::new(&tl, units.eps_xy()).unwrap();
    let mut work = Work::default();
    let secs: Vec<SectionHistory> = sections.iter().map(|&xs| SectionHistory::new(&scan, xs, &mut work)).collect();
    let t_rows = median(|| {
        for &t in &times {
            let sn = tl.snapshot(t);
            for &(px, py) in &probes {
                black_box(sn.at(px, py));
            }
            for sec in &secs {
                black_box((sec.flux(&tl, t), sec.volume(&tl, t)));
            }
        }
    });
    let added = (t_record - t_plain).max(0.0) + t_located + t_rows;
    println!(
        "run with its CSV ({} rows): {:.1} us; 4 probes + 2 sections add {:.1} us = {:.1} % \
         (trajectory kept {:.1} us over stepping, located summaries {:.1} us, field at the output times {:.1} us)",
        times.len(),
        t_run * 1e6,
        added * 1e6,
        100.0 * added / t_run,
        (t_record - t_plain) * 1e6,
        t_located * 1e6,
        t_rows * 1e6
    );
}
