//! Time against γ as SVG, one line per α: the paper's seconds beside our median milliseconds,
//! each on its own log scale (the two machines differ by thousands).

use std::fmt::Write as _;

use crate::paper::Table;
use crate::sweep::Sweep;

/// A line's colour per α column (distinct, print-safe).
const COLOURS: [&str; 10] =
    ["#1b9e77", "#d95f02", "#7570b3", "#e7298a", "#66a61e", "#e6ab02", "#a6761d", "#666666", "#1f78b4", "#b15928"];

const PANEL: (f64, f64) = (320.0, 220.0);

/// One panel: `values[column][row]` (None: no number), plotted against `table`'s γ.
fn panel(out: &mut String, x0: f64, title: &str, unit: &str, table: &Table, values: &[Vec<Option<f64>>]) {
    let (w, h) = PANEL;
    let (top, left) = (60.0, x0 + 50.0);
    let all: Vec<f64> = values.iter().flatten().flatten().copied().filter(|v| *v > 0.0).collect();
    let (lo, hi) = all.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &v| (lo.min(v), hi.max(v)));
    let (lo, hi) = if all.is_empty() {
        (1.0, 10.0)
    } else {
        (lo.log10().floor(), hi.log10().ceil().max(lo.log10().floor() + 1.0))
    };
    let (g_lo, g_hi) = table.gammas.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &g| (a.min(g), b.max(g)));
    let span = (g_hi - g_lo).max(1e-9);
    let x = |g: f64| left + (g - g_lo) / span * w;
    let y = |v: f64| top + h - (v.log10() - lo) / (hi - lo) * h;
    let _ = writeln!(out, r#"<text x="{left}" y="{}" font-size="13">{title}</text>"#, top - 12.0);
    let _ = writeln!(out, r#"<rect x="{left}" y="{top}" width="{w}" height="{h}" fill="none" stroke="grey"/>"#);
    let mut decade = lo;
    while decade <= hi {
        let yy = y(10f64.powf(decade));
        let _ = writeln!(
            out,
            r#"<text x="{}" y="{}" text-anchor="end" font-size="10">1e{decade} {unit}</text>"#,
            left - 4.0,
            yy + 3.0
        );
        decade += 1.0;
    }
    for &g in &table.gammas {
        let _ = writeln!(
            out,
            r#"<text x="{}" y="{}" text-anchor="middle" font-size="10">{g}</text>"#,
            x(g),
            top + h + 14.0
        );
    }
    let _ = writeln!(
        out,
        r#"<text x="{}" y="{}" text-anchor="middle" font-size="11">γ</text>"#,
        left + w / 2.0,
        top + h + 30.0
    );
    for (c, col) in values.iter().enumerate() {
        let mut pts: Vec<(f64, f64)> =
            table.gammas.iter().zip(col).filter_map(|(&g, v)| v.filter(|v| *v > 0.0).map(|v| (g, v))).collect();
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        let line: Vec<String> = pts.iter().map(|&(g, v)| format!("{:.1},{:.1}", x(g), y(v))).collect();
        let colour = COLOURS[c % COLOURS.len()];
        let _ =
            writeln!(out, r#"<polyline points="{}" fill="none" stroke="{colour}" stroke-width="2"/>"#, line.join(" "));
        for &(g, v) in &pts {
            let _ = writeln!(out, r#"<circle cx="{:.1}" cy="{:.1}" r="2.5" fill="{colour}"/>"#, x(g), y(v));
        }
    }
}

/// The chart of `table`: the paper's times and ours (`s`, Q-learning's medians) against γ.
#[must_use]
pub fn time_against_gamma(title: &str, table: &Table, s: &Sweep) -> String {
    let paper: Vec<Vec<Option<f64>>> = (0..table.alphas.len())
        .map(|c| (0..table.gammas.len()).map(|r| table.times[r][c].seconds()).collect())
        .collect();
    let ours: Vec<Vec<Option<f64>>> = (0..table.alphas.len())
        .map(|c| {
            (0..table.gammas.len())
                .map(|r| Some(s.cell(r, c)).filter(|x| x.converged >= 0.5).map(|x| x.wall_ms))
                .collect()
        })
        .collect();
    let (w, h) = (2.0 * PANEL.0 + 160.0, PANEL.1 + 130.0);
    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(out, r#"<text x="50" y="20" font-size="14">{}</text>"#, super::escape(title));
    panel(&mut out, 0.0, "the paper (s, MATLAB)", "s", table, &paper);
    panel(&mut out, PANEL.0 + 80.0, "qmaze (median ms; missing: no convergence)", "ms", table, &ours);
    for (c, a) in table.alphas.iter().enumerate() {
        let x = 50.0 + c as f64 * 60.0;
        let _ = writeln!(
            out,
            r#"<rect x="{x}" y="{}" width="10" height="10" fill="{}"/>"#,
            h - 22.0,
            COLOURS[c % COLOURS.len()]
        );
        let _ = writeln!(out, r#"<text x="{}" y="{}">α {a}</text>"#, x + 14.0, h - 13.0);
    }
    out.push_str("</svg>\n");
    out
}
