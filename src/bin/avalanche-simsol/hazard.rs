//! `hazard`: exceedance maps of an ensemble drawn from a scenario file, each member the scenario
//! with its own values of the `--vary` keys, drawn from their distributions by a counter-based
//! generator (member `i`'s values depend on the seed and `i` only, not on the threads).

use super::field::{FrameArgs, min_depth, output_file};
use super::progress::Progress;
use super::{SolveArgs, say, scenario_with_overrides};
use avalanche_simsol::field::map::{Extent, Grid};
use avalanche_simsol::files::Outputs;
use avalanche_simsol::hazard::{self, Counts, Drive, MAX_MEMBERS, Member, Quantity, Spec};
use avalanche_simsol::model::table::{ParamKind, short};
use avalanche_simsol::plot_field;
use avalanche_simsol::raster::Raster;
use avalanche_simsol::scenario::Scenario;
use serde_json::json;
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

#[derive(clap::Args)]
pub struct HazardArgs {
    /// Scenario file (TOML): what every member shares; its [grid] places the release centre.
    scenario: PathBuf,
    /// Members of the ensemble.
    #[arg(long)]
    members: u64,
    /// Seed of the draws: the same seed and members give the same map on any machine.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// KEY=DIST: a scenario key (of the file's form, in its unit) drawn per member from
    /// normal(MEAN,SD), lognormal(MU,SIGMA) (ln of the value normal) or uniform(LO,HI). Repeat
    /// for more keys.
    #[arg(long = "vary", value_name = "KEY=DIST")]
    vary: Vec<String>,
    /// The peak that is mapped: depth [m], speed [m/s] or pressure [Pa].
    #[arg(long, value_enum, default_value = "pressure")]
    quantity: QuantityArg,
    /// Thresholds in the quantity's unit, increasing: e.g. 1000,30000 (Pa).
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true, required = true)]
    thresholds: Vec<f64>,
    /// Peaks only where the depth exceeds this [m] (default 0: every covered point).
    #[arg(long = "min-depth", default_value_t = 0.0, allow_negative_numbers = true)]
    min_depth: f64,
    /// Cell size [m] (default: 1, 2 or 5 times a power of ten, at most 400 cells along the
    /// longer side of the extent).
    #[arg(long, allow_negative_numbers = true)]
    cell: Option<f64>,
    /// `auto` (the area every member covers) or XMIN,XMAX,YMIN,YMAX in metres of the raster frame.
    #[arg(long, default_value = "auto", allow_hyphen_values = true)]
    extent: String,
    #[command(flatten)]
    frame: FrameArgs,
    /// Threads (default: every core).
    #[arg(long)]
    threads: Option<usize>,
    /// Rasters and summary only, no PNG.
    #[arg(long = "no-plots")]
    no_plots: bool,
    /// The directory to write into (made if missing).
    #[arg(short, long)]
    output: PathBuf,
    #[command(flatten)]
    solve: SolveArgs,
    /// No summary on stderr (errors and warnings still go there).
    #[arg(short, long)]
    quiet: bool,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum QuantityArg {
    Depth,
    Speed,
    Pressure,
}

impl QuantityArg {
    fn quantity(self) -> Quantity {
        match self {
            QuantityArg::Depth => Quantity::Depth,
            QuantityArg::Speed => Quantity::Speed,
            QuantityArg::Pressure => Quantity::Pressure,
        }
    }
}

/// A distribution of a `--vary` key.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Dist {
    Normal { mean: f64, sd: f64 },
    LogNormal { mu: f64, sigma: f64 },
    Uniform { lo: f64, hi: f64 },
}

impl Dist {
    /// `normal(A,B)`, `lognormal(A,B)` or `uniform(A,B)`, its parameters checked.
    fn parse(text: &str, flag: &str) -> Result<Dist, String> {
        let usage = "give normal(MEAN,SD), lognormal(MU,SIGMA) or uniform(LO,HI)";
        let (name, rest) =
            text.split_once('(').ok_or_else(|| format!("{flag}: `{text}` is not a distribution: {usage}"))?;
        let args = rest.strip_suffix(')').ok_or_else(|| format!("{flag}: `{text}` lacks its `)`: {usage}"))?;
        let v: Vec<f64> = args.split(',').filter_map(|w| w.trim().parse().ok()).collect();
        if v.len() != 2 || args.split(',').count() != 2 || !v.iter().all(|x| x.is_finite()) {
            return Err(format!("{flag}: `{text}` needs two finite numbers: {usage}"));
        }
        let (a, b) = (v[0], v[1]);
        match name.trim() {
            "normal" if b > 0.0 => Ok(Dist::Normal { mean: a, sd: b }),
            "normal" => Err(format!("{flag}: normal({a},{b}): the standard deviation must be > 0")),
            "lognormal" if b > 0.0 && a.exp().is_finite() => Ok(Dist::LogNormal { mu: a, sigma: b }),
            "lognormal" => Err(format!(
                "{flag}: lognormal({a},{b}): SIGMA (of ln of the value) must be > 0 and MU at most 709 (the median \
                 is exp(MU))"
            )),
            "uniform" if a < b => Ok(Dist::Uniform { lo: a, hi: b }),
            "uniform" => Err(format!("{flag}: uniform({a},{b}): give LO < HI")),
            other => Err(format!("{flag}: `{other}` is not a distribution: {usage}")),
        }
    }

    /// The value of two independent uniform numbers in (0, 1).
    fn draw(self, u1: f64, u2: f64) -> f64 {
        // Box–Muller: one standard normal from two uniforms.
        let normal = || (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos();
        match self {
            Dist::Normal { mean, sd } => mean + sd * normal(),
            Dist::LogNormal { mu, sigma } => (mu + sigma * normal()).exp(),
            Dist::Uniform { lo, hi } => lo + (hi - lo) * u1,
        }
    }
}

/// A uniform number in (0, 1) for (seed, member, key, draw): SplitMix64 of the four mixed, so
/// that a member's values do not depend on the others or on the threads.
fn uniform(seed: u64, member: u64, key: u64, draw: u64) -> f64 {
    let mut z = seed
        .wrapping_mul(0x9e37_79b9_7f4a_7c15)
        .wrapping_add(member.wrapping_mul(0xd1b5_4a32_d192_ed03))
        .wrapping_add(key.wrapping_mul(0xaf25_1af3_b0f0_25b5))
        .wrapping_add(draw.wrapping_mul(0x8cb9_2ba7_2f3d_8dd7));
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^= z >> 31;
    ((z >> 11) as f64 + 0.5) / (1u64 << 53) as f64
}

/// The ensemble: the base scenario and each varied key with its distribution.
struct Ensemble {
    base: Scenario,
    vary: Vec<(String, String, Dist)>,
    seed: u64,
}

impl Ensemble {
    /// Member `i`'s values.
    fn values(&self, i: u64) -> Vec<f64> {
        self.vary
            .iter()
            .enumerate()
            .map(|(j, (_, _, d))| d.draw(uniform(self.seed, i, j as u64, 0), uniform(self.seed, i, j as u64, 1)))
            .collect()
    }

    /// Member `i`'s run: the base with its values, validated as any scenario is.
    fn member(&self, i: u64) -> Result<Member, String> {
        let mut s = self.base.clone();
        for ((key, _, _), v) in self.vary.iter().zip(self.values(i)) {
            s = s.with(key, v).map_err(|e| format!("member {i}: {}", e.0))?;
        }
        Ok(Member { params: s.params, options: s.options, t_end: s.t_end, output_dt: s.output_dt, density: s.density })
    }
}

/// A threshold for a file name: `1000Pa`, `0.5m`, `12m_per_s`.
fn threshold_tag(q: Quantity, t: f64) -> String {
    let unit = match q {
        Quantity::Depth => "m",
        Quantity::Speed => "m_per_s",
        Quantity::Pressure => "Pa",
    };
    format!("{}{unit}", short(t))
}

pub fn hazard(args: &HazardArgs) -> Result<(), String> {
    let started = Instant::now();
    // Everything is checked before any member runs.
    if args.members == 0 || args.members > MAX_MEMBERS {
        return Err(format!("--members {}: give 1 to {MAX_MEMBERS} members", args.members));
    }
    let min_depth = min_depth(args.min_depth)?;
    let base = scenario_with_overrides(&args.scenario, &args.solve)?;
    let mut vary = Vec::new();
    for v in &args.vary {
        let (key, dist) =
            v.split_once('=').ok_or_else(|| format!("--vary `{v}`: give KEY=DIST, e.g. bed_rear_deg=normal(25,1)"))?;
        let key = key.trim();
        let spec = base.inputs.spec(key).map_err(|e| format!("--vary {v}: {}", e.0))?;
        if matches!(spec.kind, ParamKind::Choice { .. }) {
            return Err(format!("--vary {v}: `{key}` takes a name, not numbers: set it in the scenario file"));
        }
        if vary.iter().any(|(k, _, _): &(String, String, Dist)| k == key) {
            return Err(format!("--vary {v}: `{key}` is varied twice: give each key once"));
        }
        vary.push((key.to_string(), dist.trim().to_string(), Dist::parse(dist.trim(), &format!("--vary {v}"))?));
    }
    let quantity = args.quantity.quantity();
    let ensemble = Ensemble { base, vary, seed: args.seed };
    let n = args.members as usize;
    // Every member's values and build, before any run: a draw out of a key's range is an error
    // that names the member, the key and the range, with how many members fall outside.
    let mut bad = (0usize, None::<String>);
    for i in 0..args.members {
        if let Err(e) = ensemble.member(i) {
            bad.0 += 1;
            bad.1.get_or_insert(e);
        }
    }
    if let (k, Some(first)) = bad {
        return Err(format!(
            "{first}; {k} of {n} members are not valid scenarios: narrow the distributions (or move them inside the \
             keys' ranges)"
        ));
    }
    let frame0 = args.frame.of(&ensemble.base);
    let spec0 = |grid: Grid| Spec {
        quantity,
        thresholds: args.thresholds.clone(),
        min_depth,
        grid,
        x0: frame0.x0,
        y0: frame0.y0,
        projection: frame0.projection,
        thickness: frame0.thickness,
    };
    // The thresholds and the extent as given, checked now (a one-cell grid stands in).
    spec0(Grid::new(1, 1, 0.0, 0.0, 1.0).map_err(|e| e.to_string())?)
        .check()
        .map_err(|e| format!("--thresholds: {e}"))?;
    if let Some(c) = args.cell
        && !(c.is_finite() && c > 0.0)
    {
        return Err(format!("--cell {c}: give the cell size as a positive length in metres"));
    }
    let given = super::field::explicit_extent(&args.extent)?;
    let grid_of = |ext: &Extent| super::field::field_grid(ext, args.cell, &frame0, &args.extent);
    let early = given.as_ref().map(grid_of).transpose()?;
    if let Some(g) = &early {
        spec0(*g).check().map_err(|e| format!("--thresholds with --cell and --extent: {e}"))?;
    }
    std::fs::create_dir_all(&args.output).map_err(|e| format!("cannot create {}: {e}", args.output.display()))?;
    if !args.no_plots {
        output_file("-o", &args.output.join("exceedance.png"), Some("png"))?;
    }
    let threads = args.threads.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |t| t.get())).max(1);
    let limit = Some(Duration::from_secs_f64(args.solve.time_limit));
    let mut progress = Progress::new(args.quiet);
    let member = |i: usize| ensemble.member(i as u64);
    // Runs `work` on a thread while this one shows the progress of `done` members.
    let with_progress = |progress: &mut Progress, what: &str, work: &(dyn Fn(&AtomicUsize) + Sync)| {
        let done = AtomicUsize::new(0);
        std::thread::scope(|scope| {
            let h = scope.spawn(|| work(&done));
            while !h.is_finished() {
                std::thread::sleep(Duration::from_millis(100));
                let k = done.load(Ordering::Relaxed);
                progress.tick(|| format!("  {what}: {k} of {n} members ({:.0} %)", 100.0 * k as f64 / n as f64));
            }
        });
        progress.clear();
    };
    let grid = match early {
        Some(g) => g,
        None => {
            let out = std::sync::Mutex::new(None);
            with_progress(&mut progress, "extent", &|done| {
                let d = Drive { threads, time_limit: limit, cancel: None, done: Some(done) };
                let unit = spec0(Grid::new(1, 1, 0.0, 0.0, 1.0).expect("one cell"));
                *out.lock().unwrap_or_else(|p| p.into_inner()) = Some(hazard::ensemble_extent(&unit, n, d, member));
            });
            let (ext, driven) = out.into_inner().unwrap_or_else(|p| p.into_inner()).expect("the extent ran");
            let ext = ext.ok_or_else(|| {
                let first = driven.failed.first().map_or(String::new(), |(i, e)| format!(": member {i}: {e}"));
                format!("no member ran to its end{first}")
            })?;
            grid_of(&ext)?
        }
    };
    let spec = spec0(grid);
    spec.check().map_err(|e| format!("--thresholds on the raster of {} x {} cells: {e}", grid.ncols, grid.nrows))?;
    let t_map = Instant::now();
    let outcome = std::sync::Mutex::new(None);
    with_progress(&mut progress, "exceedance", &|done| {
        let d = Drive { threads, time_limit: limit, cancel: None, done: Some(done) };
        *outcome.lock().unwrap_or_else(|p| p.into_inner()) = Some(hazard::exceedance(&spec, n, d, member));
    });
    let map_seconds = t_map.elapsed().as_secs_f64();
    let (counts, driven) =
        outcome.into_inner().unwrap_or_else(|p| p.into_inner()).expect("the map ran").map_err(|e| e.to_string())?;
    write_outputs(args, &ensemble, &counts, &driven.failed, map_seconds, started)?;
    Ok(())
}

/// The rasters, the summary and the picture of a finished map.
fn write_outputs(
    args: &HazardArgs,
    ensemble: &Ensemble,
    counts: &Counts,
    failed: &[(usize, String)],
    map_seconds: f64,
    started: Instant,
) -> Result<(), String> {
    let spec = counts.spec();
    let grid = spec.grid;
    let m = counts.members();
    if m == 0 {
        return Err(format!(
            "no member ran to its end: {}",
            failed.first().map_or("".into(), |(i, e)| format!("member {i}: {e}"))
        ));
    }
    let all = counts.counts();
    let dir = &args.output;
    let mut files = Outputs::new();
    let mut summary = Vec::new();
    for (j, &th) in spec.thresholds.iter().enumerate() {
        let c = &all[j * grid.len()..(j + 1) * grid.len()];
        let p: Vec<f64> = c.iter().map(|&k| k as f64 / m as f64).collect();
        let se: Vec<f64> = p.iter().map(|&p| (p * (1.0 - p) / m as f64).sqrt()).collect();
        let tag = threshold_tag(spec.quantity, th);
        let name = format!("exceedance_{}_{tag}.asc", spec.quantity);
        Raster { grid, nodata: None, values: p.clone() }.write(&files.file(&dir.join(&name))?)?;
        Raster { grid, nodata: None, values: se }
            .write(&files.file(&dir.join(format!("stderr_{}_{tag}.asc", spec.quantity)))?)?;
        let area = c.iter().filter(|&&k| k > 0).count() as f64 * grid.cell * grid.cell;
        summary.push(json!({
            "threshold": th, "unit": spec.quantity.unit(), "raster": name,
            "max_probability": p.iter().copied().fold(0.0, f64::max),
            "area_m2_probability_above_0": area,
        }));
        if !args.no_plots {
            let png = dir.join(format!("exceedance_{}_{tag}.png", spec.quantity));
            let title = format!("P({} > {} {}) from {m} members", spec.quantity, short(th), spec.quantity.unit());
            let frame = spec.frame(ensemble.base.params.tunables.zeta);
            plot_field::raster_png(
                &grid,
                &frame,
                &p,
                (0.0, 1.0),
                &plot_field::zones(),
                &title,
                "probability",
                &super::field::marks_of(&ensemble.base, &frame),
                &files.file(&png)?,
            )?;
        }
    }
    let doc = json!({
        "scenario": ensemble.base.name,
        "members": m,
        "members_asked": args.members,
        "seed": ensemble.seed,
        "vary": ensemble.vary.iter().map(|(k, d, _)| json!({"key": k, "distribution": d})).collect::<Vec<_>>(),
        "quantity": spec.quantity.name(),
        "min_depth_m": spec.min_depth,
        "frame": format!("{:?}", spec.projection).to_lowercase(),
        "thickness": format!("{:?}", spec.thickness).to_lowercase(),
        "grid": {"ncols": grid.ncols, "nrows": grid.nrows, "xllcorner": grid.xll, "yllcorner": grid.yll, "cellsize": grid.cell},
        "thresholds": summary,
        "failed": failed.iter().take(20).map(|(i, e)| json!({"member": i, "error": e})).collect::<Vec<_>>(),
        "failed_count": failed.len(),
        "outside_raster": counts.outside(),
        "seconds": {"map": map_seconds, "total": started.elapsed().as_secs_f64()},
        "stderr": "binomial standard error sqrt(p (1 - p) / members) per cell",
    });
    let text = serde_json::to_string_pretty(&doc).map_err(|e| e.to_string())?;
    std::fs::write(files.file(&dir.join("hazard.json"))?, text + "\n")
        .map_err(|e| format!("cannot write {}: {e}", dir.join("hazard.json").display()))?;
    let written = files.commit()?;
    if !failed.is_empty() {
        let (i, e) = &failed[0];
        say(format_args!(
            "warning: {} of {} members failed and are left out of the map (member {i}: {e})",
            failed.len(),
            args.members
        ));
    }
    if counts.outside() > 0 {
        say(format_args!(
            "warning: {} of {m} members reach beyond the raster: what they exceed outside it is not mapped (widen \
             --extent)",
            counts.outside()
        ));
    }
    if !args.quiet {
        say(format_args!(
            "exceedance of peak {} at {} thresholds from {m} members on {} x {} cells of {} m: {:.2} s ({:.0} members/s)",
            spec.quantity,
            spec.thresholds.len(),
            grid.ncols,
            grid.nrows,
            short(grid.cell),
            map_seconds,
            m as f64 / map_seconds
        ));
        say(format_args!("wrote {} files into {}", written.len(), dir.display()));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_follow_their_distributions() {
        let n = 20_000;
        let draw = |d: Dist| -> Vec<f64> { (0..n).map(|i| d.draw(uniform(7, i, 0, 0), uniform(7, i, 0, 1))).collect() };
        let stats = |v: &[f64]| {
            let m = v.iter().sum::<f64>() / v.len() as f64;
            (m, (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (v.len() - 1) as f64).sqrt())
        };
        let (m, s) = stats(&draw(Dist::Normal { mean: 25.0, sd: 2.0 }));
        assert!((m - 25.0).abs() < 0.05 && (s - 2.0).abs() < 0.05, "{m} {s}");
        let v: Vec<f64> = draw(Dist::LogNormal { mu: 1.0, sigma: 0.5 }).iter().map(|x| x.ln()).collect();
        let (m, s) = stats(&v);
        assert!((m - 1.0).abs() < 0.02 && (s - 0.5).abs() < 0.02, "{m} {s}");
        let v = draw(Dist::Uniform { lo: 2.0, hi: 4.0 });
        assert!(v.iter().all(|x| (2.0..4.0).contains(x)));
        let (m, s) = stats(&v);
        assert!((m - 3.0).abs() < 0.02 && (s - 2.0 / 12f64.sqrt()).abs() < 0.02, "{m} {s}");
        for (text, want) in [
            ("normal(1,0)", "the standard deviation must be > 0"),
            ("uniform(2,1)", "give LO < HI"),
            ("lognormal(800,1)", "MU at most 709"),
            ("gamma(1,2)", "`gamma` is not a distribution"),
            ("normal(1)", "needs two finite numbers"),
            ("normal(1,nan)", "needs two finite numbers"),
        ] {
            let e = Dist::parse(text, "--vary k").unwrap_err();
            assert!(e.contains(want), "{text}: {e}");
        }
    }
}
