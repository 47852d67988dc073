//! The Zhou–Hou–Mason method, unchanged: quasi-static pushing with a sticking point contact
//! under an ellipsoidal limit surface is differentially flat, and for a fixed contact it reduces
//! to a Dubins car whose time-optimal paths are planned and then mapped back to object and
//! pusher motions ("Pushing revisited: differential flatness, trajectory planning and
//! stabilization", IJRR 2019).
//!
//! This module knows nothing of the benchmark (letters, walls, the PD-driven pusher, the
//! frictionless world): that is the job of [`super::adapter`]. Read it against the paper:
//! - [`limit_surface`]: `H(w) = wᵀ A w`, `A = diag(1, 1, 1/c²)`, twist `∝ A w`.
//! - [`flatness`]: the flat output, the car it drives, the motion cone's turning radius, and the
//!   maps from a car curvature to the contact force, object twist and pusher velocity.
//! - `pushbench_planar::dubins` (re-exported here): shortest Dubins paths (LSL, LSR, RSL,
//!   RSR, LRL, RLR), shared with the `contact` controller.
//! - [`stabilization`]: curvature feedback that keeps the car on its path.
//! - `pushbench_planar::geometry`: the pose algebra shared by the above.

pub mod flatness;
pub mod limit_surface;
pub mod stabilization;

pub use flatness::{FlatPushing, FlatnessError, PointContact};
pub use limit_surface::LimitSurface;
pub use pushbench_planar::dubins::{DubinsPath, Segment, Word};
pub use stabilization::{PathError, Stabilizer};
