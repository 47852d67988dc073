//! The harness of pushbench: the one place that runs episodes.
//!
//! Depends on `pushbench-planar`, `pushbench-sim`, `pushbench-control` and `pushbench-arms`: it
//! is the one crate that holds both sides (a world, planar or an arm's, and a controller).
//!
//! Only this crate (and the binary on top of it) sees both the world and a controller. Its
//! episode runner ([`episode::run_episode`]) resets the world, hands the controller its task
//! spec, then observes → acts → steps until the episode succeeds, escapes, times out or the
//! controller fails, and records the outcome from the simulator's ground truth. `pushbench
//! eval` (and practice/exam), `pushbench demos` and `pushbench perception` all run their
//! episodes through it; what each needs on top (GIF frames, dataset frames, perception
//! measurements) it gets from a per-step [`episode::StepHook`].
//!
//! Episodes run in a [`world::World`]: the planar world (gym_pusht's, the default) or an arms
//! world (a Franka Panda or a UR5e pushing on a table in 3-D, `--embodiment`); one loop
//! serves both.
//!
//! Module map: [`episode`] (the runner and its one-step core), [`channel`] (a perturbed
//! world's latency and observation noise, between controller and world), [`world`] (the planar or an
//! arms world behind one interface), [`frames`] (every planar camera frame the harness takes),
//! [`run_folder`] (the files of an `eval --out` folder: their rows, their text, the one reader
//! that `pushbench report` and the web app's Browse share),
//! [`perception`] (perception accuracy against ground truth, on episodes of a scripted
//! pusher), [`error`] (what can go wrong before an episode starts).

#![warn(missing_docs)]

pub mod channel;
pub mod episode;
pub mod error;
pub mod frames;
pub mod perception;
pub mod run_folder;
pub mod world;

pub use channel::Channel;
pub use episode::{
    Ending, EpisodeKey, EpisodeOptions, EpisodeResult, Failure, Moment, StepHook, Transition,
    guarded, judge, observe, observe_through, run_episode, run_episode_in, step_through,
    step_world,
};
pub use error::HarnessError;
pub use world::{Embodiment, World, WorldInfo, WorldStep};
