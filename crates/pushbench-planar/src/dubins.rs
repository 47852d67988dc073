//! Time-optimal paths of the Dubins car (Dubins 1957): forward motion at unit speed with
//! curvature bounded by `1 / r`. The shortest path between two poses is one of six words made
//! of minimum-radius arcs (L = left, R = right) and straight segments (S): LSL, LSR, RSL, RSR,
//! LRL, RLR. Each word is solved here from the geometry of its turning circles (tangent lines for
//! CSC, a third tangent circle for CCC), every candidate is checked by integrating it to its end,
//! and the shortest one that lands on the goal wins.
//!
//! A pushing contact's motion cone need not be symmetric about the straight push, so the two
//! turning directions may have different minimum radii (`r_left`, `r_right`: the two edges of
//! the cone). The same six words and the same constructions apply with each arc drawn at its
//! own direction's radius; with equal radii this is exactly the classic Dubins car (and only
//! then is the shortest of the six words guaranteed time-optimal).
//!
//! "Left" is the positive-angle turn of the pose algebra ([`crate::geometry`]): a pose
//! `[x px, y px, heading rad]` moves along `(cos h, sin h)`.
//!
//! The same words serve a block pushed at one flat face by a frictionless disc: its centre of
//! gravity moves along the face's inward normal (the car's heading) and turns at a curvature
//! `(r×n)/(I/m)` set by where along the face the disc sits, so the face's reachable contact
//! offsets give the two radii ([`crate::push_model`]). [`Arc`] lists and [`sample_arcs`] let a
//! caller extend a word with further pieces (a straight lead-in, a single staged arc).
//!
//! Two constructions of the words live here, each with its own way of moving along an arc,
//! because each controller's figures were measured with its own rounding (a last-bit change
//! moves every episode of the contact controller, which replays Chipmunk to 0.001 px, and the
//! chaotic ones of the Dubins method):
//! - [`DubinsPath`] (the Dubins method's): per-word tangent constructions, every candidate
//!   checked by integrating it to the goal, moved along by [`advance`];
//! - [`signed_words`] (the `contact` controller's): signed radii (left > 0, right < 0), one
//!   tangent formula for the four CSC words and a circle intersection for CCC, moved along by
//!   [`advance_mid`].

use std::f64::consts::TAU;

use crate::geometry::{Point, Pose, add, angle_of, mod_two_pi, norm, perp, scale, sub, wrap_angle};

/// One piece of a Dubins word.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Segment {
    /// Minimum-radius turn towards positive angles.
    Left,
    /// Straight line.
    Straight,
    /// Minimum-radius turn towards negative angles.
    Right,
}

impl Segment {
    /// Signed curvature of this segment for radius `r_px` (1/px).
    pub fn curvature(self, r_px: f64) -> f64 {
        self.curvature_lr(r_px, r_px)
    }

    /// Signed curvature with radius `left_px` for left turns and `right_px` for right turns.
    pub fn curvature_lr(self, left_px: f64, right_px: f64) -> f64 {
        match self {
            Segment::Left => 1.0 / left_px,
            Segment::Straight => 0.0,
            Segment::Right => -1.0 / right_px,
        }
    }
}

/// The six candidate words of a shortest Dubins path.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Word {
    /// Left, straight, left.
    Lsl,
    /// Left, straight, right.
    Lsr,
    /// Right, straight, left.
    Rsl,
    /// Right, straight, right.
    Rsr,
    /// Left, right, left.
    Lrl,
    /// Right, left, right.
    Rlr,
}

impl Word {
    /// All six words.
    pub const ALL: [Word; 6] = [
        Word::Lsl,
        Word::Lsr,
        Word::Rsl,
        Word::Rsr,
        Word::Lrl,
        Word::Rlr,
    ];

    /// The three segments of the word.
    pub fn segments(self) -> [Segment; 3] {
        use Segment::{Left as L, Right as R, Straight as S};
        match self {
            Word::Lsl => [L, S, L],
            Word::Lsr => [L, S, R],
            Word::Rsl => [R, S, L],
            Word::Rsr => [R, S, R],
            Word::Lrl => [L, R, L],
            Word::Rlr => [R, L, R],
        }
    }

    /// Upper-case name, e.g. `"LSR"`.
    pub fn name(self) -> &'static str {
        match self {
            Word::Lsl => "LSL",
            Word::Lsr => "LSR",
            Word::Rsl => "RSL",
            Word::Rsr => "RSR",
            Word::Lrl => "LRL",
            Word::Rlr => "RLR",
        }
    }
}

/// A Dubins path: a start pose, a radius and a word with its three segment lengths.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DubinsPath {
    start: Pose,
    left_px: f64,
    right_px: f64,
    word: Word,
    lengths_px: [f64; 3],
}

/// Tolerance of the end-pose check, relative to the radius (position) and absolute (heading).
const END_TOL_REL: f64 = 1e-6;
const END_TOL_RAD: f64 = 1e-6;

impl DubinsPath {
    /// The shortest path from `start` to `goal` with turning radius `radius_px`, or `None` for a
    /// non-positive or non-finite radius or non-finite poses.
    pub fn shortest(start: Pose, goal: Pose, radius_px: f64) -> Option<DubinsPath> {
        DubinsPath::shortest_lr(start, goal, radius_px, radius_px)
    }

    /// The shortest of the six words with distinct left and right radii (px).
    pub fn shortest_lr(start: Pose, goal: Pose, left_px: f64, right_px: f64) -> Option<DubinsPath> {
        DubinsPath::all_lr(start, goal, left_px, right_px)
            .into_iter()
            .min_by(|a, b| a.length_px().total_cmp(&b.length_px()))
    }

    /// The shortest path of one word (CCC words have two solutions; the shorter is kept).
    pub fn of_word(start: Pose, goal: Pose, radius_px: f64, word: Word) -> Option<DubinsPath> {
        DubinsPath::all(start, goal, radius_px)
            .into_iter()
            .filter(|p| p.word == word)
            .min_by(|a, b| a.length_px().total_cmp(&b.length_px()))
    }

    /// Every valid solution of every word (verified by integration to the goal).
    pub fn all(start: Pose, goal: Pose, radius_px: f64) -> Vec<DubinsPath> {
        DubinsPath::all_lr(start, goal, radius_px, radius_px)
    }

    /// Every valid solution of every word with distinct left and right radii (px).
    pub fn all_lr(start: Pose, goal: Pose, left_px: f64, right_px: f64) -> Vec<DubinsPath> {
        let finite = start.iter().chain(goal.iter()).all(|v| v.is_finite());
        let ok = |r: f64| r.is_finite() && r > 0.0;
        if !(finite && ok(left_px) && ok(right_px)) {
            return Vec::new();
        }
        let scale = left_px.max(right_px).max(1.0);
        let mut out = Vec::new();
        for word in Word::ALL {
            let solutions = solve_word(start, goal, left_px, right_px, word);
            for lengths_px in solutions.into_iter().flatten() {
                let path = DubinsPath {
                    start,
                    left_px,
                    right_px,
                    word,
                    lengths_px,
                };
                let end = path.end();
                let pos_err = (end[0] - goal[0]).hypot(end[1] - goal[1]);
                let ang_err = wrap_angle(end[2] - goal[2]).abs();
                if pos_err <= END_TOL_REL * scale && ang_err <= END_TOL_RAD {
                    out.push(path);
                }
            }
        }
        out
    }

    /// The word.
    pub fn word(&self) -> Word {
        self.word
    }

    /// Turning radius, px (the larger of the two when they differ).
    pub fn radius_px(&self) -> f64 {
        self.left_px.max(self.right_px)
    }

    /// Left and right turning radii, px.
    pub fn radii_px(&self) -> (f64, f64) {
        (self.left_px, self.right_px)
    }

    /// Start pose.
    pub fn start(&self) -> Pose {
        self.start
    }

    /// Lengths of the three segments, px.
    pub fn segment_lengths_px(&self) -> [f64; 3] {
        self.lengths_px
    }

    /// Total length, px (time at unit speed: the quantity Dubins paths minimise).
    pub fn length_px(&self) -> f64 {
        self.lengths_px.iter().sum()
    }

    /// End pose (heading not wrapped).
    pub fn end(&self) -> Pose {
        self.sample(self.length_px())
    }

    /// The three pieces of the path with their signed curvatures.
    pub fn arcs(&self) -> [Arc; 3] {
        let segs = self.word.segments();
        std::array::from_fn(|i| Arc {
            curvature_per_px: segs[i].curvature_lr(self.left_px, self.right_px),
            length_px: self.lengths_px[i],
        })
    }

    /// The pose at arc length `s_px` (clamped to the path).
    pub fn sample(&self, s_px: f64) -> Pose {
        sample_arcs(self.start, &self.arcs(), s_px.clamp(0.0, self.length_px()))
    }

    /// Signed curvature at arc length `s_px` (1/px).
    pub fn curvature_at(&self, s_px: f64) -> f64 {
        curvature_at(&self.arcs(), s_px)
    }

    /// Poses every `step_px` from the start, plus the end: `(s px, pose)`.
    pub fn sample_many(&self, step_px: f64) -> Vec<(f64, Pose)> {
        let len = self.length_px();
        let step = if step_px > 0.0 { step_px } else { len.max(1.0) };
        let n = (len / step).floor() as usize;
        let mut out: Vec<(f64, Pose)> = (0..=n)
            .map(|i| {
                let s = i as f64 * step;
                (s, self.sample(s))
            })
            .collect();
        if out.last().is_none_or(|l| l.0 < len) {
            out.push((len, self.end()));
        }
        out
    }
}

/// One constant-curvature piece of a path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Arc {
    /// Signed curvature, 1/px (positive: heading increases; 0: a straight).
    pub curvature_per_px: f64,
    /// Length along the path, px.
    pub length_px: f64,
}

/// The pose reached `s_px` along the pieces `arcs` from `start` by [`advance`] (at most their
/// total length: the walk stops where they end).
pub fn sample_arcs(start: Pose, arcs: &[Arc], s_px: f64) -> Pose {
    sample_arcs_with(start, arcs, s_px, advance).0
}

/// Signed curvature of the piece at arc length `s_px` along `arcs` (that of the last piece
/// beyond their end, 0 for none), 1/px.
pub fn curvature_at(arcs: &[Arc], s_px: f64) -> f64 {
    let mut acc = 0.0;
    for (i, arc) in arcs.iter().enumerate() {
        acc += arc.length_px;
        if s_px < acc || i + 1 == arcs.len() {
            return arc.curvature_per_px;
        }
    }
    0.0
}

/// The pose reached `s_px` along the pieces `arcs` from `start`, each piece moved along by
/// `step` ([`advance`] or [`advance_mid`]), and the travel left over beyond their end (0 when
/// `s_px` is at most their total length).
pub fn sample_arcs_with(
    start: Pose,
    arcs: &[Arc],
    s_px: f64,
    step: fn(Pose, f64, f64) -> Pose,
) -> (Pose, f64) {
    let mut pose = start;
    let mut left = s_px;
    for arc in arcs {
        let d = left.min(arc.length_px);
        pose = step(pose, arc.curvature_per_px, d);
        left -= d;
        if left <= 0.0 {
            break;
        }
    }
    (pose, left)
}

/// Moves a pose `d_px` along a path of constant curvature `kappa` (1/px).
pub fn advance(pose: Pose, kappa: f64, d_px: f64) -> Pose {
    let [x, y, h] = pose;
    if kappa.abs() < 1e-12 {
        return [x + d_px * h.cos(), y + d_px * h.sin(), h];
    }
    let r = 1.0 / kappa;
    let h1 = h + kappa * d_px;
    [
        x + r * (h1.sin() - h.sin()),
        y - r * (h1.cos() - h.cos()),
        h1,
    ]
}

/// Centre of the left (`side = 1`) or right (`side = −1`) turning circle of radius `r` of `pose`.
fn circle(pose: Pose, r: f64, side: f64) -> Point {
    let (s, c) = pose[2].sin_cos();
    [pose[0] - side * r * s, pose[1] + side * r * c]
}

/// Segment lengths (px) of the solutions of one word (up to two for CCC), left arcs drawn at
/// radius `rl`, right arcs at `rr`.
fn solve_word(start: Pose, goal: Pose, rl: f64, rr: f64, word: Word) -> [Option<[f64; 3]>; 2] {
    let (h0, h1) = (start[2], goal[2]);
    let radius = |side: f64| if side > 0.0 { rl } else { rr };
    match word {
        Word::Lsl | Word::Rsr => {
            let side = if word == Word::Lsl { 1.0 } else { -1.0 };
            let r = radius(side);
            let c0 = circle(start, r, side);
            let c1 = circle(goal, r, side);
            let v = [c1[0] - c0[0], c1[1] - c0[1]];
            let p = v[0].hypot(v[1]);
            let hs = if p > 1e-12 { angle_of(v) } else { h0 };
            let t = mod_two_pi(side * (hs - h0));
            let q = mod_two_pi(side * (h1 - hs));
            [Some([t * r, p, q * r]), None]
        }
        Word::Lsr | Word::Rsl => {
            // Inner tangent between a start circle on `side` and a goal circle on the other.
            let side = if word == Word::Lsr { 1.0 } else { -1.0 };
            let (r0, r1) = (radius(side), radius(-side));
            let c0 = circle(start, r0, side);
            let c1 = circle(goal, r1, -side);
            let v = [c1[0] - c0[0], c1[1] - c0[1]];
            let d2 = v[0] * v[0] + v[1] * v[1];
            let sum = r0 + r1;
            if d2 < sum * sum {
                return [None, None];
            }
            let p = (d2 - sum * sum).sqrt();
            // c1 − c0 = R(hs)·(p, −(r0 + r1)·side).
            let hs = angle_of(v) - (-sum * side).atan2(p);
            let t = mod_two_pi(side * (hs - h0));
            let q = mod_two_pi(-side * (h1 - hs));
            [Some([t * r0, p, q * r1]), None]
        }
        Word::Lrl | Word::Rlr => {
            let side = if word == Word::Lrl { 1.0 } else { -1.0 };
            let (r, rm) = (radius(side), radius(-side));
            let c0 = circle(start, r, side);
            let c1 = circle(goal, r, side);
            let v = [c1[0] - c0[0], c1[1] - c0[1]];
            let d = v[0].hypot(v[1]);
            let sum = r + rm;
            if d > 2.0 * sum {
                return [None, None];
            }
            let base = angle_of(v);
            let gamma = (d / (2.0 * sum)).clamp(-1.0, 1.0).acos();
            let mut out = [None, None];
            for (k, g) in [gamma, -gamma].into_iter().enumerate() {
                let c2 = [
                    c0[0] + sum * (base + g).cos(),
                    c0[1] + sum * (base + g).sin(),
                ];
                // On a circle of `side` with centre c, the point at heading h is
                // c + side·r·(sin h, −cos h); tangent points split the centre lines r : rm.
                let u = [(c2[0] - c0[0]) / sum, (c2[1] - c0[1]) / sum];
                let w = [(c1[0] - c2[0]) / sum, (c1[1] - c2[1]) / sum];
                let ha = (side * u[0]).atan2(-side * u[1]);
                let hb = (-side * w[0]).atan2(side * w[1]);
                let t = mod_two_pi(side * (ha - h0));
                let p = mod_two_pi(-side * (hb - ha));
                let q = mod_two_pi(side * (h1 - hb));
                out[k] = Some([t * r, p * rm, q * r]);
            }
            out
        }
    }
}

/// [`advance`] as the `contact` controller rounds it: below a turn of 1e-9 rad a straight
/// chord at the mid heading, otherwise `sin(h + κl)·r − sin(h)·r` (and the same for cos) with
/// `r = 1/κ`.
pub fn advance_mid(pose: Pose, kappa: f64, l_px: f64) -> Pose {
    let d = kappa * l_px;
    let h = pose[2];
    let (dx, dy) = if d.abs() < 1e-9 {
        let (s, c) = (h + 0.5 * d).sin_cos();
        (l_px * c, l_px * s)
    } else {
        let r = 1.0 / kappa;
        (
            (h + d).sin() * r - h.sin() * r,
            -(h + d).cos() * r + h.cos() * r,
        )
    };
    [pose[0] + dx, pose[1] + dy, h + d]
}

/// Every CSC and CCC word from `start` to `goal` by the `contact` controller's construction
/// (unsorted; CCC words give two solutions each): signed radii, `left_px > 0` for turns of
/// increasing heading and `right_px < 0` for the others; an infinite radius marks a turning
/// sense the car does not have, and the words needing it are skipped. Pieces carry curvature
/// `1/r` (0 for the straights); sample them with [`advance_mid`].
pub fn signed_words(start: Pose, goal: Pose, left_px: f64, right_px: f64) -> Vec<(Word, [Arc; 3])> {
    let (l, r) = (left_px, right_px);
    let mut out = Vec::with_capacity(8);
    let csc_words = [Word::Lsl, Word::Lsr, Word::Rsl, Word::Rsr];
    for (w, (r1, r2)) in csc_words.into_iter().zip([(l, l), (l, r), (r, l), (r, r)]) {
        if r1.is_finite()
            && r2.is_finite()
            && let Some(arcs) = signed_csc(start, goal, r1, r2)
        {
            out.push((w, arcs));
        }
    }
    if l.is_finite() && r.is_finite() {
        out.extend(signed_ccc(start, goal, l, r, l).map(|a| (Word::Lrl, a)));
        out.extend(signed_ccc(start, goal, r, l, r).map(|a| (Word::Rlr, a)));
    }
    out
}

/// Centre of the turning circle of signed radius `rho` of `pose`: `p + rho·perp(heading)`.
fn signed_centre(pose: Pose, rho: f64) -> Point {
    let heading = [pose[2].cos(), pose[2].sin()];
    add([pose[0], pose[1]], scale(perp(heading), rho))
}

/// Angle swept turning from `from` to `to` in direction `sign` (+1 increasing), in [0, 2π).
fn sweep(from: f64, to: f64, sign: f64) -> f64 {
    let mut d = (sign * (to - from)) % TAU;
    if d < 0.0 {
        d += TAU;
    }
    if d > TAU - 1e-9 { 0.0 } else { d }
}

/// A turn of signed radius `r` over `length_px`.
fn signed_arc(r: f64, length_px: f64) -> Arc {
    Arc {
        curvature_per_px: 1.0 / r,
        length_px,
    }
}

fn signed_csc(start: Pose, goal: Pose, r1: f64, r2: f64) -> Option<[Arc; 3]> {
    let c1 = signed_centre(start, r1);
    let c2 = signed_centre(goal, r2);
    let dvec = sub(c2, c1);
    let d = norm(dvec);
    let diff = r2 - r1;
    if d < diff.abs() || d < 1e-12 {
        return None;
    }
    let alpha = angle_of(dvec) - (diff / d).asin();
    let straight = (d * d - diff * diff).max(0.0).sqrt();
    let a1 = sweep(start[2], alpha, r1.signum());
    let a2 = sweep(alpha, goal[2], r2.signum());
    Some([
        signed_arc(r1, r1.abs() * a1),
        Arc {
            curvature_per_px: 0.0,
            length_px: straight,
        },
        signed_arc(r2, r2.abs() * a2),
    ])
}

fn signed_ccc(
    start: Pose,
    goal: Pose,
    r1: f64,
    r2: f64,
    r3: f64,
) -> impl Iterator<Item = [Arc; 3]> {
    let c1 = signed_centre(start, r1);
    let c3 = signed_centre(goal, r3);
    let a = (r2 - r1).abs();
    let b = (r3 - r2).abs();
    let dvec = sub(c3, c1);
    let d = norm(dvec);
    let feasible = !(d < 1e-12 || d > a + b || d < (a - b).abs());
    let sides: &[f64] = if feasible { &[1.0, -1.0] } else { &[] };
    sides.iter().map(move |&side| {
        // Intersection of |x − c1| = a and |x − c3| = b.
        let along = (a * a - b * b + d * d) / (2.0 * d);
        let h = (a * a - along * along).max(0.0).sqrt();
        let ex = scale(dvec, 1.0 / d);
        let base = add(c1, scale(ex, along));
        let c2 = add(base, scale(perp(ex), side * h));
        // Heading at the tangency of circles i and j: J·u = (cj − ci)/(ρj − ρi).
        let ju1 = scale(sub(c2, c1), 1.0 / (r2 - r1));
        let ju2 = scale(sub(c3, c2), 1.0 / (r3 - r2));
        let h1 = angle_of([ju1[1], -ju1[0]]);
        let h2 = angle_of([ju2[1], -ju2[0]]);
        let s1 = sweep(start[2], h1, r1.signum());
        let s2 = sweep(h1, h2, r2.signum());
        let s3 = sweep(h2, goal[2], r3.signum());
        [
            signed_arc(r1, r1.abs() * s1),
            signed_arc(r2, r2.abs() * s2),
            signed_arc(r3, r3.abs() * s3),
        ]
    })
}

/// A full turn, px, for radius `r_px` (handy for bounds in tests and callers).
pub fn full_turn_px(r_px: f64) -> f64 {
    TAU * r_px
}
