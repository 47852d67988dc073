//! The benchmark tasks: which block, which success rule, which step limit and goal.
//!
//! Plain names and numbers a controller may know (they are in every task spec); the block's
//! geometry and mass properties are the world's ([`crate::block::for_task`]) and reach a
//! controller only through the spec, redacted to its visibility level.

/// gym_pusht's goal pose `(256, 256, π/4)`: px, px, rad.
pub const DEFAULT_GOAL: [f64; 3] = [256.0, 256.0, std::f64::consts::FRAC_PI_4];

/// Which benchmark task: the block and its success rule.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Task {
    /// gym_pusht's Push-T: the T block, success at coverage > 0.95, 300 steps.
    PushT,
    /// Push-Alphabet with one capital letter of DejaVu Sans: success at coverage ≥ 0.90, 720 steps.
    Alphabet(char),
}

impl Task {
    /// Coverage threshold of success (0.95 for Push-T, 0.90 for the alphabet).
    pub fn success_coverage(&self) -> f64 {
        match self {
            Task::PushT => 0.95,
            Task::Alphabet(_) => 0.90,
        }
    }

    /// Whether `coverage` is a success: strictly above 0.95 for Push-T (gym_pusht's `>`),
    /// at least 0.90 for the alphabet (the paper's "reaches 0.9").
    pub fn is_success(&self, coverage: f64) -> bool {
        match self {
            Task::PushT => coverage > 0.95,
            Task::Alphabet(_) => coverage >= 0.90,
        }
    }

    /// The benchmark's step limit: 300 (gym_pusht's `max_episode_steps`) or 720.
    pub fn default_max_steps(&self) -> u32 {
        match self {
            Task::PushT => 300,
            Task::Alphabet(_) => 720,
        }
    }

    /// Short name: `push-t` or `alphabet`.
    pub fn kind_name(&self) -> &'static str {
        match self {
            Task::PushT => "push-t",
            Task::Alphabet(_) => "alphabet",
        }
    }

    /// The letter of an alphabet task.
    pub fn letter(&self) -> Option<char> {
        match *self {
            Task::PushT => None,
            Task::Alphabet(ch) => Some(ch),
        }
    }
}
