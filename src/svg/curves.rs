//! The learning curves as an SVG figure: steps, return and max |ΔQ| per episode, one panel each,
//! from the same rows as the CSV, with a dashed mark where α, γ or ε changed (and what changed).
//! Curves of more points than the panel has pixels are drawn as their envelope (each column's
//! least and largest value), so no peak is lost.

use std::fmt::Write as _;

use crate::curve::Row;
use crate::svg::escape;

/// The figure's width, a panel's height, the margins (left, top of a panel).
const SIZE: (f64, f64, f64, f64) = (760.0, 170.0, 64.0, 28.0);

/// A panel: its title and the value of a row it draws.
type Panel = (&'static str, fn(&Row) -> f64);

/// The panels.
const PANELS: [Panel; 3] = [
    ("Steps per episode", |r| r.steps as f64),
    ("Return per episode", |r| r.ret),
    ("Max |ΔQ| per episode", |r| r.max_dq),
];

/// Where a rate changed: the episode and what changed, as `γ 0.80 → 0.10`.
#[must_use]
pub fn changes(rows: &[Row]) -> Vec<(u64, String)> {
    rows.windows(2)
        .filter_map(|w| {
            let (a, b) = (&w[0], &w[1]);
            let mut what = Vec::new();
            for (name, x, y) in [("α", a.alpha, b.alpha), ("γ", a.gamma, b.gamma), ("ε", a.epsilon, b.epsilon)] {
                if (x - y).abs() > 1e-12 {
                    what.push(format!("{name} {x:.2} → {y:.2}"));
                }
            }
            (!what.is_empty()).then(|| (b.episode, what.join(", ")))
        })
        .collect()
}

/// The figure of `rows`, titled `title`.
#[must_use]
pub fn svg(title: &str, rows: &[Row]) -> String {
    let (width, panel_h, left, top) = SIZE;
    let plot_w = width - left - 16.0;
    let height = 40.0 + 3.0 * (panel_h + top) + 24.0;
    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" font-family="DejaVu Sans, Helvetica, sans-serif" font-size="11">"#
    );
    let _ = writeln!(out, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(out, r#"<text x="{left}" y="22" font-size="14">{}</text>"#, escape(title));
    let (first, last) = (rows.first().map_or(1, |r| r.episode), rows.last().map_or(1, |r| r.episode));
    let x_of = |e: u64| left + plot_w * (e.saturating_sub(first)) as f64 / (last.saturating_sub(first)).max(1) as f64;
    let marks = changes(rows);
    for (k, (name, value)) in PANELS.iter().enumerate() {
        let y0 = 40.0 + k as f64 * (panel_h + top) + top;
        let (lo, hi) =
            rows.iter().map(value).fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(v), h.max(v)));
        let (lo, hi) = if lo.is_finite() { (lo.min(0.0), hi.max(lo.min(0.0) + 1e-9)) } else { (0.0, 1.0) };
        let y_of = |v: f64| y0 + panel_h * (1.0 - (v - lo) / (hi - lo));
        let _ = writeln!(out, r#"<text x="{left}" y="{:.1}" font-size="12">{name}</text>"#, y0 - 6.0);
        let _ = writeln!(
            out,
            r##"<rect x="{left}" y="{y0:.1}" width="{plot_w:.1}" height="{panel_h}" fill="none" stroke="#888"/>"##
        );
        for (v, anchor) in [(hi, y0 + 10.0), (lo, y0 + panel_h)] {
            let _ =
                writeln!(out, r#"<text x="{:.1}" y="{anchor:.1}" text-anchor="end">{}</text>"#, left - 4.0, label(v));
        }
        for (e, what) in &marks {
            let x = x_of(*e);
            let _ = writeln!(
                out,
                r##"<line class="mark" x1="{x:.1}" y1="{y0:.1}" x2="{x:.1}" y2="{:.1}" stroke="#c0398c" stroke-dasharray="4 3"/>"##,
                y0 + panel_h
            );
            if k == 0 {
                let _ = writeln!(
                    out,
                    r##"<text x="{:.1}" y="{:.1}" fill="#c0398c" font-size="10">{} at {e}</text>"##,
                    x + 3.0,
                    y0 + 12.0,
                    escape(what)
                );
            }
        }
        let points = envelope(rows, *value, plot_w as usize);
        let pts: Vec<String> = points.iter().map(|&(e, v)| format!("{:.1},{:.1}", x_of(e), y_of(v))).collect();
        let _ = writeln!(
            out,
            r#"<polyline class="curve" points="{}" fill="none" stroke="rgb(33,145,140)" stroke-width="1.2"/>"#,
            pts.join(" ")
        );
    }
    let foot = height - 8.0;
    let _ = writeln!(out, r#"<text x="{left}" y="{foot:.1}">episode {first}</text>"#);
    let _ = writeln!(out, r#"<text x="{:.1}" y="{foot:.1}" text-anchor="end">{last}</text>"#, left + plot_w);
    out.push_str("</svg>\n");
    out
}

/// A value as an axis shows it.
fn label(v: f64) -> String {
    if v.abs() >= 100.0 || v.fract() == 0.0 { format!("{v:.0}") } else { format!("{v:.2}") }
}

/// The points to draw: every row, or where there are more rows than `columns`, each column's
/// least and largest value (in episode order).
fn envelope(rows: &[Row], value: fn(&Row) -> f64, columns: usize) -> Vec<(u64, f64)> {
    if rows.len() <= 2 * columns.max(1) {
        return rows.iter().map(|r| (r.episode, value(r))).collect();
    }
    rows.chunks(rows.len().div_ceil(columns.max(1)))
        .flat_map(|c| {
            let lo = c.iter().min_by(|a, b| value(a).total_cmp(&value(b))).map(|r| (r.episode, value(r)));
            let hi = c.iter().max_by(|a, b| value(a).total_cmp(&value(b))).map(|r| (r.episode, value(r)));
            let mut two = [lo, hi];
            two.sort_by_key(|p| p.map_or(0, |p| p.0));
            two.into_iter().flatten()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(episode: u64, steps: u64, alpha: f64) -> Row {
        Row { episode, steps, ret: -(steps as f64), max_dq: 1.0 / episode as f64, epsilon: 0.1, alpha, gamma: 0.9 }
    }

    #[test]
    fn the_figure_has_a_curve_per_panel_and_a_mark_per_change() {
        let rows: Vec<Row> = (1..=300).map(|e| row(e, 1000 / e, if e <= 100 { 0.3 } else { 0.5 })).collect();
        let svg = svg("t", &rows);
        assert_eq!(svg.matches(r#"class="curve""#).count(), 3);
        assert_eq!(svg.matches(r#"class="mark""#).count(), 3, "one change, in each panel");
        assert!(svg.contains("α 0.30 → 0.50 at 101"), "{svg}");
        assert_eq!(changes(&rows), vec![(101, "α 0.30 → 0.50".to_owned())]);
        // every row is a point of the steps' curve when there is room for them
        let first = svg.split(r#"class="curve" points=""#).nth(1).expect("a curve");
        assert_eq!(first.split('"').next().expect("points").split(' ').count(), 300);
        // many rows: the envelope keeps the largest
        let many: Vec<Row> = (1..=100_000).map(|e| row(e, if e == 77_777 { 99_999 } else { 10 }, 0.3)).collect();
        let points = envelope(&many, |r| r.steps as f64, 600);
        assert!(points.len() <= 1200 && points.iter().any(|p| p.1 == 99_999.0));
    }
}
