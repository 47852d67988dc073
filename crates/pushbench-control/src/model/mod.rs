//! Model knowledge the controllers share, derived from the task spec and the observations
//! alone (never from the simulator).
//!
//! - [`shape`]: the block's shape: outline, convex pieces with normals, faces, hull,
//!   uniform-density centre of gravity and I/m priors, signed distances and segment
//!   clearances, in the spec's body frame or a moved one (the Dubins method's centre of mass).
//! - [`identify`]: centre of gravity and I/m from the controller's own pushes (two named
//!   estimators), and the pusher's PD gains.
//! - [`roadmap`]: the shortest-path search over a lazily tested visibility graph that the
//!   three approach roadmaps (contact, mpc, Dubins) share, and the reachable-box test.
//!
//! A controller's own room (`contact`, `mpc`, `dubins`) keeps only its decision logic and
//! builds on these.

pub mod identify;
pub mod roadmap;
pub mod shape;
