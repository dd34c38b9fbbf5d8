//! The command-line program: CSV with units, the dimensionless columns, overrides, the summary,
//! and clear errors with a non-zero exit.

use std::path::PathBuf;
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_avalanche-simsol"))
}

fn example(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("examples").join(name)
}

fn tmp(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("avalanche-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn physical_csv_has_units_in_the_header_and_one_row_per_output_step() {
    let out = bin().args(["run"]).arg(example("physical_100m.toml")).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let csv = String::from_utf8(out.stdout).unwrap();
    let mut lines = csv.lines();
    let header = lines.next().unwrap();
    for col in [
        "time_s",
        "x_c_m",
        "u_c_m_per_s",
        "semi_length_m",
        "semi_width_rate_m_per_s",
        "front_m",
        "rear_speed_m_per_s",
        "peak_depth_m",
        "footprint_area_m2",
        "mode",
        "valid",
    ] {
        assert!(header.split(',').any(|h| h == col), "missing {col} in {header}");
    }
    let rows: Vec<&str> = lines.collect();
    let scenario = std::fs::read_to_string(example("physical_100m.toml")).unwrap();
    assert!(scenario.contains("t_end_s = 60.0") && scenario.contains("output_dt_s = 0.5"));
    assert_eq!(rows.len(), 121);
    let last: Vec<&str> = rows[120].split(',').collect();
    let t: f64 = last[0].parse().unwrap();
    assert!((t - 60.0).abs() < 1e-9, "{t}");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("final:") && stderr.contains("work:") && stderr.contains("event:"), "{stderr}");
}

/// A physical run speaks metres and seconds: its final line (the groups after it), its events
/// (dimensionless time after them) and a bound's error; a dimensionless run keeps its numbers.
#[test]
fn a_physical_run_reports_in_metres_and_seconds() {
    let csv = std::env::temp_dir().join(format!("avalanche-cli-units-{}.csv", std::process::id()));
    let run = |args: &[&str], file: &str| {
        bin().arg("run").arg("-o").arg(&csv).args(args).arg(example(file)).output().unwrap()
    };
    let out = run(&[], "physical_100m.toml");
    let stderr = String::from_utf8_lossy(&out.stderr);
    let line =
        |start: &str| stderr.lines().find(|l| l.starts_with(start)).unwrap_or_else(|| panic!("{stderr}")).to_string();
    let fin = line("final:");
    assert!(fin.starts_with("final: t = 60.000000 s, mode stick, x_c = 1199."), "{fin}");
    assert!(fin.contains(" m, u_c = ") && fin.contains(" m/s, semi_length = ") && fin.ends_with(")"), "{fin}");
    assert!(fin.contains("(dimensionless: x_c = 11.994200, "), "{fin}");
    let switch = line("event: t = 20.4");
    assert!(switch.contains(" s: down-slope extend -> stick  [dimensionless t = 6.40197"), "{switch}");
    let out = run(&["--max-steps", "10"], "physical_100m.toml");
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(e.contains("stopped after 10 integrator steps at t = ") && e.contains(" s without reaching"), "{e}");
    let out = run(&[], "fig04_eps_xy_1.toml");
    let _ = std::fs::remove_file(&csv);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("x_c = 4.182477, u_c = 0.462174, g = 3.002635, f = 1.571796 (dimensionless)"), "{stderr}");
    assert!(stderr.contains("from t = 0.000000: the similarity"), "{stderr}");
}

#[test]
fn dimensionless_csv_has_exactly_the_paper_columns() {
    let out = bin().args(["run", "--dimensionless", "--quiet"]).arg(example("fig04_eps_xy_1.toml")).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let csv = String::from_utf8(out.stdout).unwrap();
    assert_eq!(csv.lines().next().unwrap(), "t,x_c,u_c,g,g_dot,f,f_dot,mode");
    let modes: Vec<&str> = csv.lines().skip(1).map(|l| l.rsplit(',').next().unwrap()).collect();
    assert!(modes.iter().all(|m| ["rest", "extend", "contract", "stick", "deposited"].contains(m)));
    assert!(out.stderr.is_empty(), "--quiet prints nothing");
}

#[test]
fn overrides_apply_and_output_goes_to_a_file() {
    let file = std::env::temp_dir().join(format!("avalanche-cli-out-{}.csv", std::process::id()));
    let out = bin()
        .args(["run", "--dimensionless", "--method", "rodas4", "--rtol", "1e-6", "--dt", "0.5", "--t-end", "2", "-o"])
        .arg(&file)
        .arg(example("fig04_eps_xy_1.toml"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let csv = std::fs::read_to_string(&file).unwrap();
    assert_eq!(csv.lines().count(), 1 + 5);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("method: rodas4") && stderr.contains("rtol 1e-6"), "{stderr}");
    std::fs::remove_file(file).ok();
}

#[test]
fn bad_scenarios_exit_non_zero_with_a_message_naming_the_problem() {
    let good = std::fs::read_to_string(example("fig04_eps_xy_1.toml")).unwrap();
    for (name, text, expect) in [
        ("unknown.toml", good.replace("[run]", "[run]\nspeed = 3"), "unknown key `speed` in [run]: its keys are"),
        ("missing.toml", good.replace("phi_deg = 35.0", ""), "`phi_deg` is missing"),
        ("range.toml", good.replace("eps_xy = 1.0", "eps_xy = -1.0"), "eps_xy"),
        ("syntax.toml", "[dimensionless\n".to_string(), "TOML"),
    ] {
        let out = bin().arg("run").arg(tmp(name, &text)).output().unwrap();
        assert!(!out.status.success(), "{name}");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(stderr.starts_with("error:") && stderr.contains(name), "{name}: {stderr}");
        assert!(stderr.to_lowercase().contains(&expect.to_lowercase()), "{name}: {stderr}");
        assert!(out.stdout.is_empty(), "nothing written before the error");
    }
    let out = bin().args(["run", "--method", "euler"]).arg(example("fig04_eps_xy_1.toml")).output().unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("rk4, dopri5, dop853, rodas4, auto"));
    let out = bin().args(["run", "/nonexistent/scenario.toml"]).output().unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("cannot read"));
}

#[test]
fn every_example_runs() {
    for entry in std::fs::read_dir(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("examples")).unwrap() {
        let p = entry.unwrap().path();
        if p.extension().is_some_and(|e| e == "toml") {
            let out = bin().args(["run", "--quiet", "-o", "/dev/null"]).arg(&p).output().unwrap();
            assert!(out.status.success(), "{}: {}", p.display(), String::from_utf8_lossy(&out.stderr));
        }
    }
}

fn stderr_of(args: &[&str]) -> (bool, String, usize) {
    let out = bin().args(args).output().unwrap();
    (out.status.success(), String::from_utf8_lossy(&out.stderr).into_owned(), out.stdout.len())
}

#[test]
fn negative_and_out_of_range_flags_get_the_range_message_not_a_parser_error() {
    let fig4 = example("fig04_eps_xy_1.toml");
    let f = fig4.to_str().unwrap();
    for (flag, value, expect) in [
        ("--rtol", "-1", "--rtol: `rtol` = -1 is out of range: allowed [1e-13, 0.1]"),
        ("--atol", "0", "--atol: `atol` = 0 is out of range"),
        ("--dt", "1e-9", "output rows, more than 1e6"),
        ("--t-end", "1e9", "--t-end: `t_end` = 1e9 is out of range: allowed [0, 1e6]"),
        ("--max-steps", "0.5", "a whole number in [1, 1e9]"),
        ("--method", "euler", "`method` = \"euler\" is not one of rk4, dopri5, dop853, rodas4, auto"),
    ] {
        let (ok, err, stdout) = stderr_of(&["run", f, flag, value]);
        assert!(!ok && err.contains(expect) && stdout == 0, "{flag} {value}: {err}");
    }
    let (ok, err, _) = stderr_of(&["run", f, "--time-limit", "-3"]);
    assert!(!ok && err.contains("not a time limit: give seconds in (0, 1e6]"), "{err}");
}

#[test]
fn physical_time_flags_are_checked_in_seconds_with_the_scale_named() {
    let p = example("physical_100m.toml");
    let (ok, err, _) = stderr_of(&["run", p.to_str().unwrap(), "--t-end", "1e9"]);
    assert!(!ok && err.contains("`t_end_s` and `semi_length_m` and `gravity_m_per_s2` give t_end"), "{err}");
}

#[test]
fn a_run_that_needs_more_steps_than_allowed_stops_with_an_error_that_says_so() {
    let fig4 = example("fig04_eps_xy_1.toml");
    let (ok, err, _) = stderr_of(&["run", fig4.to_str().unwrap(), "--max-steps", "5", "-o", "/dev/null"]);
    assert!(!ok && err.contains("stopped after 5 integrator steps") && err.contains("raise max_steps"), "{err}");
}

#[test]
fn infinity_words_and_bad_words_for_xi_are_read_or_named() {
    let good = std::fs::read_to_string(example("fig04_eps_xy_1.toml")).unwrap();
    for word in ["inf", "INF", "Infinity"] {
        let p = tmp(&format!("xi_{word}.toml"), &good.replace("xi = 10.0", &format!("xi = \"{word}\"")));
        let (ok, err, _) = stderr_of(&["run", p.to_str().unwrap(), "-o", "/dev/null", "-q"]);
        assert!(ok, "{word}: {err}");
    }
    for word in ["nan", "foo"] {
        let p = tmp(&format!("xi_{word}.toml"), &good.replace("xi = 10.0", &format!("xi = \"{word}\"")));
        let (ok, err, _) = stderr_of(&["run", p.to_str().unwrap()]);
        assert!(!ok && err.contains(&format!("`xi` = \"{word}\" is not a number")) && err.contains("\"inf\""), "{err}");
    }
}

#[test]
fn a_full_stderr_never_panics_the_program() {
    let fig4 = example("fig04_eps_xy_1.toml");
    let full = std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap();
    let out = bin().args(["run", fig4.to_str().unwrap(), "-o", "/dev/null"]).stderr(full).output().unwrap();
    assert_eq!(out.status.code(), Some(0), "a summary that cannot be written is no error of the run");
    let full = std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap();
    let out = bin().args(["run", "/nonexistent.toml"]).stderr(full).output().unwrap();
    assert_eq!(out.status.code(), Some(1), "an error, not a panic (101)");
}

#[test]
fn plotting_into_a_directory_says_to_give_a_picture_file() {
    let fig4 = example("fig04_eps_xy_1.toml");
    let dir = std::env::temp_dir();
    let (ok, err, _) = stderr_of(&["plot", fig4.to_str().unwrap(), "-o", dir.to_str().unwrap()]);
    assert!(!ok && err.contains("is a directory: give the picture file to write"), "{err}");
    let (ok, err, _) = stderr_of(&["plot", fig4.to_str().unwrap(), "-o", "/tmp/plot.jpeg"]);
    assert!(!ok && err.contains("a picture is a .png or an .svg file"), "{err}");
}

/// The README's convention: exit status 0 on success (and for --help, --version), 1 for every
/// error: a bad flag (the command-line parser's), a bad scenario, a run that fails.
#[test]
fn every_error_exits_with_status_1_and_help_and_version_with_0() {
    let fig4 = example("fig04_eps_xy_1.toml");
    let fig4 = fig4.to_str().unwrap();
    let status = |args: &[&str]| bin().args(args).output().unwrap().status.code();
    for args in [
        &["run", fig4, "--no-such-flag"][..],
        &["run", fig4, "--rtol"],
        &["run"],
        &[],
        &["no-such-command"],
        &["field", fig4, "-o", "/tmp", "--frames", "0"],
        &["run", fig4, "--rtol", "-1"],
        &["run", "/nonexistent/scenario.toml"],
        &["run", fig4, "--max-steps", "1", "-o", "/dev/null"],
    ] {
        assert_eq!(status(args), Some(1), "{args:?}");
    }
    for args in [&["--help"][..], &["--version"], &["run", "--help"], &["help", "run"]] {
        assert_eq!(status(args), Some(0), "{args:?}");
    }
}

/// `--dt` and `--t-end` are checked together on the grid that will be run, not `--dt` against the
/// file's `t_end` first (issue 17: `--t-end 1 --dt 1e-5` on a 60 s scenario was refused as 6e6 rows).
#[test]
fn output_grid_flags_are_checked_together_on_the_grid_that_runs() {
    let p = example("physical_100m.toml");
    let out = std::env::temp_dir().join(format!("avalanche-simsol-grid-{}.csv", std::process::id()));
    let run = bin()
        .args(["run", p.to_str().unwrap(), "--t-end", "1", "--dt", "1e-5", "-q", "-o"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let text = std::fs::read_to_string(&out).unwrap();
    assert_eq!(text.lines().count(), 1 + 100_001);
    assert!(text.lines().last().unwrap().starts_with("1.0,"), "the last row is t = 1 s");
    std::fs::remove_file(&out).ok();
    let (ok, err, _) = stderr_of(&["run", p.to_str().unwrap(), "--dt", "1e-5", "--t-end", "20"]);
    assert!(!ok && err.contains("--dt, --t-end: ") && err.contains("2e6 output rows"), "{err}");
    let (ok, err, _) = stderr_of(&["run", p.to_str().unwrap(), "--dt", "-1", "--t-end", "1"]);
    assert!(!ok && err.starts_with("error: --dt: "), "{err}");
}

/// A scenario path that is not a regular file, or a file over the bound, is refused before it is
/// read (issue 17: `run /dev/zero` ran until out of memory).
#[test]
fn a_device_or_an_oversized_scenario_file_is_refused_before_it_is_read() {
    let (ok, err, _) = stderr_of(&["run", "/dev/zero"]);
    assert!(!ok && err.contains("cannot read /dev/zero: it is not a regular file"), "{err}");
    let big = tmp("big.toml", &"#".repeat(5 << 20));
    let (ok, err, _) = stderr_of(&["run", big.to_str().unwrap()]);
    assert!(!ok && err.contains("it has 5 MB, more than a scenario file may have (4 MB)"), "{err}");
    std::fs::remove_file(big).ok();
}

/// The files in `dir`, sorted.
fn listing(dir: &std::path::Path) -> Vec<String> {
    let mut v: Vec<String> =
        std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    v.sort();
    v
}

/// A command that fails leaves no output that could pass for a result: no CSV, raster, picture or
/// summary of it appears, no temporary file stays, and an older result of the same name is kept
/// (issue 23: a failed run left a partial CSV of 8,662 bytes).
#[test]
fn a_command_that_fails_leaves_no_output_file() {
    let dir = std::env::temp_dir().join(format!("avalanche-cli-failed-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let fig4 = example("fig04_eps_xy_1.toml");
    let csv = dir.join("fig4.csv");
    // Fails after rows were written: the step bound is reached at t ≈ 3.
    let out = bin().arg("run").arg(&fig4).args(["--max-steps", "20", "-q", "-o"]).arg(&csv).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("20"), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(listing(&dir), Vec::<String>::new());
    std::fs::write(&csv, "an older result\n").unwrap();
    let out = bin().arg("run").arg(&fig4).args(["--max-steps", "20", "-q", "-o"]).arg(&csv).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(listing(&dir), ["fig4.csv"]);
    assert_eq!(std::fs::read_to_string(&csv).unwrap(), "an older result\n");
    std::fs::remove_file(&csv).unwrap();
    // probe: the probes' CSV is complete, but the summary cannot be written: neither appears.
    let dam = example("physical_dam.toml");
    let out = bin()
        .arg("probe")
        .arg(&dam)
        .args(["--t-end", "5", "-q", "-o"])
        .arg(dir.join("dam.csv"))
        .arg("--summary")
        .arg(dir.join("missing/dam.json"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(listing(&dir), Vec::<String>::new());
    // field: the rasters are written before the pictures; a picture that cannot be written takes
    // them all back.
    let fdir = dir.join("field");
    std::fs::create_dir_all(fdir.join("depth.gif")).unwrap();
    let out =
        bin().arg("field").arg(&dam).args(["--t-end", "5", "--cell", "20", "-q", "-o"]).arg(&fdir).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("depth.gif is a directory"), "{err}");
    assert_eq!(listing(&fdir), ["depth.gif"]);
    std::fs::remove_dir_all(&dir).ok();
}

/// `probe` on a scenario with sections works as the example file's own comment says: without
/// `-o` the sections' CSV follows the probes' on stdout after one empty line; with `-o FILE` it
/// goes beside it (issue 23: "the sections' CSV needs a file", exit 1).
#[test]
fn probe_with_sections_writes_both_tables_to_stdout_or_both_files() {
    let dam = example("physical_dam.toml");
    let out = bin().arg("probe").arg(&dam).args(["--dt", "10", "-q"]).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    let (probes, sections) = text.split_once("\n\n").expect("an empty line between the two tables");
    let probes: Vec<&str> = probes.lines().collect();
    let sections: Vec<&str> = sections.lines().collect();
    assert_eq!(probes[0], "time_s,probe,name,x_m,y_m,depth_m,u_m_per_s,v_m_per_s,speed_m_per_s,pressure_pa");
    assert_eq!(probes.len(), 1 + 9 * 2, "9 times (0..80 s by 10 s), two probes");
    assert_eq!(sections[0], "time_s,section,name,x_m,flux_m3_per_s,volume_m3");
    assert_eq!(sections.len(), 1 + 9);
    // The whole volume has crossed the dam line by the end: pi H Lx Ly / 2 = 157079.6 m3.
    let volume: f64 = sections.last().unwrap().rsplit(',').next().unwrap().parse().unwrap();
    assert!((volume - std::f64::consts::FRAC_PI_2 * 1e5).abs() < 1e-6 * volume, "{volume}");
    // With -o, the same two tables as two files.
    let dir = std::env::temp_dir().join(format!("avalanche-cli-probe-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = bin().arg("probe").arg(&dam).args(["--dt", "10", "-q", "-o"]).arg(dir.join("dam.csv")).output().unwrap();
    assert!(out.status.success() && out.stdout.is_empty());
    let file = |n: &str| std::fs::read_to_string(dir.join(n)).unwrap();
    assert_eq!(file("dam.csv").lines().collect::<Vec<_>>(), probes);
    assert_eq!(file("dam_sections.csv").lines().collect::<Vec<_>>(), sections);
    std::fs::remove_dir_all(&dir).ok();
}

/// `plot` takes `--case` and the run flags as `run` does (issue 23).
#[test]
fn plot_takes_the_case_and_the_run_flags() {
    let fig4 = example("fig04_eps_xy_1.toml");
    let png = std::env::temp_dir().join(format!("avalanche-cli-plot-{}.png", std::process::id()));
    let out = bin().arg("plot").arg(&fig4).args(["--case", "1", "--rtol", "1e-6", "-o"]).arg(&png).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(std::fs::metadata(&png).unwrap().len() > 10_000);
    std::fs::remove_file(&png).ok();
    let (ok, err, _) = stderr_of(&["plot", fig4.to_str().unwrap(), "--case", "9", "-o", png.to_str().unwrap()]);
    assert!(!ok && err.contains("case 9 does not exist"), "{err}");
    let (ok, err, _) = stderr_of(&["plot", fig4.to_str().unwrap(), "--max-steps", "20", "-o", png.to_str().unwrap()]);
    assert!(!ok && err.contains("20"), "{err}");
    let (ok, err, _) = stderr_of(&["plot", fig4.to_str().unwrap(), "--t-end", "-1", "-o", png.to_str().unwrap()]);
    assert!(!ok && err.starts_with("error: --t-end: "), "{err}");
    assert!(!png.exists());
}

/// The texts of an SVG's `<text>` elements.
fn svg_texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| t.split_once('>').and_then(|(_, r)| r.split_once("</text>")))
        .map(|(t, _)| t.trim().to_string())
        .collect()
}

/// Every picture can be an SVG (`plot -o x.svg`, `field --svg`); the maps and the contours mark
/// the scenario's probes and sections; a map's picture is as high as its raster asks, so its axes
/// span the raster (not ±550 m around a ±177.5 m raster); tick labels are short numbers ("200",
/// never "200.0"); the contours' footnote names the × marker it draws.
#[test]
fn pictures_are_png_or_svg_with_the_scenarios_marks_and_short_ticks() {
    let dir = std::env::temp_dir().join(format!("avalanche-cli-pictures-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let fig4 = example("fig04_eps_xy_1.toml");
    let out = bin().arg("plot").arg(&fig4).arg("-o").arg(dir.join("fig4.svg")).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let svg = std::fs::read_to_string(dir.join("fig4.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("<polyline"));
    let dam = example("physical_dam.toml");
    let fdir = dir.join("field");
    let out = bin()
        .arg("field")
        .arg(&dam)
        .args(["--svg", "--cell", "10", "--frames", "2", "-q", "-o"])
        .arg(&fdir)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    for name in
        ["depth_contours.svg", "profiles.svg", "peak_depth.svg", "peak_speed.svg", "peak_pressure.svg", "depth.gif"]
    {
        assert!(fdir.join(name).is_file(), "{name}");
    }
    for name in ["depth_contours.svg", "peak_pressure.svg"] {
        let svg = std::fs::read_to_string(fdir.join(name)).unwrap();
        let texts = svg_texts(&svg);
        for mark in ["dam", "dam_east_60m", "dam_line"] {
            assert!(texts.iter().any(|t| t == mark), "{name}: no mark {mark}");
        }
        assert!(texts.iter().any(|t| t == "200"), "{name}: {texts:?}");
        assert!(!texts.iter().any(|t| t.ends_with(".0") && t.parse::<f64>().is_ok()), "{name}: {texts:?}");
    }
    let contours = svg_texts(&std::fs::read_to_string(fdir.join("depth_contours.svg")).unwrap());
    assert!(contours.iter().any(|t| t.contains("× the centre of mass")), "{contours:?}");
    // The peak map's picture is 1400 px wide and as high as its plotting area (1175 px for the
    // raster's width) and 110 px of margins ask.
    let asc = std::fs::read_to_string(fdir.join("peak_depth.asc")).unwrap();
    let header: Vec<f64> = asc.lines().take(5).map(|l| l.split_whitespace().nth(1).unwrap().parse().unwrap()).collect();
    let (ncols, nrows) = (header[0], header[1]);
    let map = std::fs::read_to_string(fdir.join("peak_depth.svg")).unwrap();
    let height: f64 = map.split("height=\"").nth(1).unwrap().split('"').next().unwrap().parse().unwrap();
    let ticks: Vec<f64> = svg_texts(&map).iter().filter_map(|t| t.parse().ok()).collect();
    assert!((height - (110.0 + 1175.0 * nrows / ncols)).abs() <= 1.0, "height {height}, {ncols} x {nrows} cells");
    assert!(
        ticks.iter().all(|t| t.abs() <= 1800.0) && !ticks.contains(&-550.0) && !ticks.contains(&300.0),
        "{ticks:?}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// `-o /dev/null` (or any device) is written to, not replaced: staging the output under a
/// temporary name and renaming it over the device replaced the machine's /dev/null with a
/// regular file.
#[test]
fn an_output_to_a_device_writes_to_it_and_leaves_it_a_device() {
    use std::os::unix::fs::FileTypeExt;
    let out = bin().arg("run").arg(example("physical_100m.toml")).args(["-q", "-o", "/dev/null"]).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(std::fs::metadata("/dev/null").unwrap().file_type().is_char_device(), "/dev/null is no longer a device");
    assert!(
        !std::fs::read_dir("/dev").unwrap().any(|e| e.unwrap().file_name().to_string_lossy().contains(".partial-"))
    );
}
