//! The quasi-static model of this world: a frictionless point push on a block whose velocity
//! the space's zero damping wipes every substep.
//!
//! Chipmunk solves each substep's contact so that the contact point's normal velocity matches
//! the pusher's, starting from a block at rest. For one frictionless contact with push
//! direction `n` at `r` (relative to the centre of gravity) that is the minimum-norm twist in
//! the mass metric: `v = λ·n/m`, `ω = λ·(r×n)/I`, `λ = u_n / (1/m + (r×n)²/I)`. Only the ratio
//! `k = I/m` matters. [`pushbench_planar::push_model::push_arc`] integrates a push whose
//! body-frame contact is held fixed (a circular arc of the block), and [`QuasiStaticModel::step`] replays one control step
//! substep by substep in Chipmunk's order (positions, contacts, velocities from the contact
//! solve with its penetration bias), which the tests check against the real physics.
//!
//! With Coulomb friction μ between the disc and the block (`QuasiStaticModel::friction`, a
//! perturbed world's `pusher_friction`) the replay follows `cpArbiterApplyImpulse` in full:
//! the cached impulses of the last substep's contacts are applied first (warm starting, only
//! for a piece that was in contact the substep before), then every one of the solver's ten
//! iterations computes, per contact, the bias impulse, the normal impulse with its
//! accumulated clamp at 0 and the tangent impulse `jt = −vrt·tMass` with its accumulated
//! clamp at ±μ·jnAcc, all from the same velocities, and applies them together. The
//! accumulated impulses are carried into the next substep (and control step) in
//! [`ModelState::warm`]. With μ = 0 the frictionless solve above runs unchanged.

use crate::model::identify::{FrictionModel, OneStepModel};
use crate::model::shape::BlockShape;
use pushbench_planar::geometry::{
    Point, add, cross, dist, dot, norm, perp, rotate, scale, sub, to_body, to_world,
};
use pushbench_planar::polygon::closest_on_segment;
use pushbench_planar::push_model::Inertia;
use pushbench_planar::pusher::{PusherModel, PusherState};

/// Chipmunk's collision slop (penetration left alone), px.
pub const COLLISION_SLOP_PX: f64 = 0.1;
/// Chipmunk's default `collisionBias`: the share of penetration left after one second.
pub const COLLISION_BIAS: f64 = 0.001_797_010_299_914_43; // (1 − 0.1)^60
/// Impulse-solver iterations per substep (Chipmunk's default).
pub const SOLVER_ITERATIONS: usize = 10;
/// Pieces whose contact impulses are carried for warm starting (a disc touches at most a few
/// convex pieces at once).
pub const MAX_WARM_CONTACTS: usize = 4;

/// The accumulated impulse of one pusher–piece contact after a substep's solve (Chipmunk's
/// cached `jnAcc`, `jtAcc`), which warm-starts the next substep's solve (friction only).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CachedImpulse {
    /// Convex piece index.
    pub piece: usize,
    /// Normal impulse (mass 1), px/s.
    pub jn: f64,
    /// Tangent impulse along `perp(n)` (mass 1), px/s.
    pub jt: f64,
}

/// Full model state between control steps.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ModelState {
    /// The pusher.
    pub pusher: PusherState,
    /// Block origin pose `[x px, y px, θ rad]`.
    pub pose: [f64; 3],
    /// Block centre-of-gravity velocity carried into the next substep, px/s.
    pub block_v: Point,
    /// Block angular velocity carried into the next substep, rad/s.
    pub block_w: f64,
    /// Penetration-correction velocity carried into the next substep, px/s.
    pub bias_v: Point,
    /// Penetration-correction angular velocity, rad/s.
    pub bias_w: f64,
    /// Contact impulses of the last substep, for warm starting (empty without friction).
    pub warm: [Option<CachedImpulse>; MAX_WARM_CONTACTS],
}

/// What happened during one modelled control step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StepReport {
    /// Substeps with at least one pusher–block contact.
    pub contact_substeps: u32,
    /// Pusher–block surface gap at the end of the step, px.
    pub end_gap_px: f64,
}

/// One contact of the pusher disc with a block piece, world frame.
#[derive(Debug, Clone, Copy)]
struct Contact {
    /// Push direction (from the disc into the block), unit.
    n: Point,
    /// Contact point on the block relative to the centre of gravity, px.
    r: Point,
    /// Target bias velocity, px/s.
    bias: f64,
    /// 1 / (1/m + (r×n)²/I).
    n_mass: f64,
    j_acc: f64,
    j_bias: f64,
    /// Convex piece index.
    piece: usize,
    /// 1 / (1/m + (r×t)²/I), `t = perp(n)` (friction only).
    t_mass: f64,
    /// Accumulated tangent impulse (friction only).
    jt_acc: f64,
}

/// The quasi-static world model: block shape and parameters plus the pusher drive.
#[derive(Debug, Clone, PartialEq)]
pub struct QuasiStaticModel {
    /// Block geometry.
    pub shape: BlockShape,
    /// Block mass distribution (estimated when the spec withholds it).
    pub params: Inertia,
    /// Pusher drive.
    pub pusher: PusherModel,
    /// Coulomb friction coefficient between the disc and the block (0: gym_pusht's
    /// frictionless contact; the spec's `friction` when stated).
    pub friction: f64,
}

impl QuasiStaticModel {
    /// Closest point on convex piece `i` to body-frame point `c`: (signed distance, point).
    fn piece_closest(&self, i: usize, c: Point) -> (f64, Point, Point) {
        let (vertices, normals) = (&self.shape.pieces[i], &self.shape.piece_normals[i]);
        let n = vertices.len();
        let mut max_sep = f64::NEG_INFINITY;
        let mut max_edge = 0;
        let mut best = (f64::INFINITY, c);
        for e in 0..n {
            let a = vertices[e];
            let sep = dot(sub(c, a), normals[e]);
            if sep > max_sep {
                max_sep = sep;
                max_edge = e;
            }
            let (q, _) = closest_on_segment(c, a, vertices[(e + 1) % n]);
            let d = dist(c, q);
            if d < best.0 {
                best = (d, q);
            }
        }
        if max_sep <= 0.0 {
            // Centre inside the piece: push out through the nearest edge.
            let nrm = normals[max_edge];
            let q = sub(c, scale(nrm, max_sep));
            (max_sep, q, scale(nrm, -1.0))
        } else {
            let dir = scale(sub(best.1, c), 1.0 / best.0.max(1e-12));
            (best.0, best.1, dir)
        }
    }

    /// Surface gap between the pusher and the block for a model state, px.
    pub fn gap(&self, s: &ModelState) -> f64 {
        let c = to_body(s.pose, s.pusher.p);
        self.shape.disc_gap(c, self.pusher.radius_px())
    }

    /// One control step toward `action` (px), substep by substep.
    pub fn step(&self, s: &ModelState, action: Point) -> (ModelState, StepReport) {
        self.step_with(&self.params, s, action)
    }

    /// [`QuasiStaticModel::step`] with other block parameters (for identification).
    pub fn step_with(
        &self,
        params: &Inertia,
        s: &ModelState,
        action: Point,
    ) -> (ModelState, StepReport) {
        self.step_with_friction(params, self.friction, s, action)
    }

    /// [`QuasiStaticModel::step`] with other block parameters and disc–block friction `mu`
    /// (for identification).
    pub fn step_with_friction(
        &self,
        params: &Inertia,
        mu: f64,
        s: &ModelState,
        action: Point,
    ) -> (ModelState, StepReport) {
        let dt = self.pusher.dt_s();
        let k = params.inertia_ratio_px2;
        let bias_coef = 1.0 - COLLISION_BIAS.powf(dt);
        let radius = self.pusher.radius_px();
        let cog = params.cog;
        let mut pusher = s.pusher;
        let mut g = to_world(s.pose, cog);
        let mut theta = s.pose[2];
        let (mut v, mut w, mut bv, mut bw) = (s.block_v, s.block_w, s.bias_v, s.bias_w);
        let mut warm = s.warm;
        let mut report = StepReport::default();
        let mut contacts: Vec<Contact> = Vec::with_capacity(self.shape.pieces.len());
        for _ in 0..self.pusher.substeps() {
            // The world sets the pusher velocity, then cpSpaceStep integrates positions.
            pusher = self.pusher.substep(pusher, action);
            g = add(g, scale(add(v, bv), dt));
            theta += (w + bw) * dt;
            bv = [0.0, 0.0];
            bw = 0.0;
            // Contacts against the moved geometry.
            contacts.clear();
            let origin = sub(g, rotate(cog, theta));
            let pose = [origin[0], origin[1], theta];
            let c_body = to_body(pose, pusher.p);
            for i in 0..self.shape.pieces.len() {
                let (d, q, n_body) = self.piece_closest(i, c_body);
                if d <= radius {
                    let n = rotate(n_body, theta);
                    let q_world = to_world(pose, q);
                    let r = sub(q_world, g);
                    let dist = d - radius;
                    let rn = cross(r, n);
                    contacts.push(Contact {
                        n,
                        r,
                        bias: -bias_coef * (dist + COLLISION_SLOP_PX).min(0.0) / dt,
                        n_mass: 1.0 / (1.0 + rn * rn / k),
                        j_acc: 0.0,
                        j_bias: 0.0,
                        piece: i,
                        t_mass: 0.0,
                        jt_acc: 0.0,
                    });
                }
            }
            // Damping 0: the block starts every solve at rest.
            v = [0.0, 0.0];
            w = 0.0;
            if mu > 0.0 {
                if !contacts.is_empty() {
                    report.contact_substeps += 1;
                }
                (v, w, bv, bw) = solve_with_friction(&mut contacts, &mut warm, k, mu, pusher.v);
            } else if !contacts.is_empty() {
                report.contact_substeps += 1;
                let iters = if contacts.len() == 1 {
                    1
                } else {
                    SOLVER_ITERATIONS
                };
                for _ in 0..iters {
                    for c in contacts.iter_mut() {
                        // Bias (position correction) impulse.
                        let vb = add(bv, scale(perp(c.r), bw));
                        let vbn = dot(vb, c.n);
                        let jbn = (c.bias - vbn) * c.n_mass;
                        let old = c.j_bias;
                        c.j_bias = (old + jbn).max(0.0);
                        let dj = c.j_bias - old;
                        bv = add(bv, scale(c.n, dj));
                        bw += cross(c.r, c.n) * dj / k;
                        // Velocity impulse: relative normal velocity to zero.
                        let vr = sub(add(v, scale(perp(c.r), w)), pusher.v);
                        let vrn = dot(vr, c.n);
                        let jn = -vrn * c.n_mass;
                        let old = c.j_acc;
                        c.j_acc = (old + jn).max(0.0);
                        let dj = c.j_acc - old;
                        v = add(v, scale(c.n, dj));
                        w += cross(c.r, c.n) * dj / k;
                    }
                }
            }
        }
        let origin = sub(g, rotate(cog, theta));
        let out = ModelState {
            pusher,
            pose: [origin[0], origin[1], theta],
            block_v: v,
            block_w: w,
            bias_v: bv,
            bias_w: bw,
            warm,
        };
        report.end_gap_px = self.gap(&out);
        (out, report)
    }

    /// A model state from an observation, with the pusher velocity and block velocities given.
    pub fn state_from(&self, obs: &[f64; 5], pusher_v: Point) -> ModelState {
        ModelState {
            pusher: PusherState {
                p: [obs[0], obs[1]],
                v: pusher_v,
            },
            pose: [obs[2], obs[3], obs[4]],
            ..ModelState::default()
        }
    }

    /// Distance of a world point from the block's centre of gravity for a pose, px.
    pub fn distance_to_cog(&self, pose: [f64; 3], p: Point) -> f64 {
        norm(sub(p, to_world(pose, self.params.cog)))
    }
}

/// One substep's contact solve with Coulomb friction μ in `cpSpaceStep`'s order, from a block
/// at rest (damping 0): warm start from `warm` (contacts of pieces in contact the substep
/// before), [`SOLVER_ITERATIONS`] rounds of `cpArbiterApplyImpulse`, and the accumulated
/// impulses written back to `warm`. Returns the block's velocity, angular velocity and bias
/// velocities (mass 1, `k` = I/m px²).
fn solve_with_friction(
    contacts: &mut [Contact],
    warm: &mut [Option<CachedImpulse>; MAX_WARM_CONTACTS],
    k: f64,
    mu: f64,
    pusher_v: Point,
) -> (Point, f64, Point, f64) {
    let (mut v, mut w, mut bv, mut bw) = ([0.0, 0.0], 0.0, [0.0, 0.0], 0.0);
    for c in contacts.iter_mut() {
        let rt = cross(c.r, perp(c.n));
        c.t_mass = 1.0 / (1.0 + rt * rt / k);
        if let Some(old) = warm.iter().flatten().find(|o| o.piece == c.piece) {
            c.j_acc = old.jn;
            c.jt_acc = old.jt;
            let j = add(scale(c.n, c.j_acc), scale(perp(c.n), c.jt_acc));
            v = add(v, j);
            w += cross(c.r, j) / k;
        }
    }
    for _ in 0..SOLVER_ITERATIONS {
        for c in contacts.iter_mut() {
            let t = perp(c.n);
            let vb = add(bv, scale(perp(c.r), bw));
            let vr = sub(add(v, scale(perp(c.r), w)), pusher_v);
            let (vbn, vrn, vrt) = (dot(vb, c.n), dot(vr, c.n), dot(vr, t));
            let old_bias = c.j_bias;
            c.j_bias = (old_bias + (c.bias - vbn) * c.n_mass).max(0.0);
            let old_n = c.j_acc;
            c.j_acc = (old_n + -vrn * c.n_mass).max(0.0);
            let jt_max = mu * c.j_acc;
            let old_t = c.jt_acc;
            c.jt_acc = (old_t + -vrt * c.t_mass).clamp(-jt_max, jt_max);
            let dj_bias = c.j_bias - old_bias;
            bv = add(bv, scale(c.n, dj_bias));
            bw += cross(c.r, c.n) * dj_bias / k;
            let j = add(scale(c.n, c.j_acc - old_n), scale(t, c.jt_acc - old_t));
            v = add(v, j);
            w += cross(c.r, j) / k;
        }
    }
    *warm = [None; MAX_WARM_CONTACTS];
    for (slot, c) in warm.iter_mut().zip(contacts.iter()) {
        *slot = Some(CachedImpulse {
            piece: c.piece,
            jn: c.j_acc,
            jt: c.jt_acc,
        });
    }
    (v, w, bv, bw)
}

impl OneStepModel for QuasiStaticModel {
    type State = ModelState;

    fn predict_pose(&self, params: &Inertia, start: &ModelState, action: Point) -> [f64; 3] {
        self.step_with(params, start, action).0.pose
    }
}

/// Most steps of one [`Stretch`].
pub const MAX_STRETCH_STEPS: usize = 6;

/// A run of consecutive push steps replayed as one identification sample: the state at its
/// start and the actions of every step before the last (the last is the sample's own
/// action). Over a stretch the block moves several times as far as in one step while the
/// observation noise of its start stays the same, so the mass properties are read off a
/// signal several times stronger.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stretch {
    /// The estimated state at the stretch's start.
    pub start: ModelState,
    /// Actions of the steps before the last, px (`lead_len` of them).
    pub lead: [Point; MAX_STRETCH_STEPS - 1],
    /// How many of `lead` are used.
    pub lead_len: usize,
}

/// [`QuasiStaticModel`] replaying a [`Stretch`]: what the mass-property fit replays.
pub struct StretchReplay<'a>(pub &'a QuasiStaticModel);

impl OneStepModel for StretchReplay<'_> {
    type State = Stretch;

    fn predict_pose(&self, params: &Inertia, start: &Stretch, action: Point) -> [f64; 3] {
        let s = start.lead[..start.lead_len]
            .iter()
            .fold(start.start, |s, &a| self.0.step_with(params, &s, a).0);
        self.0.step_with(params, &s, action).0.pose
    }
}

impl FrictionModel for QuasiStaticModel {
    type State = ModelState;

    fn predict_pose_with_friction(
        &self,
        params: &Inertia,
        mu: f64,
        start: &ModelState,
        action: Point,
    ) -> [f64; 3] {
        self.step_with_friction(params, mu, start, action).0.pose
    }
}
