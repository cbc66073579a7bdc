//! What became of a run's greedy path after its stopping rule held: the live screen learns on,
//! so a rate changed after convergence (γ down to 0.09, α up to 1) can lose the path or change
//! its length. The worker checks the path at every episode's end once the rule has held and
//! keeps the first episode it differed in, with the rates changed since, so the screen can say
//! `converged at 133 · lost at 141 (γ 0.09)` rather than `converged` beside a lost path.

use super::Worker;

/// The greedy path differs from the one the stopping rule held on (lost, or of another length).
#[derive(Debug, Clone, PartialEq)]
pub struct Drift {
    /// The episode it was first seen to differ in (the episode under way, when mid-episode).
    pub episode: u64,
    /// The length it held on (`None`: none, a rule on no length).
    pub held: Option<usize>,
    /// Its length now; `None`: it no longer reaches the target.
    pub now: Option<usize>,
    /// The rates changed since the rule held, as the screen writes them (`γ 0.09`), in order
    /// α, γ, ε; empty when none changed (ε's exploring alone moved it).
    pub changed: String,
}

impl Worker {
    /// After an episode's end (or at a snapshot): once the stopping rule has held, whether the
    /// greedy path is still the one it held on. The first difference is kept until the path is
    /// back (then the drift is gone), or the run starts again.
    pub(super) fn watch_drift(&mut self) {
        let Some(at) = self.trainer.convergence().at else { return };
        if self.operational.operating.is_some() || self.replay.is_some() {
            return;
        }
        let held = self.trainer.convergence().last_length();
        let now = self.trainer.greedy_length();
        if now == held {
            self.drift = None;
            return;
        }
        if let Some(d) = self.drift.as_mut() {
            d.now = now;
            return;
        }
        let c = self.trainer.counters();
        let episode = c.episodes + u64::from(self.trainer.mid_episode());
        let changed = self.rates_changed_since(at.episodes);
        self.drift = Some(Drift { episode, held, now, changed });
    }

    /// The rates now that differ from those the episode `converged` ran at.
    fn rates_changed_since(&self, converged: u64) -> String {
        let start = &self.run_start.params;
        let then = self
            .run_start
            .changes
            .iter()
            .rev()
            .find(|ch| ch.0 < converged)
            .map_or((start.alpha, start.gamma, start.epsilon.start), |&(_, a, g, e)| (a, g, e));
        let p = self.trainer.params();
        let now = (p.alpha, p.gamma, p.epsilon.start);
        let num = crate::live::step::num;
        [("α", then.0, now.0), ("γ", then.1, now.1), ("ε", then.2, now.2)]
            .iter()
            .filter(|(_, a, b)| a.to_bits() != b.to_bits())
            .map(|(name, _, b)| format!("{name} {}", num(*b)))
            .collect::<Vec<_>>()
            .join(", ")
    }
}
