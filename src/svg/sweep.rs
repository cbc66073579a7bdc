//! Heatmaps of a sweep as SVG: median episodes to convergence over α × γ.

use std::fmt::Write as _;

use crate::palette;
use crate::sweep::Sweep;

use super::{escape, rgb};

/// Each cell's colour: fewer episodes are lighter; `None` did not converge.
#[must_use]
pub fn shade(s: &Sweep) -> Vec<Option<(u8, u8, u8)>> {
    let episodes: Vec<Option<u64>> = s.cells.iter().map(|c| (c.converged > 0.0).then_some(c.episodes)).collect();
    palette::fewer_is_lighter(&episodes)
}

/// An SVG heatmap of `s` titled `title`: rows γ, columns α, each cell its median episodes.
#[must_use]
pub fn heatmap(title: &str, s: &Sweep) -> String {
    let (cw, ch, left, top) = (64, 30, 64, 56);
    let (w, h) = (left + cw * s.alphas.len() + 16, top + ch * s.gammas.len() + 40);
    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(out, r#"<text x="{left}" y="20" font-size="14">{}</text>"#, escape(title));
    let _ = writeln!(
        out,
        r#"<text x="{left}" y="40">median episodes to convergence (lighter: fewer); grey: no convergence</text>"#
    );
    let shades = shade(s);
    for (r, g) in s.gammas.iter().enumerate() {
        let y = top + r * ch;
        let _ = writeln!(out, r#"<text x="8" y="{}">γ {g}</text>"#, y + ch / 2 + 4);
        for (c, _) in s.alphas.iter().enumerate() {
            let x = left + c * cw;
            let cell = s.cell(r, c);
            let (fill, text, ink) = match shades[r * s.alphas.len() + c] {
                Some(colour) => {
                    let ink = if palette::is_light(colour) { "black" } else { "white" };
                    (rgb(colour), cell.episodes.to_string(), ink)
                }
                None => ("#bbbbbb".to_owned(), "no conv.".to_owned(), "black"),
            };
            let _ = writeln!(out, r#"<rect x="{x}" y="{y}" width="{cw}" height="{ch}" fill="{fill}" stroke="white"/>"#);
            let _ = writeln!(
                out,
                r#"<text x="{}" y="{}" text-anchor="middle" fill="{ink}">{text}</text>"#,
                x + cw / 2,
                y + ch / 2 + 4
            );
        }
    }
    let y = top + ch * s.gammas.len() + 18;
    for (c, a) in s.alphas.iter().enumerate() {
        let _ = writeln!(out, r#"<text x="{}" y="{y}" text-anchor="middle">α {a}</text>"#, left + c * cw + cw / 2);
    }
    out.push_str("</svg>\n");
    out
}
