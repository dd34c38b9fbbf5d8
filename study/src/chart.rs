//! Work-precision charts: achieved error against wall time and against RHS evaluations,
//! log-log, one PNG per scenario; failed runs drawn in a band above the chart, labelled.

use crate::measure::Point;
use avalanche_simsol::plot::{PALETTE, init_fonts};
use plotters::prelude::*;
use std::collections::BTreeMap;
use std::path::Path;

fn e<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

/// Fixed colours and markers per solver, so every chart reads the same.
pub fn style_of(solver: &str) -> (RGBColor, usize, bool) {
    let order = [
        "ours/dopri5",
        "ours/dop853",
        "ours/rodas4",
        "ours/auto",
        "ours/rk4",
        "scipy/RK45",
        "scipy/DOP853",
        "scipy/Radau",
        "scipy/LSODA",
        "ode_solvers/dopri5",
        "diffsol/tsit45",
        "diffsol/bdf",
        "diffsol/esdirk34",
    ];
    let i = order.iter().position(|s| *s == solver).unwrap_or(order.len());
    let col = if i < PALETTE.len() { PALETTE[i] } else { RGBColor(60, 60, 60) };
    let col = match i {
        10 => RGBColor(0, 0, 0),
        11 => RGBColor(120, 0, 120),
        12 => RGBColor(0, 90, 90),
        _ => col,
    };
    (col, i % 4, solver.starts_with("ours/"))
}

fn log_range(v: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for x in v.filter(|x| x.is_finite() && *x > 0.0) {
        lo = lo.min(x);
        hi = hi.max(x);
    }
    if !lo.is_finite() {
        return (1e-6, 1.0);
    }
    (10f64.powf(lo.log10().floor()), 10f64.powf(hi.log10().ceil()).max(lo * 10.0))
}

/// Error floor drawn for points whose error is 0 (exact to rounding).
const FLOOR: f64 = 1e-16;

/// One scenario's chart: left error vs wall time, right error vs RHS evaluations.
pub fn work_precision(points: &[Point], title: &str, out: &Path) -> Result<(), String> {
    init_fonts()?;
    let mut by: BTreeMap<String, Vec<&Point>> = BTreeMap::new();
    for p in points {
        by.entry(p.solver.clone()).or_default().push(p);
    }
    let root = BitMapBackend::new(out, (1800, 820)).into_drawing_area();
    root.fill(&WHITE).map_err(e)?;
    let (top, rest) = root.split_vertically(60);
    top.draw(&Text::new(title.to_string(), (20, 14), ("sans-serif", 28).into_font().color(&BLACK))).map_err(e)?;
    let (left, right) = rest.split_horizontally(900);
    let errs = || points.iter().filter(|p| p.ok()).map(|p| p.err_state.max(FLOOR));
    let (ylo, yhi) = log_range(errs());
    // A band above the chart for failed runs ("did not finish").
    let y_fail = yhi * 30.0;
    let y_top = yhi * 200.0;
    for (k, area) in [left, right].iter().enumerate() {
        let xs: Box<dyn Fn(&Point) -> f64> =
            if k == 0 { Box::new(|p: &Point| p.wall.median) } else { Box::new(|p: &Point| p.rhs_evals as f64) };
        let (xlo, xhi) = log_range(points.iter().map(&xs));
        let mut ch = ChartBuilder::on(area)
            .caption(
                if k == 0 {
                    "error against wall time (median of repeated runs)"
                } else {
                    "error against right-hand-side evaluations"
                },
                ("sans-serif", 20),
            )
            .margin(12)
            .x_label_area_size(50)
            .y_label_area_size(80)
            .build_cartesian_2d((xlo..xhi).log_scale(), (ylo..y_top).log_scale())
            .map_err(e)?;
        ch.configure_mesh()
            .x_desc(if k == 0 { "wall time per full solve [s]" } else { "RHS evaluations per full solve [count]" })
            .y_desc("max relative error over outputs and output grid [1]")
            .x_label_formatter(&|v| format!("{v:.0e}"))
            .y_label_formatter(&|v| if *v > yhi * 1.01 { String::new() } else { format!("{v:.0e}") })
            .label_style(("sans-serif", 15))
            .axis_desc_style(("sans-serif", 16))
            .light_line_style(RGBColor(238, 238, 238))
            .draw()
            .map_err(e)?;
        ch.draw_series(std::iter::once(PathElement::new(
            vec![(xlo, yhi * 5.0), (xhi, yhi * 5.0)],
            RGBColor(150, 150, 150),
        )))
        .map_err(e)?;
        ch.draw_series(std::iter::once(Text::new(
            "did not finish (failed or over budget) ×",
            (xlo * 1.2, y_top / 2.5),
            ("sans-serif", 14).into_font().color(&RGBColor(90, 90, 90)),
        )))
        .map_err(e)?;
        for (solver, ps) in &by {
            let (col, marker, ours) = style_of(solver);
            let mut ok: Vec<(f64, f64)> =
                ps.iter().filter(|p| p.ok()).map(|p| (xs(p), p.err_state.max(FLOOR))).collect();
            ok.sort_by(|a, b| a.0.total_cmp(&b.0));
            let width = if ours { 3 } else { 2 };
            let s = if ours {
                ch.draw_series(LineSeries::new(ok.clone(), col.stroke_width(width))).map_err(e)?
            } else {
                ch.draw_series(DashedLineSeries::new(ok.clone(), 8, 5, col.stroke_width(width))).map_err(e)?
            };
            let nfail = ps.iter().filter(|p| !p.ok()).count();
            let label = if nfail > 0 { format!("{solver} ({nfail} did not finish)") } else { solver.clone() };
            if k == 1 {
                s.label(label).legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], col.stroke_width(3)));
            }
            match marker {
                0 => ch.draw_series(ok.iter().map(|&p| Circle::new(p, 5, col.filled()))).map_err(e)?,
                1 => ch.draw_series(ok.iter().map(|&p| TriangleMarker::new(p, 6, col.filled()))).map_err(e)?,
                2 => ch.draw_series(ok.iter().map(|&p| Rectangle::new([p, p], col.stroke_width(9)))).map_err(e)?,
                _ => ch.draw_series(ok.iter().map(|&p| Circle::new(p, 5, col.stroke_width(2)))).map_err(e)?,
            };
            let fails: Vec<(f64, f64)> =
                ps.iter().filter(|p| !p.ok() && xs(p).is_finite() && xs(p) > 0.0).map(|p| (xs(p), y_fail)).collect();
            ch.draw_series(fails.iter().map(|&p| Cross::new(p, 7, col.stroke_width(3)))).map_err(e)?;
        }
        if k == 1 {
            ch.configure_series_labels()
                .background_style(WHITE.mix(0.9))
                .border_style(BLACK)
                .label_font(("sans-serif", 15))
                .position(SeriesLabelPosition::LowerLeft)
                .draw()
                .map_err(e)?;
        }
    }
    root.present().map_err(|er| format!("writing {}: {er}", out.display()))?;
    Ok(())
}
