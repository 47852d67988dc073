//! Getting unstuck: when no plan is feasible, or when pushes stop making progress.
//!
//! Three situations are handled. (1) A livelock: [`ProgressMonitor`] sees several pushes in
//! a row that did not reduce the pose error; the controller then hands the next move to the
//! twin sampler ([`super::sampler`]), which searches pusher sweeps directly instead of arcs.
//! (2) A stall: the best verified plan would not reduce the error (a pusher caged in a hole,
//! a block pinned at a wall with its useful faces on the wall side); same escape. (3) Nothing
//! is plannable or sampled from where the pusher is (it starts pressed into the letter):
//! [`back_off`] along the outward normal and plan again next step. Wall traps are also
//! prevented at the source: the planner never plans a block pose closer than 2 px to a wall
//! and only picks contacts whose pusher position lies inside the arena.

use pushbench_planar::geometry::{Point, add, dist, scale, sub, to_body, to_world, unit};
use pushbench_planar::polygon::Polygon;

/// Pushes without progress that count as a livelock.
pub const LIVELOCK_PUSHES: usize = 3;
/// Pose error decrease that counts as progress far from the goal, px.
pub const PROGRESS_PX: f64 = 2.0;

/// The error a move must get below to count as progress from `error_px`: 2 px less far
/// from the goal, a fifth less near it (the last px of fine alignment are progress too).
pub fn progress_target(error_px: f64) -> f64 {
    error_px - PROGRESS_PX.min(0.2 * error_px)
}

/// The target that backs the pusher away from the letter at `pose` by `gap_px`.
pub fn back_off(
    polygon: &Polygon,
    pose: [f64; 3],
    pusher: Point,
    radius_px: f64,
    gap_px: f64,
) -> Point {
    let b = to_body(pose, pusher);
    let cl = polygon.closest(b);
    let inside = polygon.contains(b);
    let mut n = unit(sub(b, cl.point));
    if inside {
        n = scale(n, -1.0);
    }
    if dist(b, cl.point) < 1e-9 {
        n = unit(b);
    }
    to_world(pose, add(cl.point, scale(n, radius_px + gap_px)))
}

/// Tracks the pose error after each push to detect livelocks.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ProgressMonitor {
    errors_px: Vec<f64>,
    /// Contacts used by the pushes in the current streak without progress.
    pub recent_contacts: Vec<usize>,
}

impl ProgressMonitor {
    /// Records the pose error after a push that used `contact`.
    pub fn record(&mut self, error_px: f64, contact: usize) {
        let best = self.errors_px.iter().copied().fold(f64::INFINITY, f64::min);
        if error_px < progress_target(best) {
            self.recent_contacts.clear();
        } else {
            self.recent_contacts.push(contact);
        }
        self.errors_px.push(error_px);
    }

    /// Whether the last [`LIVELOCK_PUSHES`] pushes made no progress.
    pub fn livelocked(&self) -> bool {
        self.recent_contacts.len() >= LIVELOCK_PUSHES
    }

    /// Starts a new streak (after an escape).
    pub fn reset(&mut self) {
        self.recent_contacts.clear();
    }

    /// Pushes recorded.
    pub fn pushes(&self) -> usize {
        self.errors_px.len()
    }
}
