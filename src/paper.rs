//! The paper's measurements, transcribed: its Tables 1–4 (seconds to run the learning algorithm
//! in MATLAB, over α × γ), and the (α, γ) pairs it found to give smooth paths.
//!
//! Transcribed from `shared/seeds/000_04b37c55eb9d593c.txt` (lines 259–500). The extraction
//! lost the layout; where a value is absent it is [`Time::Missing`].

pub mod ablation;
pub mod drawn;
pub mod fit;
pub mod fitting;
pub mod report;
pub mod verdicts;

/// One cell of the paper's tables.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Time {
    /// Seconds.
    Seconds(f64),
    /// Hours (the paper writes "5 h.", "12.48 h.").
    Hours(f64),
    /// "Long time": it did not finish.
    Long,
    /// No value in the paper's text.
    Missing,
}

impl Time {
    /// The time in seconds, if the paper gives one.
    #[must_use]
    pub fn seconds(self) -> Option<f64> {
        match self {
            Self::Seconds(s) => Some(s),
            Self::Hours(h) => Some(h * 3600.0),
            Self::Long | Self::Missing => None,
        }
    }
}

impl std::fmt::Display for Time {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Seconds(s) => write!(f, "{s} s"),
            Self::Hours(h) => write!(f, "{h} h"),
            Self::Long => f.write_str("long time"),
            Self::Missing => f.write_str("–"),
        }
    }
}

/// One of the paper's tables: rows γ, columns α.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// "Table 1" …
    pub name: &'static str,
    /// The built-in maze it was measured on.
    pub maze: &'static str,
    /// Obstacles, as the paper counts them.
    pub obstacles: usize,
    /// The α of each column.
    pub alphas: Vec<f64>,
    /// The γ of each row, in the paper's order.
    pub gammas: Vec<f64>,
    /// `times[row][column]`.
    pub times: Vec<Vec<Time>>,
    /// The path class the paper gives for each cell (Table 1 only), in its words.
    pub paths: Option<Vec<Vec<&'static str>>>,
}

const fn s(v: f64) -> Time {
    Time::Seconds(v)
}

const fn h(v: f64) -> Time {
    Time::Hours(v)
}

const L: Time = Time::Long;
const M: Time = Time::Missing;

// The paper's path classes, as its tables write them.
const W: &str = "without smoothing";
const SM: &str = "smoothing";
const LS: &str = "less smoothing";
const WP: &str = "winding path";
const CS: &str = "critical smoothing";

/// The paper's Tables 1–4.
#[must_use]
pub fn tables() -> Vec<Table> {
    vec![table_1_open(), table_2_open(), table_3_close(), table_4_random()]
}

/// The paper's Table 1: open, α 0.1–0.3, with the path classes.
fn table_1_open() -> Table {
    Table {
        name: "Table 1",
        maze: "open",
        obstacles: 33,
        alphas: vec![0.1, 0.2, 0.3],
        gammas: vec![1.0, 0.95, 0.9, 0.8, 0.7, 0.6, 0.5, 0.0],
        times: vec![
            vec![s(1.691), s(1.566), s(1.569)],
            vec![s(1.689), s(1.577), s(1.587)],
            vec![s(1.775), s(1.524), s(1.470)],
            vec![s(1.756), s(1.5387), s(1.466)],
            vec![s(1.882), s(1.551), s(1.505)],
            vec![s(1.999), s(1.731), s(1.531)],
            vec![s(2.017), s(1.637), s(1.564)],
            vec![L, L, L],
        ],
        paths: Some(vec![
            vec![W, W, WP],
            vec![W, W, WP],
            vec![SM, W, W],
            vec![SM, SM, W],
            vec![LS, LS, SM],
            vec![WP, WP, W],
            vec![WP, WP, WP],
            vec![CS, CS, WP],
        ]),
    }
}

/// The paper's Table 2: open, α 0.1–1.
fn table_2_open() -> Table {
    Table {
        name: "Table 2",
        maze: "open",
        obstacles: 33,
        alphas: vec![0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.9, 1.0],
        gammas: vec![0.9, 0.8, 0.7, 0.6, 0.5, 0.4, 0.3, 1.0],
        times: vec![
            vec![s(1.775), s(1.524), s(1.470), s(1.474), s(1.540), s(1.566), s(1.9), h(5.0)],
            vec![s(1.756), s(1.5387), s(1.466), s(1.512), s(1.686), s(1.754), s(1.877), h(6.0)],
            vec![s(1.882), s(1.551), s(1.505), s(1.522), s(1.593), s(1.642), s(1.793), h(5.30)],
            vec![s(1.999), s(1.731), s(1.531), s(1.533), s(1.581), s(1.663), s(1.718), h(12.0)],
            vec![s(2.017), s(1.637), s(1.564), s(1.593), s(1.521), s(1.520), s(1.713), h(5.35)],
            vec![s(1.689), s(1.577), s(1.587), s(1.647), s(1.616), s(1.470), s(1.711), h(10.0)],
            vec![s(1.691), s(1.566), s(1.569), s(1.577), s(1.621), s(1.471), s(1.612), h(12.48)],
            vec![h(5.36), h(5.21), h(6.0), h(6.0), h(7.0), h(7.0), h(7.0), h(15.0)],
        ],
        paths: None,
    }
}

/// The paper's Table 3: close.
fn table_3_close() -> Table {
    Table {
        name: "Table 3",
        maze: "close",
        obstacles: 102,
        alphas: vec![0.2, 0.4, 0.5, 0.6, 0.9, 1.0],
        gammas: vec![0.95, 0.9, 0.8, 0.7, 0.6, 0.5, 0.4, 0.3, 0.1],
        times: vec![
            vec![s(2.280), s(2.325), s(2.346), s(2.237), s(2.232), L],
            vec![s(2.252), s(2.328), s(2.348), s(2.186), s(2.236), L],
            vec![s(2.314), s(2.398), s(2.471), s(2.172), s(2.396), L],
            vec![s(2.257), s(2.461), s(2.496), s(2.218), s(2.367), L],
            vec![s(2.358), s(2.463), s(2.583), s(2.209), s(2.356), L],
            vec![s(2.369), s(2.455), s(2.563), s(2.299), s(2.366), L],
            vec![s(2.401), s(2.462), s(2.568), s(2.298), s(2.419), L],
            vec![s(2.950), s(2.477), s(2.684), s(2.272), s(2.402), L],
            vec![M, s(2.523), s(2.672), s(2.311), s(2.410), L],
        ],
        paths: None,
    }
}

/// The paper's Table 4: random.
#[allow(clippy::approx_constant)] // the paper's 6.283 s is a measurement, not τ
fn table_4_random() -> Table {
    Table {
        name: "Table 4",
        maze: "random",
        obstacles: 77,
        alphas: vec![0.2, 0.4, 0.5, 0.6, 0.9, 1.0],
        gammas: vec![0.95, 0.9, 0.8, 0.7, 0.6, 0.5, 0.4, 0.3, 0.1],
        times: vec![
            vec![s(3.401), s(3.856), s(4.281), s(5.261), s(20.589), M],
            vec![s(3.412), s(3.568), s(4.639), s(5.386), s(11.583), L],
            vec![s(3.490), s(3.537), s(4.607), s(5.493), s(10.833), L],
            vec![s(3.495), s(3.618), s(4.729), s(5.894), s(9.581), L],
            vec![s(3.510), s(3.628), s(4.852), s(6.283), s(9.586), L],
            vec![s(3.603), s(3.682), s(4.892), s(6.548), s(10.527), L],
            vec![s(3.827), s(4.682), s(4.894), s(6.926), s(10.589), L],
            vec![L, s(10.586), s(8.573), s(10.893), s(7.562), L],
            vec![L, L, s(7.286), s(11.253), s(7.824), L],
        ],
        paths: None,
    }
}

/// A path class the paper's prose (under Tables 2–4) gives an (α, γ) pair of a table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProseLabel {
    /// "Table 2" …
    pub table: &'static str,
    /// α.
    pub alpha: f64,
    /// γ.
    pub gamma: f64,
    /// The label, in the paper's words: "smoothing", "without smoothing", "winding path".
    pub label: &'static str,
}

/// Every label of the prose under Tables 2–4, in the paper's order (lines 371–377, 484–487,
/// 536–538 of its text): each pair it names, once per naming. 51 in all: Table 2's "α = 0.6
/// and γ = 0.1 to 0.9" is read as every tenth from 0.1 to 0.9, two of which (0.1, 0.2) the
/// table has no row for; Table 3 calls (0.2, 0.8) both winding and smooth.
#[must_use]
pub fn prose_labels() -> Vec<ProseLabel> {
    const W: &str = "without smoothing";
    const SM: &str = "smoothing";
    const WP: &str = "winding path";
    let mut out = Vec::new();
    let mut name = |table: &'static str, alphas: &[f64], gammas: &[f64], label: &'static str| {
        for &alpha in alphas {
            for &gamma in gammas {
                out.push(ProseLabel { table, alpha, gamma, label });
            }
        }
    };
    // Table 2, open
    name("Table 2", &[0.4], &[0.8, 0.9], WP);
    name("Table 2", &[0.6], &[0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9], W);
    for (a, g) in [(0.1, 0.9), (0.2, 0.8), (0.4, 0.4), (0.5, 0.5)] {
        name("Table 2", &[a], &[g], SM);
    }
    // Table 3, close
    name("Table 3", &[0.2, 0.4, 0.6], &[0.8, 0.9, 0.95], WP);
    name("Table 3", &[0.4, 0.5, 0.6], &[0.3, 0.1], W);
    name("Table 3", &[0.5], &[0.8, 0.9], W);
    name("Table 3", &[0.9], &[0.5, 0.4, 0.3, 0.1], W);
    for (a, g) in [(0.2, 0.8), (0.4, 0.6), (0.5, 0.5), (0.6, 0.4)] {
        name("Table 3", &[a], &[g], SM);
    }
    // Table 4, random
    name("Table 4", &[0.2, 0.5], &[0.9, 0.95], WP);
    name("Table 4", &[0.2], &[0.6, 0.5, 0.4], W);
    for (a, g) in [(0.2, 0.8), (0.4, 0.6), (0.5, 0.5), (0.6, 0.4)] {
        name("Table 4", &[a], &[g], SM);
    }
    out
}

/// The paper's label in words as our class (`None`: a label with no class, "critical
/// smoothing").
#[must_use]
pub fn class_of(label: &str) -> Option<crate::metrics::Smoothness> {
    use crate::metrics::Smoothness;
    match label {
        "smoothing" => Some(Smoothness::Smooth),
        "less smoothing" => Some(Smoothness::LessSmooth),
        "without smoothing" => Some(Smoothness::WithoutSmoothing),
        "winding path" => Some(Smoothness::Winding),
        _ => None,
    }
}

/// Why a prose label is left out of the judging, if it is: its table has no such cell, or the
/// prose gives its pair two different labels.
#[must_use]
pub fn left_out(label: &ProseLabel, tables: &[Table], labels: &[ProseLabel]) -> Option<&'static str> {
    let t = tables.iter().find(|t| t.name == label.table)?;
    if !t.alphas.contains(&label.alpha) || !t.gammas.contains(&label.gamma) {
        return Some("the table has no such cell");
    }
    let twice = labels
        .iter()
        .any(|o| o.table == label.table && o.alpha == label.alpha && o.gamma == label.gamma && o.label != label.label);
    twice.then_some("the prose gives this pair two labels")
}

/// The (α, γ) pairs the paper's prose names smooth on `maze`: on open (under Table 2) (0.1,
/// 0.9), (0.2, 0.8), (0.4, 0.4), (0.5, 0.5); on close and random (under Tables 3 and 4) (0.2,
/// 0.8), (0.4, 0.6), (0.5, 0.5), (0.6, 0.4).
#[must_use]
pub fn smooth_pairs(maze: &str) -> Vec<(f64, f64)> {
    let table = match maze {
        "open" => "Table 2",
        "close" => "Table 3",
        "random" => "Table 4",
        _ => return Vec::new(),
    };
    prose_labels().iter().filter(|l| l.table == table && l.label == "smoothing").map(|l| (l.alpha, l.gamma)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::maze::presets;

    #[test]
    fn every_table_is_rectangular_and_on_a_built_in_maze() {
        for t in tables() {
            assert_eq!(t.times.len(), t.gammas.len(), "{}", t.name);
            assert!(t.times.iter().all(|r| r.len() == t.alphas.len()), "{}", t.name);
            if let Some(p) = &t.paths {
                assert!(p.len() == t.gammas.len() && p.iter().all(|r| r.len() == t.alphas.len()));
            }
            let maze = presets::named(t.maze);
            assert_eq!(maze.wall_count(), t.obstacles, "{}: the paper's obstacle count", t.name);
        }
    }

    #[test]
    fn spot_values_match_the_papers_text() {
        let t = tables();
        // Table 2, γ 0.4 row, α 0.4 column: the paper's fastest open-maze figure region
        assert_eq!(t[1].times[0][3], Time::Seconds(1.474));
        assert_eq!(t[1].times[6][7].seconds(), Some(12.48 * 3600.0));
        assert_eq!(t[2].times[8][0], Time::Missing, "Table 3 has no α 0.2 value at γ 0.1");
        assert_eq!(t[3].times[0][4], Time::Seconds(20.589));
        assert_eq!(t[0].paths.as_ref().map(|p| p[3][1]), Some("smoothing"), "Table 1: α 0.2, γ 0.8");
        let cells: usize = t.iter().map(|t| t.alphas.len() * t.gammas.len()).sum();
        assert_eq!(cells, 24 + 64 + 54 + 54);
    }

    #[test]
    fn the_prose_labels_as_the_paper_counts_them() {
        let labels = prose_labels();
        let count = |label: &str| labels.iter().filter(|l| l.label == label).count();
        // winding: 2 + 9 + 4; without smoothing: 9 (open's α 0.6) + 12 + 3; smoothing: 4 a table
        assert_eq!((count("winding path"), count("without smoothing"), count("smoothing")), (15, 24, 12));
        let tables = tables();
        let out: Vec<(&ProseLabel, &str)> =
            labels.iter().filter_map(|l| left_out(l, &tables, &labels).map(|why| (l, why))).collect();
        let pairs: Vec<(&str, f64, f64)> = out.iter().map(|(l, _)| (l.table, l.alpha, l.gamma)).collect();
        assert_eq!(
            pairs,
            [("Table 2", 0.6, 0.1), ("Table 2", 0.6, 0.2), ("Table 3", 0.2, 0.8), ("Table 3", 0.2, 0.8)],
            "no row for γ 0.1 and 0.2 in Table 2; close (0.2, 0.8) both winding and smooth"
        );
        assert_eq!(smooth_pairs("open"), [(0.1, 0.9), (0.2, 0.8), (0.4, 0.4), (0.5, 0.5)]);
    }
}
