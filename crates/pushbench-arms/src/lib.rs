//! # pushbench-arms
//!
//! The arms worlds of pushbench: a Franka Panda (7 DoF) or a UR5e (6 DoF) pushes the planar
//! task's block (the T or a letter, extruded to a prism) across a table in 3-D, simulated with
//! MuJoCo. 1 planar px = 1 mm on the table; actions and `state` observations keep the planar
//! task's frame and layout, so the planar tasks' controllers and metrics apply unchanged.
//!
//! Depends on `pushbench-planar` and, of `pushbench-sim`, the task, block and reset draw (so an
//! arm episode starts where the planar one does); never on controllers.
//!
//! The world knows nothing of controllers. Module map:
//! - [`robot`]: the two arms as plain data: published kinematics (DH tables), joint limits,
//!   link inertias, actuator gains, collision primitives, each figure with its source.
//! - [`kinematics`]: forward kinematics and Jacobians of a robot's joint chain.
//! - [`ik`]: damped-least-squares inverse kinematics with a null-space posture.
//! - [`frames`]: the planar arena frame (px, y down) and the table frame (metres, z up).
//! - [`scene`]: the MuJoCo model (MJCF text) of table, arena, block, arm and stick.
//! - [`world`]: the MuJoCo world and its step under the Cartesian controller.
//! - [`controller`]: the Cartesian tip controller (planar target → joint targets).
//! - [`camera`], [`raster`] and [`view`]: the calibrated camera, the deterministic z-buffer
//!   rasteriser and the scene's triangles.
//! - [`env`](mod@env): the gym-style environment: reset/step/observe, coverage, pushes, failures.
//! - [`bench`]: simulated seconds per wall second and the cost of a vision frame.

pub mod bench;
pub mod camera;
pub mod controller;
pub mod env;
pub mod error;
pub mod frames;
pub mod ik;
pub mod kinematics;
pub mod raster;
pub mod robot;
pub mod scene;
pub mod view;
pub mod world;

pub use error::ArmError;
pub use robot::Robot;
