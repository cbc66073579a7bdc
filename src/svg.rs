//! Every picture qmaze writes as SVG, and what the writers share: the learning curves
//! ([`curves`]), a sweep's heatmap ([`sweep`]), the paper's time-against-γ charts ([`chart`]),
//! a maze with a path ([`maze`]) and the policy figure ([`policy`]). The terminal's screens as
//! SVG (`P`, the animated recordings) draw a terminal's cells and live with the app
//! (`tui::svg`), using the helpers here.

pub mod chart;
pub mod curves;
pub mod lines;
pub mod maze;
pub mod policy;
pub mod sweep;

/// `s` as XML text or an attribute value.
#[must_use]
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// A colour as SVG writes it: `rgb(r,g,b)`.
#[must_use]
pub fn rgb((r, g, b): (u8, u8, u8)) -> String {
    format!("rgb({r},{g},{b})")
}

/// The figures' colours of a wall, the greedy path, the start and the target.
pub const WALL: &str = "rgb(51,51,51)";
/// The greedy path's stroke.
pub const PATH: &str = "rgb(217,95,2)";
/// The start's disc.
pub const START: &str = "rgb(27,158,119)";
/// The target's disc.
pub const TARGET: &str = "rgb(117,112,179)";
