//! Every camera frame the harness needs comes from here: one place to swap renderers.
//!
//! Observations (`--obs vision`), video frames, perception measurements and figure tiles all
//! call [`render_frame`], dataset frames [`camera_frame`] (the same frame, borrowed); figures redrawn later by `pushbench report` first
//! put an environment back into a saved final state with [`place_state`].

use pushbench_sim::SimError;
use pushbench_sim::env::Env;
use pushbench_sim::render::Rgb8Image;

/// The frame a camera sees of `env` now, `size`×`size` px; `marker` draws the action cross
/// (gym_pusht's `render()` look; off for observations, on for videos).
pub fn render_frame(env: &mut Env, size: usize, marker: bool) -> Rgb8Image {
    env.render(size, marker)
}

/// The frame a camera sees of `env` now, `size`×`size` px without the action marker,
/// borrowed from the renderer (no copy): for hooks that only read it (dataset frames).
pub fn camera_frame(env: &mut Env, size: usize) -> &Rgb8Image {
    env.frame(size, None)
}

/// Puts `env` into the observed state `obs` = `[ax, ay, bx, by, θ]` (px, px, px, px, rad):
/// gym_pusht's `reset_to_state` sets the position before the angle and so turns the block
/// about its centre of gravity; this pre-compensates so the block ends at exactly `obs`'s
/// pose. `seed` reproduces a randomized goal.
pub fn place_state(env: &mut Env, obs: [f64; 5], seed: Option<u64>) -> Result<(), SimError> {
    env.reset_to_state(legacy_state(env.block().center_of_gravity, obs), seed)?;
    Ok(())
}

/// The `reset_to_state` argument that ends at the observed `obs` for a block whose centre of
/// gravity is `cog` (body frame, px): see [`place_state`].
pub fn legacy_state(cog: [f64; 2], obs: [f64; 5]) -> [f64; 5] {
    let (s, c) = obs[4].sin_cos();
    let turned = [c * cog[0] - s * cog[1], s * cog[0] + c * cog[1]];
    [
        obs[0],
        obs[1],
        obs[2] - cog[0] + turned[0],
        obs[3] - cog[1] + turned[1],
        obs[4],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use pushbench_sim::env::{EnvConfig, Task};

    #[test]
    fn place_state_reproduces_a_pose() {
        let mut env = Env::new(EnvConfig::benchmark(Task::PushT)).unwrap();
        let (obs, _) = env.reset(Some(7));
        let mut other = Env::new(EnvConfig::benchmark(Task::PushT)).unwrap();
        place_state(&mut other, obs, Some(7)).unwrap();
        let got = other.obs();
        for (a, b) in got.iter().zip(obs) {
            assert!((a - b).abs() < 1e-6, "{got:?} vs {obs:?}");
        }
        assert!((other.coverage() - env.coverage()).abs() < 1e-9);
    }
}
