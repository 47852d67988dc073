//! [`TaskSpec::validate`]: the one check every task specification passes before a
//! controller, a model of the world or Chipmunk sees it.
//!
//! A spec comes from outside (the policy protocol, Python, a file) and a bad number in it
//! must be a clear error naming the field, never a panic deep in a planner or an abort in
//! Chipmunk (Debian's libchipmunk is a debug build: `cpAssertHard` ends the process on a
//! non-finite velocity). The rules:
//!
//! - `task`/`letter`: `push-t` without a letter, or `alphabet` with one of A–Z or none (the
//!   name withheld: `blind` always withholds it, and a spec whose shape a controller recovered
//!   from pixels under `blind` has none).
//! - The fields a visibility level withholds are absent (`shape` states no physics, `blind`
//!   no geometry either).
//! - `goal`, `arena`, `center_of_gravity`, vertices: finite and within
//!   [`COORDINATE_LIMIT_PX`]; the arena has positive extent; `success_coverage` in (0, 1];
//!   `max_steps` ≥ 1.
//! - `shape`: exterior and holes are simple rings (≥ 3 vertices, no repeated or collinear
//!   consecutive vertices, no crossing edges, non-zero area), holes inside the exterior;
//!   every piece strictly convex with positive area; the pieces' areas add up to the
//!   polygon's (they are its decomposition); no vertex farther than the arena's side from
//!   the body origin (the block must fit the arena).
//! - `pusher_radius` in (0, [`MAX_PUSHER_RADIUS_PX`]]; `mass`, `moment` finite and positive
//!   (at most [`MAX_MASS`], [`MAX_MOMENT`]); `friction` finite in [0, [`MAX_FRICTION`]];
//!   `dt` in (0, [`MAX_DT_S`]] s; `substeps` in 1..=[`MAX_SUBSTEPS`]; `pusher_max_speed` in
//!   (0, [`MAX_PUSHER_SPEED_PX_S`]] px/s; `block_damping_tau` finite in
//!   [0, [`MAX_DAMPING_TAU_S`]] s.
//! - `pd_gains` `[kp, kv]`: finite, kp > 0, kv ≥ 0, and the pusher's PD drive stable at the
//!   spec's `dt` (gym_pusht's 0.01 s when absent): with a = kp·dt², b = kv·dt, the
//!   semi-implicit update (v ← v + (kp·e − kv·v)·dt, p ← p + v·dt) is stable iff
//!   b < 2 and a < 4 − 2b. Outside that region the pusher's velocity grows without bound
//!   and Chipmunk aborts.

use pushbench_planar::constants::DT_S;
use pushbench_planar::polygon::{point_in_ring, segments_touch, signed_area, turn_sine};

use crate::SimError;
use crate::geometry::Point;
use crate::spec::{ShapeSpec, TaskSpec, Visibility};

/// Largest |coordinate| accepted for a goal, arena corner, centre of gravity or vertex, px.
pub const COORDINATE_LIMIT_PX: f64 = 1.0e6;
/// Largest pusher radius accepted, px (half the arena's side).
pub const MAX_PUSHER_RADIUS_PX: f64 = 256.0;
/// Largest block mass accepted.
pub const MAX_MASS: f64 = 1.0e6;
/// Largest block moment of inertia accepted, mass·px².
pub const MAX_MOMENT: f64 = 1.0e12;
/// Largest friction coefficient accepted.
pub const MAX_FRICTION: f64 = 100.0;
/// Longest physics substep accepted, s.
pub const MAX_DT_S: f64 = 1.0;
/// Largest pusher speed limit accepted, px/s.
pub const MAX_PUSHER_SPEED_PX_S: f64 = 1.0e6;
/// Longest time constant of the block's sliding accepted, s.
pub const MAX_DAMPING_TAU_S: f64 = 1.0e3;
/// Most physics substeps per control step accepted.
pub const MAX_SUBSTEPS: u32 = 1000;
/// Turns whose |sine| is below this count as collinear (a degenerate vertex).
const COLLINEAR_SINE: f64 = 1e-9;
/// Relative tolerance between the pieces' total area and the polygon's.
const AREA_REL_TOLERANCE: f64 = 1e-6;

fn bad(field: &str, why: impl std::fmt::Display) -> SimError {
    SimError::InvalidSpec(format!("{field}: {why}"))
}

fn finite_in(field: &str, v: f64, lo: f64, hi: f64) -> Result<(), SimError> {
    if v.is_finite() && (lo..=hi).contains(&v) {
        Ok(())
    } else {
        Err(bad(
            field,
            format!("must be finite and in [{lo}, {hi}], got {v}"),
        ))
    }
}

fn positive_at_most(field: &str, v: f64, hi: f64) -> Result<(), SimError> {
    if v.is_finite() && v > 0.0 && v <= hi {
        Ok(())
    } else {
        Err(bad(
            field,
            format!("must be finite, positive and at most {hi}, got {v}"),
        ))
    }
}

fn coordinates(field: &str, vs: &[f64]) -> Result<(), SimError> {
    for (i, &v) in vs.iter().enumerate() {
        if !(v.is_finite() && v.abs() <= COORDINATE_LIMIT_PX) {
            return Err(bad(
                &format!("{field}[{i}]"),
                format!("must be finite and within ±{COORDINATE_LIMIT_PX}, got {v}"),
            ));
        }
    }
    Ok(())
}

/// A ring of at least 3 finite vertices, none repeated or collinear with its neighbours,
/// edges crossing or touching only where adjacent, non-zero area; returns |area| (px²).
fn simple_ring(field: &str, ring: &[Point], reach_px: f64) -> Result<f64, SimError> {
    let n = ring.len();
    if n < 3 {
        return Err(bad(field, format!("needs at least 3 vertices, got {n}")));
    }
    for (i, v) in ring.iter().enumerate() {
        coordinates(&format!("{field}[{i}]"), v)?;
        if v[0].hypot(v[1]) > reach_px {
            return Err(bad(
                &format!("{field}[{i}]"),
                format!(
                    "vertex {v:?} is farther than {reach_px} px from the body origin: the block cannot fit the arena"
                ),
            ));
        }
    }
    for i in 0..n {
        let (a, b, c) = (ring[i], ring[(i + 1) % n], ring[(i + 2) % n]);
        if a == b {
            return Err(bad(
                field,
                format!("vertices {i} and {} repeat {a:?}", (i + 1) % n),
            ));
        }
        let s = turn_sine(a, b, c);
        if s.is_nan() || s.abs() < COLLINEAR_SINE {
            return Err(bad(
                field,
                format!(
                    "vertex {} ({b:?}) is collinear with its neighbours",
                    (i + 1) % n
                ),
            ));
        }
    }
    for i in 0..n {
        for j in i + 2..n {
            if i == 0 && j == n - 1 {
                continue; // adjacent through the closing edge
            }
            let (a, b) = (ring[i], ring[(i + 1) % n]);
            let (c, d) = (ring[j], ring[(j + 1) % n]);
            if segments_touch(a, b, c, d) {
                return Err(bad(
                    field,
                    format!("edges {i} and {j} cross or touch: not a simple ring"),
                ));
            }
        }
    }
    let area = signed_area(ring).abs();
    if area.is_nan() || area <= 0.0 {
        return Err(bad(field, "has zero area"));
    }
    Ok(area)
}

/// A strictly convex piece (every turn the same way, none collinear); returns its area.
fn convex_piece(field: &str, piece: &[Point], reach_px: f64) -> Result<f64, SimError> {
    let area = simple_ring(field, piece, reach_px)?;
    let n = piece.len();
    let signs: Vec<bool> = (0..n)
        .map(|i| turn_sine(piece[i], piece[(i + 1) % n], piece[(i + 2) % n]) > 0.0)
        .collect();
    if signs.iter().any(|&s| s != signs[0]) {
        return Err(bad(field, "is not convex"));
    }
    Ok(area)
}

fn shape(s: &ShapeSpec, reach_px: f64) -> Result<(), SimError> {
    let outer = simple_ring("shape.exterior", &s.exterior, reach_px)?;
    let mut area = outer;
    for (h, hole) in s.holes.iter().enumerate() {
        let field = format!("shape.holes[{h}]");
        area -= simple_ring(&field, hole, reach_px)?;
        if let Some(v) = hole.iter().find(|&&v| !point_in_ring(v, &s.exterior)) {
            return Err(bad(
                &field,
                format!("vertex {v:?} lies outside the exterior"),
            ));
        }
    }
    if area.is_nan() || area <= 0.0 {
        return Err(bad("shape.holes", "leave the polygon no area"));
    }
    if s.pieces.is_empty() {
        return Err(bad("shape.pieces", "needs at least one convex piece"));
    }
    let mut pieces_area = 0.0;
    for (k, p) in s.pieces.iter().enumerate() {
        pieces_area += convex_piece(&format!("shape.pieces[{k}]"), p, reach_px)?;
    }
    if (pieces_area - area).abs() > AREA_REL_TOLERANCE * area {
        return Err(bad(
            "shape.pieces",
            format!(
                "total area {pieces_area} px² differs from the polygon's {area} px²: they must decompose it"
            ),
        ));
    }
    Ok(())
}

impl TaskSpec {
    /// Checks every field (see the module docs of `validate.rs`): `Ok` means any controller
    /// and any model of the world can take this spec. The error names the field.
    pub fn validate(&self) -> Result<(), SimError> {
        match (self.task.as_str(), self.visibility, &self.letter) {
            ("alphabet", _, None) => {}
            ("alphabet", Visibility::Blind, Some(_)) => {
                return Err(bad("letter", "blind withholds the letter's name"));
            }
            _ => {
                self.task().map_err(|e| bad("task/letter", e))?;
            }
        }
        if self.task == "push-t" && self.letter.is_some() {
            return Err(bad("letter", "push-t takes no letter"));
        }
        let physics = [
            ("mass", self.mass.is_some()),
            ("moment", self.moment.is_some()),
            ("center_of_gravity", self.center_of_gravity.is_some()),
            ("friction", self.friction.is_some()),
            ("pd_gains", self.pd_gains.is_some()),
            ("dt", self.dt.is_some()),
            ("substeps", self.substeps.is_some()),
            ("block_damping_tau", self.block_damping_tau.is_some()),
            ("pusher_max_speed", self.pusher_max_speed.is_some()),
        ];
        let geometry = [
            ("shape", self.shape.is_some()),
            ("pusher_radius", self.pusher_radius.is_some()),
        ];
        let withheld: &[(&str, bool)] = match self.visibility {
            Visibility::Full => &[],
            Visibility::Shape => &physics,
            Visibility::Blind => &[physics.as_slice(), geometry.as_slice()].concat(),
        };
        if let Some((field, _)) = withheld.iter().find(|(_, present)| *present) {
            return Err(bad(
                field,
                format!(
                    "is withheld at visibility {}, yet present",
                    self.visibility.name()
                ),
            ));
        }
        coordinates("goal", &self.goal)?;
        finite_in(
            "success_coverage",
            self.success_coverage,
            f64::MIN_POSITIVE,
            1.0,
        )?;
        if self.max_steps == 0 {
            return Err(bad("max_steps", "must be at least 1"));
        }
        coordinates("arena", &self.arena)?;
        let [x0, y0, x1, y1] = self.arena;
        if !(x1 > x0 && y1 > y0) {
            return Err(bad(
                "arena",
                format!(
                    "must be [x_min, y_min, x_max, y_max] with positive extent, got {:?}",
                    self.arena
                ),
            ));
        }
        if let Some(s) = &self.shape {
            shape(s, (x1 - x0).max(y1 - y0))?;
        }
        if let Some(r) = self.pusher_radius {
            positive_at_most("pusher_radius", r, MAX_PUSHER_RADIUS_PX)?;
        }
        if let Some(m) = self.mass {
            positive_at_most("mass", m, MAX_MASS)?;
        }
        if let Some(m) = self.moment {
            positive_at_most("moment", m, MAX_MOMENT)?;
        }
        if let Some(c) = self.center_of_gravity {
            coordinates("center_of_gravity", &c)?;
        }
        if let Some(f) = self.friction {
            finite_in("friction", f, 0.0, MAX_FRICTION)?;
        }
        if let Some(dt) = self.dt {
            positive_at_most("dt", dt, MAX_DT_S)?;
        }
        if let Some(tau) = self.block_damping_tau {
            finite_in("block_damping_tau", tau, 0.0, MAX_DAMPING_TAU_S)?;
        }
        if let Some(v) = self.pusher_max_speed {
            positive_at_most("pusher_max_speed", v, MAX_PUSHER_SPEED_PX_S)?;
        }
        if let Some(n) = self.substeps
            && !(1..=MAX_SUBSTEPS).contains(&n)
        {
            return Err(bad(
                "substeps",
                format!("must be in 1..={MAX_SUBSTEPS}, got {n}"),
            ));
        }
        if let Some([kp, kv]) = self.pd_gains {
            let dt = self.dt.unwrap_or(DT_S);
            let (a, b) = (kp * dt * dt, kv * dt);
            if !(kp.is_finite() && kv.is_finite() && kp > 0.0 && kv >= 0.0) {
                return Err(bad(
                    "pd_gains",
                    format!("[kp, kv] must be finite with kp > 0 and kv ≥ 0, got [{kp}, {kv}]"),
                ));
            }
            if !(b < 2.0 && a < 4.0 - 2.0 * b) {
                return Err(bad(
                    "pd_gains",
                    format!(
                        "[{kp}, {kv}] make the pusher's PD drive unstable at dt = {dt} s (need kv·dt < 2 and kp·dt² < 4 − 2·kv·dt)"
                    ),
                ));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::task::Task;

    /// A field name and a mutation that must make the spec fail on it.
    type Case<T> = (&'static str, Box<dyn Fn(&mut T)>);

    fn full(task: Task) -> TaskSpec {
        TaskSpec::for_task(task, Visibility::Full).unwrap()
    }

    fn msg(spec: &TaskSpec) -> String {
        match spec.validate() {
            Err(SimError::InvalidSpec(m)) => m,
            other => panic!("expected an invalid spec, got {other:?}"),
        }
    }

    #[test]
    fn every_benchmark_spec_is_valid() {
        let tasks = std::iter::once(Task::PushT).chain(('A'..='Z').map(Task::Alphabet));
        for task in tasks {
            for vis in [Visibility::Full, Visibility::Shape, Visibility::Blind] {
                let spec = TaskSpec::for_task(task, vis).unwrap();
                assert_eq!(spec.validate(), Ok(()), "{task:?} {vis:?}");
            }
        }
    }

    #[test]
    fn bad_numbers_are_named() {
        let cases: Vec<Case<TaskSpec>> = vec![
            ("dt", Box::new(|s| s.dt = Some(0.0))),
            ("dt", Box::new(|s| s.dt = Some(f64::NAN))),
            ("dt", Box::new(|s| s.dt = Some(-0.01))),
            ("pd_gains", Box::new(|s| s.pd_gains = Some([1e308, 1e308]))),
            (
                "pd_gains",
                Box::new(|s| s.pd_gains = Some([f64::INFINITY, 20.0])),
            ),
            ("pd_gains", Box::new(|s| s.pd_gains = Some([0.0, 20.0]))),
            ("pd_gains", Box::new(|s| s.pd_gains = Some([100.0, -1.0]))),
            // kv·dt = 2: the velocity flips sign and never decays.
            ("pd_gains", Box::new(|s| s.pd_gains = Some([100.0, 200.0]))),
            // kp·dt² = 4 at kv = 0: just outside the stable region.
            ("pd_gains", Box::new(|s| s.pd_gains = Some([40_000.0, 0.0]))),
            ("mass", Box::new(|s| s.mass = Some(0.0))),
            ("mass", Box::new(|s| s.mass = Some(-1.0))),
            ("moment", Box::new(|s| s.moment = Some(-3000.0))),
            ("moment", Box::new(|s| s.moment = Some(f64::INFINITY))),
            ("substeps", Box::new(|s| s.substeps = Some(0))),
            (
                "substeps",
                Box::new(|s| s.substeps = Some(MAX_SUBSTEPS + 1)),
            ),
            ("friction", Box::new(|s| s.friction = Some(-0.1))),
            (
                "block_damping_tau",
                Box::new(|s| s.block_damping_tau = Some(f64::NAN)),
            ),
            (
                "block_damping_tau",
                Box::new(|s| s.block_damping_tau = Some(-0.01)),
            ),
            (
                "pusher_max_speed",
                Box::new(|s| s.pusher_max_speed = Some(0.0)),
            ),
            (
                "pusher_max_speed",
                Box::new(|s| s.pusher_max_speed = Some(f64::NAN)),
            ),
            (
                "pusher_max_speed",
                Box::new(|s| s.pusher_max_speed = Some(MAX_PUSHER_SPEED_PX_S * 2.0)),
            ),
            ("pusher_radius", Box::new(|s| s.pusher_radius = Some(0.0))),
            (
                "pusher_radius",
                Box::new(|s| s.pusher_radius = Some(f64::NAN)),
            ),
            (
                "center_of_gravity",
                Box::new(|s| s.center_of_gravity = Some([f64::NAN, 0.0])),
            ),
            ("goal", Box::new(|s| s.goal[2] = f64::INFINITY)),
            ("goal", Box::new(|s| s.goal[0] = 1e300)),
            ("success_coverage", Box::new(|s| s.success_coverage = 0.0)),
            ("success_coverage", Box::new(|s| s.success_coverage = 1.5)),
            ("max_steps", Box::new(|s| s.max_steps = 0)),
            ("arena", Box::new(|s| s.arena = [0.0, 0.0, 0.0, 512.0])),
            ("arena", Box::new(|s| s.arena[3] = f64::NAN)),
            ("letter", Box::new(|s| s.letter = Some("B".into()))),
            ("task", Box::new(|s| s.task = "chess".into())),
        ];
        for (field, mutate) in cases {
            let mut spec = full(Task::PushT);
            mutate(&mut spec);
            let m = msg(&spec);
            assert!(m.starts_with(field), "{field}: {m}");
        }
        // The stable region's edge is where it should be: just inside is accepted.
        let mut spec = full(Task::PushT);
        spec.pd_gains = Some([39_999.0, 0.0]);
        assert_eq!(spec.validate(), Ok(()));
        spec.pd_gains = Some([100.0, 199.0]);
        assert_eq!(spec.validate(), Ok(()));
    }

    #[test]
    fn degenerate_shapes_are_named() {
        let cases: Vec<Case<ShapeSpec>> = vec![
            // Issue 15: a piece of three equal points.
            (
                "shape.pieces[0]",
                Box::new(|s| s.pieces[0] = vec![[1.0, 1.0]; 3]),
            ),
            (
                "shape.pieces[1]",
                Box::new(|s| s.pieces[1] = vec![[0.0, 0.0], [10.0, 0.0], [20.0, 0.0]]),
            ),
            ("shape.pieces[0]", Box::new(|s| s.pieces[0].truncate(2))),
            (
                "shape.pieces[0]",
                Box::new(|s| s.pieces[0][1] = [f64::NAN, 0.0]),
            ),
            // A non-convex "piece": an L.
            (
                "shape.pieces[0]",
                Box::new(|s| {
                    s.pieces[0] = vec![
                        [0.0, 0.0],
                        [20.0, 0.0],
                        [20.0, 10.0],
                        [10.0, 10.0],
                        [10.0, 20.0],
                        [0.0, 20.0],
                    ]
                }),
            ),
            ("shape.pieces", Box::new(|s| s.pieces.clear())),
            (
                "shape.pieces",
                Box::new(|s| {
                    s.pieces.pop();
                }),
            ),
            ("shape.exterior", Box::new(|s| s.exterior.truncate(2))),
            (
                "shape.exterior",
                Box::new(|s| {
                    let v = s.exterior[0];
                    s.exterior.insert(1, v);
                }),
            ),
            // A bow tie.
            (
                "shape.exterior",
                Box::new(|s| s.exterior = vec![[0.0, 0.0], [10.0, 10.0], [10.0, 0.0], [0.0, 10.0]]),
            ),
            (
                "shape.exterior[0]",
                Box::new(|s| s.exterior[0] = [5000.0, 0.0]),
            ),
            (
                "shape.holes[0]",
                Box::new(|s| s.holes.push(vec![[500.0, 0.0], [501.0, 0.0], [500.0, 1.0]])),
            ),
        ];
        for (field, mutate) in cases {
            let mut spec = full(Task::PushT);
            mutate(spec.shape.as_mut().unwrap());
            let m = msg(&spec);
            assert!(m.starts_with(field), "{field}: {m}");
        }
    }

    #[test]
    fn withheld_fields_must_be_absent() {
        let mut spec = TaskSpec::for_task(Task::Alphabet('B'), Visibility::Shape).unwrap();
        spec.mass = Some(1.0);
        assert!(msg(&spec).starts_with("mass"));
        let mut spec = TaskSpec::for_task(Task::Alphabet('B'), Visibility::Shape).unwrap();
        spec.pusher_max_speed = Some(1000.0);
        assert!(msg(&spec).starts_with("pusher_max_speed"));
        let mut spec = TaskSpec::for_task(Task::Alphabet('B'), Visibility::Shape).unwrap();
        spec.block_damping_tau = Some(0.02);
        assert!(msg(&spec).starts_with("block_damping_tau"));
        let mut spec = TaskSpec::for_task(Task::Alphabet('B'), Visibility::Blind).unwrap();
        spec.pusher_radius = Some(15.0);
        assert!(msg(&spec).starts_with("pusher_radius"));
    }
}
