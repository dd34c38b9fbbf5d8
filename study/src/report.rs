//! The CSV of every point, the headline table and the target checks.

use crate::measure::Point;
use std::collections::BTreeSet;
use std::fmt::Write as _;

pub const CSV_HEADER: &str = "scenario,solver,family,setting,rtol,atol,h,status,err_state,err_event,extra_events,wall_median_s,wall_min_s,wall_p25_s,wall_p75_s,wall_max_s,repeats,rhs_evals,jac_evals,steps,to_fastest_in_turns";

pub fn csv(points: &[Point]) -> String {
    let mut s = String::from(CSV_HEADER);
    s.push('\n');
    for p in points {
        let _ = writeln!(
            s,
            "{},{},{},{},{:e},{:e},{:e},\"{}\",{:e},{:e},{},{:e},{:e},{:e},{:e},{:e},{},{},{},{},{:e}",
            p.scenario,
            p.solver,
            p.family,
            p.setting(),
            p.rtol,
            p.atol,
            p.h,
            p.status.replace('"', "'"),
            p.err_state,
            p.err_event,
            p.extra_events,
            p.wall.median,
            p.wall.min,
            p.wall.p25,
            p.wall.p75,
            p.wall.max,
            p.wall.repeats,
            p.rhs_evals,
            p.jac_evals,
            p.steps,
            p.wall.to_fastest
        );
    }
    s
}

/// The cheapest successful point of `solver` on `scenario` whose error is ≤ `level`.
pub fn cost_at<'a>(points: &'a [Point], scenario: &str, solver: &str, level: f64) -> Option<&'a Point> {
    points
        .iter()
        .filter(|p| {
            p.scenario == scenario
                && p.solver == solver
                && p.ok()
                && p.err_state <= level
                && p.err_event <= level.max(1e-12) * 10.0
        })
        .min_by(|a, b| a.wall.median.total_cmp(&b.wall.median))
}

pub fn fmt_time(s: f64) -> String {
    if !s.is_finite() {
        "–".into()
    } else if s < 1e-3 {
        format!("{:.1} µs", s * 1e6)
    } else if s < 1.0 {
        format!("{:.2} ms", s * 1e3)
    } else {
        format!("{s:.2} s")
    }
}

/// The error levels at which solvers are compared ("at equal achieved error").
pub const LEVELS: [f64; 3] = [1e-4, 1e-7, 1e-10];

/// Target 3: `auto` within this factor of the fastest of our adaptive methods (issue 20).
pub const AUTO_WITHIN: f64 = 1.1;

/// The headline table: per scenario and error level, the cost of each solver (median wall
/// time of its cheapest run reaching that error), markdown.
pub fn headline(points: &[Point], scenarios: &[(String, String)]) -> String {
    let solvers: BTreeSet<String> = points.iter().map(|p| p.solver.clone()).collect();
    let mut order: Vec<String> = solvers.into_iter().collect();
    order.sort_by_key(|s| (crate::chart::style_of(s).1 + 100 * (!s.starts_with("ours/")) as usize, s.clone()));
    let mut out = String::new();
    for &level in &LEVELS {
        let _ = writeln!(
            out,
            "\n**Median wall time of the cheapest run reaching error ≤ {level:.0e}** (and the event time within {:.0e}); `–`: no run of that solver reached it.\n",
            level.max(1e-12) * 10.0
        );
        let _ = write!(out, "| solver |");
        for (_, title) in scenarios {
            let _ = write!(out, " {title} |");
        }
        let _ = writeln!(out);
        let _ = writeln!(out, "|---|{}", "---|".repeat(scenarios.len()));
        for s in &order {
            let _ = write!(out, "| {} |", if s == "ours/dopri5" { format!("**{s}** (default)") } else { s.clone() });
            for (name, _) in scenarios {
                match cost_at(points, name, s, level) {
                    Some(p) => {
                        let _ = write!(out, " {} ({}) |", fmt_time(p.wall.median), p.setting().replace(" = ", " "));
                    }
                    None => {
                        let any = points.iter().any(|p| &p.scenario == name && &p.solver == s);
                        let _ = write!(out, " {} |", if any { "–" } else { "n/a" });
                    }
                }
            }
            let _ = writeln!(out);
        }
    }
    out
}

/// The three targets, checked on the measured points; markdown lines.
pub fn targets(points: &[Point], scenarios: &[(String, String)]) -> String {
    let mut out = String::new();
    let peers: BTreeSet<String> = points.iter().filter(|p| p.family == "peer").map(|p| p.solver.clone()).collect();
    let ours: BTreeSet<String> = points.iter().filter(|p| p.family == "ours").map(|p| p.solver.clone()).collect();
    let t = |sc: &str, s: &str, l: f64| cost_at(points, sc, s, l).map(|p| p.wall.median);
    // 1. default beats every peer at equal error
    let _ = writeln!(out, "\n**Target 1: at equal achieved error the default method (dopri5) beats every peer.**\n");
    let _ = writeln!(out, "| scenario | error ≤ | ours/dopri5 | fastest peer | ratio (peer / dopri5) | met |");
    let _ = writeln!(out, "|---|---|---|---|---|---|");
    let mut all1 = true;
    for (sc, title) in scenarios {
        for &l in &LEVELS {
            let d = t(sc, "ours/dopri5", l);
            let best =
                peers.iter().filter_map(|p| t(sc, p, l).map(|v| (v, p.clone()))).min_by(|a, b| a.0.total_cmp(&b.0));
            let (met, ratio) = match (d, &best) {
                (Some(d), Some((b, _))) => (d < *b, format!("{:.1}×", b / d)),
                (Some(_), None) => (true, "no peer reached it".into()),
                (None, Some(_)) => (false, "dopri5 did not reach it".into()),
                (None, None) => (true, "nobody reached it".into()),
            };
            all1 &= met;
            let _ = writeln!(
                out,
                "| {title} | {l:.0e} | {} | {} | {ratio} | {} |",
                d.map_or("–".into(), fmt_time),
                best.as_ref().map_or("–".into(), |(v, p)| format!("{p} {}", fmt_time(*v))),
                if met { "yes" } else { "**no**" }
            );
        }
    }
    let _ = writeln!(out, "\nTarget 1 overall: {}.", if all1 { "met" } else { "**missed** (see the rows marked no)" });
    // 2. fastest ours ≥ 100× scipy best on fig4
    let _ = writeln!(
        out,
        "\n**Target 2: on the Fig. 4 case our fastest method is at least 100× faster than SciPy's best.**\n"
    );
    let _ = writeln!(out, "| error ≤ | our fastest | SciPy's fastest | speed-up | met |");
    let _ = writeln!(out, "|---|---|---|---|---|");
    let mut all2 = true;
    for &l in &LEVELS {
        let o = ours
            .iter()
            .filter_map(|s| t("fig4_stick", s, l).map(|v| (v, s.clone())))
            .min_by(|a, b| a.0.total_cmp(&b.0));
        let p = peers
            .iter()
            .filter(|s| s.starts_with("scipy/"))
            .filter_map(|s| t("fig4_stick", s, l).map(|v| (v, s.clone())))
            .min_by(|a, b| a.0.total_cmp(&b.0));
        let (met, r) = match (&o, &p) {
            (Some(o), Some(p)) => (p.0 / o.0 >= 100.0, format!("{:.0}×", p.0 / o.0)),
            (Some(_), None) => (true, "SciPy did not reach it".into()),
            _ => (false, "–".into()),
        };
        all2 &= met;
        let f = |x: &Option<(f64, String)>| x.as_ref().map_or("–".into(), |(v, s)| format!("{s} {}", fmt_time(*v)));
        let _ = writeln!(out, "| {l:.0e} | {} | {} | {r} | {} |", f(&o), f(&p), if met { "yes" } else { "**no**" });
    }
    let _ = writeln!(out, "\nTarget 2 overall: {}.", if all2 { "met" } else { "**missed**" });
    // 3. auto ≤ 1.1× the fastest of ours at every tolerance
    let _ = writeln!(
        out,
        "\n**Target 3: at every tolerance (rtol 1e-3 … 1e-12) `auto` is within {AUTO_WITHIN}× of the fastest of our \
         adaptive methods at that tolerance** (1.25× before issue 20). The four are timed in turns; the ratio is the \
         median over the rounds of `auto`'s time over the fastest method's in the same round. Per scenario, the worst \
         ratio and the tolerance it occurs at.\n"
    );
    let _ = writeln!(out, "| scenario | worst auto / fastest | at rtol | fastest there | met |");
    let _ = writeln!(out, "|---|---|---|---|---|");
    let mut all3 = true;
    let adaptive = ["ours/dopri5", "ours/dop853", "ours/rodas4", "ours/auto"];
    let point = |sc: &str, solver: &str, rtol: f64| {
        points.iter().find(|p| p.ok() && p.scenario == sc && p.solver == solver && p.rtol == rtol)
    };
    let at = |sc: &str, solver: &str, rtol: f64| point(sc, solver, rtol).map(|p| p.wall.median);
    for (sc, title) in scenarios {
        let mut rtols: Vec<f64> =
            points.iter().filter(|p| p.scenario == *sc && p.solver == "ours/auto").map(|p| p.rtol).collect();
        rtols.sort_by(f64::total_cmp);
        let mut worst: Option<(f64, f64, String)> = None;
        let mut auto_failed = false;
        for &rtol in &rtols {
            let Some(auto) = point(sc, "ours/auto", rtol) else {
                auto_failed = true;
                continue;
            };
            let fastest = adaptive
                .iter()
                .filter_map(|s| at(sc, s, rtol).map(|v| (v, s.to_string())))
                .min_by(|x, y| x.0.total_cmp(&y.0));
            if let Some((b, s)) = fastest {
                // Timed in turns: the ratio round by round; else the ratio of the medians.
                let ratio = Some(auto.wall.to_fastest).filter(|r| r.is_finite()).unwrap_or(auto.wall.median / b);
                if worst.as_ref().is_none_or(|w| ratio > w.0) {
                    worst = Some((ratio, rtol, s));
                }
            }
        }
        let met = !auto_failed && worst.as_ref().is_some_and(|w| w.0 <= AUTO_WITHIN);
        all3 &= met;
        let (r, rt, s) = worst.map_or(("–".into(), "–".into(), "–".into()), |(r, rt, s)| {
            (format!("{r:.2}"), format!("{rt:.0e}"), s)
        });
        let _ = writeln!(out, "| {title} | {r} | {rt} | {s} | {} |", if met { "yes" } else { "**no**" });
    }
    let _ = writeln!(out, "\nTarget 3 overall: {}.", if all3 { "met" } else { "**missed**" });
    out
}

/// Ours against the peer on identical work: the same right-hand side, the same tolerances and
/// the same events, per scenario and tolerance; ratio = peer / ours (> 1: we are faster).
pub fn peer_ratios(points: &[Point], ours: &str, peer: &str) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "| scenario | ratio {peer} / {ours} (medians): min | median | max | per rtol 1e-3 … 1e-12 | RHS evaluations ours / peer at rtol 1e-6 |"
    );
    let _ = writeln!(out, "|---|---|---|---|---|---|");
    let scenarios: Vec<&str> =
        points.iter().map(|p| p.scenario.as_str()).collect::<BTreeSet<_>>().into_iter().collect();
    for sc in scenarios {
        let at = |solver: &str, rtol: f64| {
            points.iter().find(|p| p.scenario == sc && p.solver == solver && p.ok() && p.rtol == rtol)
        };
        let rtols: Vec<f64> = crate::ours::RTOLS.to_vec();
        let pairs: Vec<(f64, Option<f64>)> = rtols
            .iter()
            .map(|&r| (r, at(ours, r).zip(at(peer, r)).map(|(o, p)| p.wall.median / o.wall.median)))
            .collect();
        let t = crate::measure::Timing::of(pairs.iter().filter_map(|p| p.1).collect());
        let each: Vec<String> = pairs.iter().map(|(_, v)| v.map_or("–".into(), |v| format!("{v:.2}"))).collect();
        let rhs = match at(ours, 1e-6).zip(at(peer, 1e-6)) {
            Some((o, p)) => format!("{} / {}", o.rhs_evals, p.rhs_evals),
            None => "–".into(),
        };
        let _ = writeln!(out, "| {sc} | {:.2} | {:.2} | {:.2} | {} | {rhs} |", t.min, t.median, t.max, each.join(" "));
    }
    out
}
