//! The contacts the planner considers, thinned from the dense set, with their arcs.
//!
//! Dense contacts are 2 px apart; planning needs far fewer. Contacts on sharp corners are
//! dropped: there the normal swings over a few px, so a contact held on a corner is fragile
//! (a px of tracking error changes the arc completely). What remains is re-weighted whenever
//! the mass-distribution estimate changes.

use super::touches::ContactSet;
use pushbench_planar::geometry::dot;
use pushbench_planar::push_model::{Inertia, PushTwist, point_speed, push_twist};

/// Spacing of planning contacts along the disc-centre path, px.
pub const PLAN_SPACING_PX: f64 = 5.0;
/// Largest normal swing within ±[`FRAGILE_WINDOW`] samples for a contact to be used, rad.
pub const MAX_NORMAL_SWING_RAD: f64 = 0.35;
/// Largest angle between a corner contact's normal and the nearest edge normal, rad:
/// twin rollouts show pushes on a corner more than ~10° away from an edge normal diverge
/// (a px of tracking error swings the push direction by 4°).
pub const MAX_CORNER_RAD: f64 = 0.01;
/// Clearance a planning contact needs from every other feature beyond the disc radius, px.
pub const MIN_CLEARANCE_PX: f64 = 2.5;
/// Distance a planning contact keeps from the ends of its edge, px.
pub const MIN_VERTEX_PX: f64 = 1.5;
/// Neighbour window for the fragility test, samples (2 px each).
pub const FRAGILE_WINDOW: usize = 2;

/// One planning contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Candidate {
    /// Index into `ContactSet::all`.
    pub contact: usize,
    /// Its arc per px of CoG travel.
    pub twist: PushTwist,
    /// Pusher travel per px of CoG travel.
    pub pusher_ratio: f64,
}

/// Picks planning contacts from `contacts` and computes their arcs for `inertia`.
pub fn select(contacts: &ContactSet, inertia: &Inertia, radius_px: f64) -> Vec<Candidate> {
    let all = &contacts.all;
    let mut out: Vec<Candidate> = Vec::new();
    let mut last: Option<(usize, f64)> = None;
    for (i, c) in all.iter().enumerate() {
        // Fragility: the normal must not swing much among slidable neighbours.
        let lo = i.saturating_sub(FRAGILE_WINDOW);
        let hi = (i + FRAGILE_WINDOW).min(all.len() - 1);
        let mut swing: f64 = 0.0;
        let mut neighbours = 0;
        for (k, other) in all.iter().enumerate().take(hi + 1).skip(lo) {
            if k != i && contacts.slide_length(i, k).is_some() {
                neighbours += 1;
                swing = swing.max(dot(other.normal, c.normal).clamp(-1.0, 1.0).acos());
            }
        }
        if neighbours < 2
            || swing > MAX_NORMAL_SWING_RAD
            || c.corner_rad > MAX_CORNER_RAD
            || c.clearance_px < radius_px + MIN_CLEARANCE_PX
            || c.vertex_px < MIN_VERTEX_PX
        {
            continue;
        }
        let far = match last {
            Some((ring, s)) => c.ring != ring || (c.s_px - s).abs() >= PLAN_SPACING_PX,
            None => true,
        };
        if !far {
            continue;
        }
        last = Some((c.ring, c.s_px));
        let tw = push_twist(c.point, c.normal, inertia);
        out.push(Candidate {
            contact: i,
            twist: tw,
            pusher_ratio: point_speed(c.center, inertia.cog, &tw),
        });
    }
    out
}

/// Recomputes the arcs of `cands` for a new mass-distribution estimate.
pub fn reweigh(cands: &mut [Candidate], contacts: &ContactSet, inertia: &Inertia) {
    for c in cands.iter_mut() {
        let k = contacts.all[c.contact];
        c.twist = push_twist(k.point, k.normal, inertia);
        c.pusher_ratio = point_speed(k.center, inertia.cog, &c.twist);
    }
}
