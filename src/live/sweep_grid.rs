//! The α × γ grid of the sweep view: the cells for the current maze, filled in as they finish
//! on a thread of their own; the selected cell's α and γ can be loaded into the live run.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, channel};

use crate::learn::Params;
use crate::maze::Maze;
use crate::sweep::{self, Cell};
use crate::train::Trainer;

/// The α of the view's columns.
pub const ALPHAS: [f64; 10] = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0];
/// The γ of the view's rows (the paper's range).
pub const GAMMAS: [f64; 8] = [0.5, 0.6, 0.7, 0.8, 0.9, 0.95, 0.99, 1.0];
/// Seeds per cell in the view (a quick look; `qmaze sweep` for more).
pub const SEEDS: u64 = 3;

/// The grid and what of it has finished.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepView {
    /// Finished cells, row by row (rows γ, columns α).
    pub cells: Vec<Option<Cell>>,
    /// The selected (row, column).
    pub selected: (usize, usize),
}

impl Default for SweepView {
    fn default() -> Self {
        Self { cells: vec![None; ALPHAS.len() * GAMMAS.len()], selected: (GAMMAS.len() - 2, 2) }
    }
}

impl SweepView {
    /// The grid with the cell nearest the run's `alpha` and `gamma` selected (the default γ
    /// 0.99 has a row of its own).
    #[must_use]
    pub fn near(alpha: f64, gamma: f64) -> Self {
        let nearest = |v: &[f64], x: f64| {
            (0..v.len()).min_by(|&i, &j| (v[i] - x).abs().total_cmp(&(v[j] - x).abs())).unwrap_or(0)
        };
        Self { selected: (nearest(&GAMMAS, gamma), nearest(&ALPHAS, alpha)), ..Self::default() }
    }

    /// Moves the selection.
    pub fn select(&mut self, drow: i64, dcol: i64) {
        let r = (self.selected.0 as i64 + drow).clamp(0, GAMMAS.len() as i64 - 1);
        let c = (self.selected.1 as i64 + dcol).clamp(0, ALPHAS.len() as i64 - 1);
        self.selected = (r as usize, c as usize);
    }

    /// The selected cell's (α, γ).
    #[must_use]
    pub fn rates(&self) -> (f64, f64) {
        (ALPHAS[self.selected.1], GAMMAS[self.selected.0])
    }

    /// Cells finished.
    #[must_use]
    pub fn done(&self) -> usize {
        self.cells.iter().filter(|c| c.is_some()).count()
    }
}

/// The sweep view's runs under way: the cells as they finish; dropped, the runs stop within an
/// episode (closing the view leaves nothing running).
pub struct SweepRun {
    /// Each finished cell, as `(index, cell)`.
    pub cells: Receiver<(usize, Cell)>,
    stop: Arc<AtomicBool>,
    #[cfg_attr(not(test), expect(dead_code, reason = "the app drops the run and its thread ends alone"))]
    thread: Option<std::thread::JoinHandle<()>>,
}

impl SweepRun {
    /// Stops the runs and waits for their thread to end (the tests' way to see it end).
    #[cfg(test)]
    pub fn close(mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

impl Drop for SweepRun {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
    }
}

/// Starts the sweep of `maze` on a thread: each finished cell arrives as `(index, cell)`, its
/// runs seeded as `qmaze sweep` seeds them (1 to [`SEEDS`]).
#[must_use]
pub fn start(maze: Maze, base: Params) -> SweepRun {
    let (tx, rx) = channel();
    let stop = Arc::new(AtomicBool::new(false));
    let stopped = Arc::clone(&stop);
    let thread = std::thread::spawn(move || {
        for (r, &g) in GAMMAS.iter().enumerate() {
            for (c, &a) in ALPHAS.iter().enumerate() {
                let params = Params { alpha: a, gamma: g, ..base };
                let mut reports = Vec::new();
                for seed in 1..=SEEDS {
                    let Ok(mut t) = Trainer::new(&maze, params, seed) else { return };
                    let report = t.train_each(|_, _| !stopped.load(Ordering::Relaxed));
                    if stopped.load(Ordering::Relaxed) {
                        return; // the view was closed
                    }
                    reports.push(report);
                }
                if tx.send((r * ALPHAS.len() + c, sweep::summarise(a, g, &reports))).is_err() {
                    return;
                }
            }
        }
    });
    SweepRun { cells: rx, stop, thread: Some(thread) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_views_cells_are_the_sweeps_and_closing_it_stops_its_runs_at_once() {
        let open = crate::maze::presets::named("open");
        let base = Params::default();
        let run = start(open.clone(), base);
        let (i, mut cell) = run.cells.recv().expect("the first cell");
        let mut alone = sweep::run(&open, base, &[ALPHAS[0]], &[GAMMAS[0]], SEEDS, 1).expect("sweep").cells[0].clone();
        (cell.wall_ms, alone.wall_ms) = (0.0, 0.0);
        assert_eq!((i, cell), (0, alone), "the cell qmaze sweep makes");
        run.close();
        // a big maze whose runs take long: closed, they stop within an episode
        let big = crate::maze::generate::random_obstacles(128, 128, 3000, 5).expect("a maze");
        let run = start(big, Params { gamma: 1.0, ..base });
        std::thread::sleep(std::time::Duration::from_millis(200));
        let asked = std::time::Instant::now();
        run.close();
        assert!(asked.elapsed() < std::time::Duration::from_secs(2), "closed in {:?}", asked.elapsed());
    }
}
