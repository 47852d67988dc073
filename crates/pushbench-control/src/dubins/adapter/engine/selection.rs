//! Contact selection: which corner to push, toward which goal pose, along which Dubins path.
//!
//! Every candidate is one fixed-contact plan of the method, scored by its Dubins length plus
//! the cost of getting there (approach length, a fixed switching cost). The refined adapter
//! adds reachability: paths must keep the block and pusher inside the arena, a goal no single
//! contact reaches well is approached through an intermediate pose handed over to a second
//! contact, and a block pinned at a wall is first pushed away from it.

use pushbench_sim::geometry::Point;

use super::{Adapter, Engagement};
use crate::dubins::adapter::approach::ApproachPlanner;
use crate::dubins::algorithm::{DubinsPath, FlatPushing};
use pushbench_planar::dubins::advance;
use pushbench_planar::geometry::{Pose, norm_hypot, sub, to_world};

/// Turning radii are capped here (a one-sided cone's weak side), px.
const MAX_RADIUS_PX: f64 = 2000.0;
/// A single-contact plan costing more than this makes the refined adapter look for a
/// two-contact plan through an intermediate pose, px.
const TWO_LEG_ABOVE_PX: f64 = 250.0;
/// Lengths of the second leg tried backward from the goal, px.
const SECOND_LEG_PX: [f64; 5] = [40.0, 80.0, 120.0, 160.0, 200.0];
/// Curvature fractions of the second leg (of each side's bound).
const SECOND_LEG_TURN: [f64; 5] = [1.0, 0.5, 0.0, -0.5, -1.0];
/// Candidates whose approach is costed exactly (the rest only by their Dubins length).
const EXACT_APPROACHES: usize = 6;
/// Two-leg candidates given the (costly) wall check, at most.
const MAX_WALL_CHECKS: usize = 60;
/// Distance a wall-pinned block is pushed off the wall before replanning, px.
const WALL_ESCAPE_PX: f64 = 40.0;
/// Wall margin below which the refined adapter considers the block pinned, px.
const PINNED_PX: f64 = 4.0;

/// A scored plan.
struct Candidate {
    cost: f64,
    eng: Engagement,
    holding: bool,
}

impl Adapter {
    /// Picks the cheapest candidate; `None` for the approach when the pusher already holds
    /// that contact.
    pub(super) fn select(&self, p: Point, pose: Pose) -> Option<(Engagement, Option<Vec<Point>>)> {
        let r = self.radius_px;
        let planner = ApproachPlanner::new(
            &self.shape,
            pose,
            p,
            r,
            r + self.cfg.clearance_px,
            r + self.cfg.standoff_px - 1.0,
            self.arena.bounds,
        );
        let holding: Vec<bool> = (0..self.sites.len())
            .map(|s| {
                let (gap, on) = self.contact_state(s, pose, p);
                gap < 1.5 && on
            })
            .collect();
        let goals = self.goals.poses.clone();
        let mut best = self.best_of(&planner, pose, &holding, &goals, 0.0);
        if self.cfg.wall_recovery
            && best.is_none()
            && self.arena.wall_margin_px(&self.shape, pose) < PINNED_PX
        {
            best = self.wall_escape(&planner, pose, &holding);
        }
        if self.cfg.two_leg
            && best.as_ref().is_none_or(|b| b.cost > TWO_LEG_ABOVE_PX)
            && let Some(two) = self.two_leg(&planner, pose, &holding)
            && best.as_ref().is_none_or(|b| two.cost < b.cost)
        {
            best = Some(two);
        }
        if best.is_none() && self.cfg.wall_aware {
            // Nothing keeps clear of the walls: take the best plan regardless and let the
            // tracking's monitors end it early if it goes wrong.
            best = self.unchecked_best(&planner, pose, &holding);
        }
        let c = best?;
        if c.holding {
            return Some((c.eng, None));
        }
        let wps = planner.path_to(self.standoff(&c.eng, pose))?;
        Some((c.eng, Some(wps)))
    }

    /// The best single-contact candidate toward any of `goals`, with `extra_px` added.
    fn best_of(
        &self,
        planner: &ApproachPlanner<'_>,
        pose: Pose,
        holding: &[bool],
        goals: &[Pose],
        extra_px: f64,
    ) -> Option<Candidate> {
        let mut cands = Vec::new();
        for (site, &held) in holding.iter().enumerate() {
            for &goal in goals {
                if let Some(eng) = self.plan(site, goal, pose) {
                    let cost = eng.path.length_px() + extra_px + self.site_penalty(site);
                    cands.push(Candidate {
                        cost,
                        eng,
                        holding: held,
                    });
                }
            }
        }
        self.cheapest_reachable(planner, pose, cands, 0.0)
    }

    /// Adds approach costs to the cheapest candidates (an approach is never cheaper than the
    /// switching cost, so the order by Dubins length bounds the rest) and returns the best
    /// reachable one. `later_px` is added for switches still to come.
    fn cheapest_reachable(
        &self,
        planner: &ApproachPlanner<'_>,
        pose: Pose,
        mut cands: Vec<Candidate>,
        later_px: f64,
    ) -> Option<Candidate> {
        cands.sort_by(|a, b| a.cost.total_cmp(&b.cost));
        let mut best: Option<Candidate> = None;
        let mut exact = 0;
        for mut c in cands {
            if best.as_ref().is_some_and(|b| c.cost >= b.cost) {
                break;
            }
            if !c.holding {
                if exact >= EXACT_APPROACHES && best.is_some() {
                    break;
                }
                exact += 1;
                let standoff = self.standoff(&c.eng, pose);
                if !self.arena.in_action_space(standoff) {
                    continue;
                }
                let Some(len) = planner.cost_to(standoff) else {
                    continue;
                };
                c.cost += self.cfg.approach_weight * len + self.cfg.switch_cost_px;
            }
            c.cost += later_px;
            if best.as_ref().is_none_or(|b| c.cost < b.cost) {
                best = Some(c);
            }
        }
        best
    }

    /// Extra cost of a site for its earlier failures (smart re-engagement).
    fn site_penalty(&self, site: usize) -> f64 {
        if self.cfg.smart_reengage {
            self.cfg.failure_cost_px * f64::from(self.failures[site])
        } else {
            0.0
        }
    }

    /// [`Adapter::best_of`] toward the goals without the wall check.
    fn unchecked_best(
        &self,
        planner: &ApproachPlanner<'_>,
        pose: Pose,
        holding: &[bool],
    ) -> Option<Candidate> {
        let mut cands = Vec::new();
        for (site, &held) in holding.iter().enumerate() {
            for &goal in &self.goals.poses {
                if let Some(eng) = self.plan_unchecked(site, goal, pose) {
                    cands.push(Candidate {
                        cost: eng.path.length_px() + self.site_penalty(site),
                        eng,
                        holding: held,
                    });
                }
            }
        }
        self.cheapest_reachable(planner, pose, cands, 0.0)
    }

    /// Two contacts in sequence: the second leg is a constant-curvature arc of contact `j`
    /// ending at a goal; the first is contact `k`'s Dubins path to that arc's start.
    fn two_leg(
        &self,
        planner: &ApproachPlanner<'_>,
        pose: Pose,
        holding: &[bool],
    ) -> Option<Candidate> {
        let mut mids: Vec<(Pose, f64, usize)> = Vec::new();
        for &goal in &self.goals.poses {
            for j in 0..self.sites.len() {
                let Some(flat) = self.site_flat(j) else {
                    continue;
                };
                let (rl, rr) = self.planning_radii(&flat);
                let car_g = flat.car_pose(goal);
                for frac in SECOND_LEG_TURN {
                    let kappa = if frac >= 0.0 { frac / rl } else { frac / rr };
                    for len in SECOND_LEG_PX {
                        let car_m = advance(car_g, kappa, -len);
                        let obj_m = flat.object_pose(car_m);
                        if self.cfg.wall_aware
                            && self.arena.wall_margin_px(&self.shape, obj_m)
                                < self.cfg.wall_margin_px + 4.0
                        {
                            continue;
                        }
                        mids.push((obj_m, len, j));
                    }
                }
            }
        }
        let mut cands = Vec::new();
        for (obj_m, len2, j) in mids {
            for (k, &held) in holding.iter().enumerate() {
                if k == j {
                    continue;
                }
                // Cheap bound first: the Dubins length alone, wall check deferred.
                let Some(eng) = self.plan_unchecked(k, obj_m, pose) else {
                    continue;
                };
                let hop = norm_hypot(sub(self.sites[k].point_px, self.sites[j].point_px));
                let cost = eng.path.length_px()
                    + len2
                    + self.cfg.switch_cost_px
                    + self.cfg.approach_weight * hop
                    + self.site_penalty(k);
                cands.push(Candidate {
                    cost,
                    eng,
                    holding: held,
                });
            }
        }
        cands.sort_by(|a, b| a.cost.total_cmp(&b.cost));
        // Keep the first few that also pass the wall check (looking at a bounded number).
        let checked: Vec<Candidate> = cands
            .into_iter()
            .take(MAX_WALL_CHECKS)
            .filter_map(|c| {
                if !self.cfg.wall_aware {
                    return Some(c);
                }
                let goal = c.eng.goal;
                let eng = self.plan(c.eng.site, goal, pose)?;
                let extra = c.cost - c.eng.path.length_px();
                Some(Candidate {
                    cost: eng.path.length_px() + extra,
                    eng,
                    holding: c.holding,
                })
            })
            .take(3 * EXACT_APPROACHES)
            .collect();
        self.cheapest_reachable(planner, pose, checked, 0.0)
    }

    /// A block pinned at a wall: push it straight off the wall first.
    fn wall_escape(
        &self,
        planner: &ApproachPlanner<'_>,
        pose: Pose,
        holding: &[bool],
    ) -> Option<Candidate> {
        let w = self.arena.walls();
        let ext = self.shape.geometry.exterior_world(pose);
        let lo = |i: usize| ext.iter().map(|p| p[i]).fold(f64::INFINITY, f64::min);
        let hi = |i: usize| ext.iter().map(|p| p[i]).fold(f64::NEG_INFINITY, f64::max);
        let mut away = [0.0, 0.0];
        if lo(0) - w[0] < PINNED_PX {
            away[0] += 1.0;
        }
        if w[2] - hi(0) < PINNED_PX {
            away[0] -= 1.0;
        }
        if lo(1) - w[1] < PINNED_PX {
            away[1] += 1.0;
        }
        if w[3] - hi(1) < PINNED_PX {
            away[1] -= 1.0;
        }
        let n = norm_hypot(away);
        if n < 1e-9 {
            return None;
        }
        let target = [
            pose[0] + WALL_ESCAPE_PX * away[0] / n,
            pose[1] + WALL_ESCAPE_PX * away[1] / n,
            pose[2],
        ];
        // Any rotation that helps toward a goal is welcome; try a few headings.
        let goals: Vec<Pose> = [-0.3, 0.0, 0.3]
            .iter()
            .map(|d| [target[0], target[1], target[2] + d])
            .collect();
        self.best_of(planner, pose, holding, &goals, 0.0)
    }

    /// The method's plan for `site` to `goal` from `pose` (with the wall check when
    /// wall-aware): the shortest of its Dubins words that passes.
    pub(super) fn plan(&self, site: usize, goal: Pose, pose: Pose) -> Option<Engagement> {
        let flat = self.site_flat(site)?;
        let (rl, rr) = self.planning_radii(&flat);
        let mut paths = DubinsPath::all_lr(flat.car_pose(pose), flat.car_pose(goal), rl, rr);
        paths.sort_by(|a, b| a.length_px().total_cmp(&b.length_px()));
        let path = paths
            .into_iter()
            .find(|path| !self.cfg.wall_aware || self.path_in_arena(&flat, site, path, pose))?;
        Some(Engagement {
            site,
            goal,
            flat,
            path,
        })
    }

    /// [`Adapter::plan`] without the wall check.
    fn plan_unchecked(&self, site: usize, goal: Pose, pose: Pose) -> Option<Engagement> {
        let flat = self.site_flat(site)?;
        let (rl, rr) = self.planning_radii(&flat);
        let path = DubinsPath::shortest_lr(flat.car_pose(pose), flat.car_pose(goal), rl, rr)?;
        Some(Engagement {
            site,
            goal,
            flat,
            path,
        })
    }

    /// The flat model of a site with its identified cone.
    fn site_flat(&self, site: usize) -> Option<FlatPushing> {
        let gain = self.gain[site].unwrap_or(1.0);
        self.sites[site].flat(self.shape.limit_surface, self.cfg.cone_margin_rad, gain)
    }

    /// Planning radii `(left, right)`: the model's, with headroom, floored and capped, px.
    fn planning_radii(&self, flat: &FlatPushing) -> (f64, f64) {
        let (rl, rr) = flat.turning_radii_px();
        let k = self.cfg.radius_factor;
        let clamp = |r: f64| (r * k).clamp(self.cfg.min_radius_px, MAX_RADIUS_PX);
        (clamp(rl), clamp(rr))
    }

    /// Where the pusher waits before engaging `eng`, world px.
    fn standoff(&self, eng: &Engagement, pose: Pose) -> Point {
        let alpha = eng
            .flat
            .force_angle_for_curvature(eng.path.curvature_at(0.0));
        to_world(pose, self.pusher_body(eng, alpha, self.cfg.standoff_px))
    }

    /// Whether the block's outline and the pusher stay inside the arena along `path`.
    fn path_in_arena(
        &self,
        flat: &FlatPushing,
        site: usize,
        path: &DubinsPath,
        pose: Pose,
    ) -> bool {
        let start_margin = self.arena.wall_margin_px(&self.shape, pose);
        let need = self.cfg.wall_margin_px.min(start_margin - 0.5);
        path.sample_many(6.0).into_iter().all(|(s, car)| {
            let obj = flat.object_pose(car);
            if self.arena.wall_margin_px(&self.shape, obj) < need {
                return false;
            }
            let alpha = flat.force_angle_for_curvature(path.curvature_at(s));
            let f = flat.force_direction(alpha);
            let c = self.sites[site].point_px;
            let pb = [c[0] - self.radius_px * f[0], c[1] - self.radius_px * f[1]];
            self.arena.in_action_space(to_world(obj, pb))
        })
    }
}
