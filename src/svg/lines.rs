//! A chart of lines on linear axes, one colour each with its name in a key: the textbooks'
//! figures rerun (`qmaze textbook`), drawn the way the books draw them.

use std::fmt::Write as _;

use crate::svg::escape;

/// The lines' colours (distinct, print-safe).
const COLOURS: [&str; 4] = ["#1b9e77", "#d95f02", "#7570b3", "#e7298a"];

/// The figure's size and the plot's margins (left, top, right, bottom).
const SIZE: (f64, f64) = (640.0, 400.0);
const MARGIN: (f64, f64, f64, f64) = (70.0, 40.0, 20.0, 70.0);

/// What a chart shows: its title, the axes' names, and the y range drawn (values outside are
/// clamped to it, as the books clip their curves); `None` takes the lines' own range.
pub struct Chart<'a> {
    /// The title over the plot.
    pub title: &'a str,
    /// The x axis's name.
    pub x: &'a str,
    /// The y axis's name.
    pub y: &'a str,
    /// The y range, if fixed.
    pub y_range: Option<(f64, f64)>,
}

/// The chart of `lines` (a name and its points each).
#[must_use]
pub fn chart(c: &Chart<'_>, lines: &[(String, Vec<(f64, f64)>)]) -> String {
    let (width, height) = SIZE;
    let (left, top, right, bottom) = MARGIN;
    let (w, h) = (width - left - right, height - top - bottom);
    let points = || lines.iter().flat_map(|(_, p)| p.iter().copied());
    let span =
        |v: &mut dyn Iterator<Item = f64>| v.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), x| (l.min(x), h.max(x)));
    let (x_lo, x_hi) = span(&mut points().map(|p| p.0));
    let (y_lo, y_hi) = c.y_range.unwrap_or_else(|| span(&mut points().map(|p| p.1)));
    let (x_lo, x_hi) = if x_lo.is_finite() { (x_lo, x_hi.max(x_lo + 1.0)) } else { (0.0, 1.0) };
    let (y_lo, y_hi) = if y_lo.is_finite() { (y_lo, y_hi.max(y_lo + 1.0)) } else { (0.0, 1.0) };
    let px = |x: f64| left + (x - x_lo) / (x_hi - x_lo) * w;
    let py = |y: f64| top + h - (y.clamp(y_lo, y_hi) - y_lo) / (y_hi - y_lo) * h;
    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" font-family="DejaVu Sans, Helvetica, sans-serif" font-size="11">"#
    );
    let _ = writeln!(out, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(out, r#"<text x="{left}" y="24" font-size="14">{}</text>"#, escape(c.title));
    let _ = writeln!(out, r#"<rect x="{left}" y="{top}" width="{w}" height="{h}" fill="none" stroke="grey"/>"#);
    for xv in ticks(x_lo, x_hi) {
        let _ = writeln!(
            out,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
            px(xv),
            top + h + 14.0,
            tick(xv)
        );
    }
    for yv in ticks(y_lo, y_hi) {
        let _ = writeln!(
            out,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="end">{}</text>"#,
            left - 6.0,
            py(yv) + 4.0,
            tick(yv)
        );
    }
    let _ = writeln!(
        out,
        r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
        left + w / 2.0,
        top + h + 32.0,
        escape(c.x)
    );
    let _ = writeln!(
        out,
        r#"<text x="16" y="{:.1}" text-anchor="middle" transform="rotate(-90 16 {:.1})">{}</text>"#,
        top + h / 2.0,
        top + h / 2.0,
        escape(c.y)
    );
    for (k, (name, pts)) in lines.iter().enumerate() {
        let colour = COLOURS[k % COLOURS.len()];
        let line: Vec<String> = pts.iter().map(|&(x, y)| format!("{:.1},{:.1}", px(x), py(y))).collect();
        let _ = writeln!(
            out,
            r#"<polyline points="{}" fill="none" stroke="{colour}" stroke-width="1.5"/>"#,
            line.join(" ")
        );
        let kx = left + k as f64 * 150.0;
        let ky = height - 18.0;
        let _ = writeln!(out, r#"<rect x="{kx}" y="{}" width="12" height="12" fill="{colour}"/>"#, ky - 10.0);
        let _ = writeln!(out, r#"<text x="{}" y="{ky}">{}</text>"#, kx + 16.0, escape(name));
    }
    out.push_str("</svg>\n");
    out
}

/// Round numbers from `lo` to `hi` a step of 1, 2 or 5 × 10ⁿ apart, four to ten of them.
fn ticks(lo: f64, hi: f64) -> Vec<f64> {
    let rough = (hi - lo) / 5.0;
    let power = 10f64.powf(rough.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0].into_iter().map(|k| k * power).find(|&s| s >= rough).unwrap_or(10.0 * power);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

/// A tick's number: whole where it is, else to two places.
fn tick(v: f64) -> String {
    if (v - v.round()).abs() < 1e-9 { format!("{}", v.round()) } else { format!("{v:.2}") }
}
