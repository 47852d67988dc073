//! The one function through which the bindings draw frames.
//!
//! Every frame the Python package shows (pixel observations of the single and the vector
//! environment, and `render()`) comes from [`render_frame`], which hands over to
//! `pushbench_sim`'s renderer (gym_pusht's pygame look and cv2 resize, bit for bit).

use pushbench_sim::SimError;
use pushbench_sim::env::Env;
use pushbench_sim::geometry::Point;
use pushbench_sim::render::Rgb8Image;

/// Whether frames can be drawn: always, since the renderer landed (exported to Python as
/// `RENDER_AVAILABLE`, which the pixel tests key on).
pub const AVAILABLE: bool = true;

/// Why a batched call failed: the simulator refused (a bad size, a bad state or action).
#[derive(Debug, Clone, PartialEq)]
pub enum RenderError {
    /// The simulator's error.
    Sim(SimError),
}

impl std::fmt::Display for RenderError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RenderError::Sim(e) => write!(f, "{e}"),
        }
    }
}

/// A `size_px`×`size_px` RGB frame of `env` as gym_pusht draws it, with the action marker at
/// `marker` (px, gym_pusht's `render()`) or without one (`None`: its pixel observation).
///
/// The marker is a position rather than a flag because gym_pusht draws its last action even
/// after a reset (its `_last_action` survives `reset()`), while the simulator forgets it.
///
/// The frame is the environment's own (its renderer redraws only what moved since its last
/// frame of that size): copy it out before the next render.
pub fn render_frame(
    env: &mut Env,
    size_px: usize,
    marker: Option<Point>,
) -> Result<&Rgb8Image, RenderError> {
    if size_px == 0 {
        return Err(RenderError::Sim(SimError::Invalid(
            "image size must be at least 1 px".into(),
        )));
    }
    Ok(env.frame(size_px, marker))
}
