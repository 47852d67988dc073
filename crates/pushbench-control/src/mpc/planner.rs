//! The push planner: which contact to push, how far, and what comes after.
//!
//! Candidates are arcs of the closed-form model ([`super::model`]): every planning contact
//! pushed over a grid of CoG travels from the observed pose (forward arcs), and every
//! contact pushed *backwards* from the goal and its symmetric equivalents (backward arcs).
//! A two-push plan is a forward arc whose end lands near the start of a backward arc, found
//! by hashing backward poses on a (x, y, θ) grid; a one-push plan is a forward arc ending
//! near the goal. Each plan is scored in control steps: approach path length over the free
//! speed, push length over the push speed, a fixed price per push, and a penalty growing with
//! the residual pose error. The best few first pushes are then rolled out in the twin by the
//! controller, which picks the winner from what the twin predicts.

use super::approach::{ApproachGraph, Sources, in_arena};
use super::body::Block;
use super::candidates::Candidate;
use super::executor::ExecParams;
use super::touches::ContactSet;
use pushbench_planar::constants::WALL_INNER;
use pushbench_planar::geometry::{Point, to_world, wrap_angle};
use pushbench_planar::push_model::{Inertia, advance};
use pushbench_planar::symmetry::equivalent_pose;

/// Tunables of the search and of its cost model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanParams {
    /// Grid step of CoG travel, px.
    pub ell_step_px: f64,
    /// Longest push considered, px of CoG travel.
    pub ell_max_px: f64,
    /// Largest rotation of one push, rad.
    pub max_turn_rad: f64,
    /// Price of one push, in control steps.
    pub push_cost_steps: f64,
    /// Largest junction error of a two-push plan considered, px.
    pub match_px: f64,
    /// Gap kept between block and walls, px.
    pub wall_margin_px: f64,
    /// Shortest first push of a two-push plan, px (a shorter one is really a one-push plan
    /// and only invites dithering).
    pub min_first_px: f64,
}

impl Default for PlanParams {
    fn default() -> Self {
        PlanParams {
            ell_step_px: 6.0,
            ell_max_px: 300.0,
            max_turn_rad: 1.25 * std::f64::consts::PI,
            push_cost_steps: 12.0,
            match_px: 14.0,
            wall_margin_px: 2.0,
            min_first_px: 12.0,
        }
    }
}

/// One push of a plan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Push {
    /// Index into the planner's candidates.
    pub cand: usize,
    /// Index into `ContactSet::all`.
    pub contact: usize,
    /// CoG travel, px.
    pub ell_px: f64,
    /// Pose where the push starts.
    pub start: [f64; 3],
    /// Pose where it ends.
    pub end: [f64; 3],
}

/// A plan of one or two pushes.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// The push to do now.
    pub first: Push,
    /// The push after it, if any (replanned anyway once the first is done).
    pub second: Option<Push>,
    /// Index of the goal equivalent aimed at.
    pub equivalent: usize,
    /// Estimated cost, control steps.
    pub cost: f64,
    /// Pose error the plan leaves (junction or final), px.
    pub residual_px: f64,
}

/// What the planner knows about the episode.
pub struct Scene<'a> {
    /// Block geometry.
    pub block: &'a Block,
    /// Feasible contacts.
    pub contacts: &'a ContactSet,
    /// Approach graph.
    pub graph: &'a ApproachGraph,
    /// Planning contacts with their arcs.
    pub cands: &'a [Candidate],
    /// Mass distribution estimate.
    pub inertia: Inertia,
    /// Goal pose.
    pub goal: [f64; 3],
    /// Pose error (px, as `sqrt(pose_distance2)`) at which coverage drops to about success.
    pub tolerance_px: f64,
    /// Pusher radius, px.
    pub radius_px: f64,
    /// Executor limits (for time estimates).
    pub exec: &'a ExecParams,
    /// Search parameters.
    pub prm: &'a PlanParams,
}

/// Whether the block at `pose` keeps `margin_px` from the walls (hull vertices checked).
pub fn block_in_arena(hull: &[Point], pose: [f64; 3], margin_px: f64) -> bool {
    let lo = WALL_INNER[0] + margin_px;
    let hi = WALL_INNER[1] - margin_px;
    hull.iter().all(|&v| {
        let w = to_world(pose, v);
        (lo..=hi).contains(&w[0]) && (lo..=hi).contains(&w[1])
    })
}

/// How far the block at `pose` reaches beyond the walls' inner faces less `margin_px`, px
/// (negative: the clearance left).
pub fn wall_violation(hull: &[Point], pose: [f64; 3], margin_px: f64) -> f64 {
    let lo = WALL_INNER[0] + margin_px;
    let hi = WALL_INNER[1] - margin_px;
    hull.iter()
        .map(|&v| {
            let w = to_world(pose, v);
            (lo - w[0]).max(w[0] - hi).max(lo - w[1]).max(w[1] - hi)
        })
        .fold(f64::NEG_INFINITY, f64::max)
}

/// Backward samples bucketed by (x, y, θ) cell in one flat array (counting sort over the
/// samples' bounding box): much faster to build and probe than a hash map.
struct Grid {
    start: Vec<u32>,
    items: Vec<u32>,
    x0: i32,
    y0: i32,
    nx: i32,
    ny: i32,
    na: i32,
}

impl Grid {
    fn new(samples: &[Sample], cell_rad: f64) -> Grid {
        let na = (std::f64::consts::TAU / cell_rad).round() as i32;
        let keys: Vec<(i32, i32, i32)> = samples.iter().map(|s| cell(s, cell_rad)).collect();
        let (mut x0, mut y0, mut x1, mut y1) = (i32::MAX, i32::MAX, i32::MIN, i32::MIN);
        for &(x, y, _) in &keys {
            x0 = x0.min(x);
            y0 = y0.min(y);
            x1 = x1.max(x);
            y1 = y1.max(y);
        }
        if keys.is_empty() {
            (x0, y0, x1, y1) = (0, 0, 0, 0);
        }
        let (nx, ny) = (x1 - x0 + 1, y1 - y0 + 1);
        let cells = (nx * ny * na) as usize;
        let index = |&(x, y, t): &(i32, i32, i32)| (((x - x0) * ny + (y - y0)) * na + t) as usize;
        let mut start = vec![0u32; cells + 1];
        for k in &keys {
            start[index(k) + 1] += 1;
        }
        for i in 0..cells {
            start[i + 1] += start[i];
        }
        let mut fill = start.clone();
        let mut items = vec![0u32; samples.len()];
        for (i, k) in keys.iter().enumerate() {
            let c = index(k);
            items[fill[c] as usize] = i as u32;
            fill[c] += 1;
        }
        Grid {
            start,
            items,
            x0,
            y0,
            nx,
            ny,
            na,
        }
    }

    /// Samples in cell (x, y, t); empty outside the grid.
    fn cell(&self, x: i32, y: i32, t: i32) -> &[u32] {
        let (x, y) = (x - self.x0, y - self.y0);
        if x < 0 || y < 0 || x >= self.nx || y >= self.ny {
            return &[];
        }
        let c = ((x * self.ny + y) * self.na + t) as usize;
        &self.items[self.start[c] as usize..self.start[c + 1] as usize]
    }
}

/// A sampled arc end.
#[derive(Debug, Clone, Copy)]
struct Sample {
    cand: usize,
    ell: f64,
    pose: [f64; 3],
    equivalent: usize,
    /// Centroid, world frame, px.
    centroid: Point,
    /// cos θ, sin θ.
    cs: [f64; 2],
}

impl Sample {
    /// [`Block::pose_distance2`] from precomputed parts, px².
    fn distance2(&self, other: &Sample, rho2: f64) -> f64 {
        let dx = self.centroid[0] - other.centroid[0];
        let dy = self.centroid[1] - other.centroid[1];
        let cos_d = self.cs[0] * other.cs[0] + self.cs[1] * other.cs[1];
        dx * dx + dy * dy + 2.0 * rho2 * (1.0 - cos_d)
    }
}

const CELL_PX: f64 = 10.0;

/// Angle cell of the matching grid for a metric ρ (px): as wide as [`CELL_PX`] in the
/// metric, within [0.2, 1.0] rad, and dividing the circle evenly.
fn cell_rad(rho_px: f64) -> f64 {
    let raw = (CELL_PX / rho_px).clamp(0.2, 1.0);
    std::f64::consts::TAU / (std::f64::consts::TAU / raw).ceil()
}

fn cell(s: &Sample, cell_rad: f64) -> (i32, i32, i32) {
    let c = s.centroid;
    let th = wrap_angle(s.pose[2]) + std::f64::consts::PI;
    (
        (c[0] / CELL_PX).floor() as i32,
        (c[1] / CELL_PX).floor() as i32,
        ((th / cell_rad).floor() as i32)
            .rem_euclid((std::f64::consts::TAU / cell_rad).round() as i32),
    )
}

impl Scene<'_> {
    /// Control steps to travel `len_px` on an approach path.
    pub fn free_steps(&self, len_px: f64) -> f64 {
        len_px / self.exec.free_speed_px + self.exec.free_speed_px / self.exec.free_accel_px
    }

    /// Control steps of a push of `ell_px` CoG travel with candidate `c`.
    pub fn push_steps(&self, c: &Candidate, ell_px: f64) -> f64 {
        let per_step = self
            .exec
            .cog_speed_px
            .min(self.exec.push_speed_px / c.pusher_ratio.max(1e-6));
        ell_px / per_step + 2.0
    }

    /// Penalty (control steps) for a final pose error of `d_px`.
    pub fn final_penalty(&self, d_px: f64) -> f64 {
        let tol = self.tolerance_px;
        let s = 1.0 / (1.0 + (-(d_px - tol) / (0.25 * tol)).exp());
        0.5 * d_px + (self.prm.push_cost_steps + 25.0) * s
    }

    /// Penalty for a two-push plan's junction error of `d_px` (replanning absorbs some).
    pub fn junction_penalty(&self, d_px: f64) -> f64 {
        let tol = self.tolerance_px;
        let s = 1.0 / (1.0 + (-(d_px - 3.0 * tol) / tol).exp());
        0.8 * d_px + (self.prm.push_cost_steps + 25.0) * s
    }

    /// Whether the pusher holding candidate `c` at `pose` is inside the arena.
    fn pusher_ok(&self, c: &Candidate, pose: [f64; 3]) -> bool {
        let k = self.contacts.all[c.contact];
        in_arena(to_world(pose, k.center), self.radius_px, 0.5)
    }

    /// Samples the arcs of every admitted candidate from `start` (forward for `sign = 1`,
    /// backward for `-1`) every `ell_step_px`, stopping each arc where the block would touch
    /// a wall or the pusher leave the arena. One `sin_cos` per sample: the arc's closed form
    /// is evaluated directly rather than through [`advance`].
    #[allow(clippy::too_many_arguments)]
    fn arc_samples(
        &self,
        hull: &[Point],
        start: [f64; 3],
        cand_ok: &dyn Fn(usize) -> bool,
        sign: f64,
        equivalent: usize,
        out: &mut Vec<Sample>,
    ) {
        let prm = self.prm;
        let cog = self.inertia.cog;
        let g0 = to_world(start, cog);
        let th0 = start[2];
        let (s0, c0) = th0.sin_cos();
        let lo = WALL_INNER[0] + prm.wall_margin_px;
        let hi = WALL_INNER[1] - prm.wall_margin_px;
        let plo = WALL_INNER[0] + self.radius_px + 0.5;
        let phi = WALL_INNER[1] - self.radius_px - 0.5;
        let cen = self.block.centroid;
        let allowed = wall_violation(hull, start, prm.wall_margin_px).max(0.0) + 1e-9;
        for (ci, c) in self.cands.iter().enumerate() {
            if !cand_ok(ci) {
                continue;
            }
            let u = c.twist.dir;
            let k = c.twist.kappa_per_px;
            let b0 = [s0 * u[0] + c0 * u[1], -c0 * u[0] + s0 * u[1]];
            let centre = self.contacts.all[c.contact].center;
            let mut ell = prm.ell_step_px;
            while ell <= prm.ell_max_px {
                let l = sign * ell;
                let turn = k * l;
                if turn.abs() > prm.max_turn_rad {
                    break;
                }
                let th = th0 + turn;
                let (s1, c1) = th.sin_cos();
                let disp = if turn.abs() < 1e-9 {
                    [l * (c0 * u[0] - s0 * u[1]), l * (s0 * u[0] + c0 * u[1])]
                } else {
                    let a = [s1 * u[0] + c1 * u[1], -c1 * u[0] + s1 * u[1]];
                    [(a[0] - b0[0]) / k, (a[1] - b0[1]) / k]
                };
                let g = [g0[0] + disp[0], g0[1] + disp[1]];
                let rot = |v: Point| [c1 * v[0] - s1 * v[1], s1 * v[0] + c1 * v[1]];
                let rc = rot(cog);
                let o = [g[0] - rc[0], g[1] - rc[1]];
                // A block that starts against a wall (gym_pusht's reset can place it
                // partly beyond one) may keep its overlap but not deepen it.
                let mut worst = f64::NEG_INFINITY;
                for &v in hull {
                    let w = rot(v);
                    let (x, y) = (o[0] + w[0], o[1] + w[1]);
                    worst = worst.max(lo - x).max(x - hi).max(lo - y).max(y - hi);
                }
                let inside = worst <= allowed;
                let pc = rot(centre);
                let (px, py) = (o[0] + pc[0], o[1] + pc[1]);
                if !inside || px < plo || px > phi || py < plo || py > phi {
                    break;
                }
                let cw = rot(cen);
                out.push(Sample {
                    cand: ci,
                    ell,
                    pose: [o[0], o[1], th],
                    equivalent,
                    centroid: [o[0] + cw[0], o[1] + cw[1]],
                    cs: [c1, s1],
                });
                ell += prm.ell_step_px;
            }
        }
    }

    /// Plans from `pose` with the pusher at approach distances `src`; returns plans sorted
    /// by cost (distinct first contacts, at most `keep`).
    pub fn plan(&self, hull: &[Point], pose: [f64; 3], src: &Sources, keep: usize) -> Vec<Plan> {
        let approach: Vec<f64> = self
            .cands
            .iter()
            .map(|c| self.graph.length_to(src, c.contact))
            .collect();
        let reachable =
            |ci: usize| approach[ci].is_finite() && self.pusher_ok(&self.cands[ci], pose);
        let mut forward = Vec::new();
        self.arc_samples(hull, pose, &reachable, 1.0, 0, &mut forward);
        let mut backward = Vec::new();
        for (e, eq) in self.block.symmetries.iter().enumerate() {
            let g = equivalent_pose(self.goal, eq);
            self.arc_samples(hull, g, &|_| true, -1.0, e, &mut backward);
        }
        let crad = cell_rad(self.block.metric_rho2_px2().sqrt());
        let grid = Grid::new(&backward, crad);
        let eq_poses: Vec<[f64; 3]> = self
            .block
            .symmetries
            .iter()
            .map(|e| equivalent_pose(self.goal, e))
            .collect();
        // Best plan per first candidate.
        let nc = self.cands.len();
        let mut best: Vec<Option<Plan>> = vec![None; nc];
        let mut best_cost = vec![f64::INFINITY; nc];
        let mut offer = |plan: Plan, best_cost: &mut Vec<f64>| {
            let i = plan.first.cand;
            if plan.cost < best_cost[i] {
                best_cost[i] = plan.cost;
                best[i] = Some(plan);
            }
        };
        // Re-approach time between every two candidates, control steps.
        let mut between = vec![0.0; nc * nc];
        for i in 0..nc {
            for j in 0..nc {
                between[i * nc + j] = self.free_steps(
                    self.graph
                        .contact_to_contact_px(self.cands[i].contact, self.cands[j].contact),
                );
            }
        }
        let na = (std::f64::consts::TAU / crad).round() as i32;
        let rho2 = self.block.metric_rho2_px2();
        let now_err = self.block.pose_error2(pose, self.goal).0.sqrt();
        let eq_samples: Vec<Sample> = eq_poses
            .iter()
            .enumerate()
            .map(|(e, &g)| {
                let (s1, c1) = g[2].sin_cos();
                Sample {
                    cand: 0,
                    ell: 0.0,
                    pose: g,
                    equivalent: e,
                    centroid: self.block.centroid_world(g),
                    cs: [c1, s1],
                }
            })
            .collect();
        let match2 = self.prm.match_px * self.prm.match_px;
        for f in &forward {
            let c1 = &self.cands[f.cand];
            let base = self.free_steps(approach[f.cand]) + self.push_steps(c1, f.ell);
            let first = Push {
                cand: f.cand,
                contact: c1.contact,
                ell_px: f.ell,
                start: pose,
                end: f.pose,
            };
            // One push (only if it gets closer: a push that does not is no plan).
            for (e, g) in eq_samples.iter().enumerate() {
                let d = f.distance2(g, rho2).sqrt();
                if d > super::recovery::progress_target(now_err) {
                    continue;
                }
                let cost = base + self.prm.push_cost_steps + self.final_penalty(d);
                offer(
                    Plan {
                        first,
                        second: None,
                        equivalent: e,
                        cost,
                        residual_px: d,
                    },
                    &mut best_cost,
                );
            }
            // Two pushes.
            if f.ell < self.prm.min_first_px {
                continue;
            }
            let (cx, cy, ct) = cell(f, crad);
            for dx in -1..=1 {
                for dy in -1..=1 {
                    for dt in -1..=1 {
                        let list = grid.cell(cx + dx, cy + dy, (ct + dt).rem_euclid(na));
                        for &k in list {
                            let b = &backward[k as usize];
                            let d2 = f.distance2(b, rho2);
                            if d2 > match2 {
                                continue;
                            }
                            let c2 = &self.cands[b.cand];
                            // The same (or a neighbouring) contact twice is one push cut in
                            // two: leave that to the one-push plans.
                            if b.cand.abs_diff(f.cand) <= 1 {
                                continue;
                            }
                            let d = d2.sqrt();
                            let lower = base
                                + between[f.cand * nc + b.cand]
                                + self.push_steps(c2, b.ell)
                                + 2.0 * self.prm.push_cost_steps;
                            // The junction penalty is at least 0.8·d: skip hopeless pairs
                            // before paying for its exponential.
                            if lower + 0.8 * d >= best_cost[f.cand] {
                                continue;
                            }
                            let cost = lower + self.junction_penalty(d);
                            offer(
                                Plan {
                                    first,
                                    second: Some(Push {
                                        cand: b.cand,
                                        contact: c2.contact,
                                        ell_px: b.ell,
                                        start: b.pose,
                                        end: eq_poses[b.equivalent],
                                    }),
                                    equivalent: b.equivalent,
                                    cost,
                                    residual_px: d,
                                },
                                &mut best_cost,
                            );
                        }
                    }
                }
            }
        }
        let mut plans: Vec<Plan> = best.into_iter().flatten().collect();
        plans.sort_by(|a, b| a.cost.total_cmp(&b.cost));
        // Diversity: at most two plans share a second contact (when that contact turns out
        // unreachable in the twin, the others are not all lost with it).
        let mut kept: Vec<Plan> = Vec::with_capacity(keep);
        for p in plans {
            let same = kept
                .iter()
                .filter(|k| {
                    k.second
                        .map(|s| s.cand.abs_diff(p.second.map_or(usize::MAX, |t| t.cand)) <= 2)
                        == Some(true)
                })
                .count();
            if same < 2 {
                kept.push(p);
            }
            if kept.len() >= keep {
                break;
            }
        }
        let mut plans = kept;
        for p in plans.iter_mut() {
            self.refine(p);
        }
        plans
    }

    /// Refines the push lengths of a plan continuously (coordinate descent on the residual).
    pub fn refine(&self, plan: &mut Plan) {
        let cog = self.inertia.cog;
        let g = equivalent_pose(self.goal, &self.block.symmetries[plan.equivalent]);
        let t1 = self.cands[plan.first.cand].twist;
        let start = plan.first.start;
        match plan.second {
            None => {
                let f = |l: f64| self.block.pose_distance2(advance(start, cog, &t1, l), g);
                let l = golden(
                    &f,
                    (plan.first.ell_px - 6.0).max(0.0),
                    plan.first.ell_px + 6.0,
                );
                plan.first.ell_px = l;
                plan.first.end = advance(start, cog, &t1, l);
                plan.residual_px = f(l).sqrt();
            }
            Some(mut second) => {
                let t2 = self.cands[second.cand].twist;
                let res = |l1: f64, l2: f64| {
                    self.block
                        .pose_distance2(advance(start, cog, &t1, l1), advance(g, cog, &t2, -l2))
                };
                let (mut l1, mut l2) = (plan.first.ell_px, second.ell_px);
                for _ in 0..4 {
                    l1 = golden(
                        &|x| res(x, l2),
                        (l1 - 8.0).max(self.prm.min_first_px),
                        (l1 + 8.0).max(self.prm.min_first_px + 1.0),
                    );
                    l2 = golden(&|x| res(l1, x), (l2 - 8.0).max(0.0), l2 + 8.0);
                }
                plan.first.ell_px = l1;
                plan.first.end = advance(start, cog, &t1, l1);
                second.ell_px = l2;
                second.start = advance(g, cog, &t2, -l2);
                plan.second = Some(second);
                plan.residual_px = res(l1, l2).sqrt();
            }
        }
    }
}

/// Golden-section minimum of `f` on `[lo, hi]`.
pub fn golden(f: &dyn Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    let r = 0.618_033_988_749_895;
    let mut a = hi - r * (hi - lo);
    let mut b = lo + r * (hi - lo);
    let (mut fa, mut fb) = (f(a), f(b));
    for _ in 0..30 {
        if fa < fb {
            hi = b;
            b = a;
            fb = fa;
            a = hi - r * (hi - lo);
            fa = f(a);
        } else {
            lo = a;
            a = b;
            fa = fb;
            b = lo + r * (hi - lo);
            fb = f(b);
        }
    }
    0.5 * (lo + hi)
}
