//! Identifying what the `shape` visibility level withholds (the block's centre of gravity and
//! I/m, the pusher's PD gains), and what no world states (how far the block slides on a
//! table), from the observation stream alone.
//!
//! The starting point of every estimate is the uniform-density prior of
//! [`super::shape::BlockShape`] (`area_centroid`, `uniform_inertia_ratio_px2`). Two CoG + I/m
//! estimators are kept as named variants because the controllers were tuned with them and
//! their results differ:
//!
//! - [`replay`]: Gauss–Newton on a one-step model's prediction error over the recent push
//!   samples ([`ReplayFit`] over any [`OneStepModel`]; the `contact` controller's).
//! - [`kinematic`]: linear least squares on the quasi-static kinematics of clean
//!   single-contact steps ([`InertiaId`]; the `mpc` controller's).
//!
//! [`friction`] fits the disc–block friction coefficient μ beside [`replay`]'s fit
//! ([`FrictionFit`] over any [`FrictionModel`]).
//!
//! [`pusher_gains`] fits the PD gains by replaying the actions ([`PusherId`]); [`slide`] the
//! block's slide after release on a table ([`SlideId`]). The Dubins
//! adapter's μ probing stays in its room (`dubins::adapter::identify`): it identifies a
//! parameter of that method's flat model, not of the block.

pub mod friction;
pub mod kinematic;
pub mod pusher_gains;
pub mod replay;
pub mod slide;

pub use friction::{FrictionConfig, FrictionFit, FrictionModel};
pub use kinematic::InertiaId;
pub use pusher_gains::PusherId;
pub use replay::{IdentifyConfig, MAX_SAMPLES, OneStepModel, ReplayFit, Sample};
pub use slide::SlideId;

use pushbench_planar::push_model::Inertia;

use super::shape::BlockShape;

impl BlockShape {
    /// The uniform-density prior of the block's mass distribution: the area centroid and
    /// the uniform I/m about it.
    pub fn uniform_inertia(&self) -> Inertia {
        Inertia {
            cog: self.area_centroid,
            inertia_ratio_px2: self.uniform_inertia_ratio_px2,
        }
    }
}
