//! What every SVG writer shares (the screen, the figures, the curves, the paper's charts).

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
