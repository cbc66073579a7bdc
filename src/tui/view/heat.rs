//! The heatmap of each cell's best Q-value, in the scale chosen (`H` cycles off, linear,
//! diverging around 0, rank): cells no update has reached are a neutral grey in every scale, so
//! an untouched 0 never looks best; without colour the scale is drawn in shading characters.

use crate::learn::qtable::best_of;
use crate::live::trainer::Snapshot;
use crate::maze::Maze;
use crate::palette::{self, UNVISITED};

/// How values become colours.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Scale {
    /// No heatmap.
    Off,
    /// Viridis from the lowest to the highest value.
    #[default]
    Linear,
    /// Cool below 0, warm above, light at 0.
    Diverging,
    /// Viridis by rank: every step of order shows, however small.
    Rank,
}

impl Scale {
    /// The next scale of the cycle.
    #[must_use]
    pub const fn next(self) -> Self {
        match self {
            Self::Off => Self::Linear,
            Self::Linear => Self::Diverging,
            Self::Diverging => Self::Rank,
            Self::Rank => Self::Off,
        }
    }

    /// Its name.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::Off => "off",
            Self::Linear => "linear",
            Self::Diverging => "diverging around 0",
            Self::Rank => "rank",
        }
    }
}

/// One frame's heatmap: the scale, and the values it is drawn against.
#[derive(Debug, Clone)]
pub struct Heat {
    /// The scale.
    pub scale: Scale,
    /// The lowest and highest value of the cells reached.
    pub range: (f64, f64),
    /// The cells reached, their values sorted (for the rank scale).
    sorted: Vec<f64>,
}

/// A cell's best value, and whether any update has reached it.
#[must_use]
pub fn value_of(s: &Snapshot, i: usize) -> (f64, bool) {
    let row = &s.values[i];
    let reached = match s.visits.get(i) {
        Some(v) => v.iter().any(|&n| n > 0) || row.iter().any(|&q| q != 0.0),
        None => row.iter().any(|&q| q != 0.0),
    };
    (row[best_of(row)], reached)
}

impl Heat {
    /// The heatmap of `s` on `maze` in `scale`; `None` when off or when no cell is reached yet.
    #[must_use]
    pub fn of(scale: Scale, maze: &Maze, s: &Snapshot) -> Option<Self> {
        if scale == Scale::Off {
            return None;
        }
        let walls = maze.walls();
        let reached =
            (0..s.values.len().min(walls.len())).filter(|&i| !walls[i]).map(|i| value_of(s, i)).filter(|v| v.1);
        // the values sorted only for the rank scale: a big maze's frame does not pay for a sort
        if scale == Scale::Rank {
            let mut sorted: Vec<f64> = reached.map(|v| v.0).collect();
            sorted.sort_by(f64::total_cmp);
            let range = (*sorted.first()?, *sorted.last()?);
            return Some(Self { scale, range, sorted });
        }
        let range = reached
            .fold(None, |r: Option<(f64, f64)>, (v, _)| Some(r.map_or((v, v), |(lo, hi)| (lo.min(v), hi.max(v)))))?;
        Some(Self { scale, range, sorted: Vec::new() })
    }

    /// The heatmap of some values (a zoomed-out maze's blocks) in `scale`.
    #[must_use]
    pub fn of_values(scale: Scale, values: impl Iterator<Item = f64>) -> Option<Self> {
        if scale == Scale::Off {
            return None;
        }
        let mut sorted: Vec<f64> = values.collect();
        if sorted.is_empty() {
            return None;
        }
        let range = sorted.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| (lo.min(v), hi.max(v)));
        if scale == Scale::Rank {
            sorted.sort_by(f64::total_cmp);
        } else {
            sorted.clear();
        }
        Some(Self { scale, range, sorted })
    }

    /// Where `v` falls on the scale, from 0 to 1.
    #[must_use]
    pub fn position(&self, v: f64) -> f64 {
        let (lo, hi) = self.range;
        match self.scale {
            Scale::Rank if self.sorted.len() > 1 => {
                self.sorted.partition_point(|&x| x < v) as f64 / (self.sorted.len() - 1) as f64
            }
            Scale::Diverging => {
                let m = lo.abs().max(hi.abs());
                if m > 0.0 { (v / m).clamp(-1.0, 1.0) * 0.5 + 0.5 } else { 0.5 }
            }
            _ if hi > lo => ((v - lo) / (hi - lo)).clamp(0.0, 1.0),
            _ => 0.5,
        }
    }

    /// The colour of a cell: its value's on the scale, or grey when not reached.
    #[must_use]
    pub fn colour(&self, v: f64, reached: bool) -> (u8, u8, u8) {
        if !reached {
            return UNVISITED;
        }
        match self.scale {
            Scale::Diverging => {
                let (lo, hi) = self.range;
                palette::diverging(v, lo.abs().max(hi.abs()))
            }
            _ => palette::screen_viridis(self.position(v)),
        }
    }

    /// The colour at a place of the scale (for its bar in the legend).
    #[must_use]
    pub fn colour_at(&self, t: f64) -> (u8, u8, u8) {
        match self.scale {
            Scale::Diverging => palette::diverging(2.0 * t - 1.0, 1.0),
            _ => palette::screen_viridis(t),
        }
    }

    /// The shading character of a cell without colour: lighter to denser with the value, blank
    /// when not reached; the highest a diagonal `▞`, never the `▓` that looks like the walls'
    /// `█` beside it.
    #[must_use]
    pub fn shade(&self, v: f64, reached: bool, ascii: bool) -> &'static str {
        if !reached {
            return " ";
        }
        let levels: [&str; 3] = if ascii { [".", ":", "+"] } else { ["░", "▒", "▞"] };
        levels[((self.position(v) * 3.0) as usize).min(2)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::learn::Params;
    use crate::live::trainer::{TrainerCmd, Worker};
    use crate::maze::presets;

    #[test]
    fn unreached_cells_are_grey_and_rank_spreads_the_values() {
        let maze = presets::named("open");
        let mut w = Worker::new(maze.clone(), Params { gamma: 0.8, ..Params::default() }, 1).expect("world");
        for _ in 0..3 {
            w.apply(TrainerCmd::Episode);
        }
        let s = w.snapshot();
        let heat = Heat::of(Scale::Linear, &maze, &s).expect("values");
        let unreached = (0..maze.cells()).find(|&i| !maze.walls()[i] && !value_of(&s, i).1);
        if let Some(i) = unreached {
            assert_eq!(heat.colour(value_of(&s, i).0, false), UNVISITED, "an untouched 0 is grey, not bright");
        }
        // rank: as many distinct colours as the linear scale, at least
        let colours = |h: &Heat| {
            (0..maze.cells())
                .filter(|&i| !maze.walls()[i])
                .map(|i| value_of(&s, i))
                .map(|(v, r)| h.colour(v, r))
                .collect::<std::collections::HashSet<_>>()
                .len()
        };
        let rank = Heat::of(Scale::Rank, &maze, &s).expect("values");
        assert!(colours(&rank) >= colours(&heat), "rank {} linear {}", colours(&rank), colours(&heat));
        assert!(Heat::of(Scale::Off, &maze, &s).is_none());
        // diverging: below 0 cool, above warm
        let div = Heat::of(Scale::Diverging, &maze, &s).expect("values");
        let low = div.range.0;
        assert!(low < 0.0 && div.colour(low, true).2 > div.colour(low, true).0, "below 0 is blue");
        assert_eq!(heat.shade(0.0, false, false), " ");
    }
}
