//! The reward readings: named sets of rewards, for the paper's words that leave the rewards
//! open ("a reward for reaching the target, a penalty for an obstacle").

use super::Rewards;

crate::named_enum! {
    /// A named set of rewards (`--rewards`, and `preset` in a maze file's `[rewards]`).
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
    pub enum Reading ("reward reading") {
        /// −1 a step, −1 more for a bump, −10 for a collision, +100 at the target: every step
        /// costs, so an empty table (all 0) is optimistic and the robot explores systematically.
        StepCost = "step-cost",
        /// 0 a step, −1 for a bump, −10 for a collision, +100 at the target: only the target
        /// pays, so the robot finds its way at random until the reward spreads back (at γ = 1
        /// every state is worth the same and the greedy path never settles).
        Sparse = "sparse",
    }
}

impl Reading {
    /// Its rewards.
    #[must_use]
    pub const fn rewards(self) -> Rewards {
        match self {
            Self::StepCost => {
                Rewards { step: -1.0, bump: -1.0, collision: -10.0, goal: 100.0, hazard: -100.0, exit: 10.0 }
            }
            Self::Sparse => {
                Rewards { step: 0.0, bump: -1.0, collision: -10.0, goal: 100.0, hazard: -100.0, exit: 10.0 }
            }
        }
    }

    /// The reading `rewards` are, if they are one.
    #[must_use]
    pub fn of(rewards: &Rewards) -> Option<Self> {
        Self::ALL.into_iter().find(|r| r.rewards() == *rewards)
    }

    /// `rewards` in a few words: the reading's name, or the numbers.
    #[must_use]
    pub fn describe(rewards: &Rewards) -> String {
        Self::of(rewards).map_or_else(
            || format!("custom (step {}, bump {}, goal {})", rewards.step, rewards.bump, rewards.goal),
            |r| r.name().to_owned(),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_rewards_are_the_step_cost_reading() {
        assert_eq!(Reading::of(&Rewards::default()), Some(Reading::StepCost));
        assert_eq!(Reading::Sparse.rewards().step, 0.0);
        assert_eq!("sparse".parse::<Reading>(), Ok(Reading::Sparse));
        assert!("dense".parse::<Reading>().is_err());
        let odd = Rewards { step: -0.5, ..Rewards::default() };
        assert_eq!(Reading::describe(&odd), "custom (step -0.5, bump -1, goal 100)");
    }

    #[test]
    fn a_maze_file_names_a_reading_and_may_change_a_part_of_it() {
        let text = "map = '''\nS.G\n'''\n[rewards]\npreset = \"sparse\"\nbump = -2\n";
        let m = crate::maze::format::parse(text, "t", "t").expect("valid");
        assert_eq!(m.rewards, Rewards { bump: -2.0, ..Reading::Sparse.rewards() });
        let mut pure = m.clone();
        pure.rewards = Reading::Sparse.rewards();
        let written = crate::maze::format::write(&pure);
        assert!(written.contains("[rewards]\npreset = \"sparse\"\n"), "{written}");
        let back = crate::maze::format::parse(&written, "t", "t").expect("valid");
        assert_eq!(back.rewards, pure.rewards);
        let custom = crate::maze::format::write(&m);
        assert!(custom.contains("bump = -2.0"), "{custom}");
    }
}
