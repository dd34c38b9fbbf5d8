//! The field's commands: the probe and section CSVs and summaries, the rasters and pictures, the
//! comparison with a raster perturbed by a known amount, and every bad input refused in one line.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_avalanche-simsol"))
}

fn example(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("examples").join(name)
}

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("avalanche-field-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn ok(out: &Output) -> String {
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// The one-line error of a failed run.
fn fails(out: &Output) -> String {
    assert!(!out.status.success(), "must fail");
    let e = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(e.starts_with("error: ") && e.lines().count() == 1, "one line: {e}");
    e
}

#[test]
fn the_dimensionless_probe_csv_has_exactly_its_columns_and_numbers_file_probes_then_at_probes() {
    let d = dir("dimless");
    let text = std::fs::read_to_string(example("fig04_eps_xy_1.toml")).unwrap()
        + "\n[[probe]]\nname = \"p\"\nx = 2.0\ny = 0.5\n";
    let scen = d.join("s.toml");
    std::fs::write(&scen, text).unwrap();
    let out = bin()
        .args(["probe", "--dimensionless", "--at", "1,0", "--at", "-3,0.25", "--quiet"])
        .arg(&scen)
        .output()
        .unwrap();
    ok(&out);
    let csv = String::from_utf8(out.stdout).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next().unwrap(), "t,probe,x,y,h,u,v");
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    assert_eq!(rows.len(), 101 * 3, "one row per output time and probe");
    assert_eq!((rows[0][1], rows[0][2], rows[0][3]), (0.0, 2.0, 0.5));
    assert_eq!((rows[1][1], rows[1][2], rows[2][1], rows[2][2]), (1.0, 1.0, 2.0, -3.0));
    // Outside the footprint: no material and no velocity; the point (1, 0) at t = 0 is on the
    // margin, the point (-3, 0.25) is never reached.
    assert!(rows.iter().filter(|r| r[1] == 2.0).all(|r| r[4] == 0.0 && r[5] == 0.0 && r[6] == 0.0));
    let at = |t: f64, p: f64| rows.iter().find(|r| (r[0] - t).abs() < 1e-9 && r[1] == p).unwrap().clone();
    let r = at(5.0, 0.0);
    assert!(r[4] > 0.0 && r[5] > 0.0, "{r:?}");
}

#[test]
fn the_physical_probe_csv_sections_and_summary_carry_units_and_located_times() {
    let d = dir("phys");
    let (csv, json) = (d.join("p.csv"), d.join("p.json"));
    let out = bin()
        .arg("probe")
        .arg(example("physical_dam.toml"))
        .arg("-o")
        .arg(&csv)
        .arg("--summary")
        .arg(&json)
        .output()
        .unwrap();
    let stderr = ok(&out);
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(
        text.lines().next().unwrap(),
        "time_s,probe,name,x_m,y_m,depth_m,u_m_per_s,v_m_per_s,speed_m_per_s,pressure_pa"
    );
    assert_eq!(text.lines().count(), 1 + 161 * 2);
    let sec = std::fs::read_to_string(d.join("p_sections.csv")).unwrap();
    assert_eq!(sec.lines().next().unwrap(), "time_s,section,name,x_m,flux_m3_per_s,volume_m3");
    let last: Vec<&str> = sec.lines().last().unwrap().split(',').collect();
    let v: f64 = last[5].parse().unwrap();
    assert!((v - std::f64::consts::PI * 10.0 * 100.0 * 100.0 / 2.0).abs() < 1e-3, "the whole pile passed: {v}");
    assert!(stderr.contains("probe 0 `dam` at x = 800 m, y = 0 m: arrival"), "{stderr}");
    assert!(stderr.contains("section 0 `dam_line` at x = 800 m: first material at"), "{stderr}");
    let j: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let dam = &j["probes"][0];
    assert_eq!(dam["name"], "dam");
    let (arr, end) = (dam["arrival"].as_f64().unwrap(), dam["passage_end"].as_f64().unwrap());
    let tpd = dam["peak_depth"]["time"].as_f64().unwrap();
    assert!(arr < tpd && tpd < end, "{dam}");
    // The pressure is rho |u|^2 with the scenario's density (300 kg/m3) at the speed's peak.
    let (sp, pp) = (dam["peak_speed"]["value"].as_f64().unwrap(), dam["peak_pressure"]["value"].as_f64().unwrap());
    assert!((pp - 300.0 * sp * sp).abs() < 1e-9 * pp);
    assert_eq!(j["sections"][0]["first"], dam["arrival"], "the front reaches the section's axis point first");
    assert_eq!(j["units"]["pressure"], "Pa");
    // The summary's numbers are the core's located values (what Python's station outputs read).
    use avalanche_simsol::runner::{Follow, locate, located_columns, start};
    let s = avalanche_simsol::scenario::Scenario::from_file(&example("physical_dam.toml")).unwrap();
    let mut sim = start(&s.plan(), &s.field, Follow::Pile, s.t_end, &mut |_| {}).unwrap().sim;
    let found = locate(&s.plan(), &s.field, &avalanche_simsol::simulation::Budget::default(), &mut sim).unwrap();
    let columns = located_columns(&s.field, true);
    let value = |name: &str| {
        let (_, c) = columns.iter().find(|(n, _)| n == name).unwrap_or_else(|| panic!("no {name}"));
        found.value(c.quantity, c.station, true)
    };
    for (k, p) in ["dam", "dam_east_60m"].iter().enumerate() {
        let json = &j["probes"][k];
        for (name, key) in [
            ("arrival_time_s", &json["arrival"]),
            ("passage_end_s", &json["passage_end"]),
            ("peak_depth_m", &json["peak_depth"]["value"]),
            ("peak_depth_time_s", &json["peak_depth"]["time"]),
            ("peak_speed_m_per_s", &json["peak_speed"]["value"]),
            ("peak_pressure_pa", &json["peak_pressure"]["value"]),
            ("peak_pressure_time_s", &json["peak_pressure"]["time"]),
        ] {
            assert_eq!(value(&format!("{p}.{name}")), key.as_f64(), "{p}.{name}");
        }
    }
    let line = &j["sections"][0];
    for (name, key) in
        [("first_s", &line["first"]), ("last_s", &line["last"]), ("volume_passed_m3", &line["volume_passed"])]
    {
        assert_eq!(value(&format!("dam_line.{name}")), key.as_f64(), "dam_line.{name}");
    }
}

#[test]
fn bad_probes_and_field_tables_are_refused_in_one_line_naming_the_key_and_the_range() {
    let d = dir("bad");
    let base = std::fs::read_to_string(example("physical_100m.toml")).unwrap();
    for (extra, want) in [
        (
            "[[probe]]\nname = \"a\"\nx_m = nan\ny_m = 0.0\n",
            "[[probe]] 0 (`a`): `x_m` = nan m is out of range: allowed [-1e9, 1e9] m",
        ),
        ("[[probe]]\nname = \"a\"\nx_m = inf\ny_m = 0.0\n", "[[probe]] 0 (`a`): `x_m` = inf m is out of range"),
        ("[[probe]]\nname = \"a\"\nx_m = 1.0\n", "[[probe]] 0 (`a`): give either `x_m` and `y_m`"),
        ("[[probe]]\nname = \"a\"\nx_m = 1.0\ny = 0.0\n", "give either `x_m` and `y_m`"),
        ("[[probe]]\nx_m = 1.0\ny_m = 0.0\n", "[[probe]] 0: `name` is missing"),
        (
            "[[probe]]\nname = \"a,b\"\nx_m = 1.0\ny_m = 0.0\n",
            "[[probe]] 0: `name` = \"a,b\" cannot name its outputs (`<name>.<quantity>`): give a name of letters, \
             digits and _ that does not start with a digit",
        ),
        ("[[probe]]\nname = \"dam.1\"\nx_m = 1.0\ny_m = 0.0\n", "`name` = \"dam.1\" cannot name its outputs"),
        ("[[section]]\nname = \"2nd\"\nx_m = 1.0\n", "[[section]] 0: `name` = \"2nd\" cannot name its outputs"),
        (
            "[[probe]]\nname = \"dam\"\nx_m = 1.0\ny_m = 0.0\n[[section]]\nname = \"dam\"\nx_m = 1.0\n",
            "section 0 (`dam`): the name `dam` is also probe 0's: give each probe and section its own name, as it \
             names their outputs (`dam.<quantity>`)",
        ),
        (
            "[[probe]]\nname = \"a\"\nx_m = 1.0\ny_m = 0.0\nz_m = 1\n",
            "unknown key `z_m` in [[probe]] 0: its keys are name, x_m, y_m, x, y",
        ),
        ("[[section]]\nname = \"s\"\n", "[[section]] 0 (`s`): give either `x_m`"),
        (
            "[flow]\ndensity_kg_per_m3 = 0.0\n",
            "`density_kg_per_m3` = 0 kg/m3 is out of range: allowed [1, 20000] kg/m3",
        ),
        ("[flow]\nrho = 300.0\n", "unknown key `rho` in [flow]: its keys are density_kg_per_m3"),
        ("[grid]\nx0_m = \"left\"\n", "[grid] `x0_m` = \"left\" is not a number"),
        ("probe = 3\n", "`probe` must be a list of tables [[probe]]"),
    ] {
        let p = d.join("s.toml");
        std::fs::write(&p, format!("{extra}{base}")).unwrap();
        let e = fails(&bin().arg("probe").arg(&p).output().unwrap());
        assert!(e.contains(want), "{extra}: {e}");
    }
    let s = example("physical_dam.toml");
    for (args, want) in [
        (vec!["--at", "nan,0"], "--at `nan,0`: give a probe's X,Y as 2 finite numbers"),
        (vec!["--at", "1"], "--at `1`: give a probe's X,Y as 2 finite numbers"),
        (vec!["--at", "2e9,0"], "--at 2e9,0: `x_m` = 2e9 m is out of range: allowed [-1e9, 1e9] m"),
        (vec!["--section", "inf"], "--section `inf`: give a section's X as 1 finite numbers"),
    ] {
        let e = fails(&bin().arg("probe").args(&args).arg(&s).output().unwrap());
        assert!(e.contains(want), "{args:?}: {e}");
    }
}

fn field(args: &[&str], out: &Path) -> Output {
    bin().arg("field").arg(example("physical_dam.toml")).args(args).arg("-o").arg(out).output().unwrap()
}

#[test]
fn the_field_command_writes_rasters_peak_maps_and_pictures() {
    let d = dir("field");
    let stderr = ok(&field(&["--times", "0,40", "--cell", "10", "--frames", "3"], &d));
    for f in [
        "depth_t0s.asc",
        "speed_t40s.asc",
        "pressure_t40s.asc",
        "peak_depth.asc",
        "peak_speed.asc",
        "peak_pressure.asc",
        "depth_contours.png",
        "profiles.png",
        "peak_depth.png",
        "depth.gif",
    ] {
        assert!(d.join(f).metadata().is_ok_and(|m| m.len() > 100), "{f}");
    }
    assert!(stderr.contains("the release centre at (0, 0) m is a cell centre"), "{stderr}");
    let peak = avalanche_simsol::raster::Raster::read(&d.join("peak_depth.asc")).unwrap();
    let at0 = avalanche_simsol::raster::Raster::read(&d.join("depth_t0s.asc")).unwrap();
    assert_eq!(peak.grid, at0.grid);
    // The release centre's cell: the peak depth there is the release height, reached at t = 0.
    let g = peak.grid;
    let (i, r) = (((0.0 - g.xll) / g.cell) as usize, ((g.yll + g.nrows as f64 * g.cell - 0.0) / g.cell) as usize);
    assert_eq!(peak.values[r * g.ncols + i], 10.0);
    assert!(peak.values.iter().zip(&at0.values).all(|(p, a)| p >= a), "a peak is at least any time's value");
    let png = std::fs::read(d.join("peak_depth.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    assert_eq!(&std::fs::read(d.join("depth.gif")).unwrap()[..6], b"GIF89a");
}

#[test]
fn a_raster_of_too_many_cells_is_refused_before_any_work_with_the_cell_size_that_fits() {
    let d = dir("big");
    let e = fails(&field(&["--cell", "0.1", "--extent", "-200,2000,-300,300"], &d));
    assert!(e.contains("cells, more than 10000000: choose a cell size of at least 0.364 m"), "{e}");
    assert!(std::fs::read_dir(&d).unwrap().next().is_none(), "nothing written");
    for (args, want) in [
        (vec!["--cell", "-1"], "--cell -1: give the cell size as a positive length"),
        (vec!["--extent", "0,1,2"], "--extent `0,1,2`: give auto or XMIN,XMAX,YMIN,YMAX as 4 finite numbers"),
        (vec!["--extent", "5,1,0,1"], "the extent 5,1,0,1 is empty"),
        (vec!["--times", "100"], "--times 100: not a time of the run, which goes from 0 to 80 s"),
    ] {
        let e = fails(&field(&args, &d));
        assert!(e.contains(want), "{args:?}: {e}");
    }
}

fn compare(raster: &Path, time: &str, quantity: &str, png: &Path) -> Output {
    bin()
        .arg("compare")
        .arg(example("physical_dam.toml"))
        .arg("--raster")
        .arg(raster)
        .args(["--time", time, "--quantity", quantity, "--png"])
        .arg(png)
        .arg("--json")
        .arg(png.with_extension("json"))
        .output()
        .unwrap()
}

#[test]
fn compare_reports_a_known_perturbation_of_a_raster_the_project_wrote() {
    let d = dir("compare");
    ok(&field(&["--times", "30", "--cell", "5", "--no-plots"], &d));
    for (file, q) in [("depth_t30s.asc", "depth"), ("speed_t30s.asc", "speed")] {
        let mut r = avalanche_simsol::raster::Raster::read(&d.join(file)).unwrap();
        let exact = compare(&d.join(file), "30", q, &d.join("same.png"));
        ok(&exact);
        let j: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(d.join("same.json")).unwrap()).unwrap();
        assert!(j["l1"].as_f64().unwrap() < 1e-8 && j["max"].as_f64().unwrap() < 1e-8, "{j}");
        // Every value 2 % too large: each relative error is 0.02.
        r.values.iter_mut().for_each(|v| *v *= 1.02);
        let p = d.join(format!("perturbed_{file}"));
        r.write(&p).unwrap();
        let stderr = ok(&compare(&p, "30", q, &d.join("diff.png")));
        let j: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(d.join("diff.json")).unwrap()).unwrap();
        for k in ["l1", "l2", "max"] {
            assert!((j[k].as_f64().unwrap() - 0.02).abs() < 1e-7, "{q} {k}: {j}");
        }
        assert!(stderr.contains("errors relative to the analytic field's norms: L1 0.02"), "{stderr}");
        assert!(d.join("diff.png").metadata().unwrap().len() > 1000);
    }
}

#[test]
fn compare_refuses_a_malformed_raster_naming_the_file_and_line() {
    let d = dir("badasc");
    let good = "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 5\n1 2\n3 4\n";
    for (text, want) in [
        (good.replace("nrows 2", "rows 2"), "bad.asc:2: expected the header line `nrows VALUE`, found `rows 2`"),
        (good.replace("3 4", "3"), "bad.asc:7: row 2 has 1 values, expected ncols = 2"),
        (good.replace("\n3 4", ""), "bad.asc:7: the file ends after 1 rows of values, expected nrows = 2"),
    ] {
        let p = d.join("bad.asc");
        std::fs::write(&p, text).unwrap();
        let e = fails(&compare(&p, "30", "depth", &d.join("x.png")));
        assert!(e.contains(want), "{e}");
    }
    let p = d.join("far.asc");
    std::fs::write(&p, "ncols 2\nnrows 2\nxllcorner 1e6\nyllcorner 0\ncellsize 5\n1 2\n3 4\n").unwrap();
    let e = fails(&compare(&p, "30", "depth", &d.join("x.png")));
    assert!(e.contains("the raster does not overlap the pile"), "{e}");
}

/// The output of `cmd`, which must return within `secs` seconds (it is killed otherwise).
fn within(mut cmd: Command, secs: u64) -> Output {
    use std::process::Stdio;
    let mut child = cmd.stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
    let t0 = std::time::Instant::now();
    while child.try_wait().unwrap().is_none() {
        if t0.elapsed().as_secs() > secs {
            child.kill().ok();
            panic!("{cmd:?} did not return within {secs} s");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.wait_with_output().unwrap()
}

fn compare_cmd(raster: &Path, extra: &[&str]) -> Command {
    let mut c = bin();
    c.arg("compare").arg(example("physical_dam.toml")).arg("--raster").arg(raster);
    c.args(["--time", "30", "--quantity", "depth"]).args(extra);
    c
}

#[test]
fn compare_of_values_near_the_largest_double_returns_finite_errors_or_says_why() {
    let d = dir("huge");
    ok(&field(&["--times", "30", "--cell", "5", "--no-plots"], &d));
    let r = avalanche_simsol::raster::Raster::read(&d.join("depth_t30s.asc")).unwrap();
    for scale in [1e155, 1e300, 1.7e308] {
        let mut big = r.clone();
        big.values.iter_mut().for_each(|v| *v = if *v > 0.0 { scale } else { 0.0 });
        let p = d.join(format!("big{scale:e}.asc"));
        big.write(&p).unwrap();
        let json = d.join("big.json");
        let out = within(
            compare_cmd(&p, &["--png", d.join("big.png").to_str().unwrap(), "--json", json.to_str().unwrap()]),
            120,
        );
        let stderr = ok(&out);
        assert!(!stderr.contains("inf") && !stderr.contains("NaN"), "{scale:e}: {stderr}");
        let j: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
        for k in ["l1", "l2", "max", "max_abs_difference"] {
            assert!(j[k].as_f64().is_some_and(f64::is_finite), "{scale:e} {k}: {j}");
        }
        // Every covered cell holds `scale`: the largest difference is scale less the depth there.
        assert!((j["max_abs_difference"].as_f64().unwrap() / scale - 1.0).abs() < 1e-12, "{j}");
    }
}

#[test]
fn compare_reads_only_a_regular_raster_bounded_by_its_header() {
    let d = dir("unbounded");
    let png = d.join("x.png");
    let png = png.to_str().unwrap();
    let e = fails(&within(compare_cmd(Path::new("/dev/zero"), &["--png", png]), 30));
    assert!(e.contains("/dev/zero") && e.contains("not a regular file"), "{e}");
    let fifo = d.join("fifo.asc");
    let made = Command::new("mkfifo").arg(&fifo).status().is_ok_and(|s| s.success());
    if made {
        let e = fails(&within(compare_cmd(&fifo, &["--png", png]), 30));
        assert!(e.contains("not a regular file"), "{e}");
    }
    // A header of 2 x 2 cells with 10 MB behind it: refused from the header, before the rest.
    let p = d.join("long.asc");
    let mut text = b"ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 5\n1 2\n3 4\n".to_vec();
    text.resize(10 << 20, b' ');
    std::fs::write(&p, text).unwrap();
    let e = fails(&within(compare_cmd(&p, &["--png", png]), 30));
    assert!(e.contains("long.asc") && e.contains("more than a raster (ESRI ASCII grid) may have (4256 bytes)"), "{e}");
}

#[test]
fn field_and_compare_messages_name_the_flags_given_and_show_what_differs() {
    let d = dir("messages");
    for (args, want, not) in [
        (vec!["--times", "80.0000001"], "--times 80.0000001: not a time of the run, which goes from 0 to 80 s", ""),
        (vec!["--cell", "5e-324"], "--cell 5e-324 --extent auto:", "nan"),
        (vec!["--extent", "-1.7e308,1.7e308,0,1"], "--extent -1.7e308,1.7e308,0,1: the extent", "--cell"),
        (vec!["--extent", "0,0,0,0"], "--extent 0,0,0,0: the extent 0,0,0,0 is empty", "--cell"),
    ] {
        let e = fails(&field(&args, &d));
        assert!(e.contains(want) && (not.is_empty() || !e.contains(not)), "{args:?}: {e}");
    }
    ok(&field(&["--times", "30", "--cell", "10", "--no-plots"], &d));
    let raster = d.join("depth_t30s.asc");
    for (png, want) in [
        (".", "--png .: it is a directory: give a file name ending in .png"),
        ("/nonexistent/x.png", "the directory /nonexistent does not exist: create it first"),
        ("x.jpg", "--png x.jpg: give a file name ending in .png"),
    ] {
        let e = fails(&compare_cmd(&raster, &["--png", png]).output().unwrap());
        assert!(e.contains(want), "{png}: {e}");
    }
    let png = d.join("x.png");
    let png = png.to_str().unwrap();
    // Every cell without data; and a raster behind a byte-order mark, which is read.
    let r = avalanche_simsol::raster::Raster::read(&raster).unwrap();
    let none =
        avalanche_simsol::raster::Raster { nodata: Some(-9999.0), values: vec![-9999.0; r.values.len()], ..r.clone() };
    let p = d.join("none.asc");
    none.write(&p).unwrap();
    let e = fails(&compare_cmd(&p, &["--png", png]).output().unwrap());
    assert!(e.contains("every cell of the raster is without data (NODATA)"), "{e}");
    let p = d.join("bom.asc");
    std::fs::write(&p, format!("\u{feff}{}", r.to_asc())).unwrap();
    ok(&compare_cmd(&p, &["--png", png]).output().unwrap());
    // --quiet: nothing on stderr.
    let out = compare_cmd(&raster, &["--png", png, "--quiet"]).output().unwrap();
    assert!(out.status.success() && out.stderr.is_empty(), "{}", String::from_utf8_lossy(&out.stderr));
}

#[test]
fn hazard_refuses_bad_input_before_any_work_and_maps_an_ensemble() {
    let d = dir("hazard");
    let hazard = |args: &[&str]| {
        bin().arg("hazard").arg(example("physical_dam.toml")).args(args).arg("-o").arg(&d).output().unwrap()
    };
    let vary = ["--vary", "bed_rear_deg=normal(25,1)"];
    for (args, want) in [
        (vec!["--members", "0", "--thresholds", "1000"], "--members 0: give 1 to"),
        (vec!["--members", "10", "--thresholds", "1000,nan"], "the threshold NaN Pa is not a positive pressure"),
        (vec!["--members", "10", "--thresholds", "30000,1000"], "are not increasing"),
        (vec!["--members", "10", "--thresholds", "1000", "--vary", "friction=normal(25,1)"], "unknown key `friction`"),
        (vec!["--members", "10", "--thresholds", "1000", "--vary", "bed_rear_deg=normal(25,-1)"], "must be > 0"),
        (vec!["--members", "10", "--thresholds", "1000", "--vary", "bed_rear_deg=gamma(1,2)"], "not a distribution"),
        (vec!["--members", "10", "--thresholds", "1000", "--vary", "bed_rear_deg"], "give KEY=DIST"),
        (
            vec!["--members", "50", "--thresholds", "1000", "--vary", "bed_rear_deg=uniform(20,40)"],
            "members are not valid scenarios",
        ),
        (
            vec!["--members", "10", "--thresholds", "1000", "--cell", "0.1", "--extent", "-200,2000,-300,300"],
            "more than 10000000",
        ),
        (vec!["--members", "10", "--thresholds", "1000", "--min-depth", "-1"], "--min-depth -1"),
    ] {
        let e = fails(&hazard(&args));
        assert!(e.contains(want), "{args:?}: {e}");
        assert!(!d.join("hazard.json").exists(), "{args:?}: nothing written");
    }
    let stderr = ok(&hazard(
        &[
            &["--members", "200", "--seed", "4", "--thresholds", "1000,30000", "--cell", "20", "--no-plots"][..],
            &vary[..],
        ]
        .concat(),
    ));
    assert!(stderr.contains("from 200 members"), "{stderr}");
    let j: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(d.join("hazard.json")).unwrap()).unwrap();
    assert_eq!((j["members"].as_u64(), j["failed_count"].as_u64()), (Some(200), Some(0)), "{j}");
    let p = avalanche_simsol::raster::Raster::read(&d.join("exceedance_pressure_1000Pa.asc")).unwrap();
    let q = avalanche_simsol::raster::Raster::read(&d.join("exceedance_pressure_30000Pa.asc")).unwrap();
    assert!(p.values.iter().zip(&q.values).all(|(a, b)| a >= b && (0.0..=1.0).contains(a)));
    assert!(p.values.iter().any(|&v| v > 0.0 && v < 1.0), "a cell in between");
    // The same seed gives the same map on one thread.
    let again = dir("hazard-again");
    let args = [&["--members", "200", "--seed", "4", "--thresholds", "1000,30000", "--cell", "20"][..], &vary[..]];
    ok(&bin()
        .arg("hazard")
        .arg(example("physical_dam.toml"))
        .args(args.concat())
        .args(["--threads", "1", "--no-plots", "-o"])
        .arg(&again)
        .output()
        .unwrap());
    let p1 = std::fs::read(again.join("exceedance_pressure_1000Pa.asc")).unwrap();
    assert_eq!(p1, std::fs::read(d.join("exceedance_pressure_1000Pa.asc")).unwrap());
}

#[test]
fn dem_writes_the_plane_and_the_release_in_the_horizontal_frame() {
    let d = dir("dem");
    for thickness in ["normal", "vertical"] {
        let out = bin()
            .arg("dem")
            .arg(example("physical_dam.toml"))
            .args(["--cell", "2", "--extent", "-150,150,-120,120", "--thickness", thickness, "-o"])
            .arg(&d)
            .output()
            .unwrap();
        ok(&out);
        let z = avalanche_simsol::raster::Raster::read(&d.join("dem.asc")).unwrap();
        let h = avalanche_simsol::raster::Raster::read(&d.join("release.asc")).unwrap();
        assert_eq!(z.grid, h.grid);
        let g = z.grid;
        // The plane of the dam example (40 deg): the elevation falls by tan 40 deg per metre of X.
        let tan = 40f64.to_radians().tan();
        for row in z.values.chunks(g.ncols) {
            for w in row.windows(2) {
                assert!((w[0] - w[1] - g.cell * tan).abs() < 1e-5, "{w:?}");
            }
        }
        // The release is 10 m at its centre (normal), its footprint X/cos(zeta) by 100 m, and its
        // volume pi H Lx Ly / 2 (the horizontal frame's identity: normal thickness over the
        // horizontal area is the volume times cos zeta).
        let cos = 40f64.to_radians().cos();
        let v: f64 = h.values.iter().sum::<f64>() * g.cell * g.cell;
        let want = std::f64::consts::PI * 10.0 * 100.0 * 100.0 / 2.0 * if thickness == "normal" { cos } else { 1.0 };
        assert!((v - want).abs() < 1e-3 * want, "{thickness}: {v} vs {want}");
        let top = h.values.iter().copied().fold(0.0, f64::max);
        assert!((top - if thickness == "normal" { 10.0 } else { 10.0 / cos }).abs() < 1e-2, "{top}");
    }
}
