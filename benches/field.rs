//! Speed of the flow field (`cargo bench --bench field`), each number with its baseline measured
//! in the same run:
//! - field evaluation: points per second on one core (`Snapshot::eval_many` on a block that
//!   stays in cache), against one solve of the Fig. 4 case;
//! - peak maps: a 1000 × 1000-cell set (depth, speed, pressure) of the Fig. 4 case, all cores,
//!   and its ratio to one solve;
//! - exceedance maps: 10⁴ members of the dam scenario (rear friction and Voellmy ξ varied) on a
//!   500 × 500 raster over the area the base covers, all cores, against the baseline of today's
//!   per-member peak maps on the same raster (timed on a few members in the same run, all cores,
//!   and multiplied by the members);
//! - the run's CSV: the time its text takes (the run with its CSV less the same run taking the
//!   same values without text) against the solve stepped to the output times;
//! - probes and sections: what four probes and two sections add to a run that writes its default
//!   CSV (101 rows of 18 columns, formatted into memory as `avalanche-simsol run` formats them;
//!   the file writes are not timed). Counted: the run kept as its pieces instead of only stepped
//!   to the output times; the located summaries (the sampled run, each probe's arrival, passage
//!   end and peaks, each section's crossings and volume passed); the probes' and sections' numbers
//!   at every output time as `probe` computes them (the field, the flux and the volume passed, in
//!   physical units). Not counted, and printed apart: those numbers as CSV text, which is output
//!   like the run's own and costs what formatting that many numbers costs (4040 of them, more
//!   than the run's CSV holds), and the summary's JSON. Each of 1001 rounds calls every part once
//!   and times each call, so that a change of the machine's load reaches all parts alike and a
//!   lost time slice spoils one round: the ratio printed is the median over the rounds, with its
//!   quartiles, and the ratio of each part's fastest call (the least disturbed).

use avalanche_simsol::field::Units;
use avalanche_simsol::field::history::{Scan, Timeline, Work};
use avalanche_simsol::field::map::{self, Frame, Grid};
use avalanche_simsol::field::section::SectionHistory;
use avalanche_simsol::hazard::{self, Drive, Quantity, Spec};
use avalanche_simsol::outputs::{self, Record, Value};
use avalanche_simsol::runner;
use avalanche_simsol::scenario::Scenario;
use avalanche_simsol::simulation::{Budget, Simulation};
use std::hint::black_box;
use std::time::Instant;

fn fig4() -> Scenario {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/examples/fig04_eps_xy_1.toml")).unwrap();
    Scenario::from_toml(&text, "fig04").unwrap()
}

/// How many calls of `f` take about `secs` (at least one).
fn calls_for(secs: f64, f: &mut dyn FnMut()) -> u32 {
    let t0 = Instant::now();
    let mut n = 0u32;
    while n == 0 || t0.elapsed().as_secs_f64() < secs {
        f();
        n += 1;
    }
    n
}

/// Seconds per call of `f` over `n` calls.
fn per_call(n: u32, f: &mut dyn FnMut()) -> f64 {
    let t = Instant::now();
    for _ in 0..n {
        f();
    }
    t.elapsed().as_secs_f64() / n as f64
}

/// The median of `v`.
fn mid(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Median seconds of `f` over 11 batches of about 20 ms.
fn median(mut f: impl FnMut()) -> f64 {
    let n = calls_for(0.02, &mut f);
    mid((0..11).map(|_| per_call(n, &mut f)).collect())
}

fn solve(s: &Scenario) -> Timeline {
    let mut sim = Simulation::new(s.params, s.options).unwrap();
    sim.set_horizon(s.t_end);
    Timeline::record(&mut sim, s.t_end, &Budget::default()).unwrap()
}

/// What `avalanche-simsol run` does: the run and its physical CSV, into memory.
fn run_csv(s: &Scenario) -> usize {
    let cols: Vec<_> = outputs::csv_columns(false).into_iter().map(|(_, o)| o).collect();
    let mut out = String::new();
    runner::run(
        s,
        |r: &Record| -> Result<(), ()> {
            for o in &cols {
                outputs::push_csv_value(&mut out, o.value(r));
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

/// The solve of `s` stepped to the output `times` (the run's work without its records).
fn step_to(s: &Scenario, times: &[f64]) {
    let mut sim = Simulation::new(s.params, s.options).unwrap();
    sim.set_horizon(s.t_end);
    for &t in times {
        sim.advance_to(t).unwrap();
        black_box(sim.state());
    }
}

/// Each part timed once in each of 1001 rounds, after 20 rounds not timed: a time slice lost to
/// other work on a shared machine spoils one call of one round, not a part's whole measurement.
fn in_rounds<const N: usize>(parts: &mut [Box<dyn FnMut() + '_>; N]) -> Vec<[f64; N]> {
    let mut round = || {
        let mut t = [0.0; N];
        for (k, f) in parts.iter_mut().enumerate() {
            let t0 = Instant::now();
            f();
            t[k] = t0.elapsed().as_secs_f64();
        }
        t
    };
    for _ in 0..20 {
        round();
    }
    (0..1001).map(|_| round()).collect()
}

/// The run `run_csv` makes, with every value of its CSV taken from each record but no text.
fn run_values(s: &Scenario) -> f64 {
    let cols: Vec<_> = outputs::csv_columns(false).into_iter().map(|(_, o)| o).collect();
    let mut sum = 0.0;
    runner::run(
        s,
        |r: &Record| -> Result<(), ()> {
            for o in &cols {
                if let Value::Real(x) = o.value(r) {
                    sum += x;
                }
            }
            Ok(())
        },
        |_| {},
    )
    .unwrap();
    sum
}

/// The CSV's text against the solve: the run with its CSV, the same run taking the same values
/// without text, and the solve stepped to the output times, each timed once in each of 1001
/// rounds (medians over the rounds).
fn csv_text() {
    let s = fig4();
    let times: Vec<f64> = runner::output_times(s.t_end, s.output_dt).collect();
    let mut parts: [Box<dyn FnMut()>; 3] = [
        Box::new(|| {
            black_box(run_csv(black_box(&s)));
        }),
        Box::new(|| {
            black_box(run_values(black_box(&s)));
        }),
        Box::new(|| step_to(&s, &times)),
    ];
    let rounds = in_rounds(&mut parts);
    let part = |k: usize| mid(rounds.iter().map(|t| t[k]).collect());
    let text = mid(rounds.iter().map(|t| t[0] - t[1]).collect());
    println!(
        "the run's CSV ({} rows of {} columns): its text {:.1} us = {:.2} x the solve stepped to the output times \
         ({:.1} us; the run with its CSV {:.1} us, without the text {:.1} us; medians of {} rounds)",
        times.len(),
        outputs::csv_columns(false).len(),
        text * 1e6,
        text / part(2),
        part(2) * 1e6,
        part(0) * 1e6,
        part(1) * 1e6,
        rounds.len()
    );
}

fn main() {
    let s = fig4();
    let units = Units::new(s.params.scales, 200.0);
    let t_solve = median(|| {
        black_box(solve(black_box(&s)));
    });
    println!("one solve of the Fig. 4 case (dopri5, rtol 1e-8, trajectory kept): {:.1} us", t_solve * 1e6);
    csv_text();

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

    exceedance();

    // Probes and sections against the run with its CSV (what `avalanche-simsol run` does), every
    // part timed once in each round so that a change of the machine's load reaches them alike.
    let probes = [(1.0, 0.0), (3.0, 0.2), (5.0, -0.5), (0.0, 0.0)];
    let sections = [2.0, 4.0];
    let times: Vec<f64> = runner::output_times(s.t_end, s.output_dt).collect();
    let scan = Scan::new(&tl, units.eps_xy()).unwrap();
    let mut work = Work::default();
    let secs: Vec<SectionHistory> = sections.iter().map(|&xs| SectionHistory::new(&scan, xs, &mut work)).collect();
    let rows = field_rows(&tl, &units, &probes, &secs, &times);
    let mut parts: [Box<dyn FnMut()>; 6] = [
        // The baseline: the run and its CSV text.
        Box::new(|| {
            black_box(run_csv(black_box(&s)));
        }),
        // The run kept as its pieces, against only stepped to the output times.
        Box::new(|| {
            black_box(solve(black_box(&s)));
        }),
        Box::new(|| step_to(&s, &times)),
        // The located summaries: the sampled run, each probe's history, each section's.
        Box::new(|| {
            let scan = Scan::new(&tl, units.eps_xy()).unwrap();
            let mut work = Work::default();
            for &(px, py) in &probes {
                black_box(scan.analyse(px, py, &mut work));
            }
            for &xs in &sections {
                black_box(SectionHistory::new(&scan, xs, &mut work));
            }
        }),
        // The probes' and sections' numbers at every output time, as `probe` computes them.
        Box::new(|| {
            black_box(field_rows(&tl, &units, black_box(&probes), &secs, &times));
        }),
        // Not counted: those numbers as CSV text.
        Box::new(|| {
            black_box(rows_csv(black_box(&rows), PROBE_ROW * probes.len() * times.len()));
        }),
    ];
    let rounds = in_rounds(&mut parts);
    let added = |t: &[f64; 6]| (t[1] - t[2]).max(0.0) + t[3] + t[4];
    let mut ratios: Vec<f64> = rounds.iter().map(|t| added(t) / t[0]).collect();
    ratios.sort_by(f64::total_cmp);
    let pct = |q: f64| 100.0 * ratios[((ratios.len() - 1) as f64 * q).round() as usize];
    let part = |k: usize| mid(rounds.iter().map(|t| t[k]).collect());
    let least = |k: usize| rounds.iter().map(|t| t[k]).fold(f64::INFINITY, f64::min);
    let least_added = (least(1) - least(2)).max(0.0) + least(3) + least(4);
    println!(
        "run with its CSV ({} rows): {:.1} us; 4 probes + 2 sections add {:.1} us = {:.1} % (median of {} rounds; \
         quartiles {:.1} % and {:.1} %; the fastest call of each part: {:.1} %): trajectory kept {:.1} us over \
         stepping, located summaries {:.1} us, field at the output times {:.1} us; not counted: their own CSV text \
         ({} numbers) {:.1} us",
        times.len(),
        part(0) * 1e6,
        mid(rounds.iter().map(added).collect()) * 1e6,
        pct(0.5),
        rounds.len(),
        pct(0.25),
        pct(0.75),
        100.0 * least_added / least(0),
        mid(rounds.iter().map(|t| t[1] - t[2]).collect()) * 1e6,
        part(3) * 1e6,
        part(4) * 1e6,
        rows.len(),
        part(5) * 1e6
    );
}

/// The numbers `avalanche-simsol probe` writes at each output time, physical: per probe
/// `time, x, y, depth, u, v, speed, pressure`, then per section `time, x, flux, volume`.
fn field_rows(tl: &Timeline, u: &Units, probes: &[(f64, f64)], secs: &[SectionHistory], times: &[f64]) -> Vec<f64> {
    let mut out = Vec::with_capacity(times.len() * (PROBE_ROW * probes.len() + SECTION_ROW * secs.len()));
    for &t in times {
        let snap = tl.snapshot(t);
        for &(x, y) in probes {
            let f = snap.at(x, y);
            let sq = f.u * f.u + (u.eps_xy() * f.v).powi(2);
            out.extend([
                u.time_s(t),
                u.x_m(x),
                u.y_m(y),
                u.depth_m(f.h),
                u.u_m_per_s(f.u),
                u.v_m_per_s(f.v),
                u.speed_m_per_s(sq),
                u.pressure_pa(sq),
            ]);
        }
    }
    for &t in times {
        for sec in secs {
            let (q, v) = (sec.flux(tl, t), sec.volume(tl, t));
            out.extend([u.time_s(t), u.x_m(sec.x), u.flux_m3_per_s(q), u.volume_m3(v)]);
        }
    }
    out
}

/// Numbers in a probe's row and in a section's.
const PROBE_ROW: usize = 8;
const SECTION_ROW: usize = 4;

/// The numbers as CSV text, each as the run's CSV writes it (a row per probe or section and time).
fn rows_csv(numbers: &[f64], probe_numbers: usize) -> usize {
    let mut out = String::new();
    for (k, &v) in numbers.iter().enumerate() {
        out.push_str(&outputs::csv_value(Value::Real(v)));
        let end = if k < probe_numbers {
            (k + 1).is_multiple_of(PROBE_ROW)
        } else {
            (k + 1 - probe_numbers).is_multiple_of(SECTION_ROW)
        };
        out.push(if end { '\n' } else { ',' });
    }
    out.len()
}

/// The exceedance maps of 10⁴ members against the per-member peak maps of the same raster.
fn exceedance() {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/examples/physical_dam.toml")).unwrap();
    let dam = Scenario::from_toml(&text, "dam").unwrap();
    let n: usize = std::env::var("BENCH_MEMBERS").ok().and_then(|v| v.parse().ok()).unwrap_or(10_000);
    let member = |i: usize| -> Result<hazard::Member, String> {
        // A deterministic spread: rear friction 23..27 deg, xi 500..2000 m/s² (log-spaced).
        let a = (i as f64 + 0.5) / n as f64;
        let b = ((i * 7919) % n) as f64 / n as f64;
        let s =
            dam.with("bed_rear_deg", 23.0 + 4.0 * a).and_then(|s| s.with("voellmy_xi_m_per_s2", 500.0 * 4f64.powf(b)));
        let s = s.map_err(|e| e.0)?;
        Ok(hazard::Member {
            params: s.params,
            options: s.options,
            t_end: s.t_end,
            output_dt: s.output_dt,
            density: s.density,
        })
    };
    let tl = solve(&dam);
    let units = Units::new(dam.params.scales, dam.density);
    let scan = Scan::new(&tl, units.eps_xy()).unwrap();
    let frame = Frame::default();
    let ext = map::footprint_extent(&scan, &units, &frame);
    let cell = (ext.xmax - ext.xmin).max(ext.ymax - ext.ymin) / 500.0;
    let grid = Grid::new(500, 500, ext.xmin, 0.5 * (ext.ymin + ext.ymax) - 250.0 * cell, cell).unwrap();
    let spec = Spec {
        quantity: Quantity::Pressure,
        thresholds: vec![1e3, 3e4],
        min_depth: 0.0,
        grid,
        x0: 0.0,
        y0: 0.0,
        projection: map::Projection::Plane,
        thickness: map::Thickness::Normal,
    };
    let threads = std::thread::available_parallelism().map_or(1, |t| t.get());
    // The baseline: a member's run, its scan and its peak maps on the raster, as `field` makes them.
    let base: Vec<f64> = (0..3)
        .map(|k| {
            let t = Instant::now();
            let m = member(k * n / 3).unwrap();
            let mut sim = Simulation::new(m.params, m.options).unwrap();
            sim.set_horizon(m.t_end);
            let tl = Timeline::record(&mut sim, m.t_end, &Budget::default()).unwrap();
            let scan = Scan::new(&tl, m.params.eps_xy).unwrap();
            let u = Units::new(m.params.scales, m.density);
            black_box(map::peak_maps(&scan, &grid, &frame, &u));
            t.elapsed().as_secs_f64()
        })
        .collect();
    let per_member = mid(base);
    let drive = Drive { threads, time_limit: None, cancel: None, done: None };
    let t = Instant::now();
    let (counts, driven) = hazard::exceedance(&spec, n, drive, member).unwrap();
    let secs = t.elapsed().as_secs_f64();
    assert!(driven.failed.is_empty(), "{:?}", driven.failed.first());
    black_box(counts.counts());
    println!(
        "exceedance maps of {n} members (dam, pressure > 1 and 30 kPa, 500 x 500 cells of {:.2} m, {threads} \
         threads): {secs:.2} s = {:.0} members/s; baseline, the per-member peak maps on the same raster: {:.3} s a \
         member = {:.0} s for the ensemble ({:.0} x the exceedance maps' time)",
        grid.cell,
        n as f64 / secs,
        per_member,
        per_member * n as f64,
        per_member * n as f64 / secs
    );
}
