//! One Bellman backup of value iteration, with its numbers, for the step panel while the maze
//! shows `Q*` (`O`): the value of each move from the cursor's cell as the reward and the
//! discounted value of where it leads (averaged over where it can lead, where moves slip).

use crate::live::step::{arrow, num};
use crate::maze::Pos;
use crate::solve::outcome;
use crate::world::{World, perpendicular};

/// The panel's lines for the cell at `p`, from `star`, the rows of `Q*` at discount `gamma`.
#[must_use]
pub fn lines(world: &World, p: Pos, gamma: f64, star: &[[f64; 4]]) -> Vec<String> {
    let maze = world.maze();
    let cell = crate::maze::to_u32(maze.index(p));
    if maze.is_wall(p) {
        return vec![format!("value iteration: {p} is a wall, it has no value")];
    }
    if cell == world.target_start() || world.kind_of(cell).1 {
        return vec![format!("value iteration: the episode ends at {p}, so V*({p}) = 0: nothing follows")];
    }
    let v = |c: u32| star.get(c as usize).map_or(0.0, |r| r.iter().copied().fold(f64::NEG_INFINITY, f64::max));
    let term = |m: usize| {
        let (r, to, done) = outcome(world, cell, m);
        let after = if done { 0.0 } else { gamma * v(to) };
        let text = if done {
            format!("{} (the episode ends)", num(r))
        } else {
            format!("{} + {} × {}", num(r), num(gamma), num(v(to)))
        };
        (r + after, text, to)
    };
    let slip = world.slip();
    let mut out = vec![format!(
        "{p}, γ {}: each move's r + γ·V*(next){}",
        num(gamma),
        if slip > 0.0 { format!(", averaged over the slips ({:.0} %)", slip * 100.0) } else { String::new() }
    )];
    // each move's value first, then how it is made: where the panel is short, the sums go
    let mut best = (f64::NEG_INFINITY, 0);
    let mut moves = Vec::with_capacity(4);
    let mut values = Vec::with_capacity(4);
    for m in 0..4 {
        let (value, text, to) = term(m);
        let line = if slip > 0.0 {
            let (a, b) = (term(perpendicular(m, 0)).0, term(perpendicular(m, 1)).0);
            let q = (1.0 - slip) * value + slip / 2.0 * (a + b);
            best = if q > best.0 { (q, m) } else { best };
            values.push(q);
            format!(
                "  {}: {} = {} × ({text}) + {} × {} + {} × {}",
                arrow(m),
                num(q),
                num(1.0 - slip),
                num(slip / 2.0),
                num(a),
                num(slip / 2.0),
                num(b),
            )
        } else {
            best = if value > best.0 { (value, m) } else { best };
            values.push(value);
            format!("  {} to {}: {} = {text}", arrow(m), world.pos(to), num(value))
        };
        moves.push(line);
    }
    // the result before the sums that make it, with the four it is the best of
    let four: Vec<String> = values.iter().enumerate().map(|(m, &v)| format!("{} {}", arrow(m), num(v))).collect();
    out.push(format!("V*({p}) = max({}) = {}: {}", four.join(", "), num(best.0), arrow(best.1)));
    out.extend(moves);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_panel_recomputes_q_star_from_the_values_it_names() {
        // a cliff whose hazard ends the episode, at the default rewards
        let ending = || {
            let mut maze = crate::maze::presets::named("cliff");
            maze.on_hazard = crate::maze::OnHazard::End;
            maze.rewards = crate::maze::Rewards::default();
            maze
        };
        for slip in [0.0, 0.2] {
            let mut maze = ending();
            maze.slip = slip;
            let w = World::new(&maze).expect("world");
            let s = crate::solve::value_iteration(&w, 0.9, 1e-12, 10_000).expect("static");
            let p = Pos::new(3, 2);
            let lines = lines(&w, p, 0.9, s.q.rows());
            assert_eq!(lines.len(), 6, "{lines:?}");
            let best = s.q.max(maze.index(p));
            assert!(lines[1].starts_with("V*((3, 2)) = max(↑ "), "{lines:?}");
            assert!(lines[1].contains(&format!(") = {}: ", num(best))), "{lines:?}");
            // down is into the cliff: the hazard's −100 and the end of the episode
            assert!(lines[3].contains("−101.00 (the episode ends)"), "{lines:?}");
            if slip > 0.0 {
                assert!(lines[0].contains("averaged over the slips (20 %)"));
            } else {
                let right = s.q.rows()[maze.index(p)][3];
                assert!(lines[5].starts_with(&format!("  → to (4, 2): {} = −1.00 + 0.90 × ", num(right))), "{lines:?}");
            }
        }
        let w = World::new(&ending()).expect("world");
        let s = crate::solve::value_iteration(&w, 0.9, 1e-12, 10_000).expect("static");
        assert!(lines(&w, Pos::new(2, 3), 0.9, s.q.rows())[0].contains("the episode ends at (2, 3)"));
        // the book's cliff: down into it costs 100 and leads back to the start, whose value follows
        let book = crate::maze::presets::named("cliff");
        let w = World::new(&book).expect("world");
        let s = crate::solve::value_iteration(&w, 0.9, 1e-12, 10_000).expect("static");
        let l = lines(&w, Pos::new(3, 2), 0.9, s.q.rows());
        let start = s.q.max(book.index(book.start));
        assert!(
            l[3].contains("to (0, 3): ") && l[3].ends_with(&format!(" = −100.00 + 0.90 × {}", num(start))),
            "{l:?}"
        );
    }
}
