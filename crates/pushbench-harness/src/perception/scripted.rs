//! The scripted pusher that makes the frames perception is measured on, and the state
//! controller built on it.
//!
//! It is driven by the true state (it is not a controller under test): it walks around the
//! block and pushes it in random directions with random offsets, so most frames show the
//! pusher touching the block, where occlusion is worst.

use pushbench_control::perception::template::{ShapeTemplate, angle_diff};
use pushbench_control::{Action, ControlError, Controller, Observation};
use pushbench_planar::geometry::Point;
use pushbench_sim::spec::TaskSpec;

/// A tiny deterministic generator (xorshift64*) for the scripted pusher.
#[derive(Debug, Clone)]
pub struct Xorshift(u64);

impl Xorshift {
    /// Seeded generator (any seed, zero included).
    pub fn new(seed: u64) -> Xorshift {
        Xorshift(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }

    /// Uniform in [0, 1).
    pub fn next_f64(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let v = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D);
        (v >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// A scripted pusher that walks around the block and pushes it, driven by the true state
/// (frame generation for measurements; not a controller under test).
#[derive(Debug, Clone)]
pub struct ScriptedPusher {
    rng: Xorshift,
    dir: Point,
    offset_px: f64,
    push_left: usize,
    pushing: bool,
    walk_sign: f64,
    /// When set, every push heads for this point (world px) instead of a random direction.
    pub target: Option<Point>,
}

impl ScriptedPusher {
    /// A seeded script.
    pub fn new(seed: u64) -> ScriptedPusher {
        ScriptedPusher {
            rng: Xorshift::new(seed ^ 0x5eed_f00d),
            dir: [1.0, 0.0],
            offset_px: 0.0,
            push_left: 0,
            pushing: false,
            walk_sign: 0.0,
            target: None,
        }
    }

    fn new_push(&mut self, cw: Point) {
        if let Some(t) = self.target {
            let d = [t[0] - cw[0], t[1] - cw[1]];
            let l = d[0].hypot(d[1]).max(1e-9);
            self.dir = [d[0] / l, d[1] / l];
            self.offset_px = 0.0;
            self.push_left = ((l / 8.0).ceil() as usize).clamp(1, 8);
            self.pushing = false;
            return;
        }
        // Toward the middle when near the walls, else anywhere.
        let to_mid = [256.0 - cw[0], 256.0 - cw[1]];
        let far = to_mid[0].hypot(to_mid[1]) > 110.0;
        let a = if far {
            to_mid[1].atan2(to_mid[0]) + (self.rng.next_f64() - 0.5) * 1.2
        } else {
            self.rng.next_f64() * std::f64::consts::TAU
        };
        self.dir = [a.cos(), a.sin()];
        self.offset_px = (self.rng.next_f64() - 0.5) * 50.0;
        self.push_left = 10 + (self.rng.next_f64() * 16.0) as usize;
        self.pushing = false;
    }

    /// The next action for the true state `obs` and block outline `exterior` (body frame),
    /// kept inside the walls.
    pub fn act(&mut self, obs: [f64; 5], exterior: &[Point], centroid: Point) -> Point {
        let a = self.act_unclamped(obs, exterior, centroid);
        [a[0].clamp(20.0, 492.0), a[1].clamp(20.0, 492.0)]
    }

    fn act_unclamped(&mut self, obs: [f64; 5], exterior: &[Point], centroid: Point) -> Point {
        let (s, c) = obs[4].sin_cos();
        let world = |v: Point| [obs[2] + c * v[0] - s * v[1], obs[3] + s * v[0] + c * v[1]];
        let cw = world(centroid);
        let verts: Vec<Point> = exterior.iter().map(|&v| world(v)).collect();
        let agent = [obs[0], obs[1]];
        if self.push_left == 0 {
            self.new_push(cw);
        }
        let d = self.dir;
        if self.pushing {
            self.push_left -= 1;
            return [agent[0] + d[0] * 40.0, agent[1] + d[1] * 40.0];
        }
        let n = [-d[1], d[0]];
        // Extent of the block behind its centroid along −d, and its reach.
        let back = verts
            .iter()
            .map(|v| -((v[0] - cw[0]) * d[0] + (v[1] - cw[1]) * d[1]))
            .fold(0.0, f64::max);
        let reach = verts
            .iter()
            .map(|v| (v[0] - cw[0]).hypot(v[1] - cw[1]))
            .fold(0.0, f64::max);
        let mut start = [
            cw[0] - d[0] * (back + 20.0) + n[0] * self.offset_px,
            cw[1] - d[1] * (back + 20.0) + n[1] * self.offset_px,
        ];
        let inside = |p: Point| p.iter().all(|v| (24.0..=488.0).contains(v));
        if !inside(start) {
            // No room behind the block: push it toward the middle of the arena first.
            let m = [256.0 - cw[0], 256.0 - cw[1]];
            let l = m[0].hypot(m[1]).max(1e-9);
            self.dir = [m[0] / l, m[1] / l];
            self.offset_px = 0.0;
            let d = self.dir;
            let back = verts
                .iter()
                .map(|v| -((v[0] - cw[0]) * d[0] + (v[1] - cw[1]) * d[1]))
                .fold(0.0, f64::max);
            start = [cw[0] - d[0] * (back + 20.0), cw[1] - d[1] * (back + 20.0)];
        }
        let d = self.dir;
        let to_start = [start[0] - agent[0], start[1] - agent[1]];
        if to_start[0].hypot(to_start[1]) < 6.0 {
            self.pushing = true;
            self.walk_sign = 0.0;
            return [agent[0] + d[0] * 40.0, agent[1] + d[1] * 40.0];
        }
        // Walk around the block on a circle clear of it, turning toward the start (the other
        // way round when that side runs into a wall).
        let rel = [agent[0] - cw[0], agent[1] - cw[1]];
        let clear = reach + 22.0;
        let ra = rel[1].atan2(rel[0]);
        let sa = (start[1] - cw[1]).atan2(start[0] - cw[0]);
        let diff = angle_diff(sa, ra);
        if diff.abs() < 0.5 {
            self.walk_sign = 0.0;
            return start;
        }
        let dist = rel[0].hypot(rel[1]).max(1e-6);
        if dist < clear - 6.0 {
            return [
                cw[0] + rel[0] / dist * (clear + 6.0),
                cw[1] + rel[1] / dist * (clear + 6.0),
            ];
        }
        let step = diff.abs().min(0.9);
        if self.walk_sign == 0.0 {
            self.walk_sign = diff.signum();
        }
        let a = ra + self.walk_sign * step;
        let p = [cw[0] + a.cos() * clear, cw[1] + a.sin() * clear];
        if inside(p) {
            return p;
        }
        // That way runs into a wall: walk the other way round (and keep to it).
        self.walk_sign = -self.walk_sign;
        let a = ra + self.walk_sign * step;
        [cw[0] + a.cos() * clear, cw[1] + a.sin() * clear]
    }
}

/// The scripted pusher as a state controller: it reads the block outline and centroid from
/// a `full` or `shape` spec. With `aim_at_goal`, every push heads for where the goal pose
/// puts the centroid (a minimal controller for developing vision in the loop: straight
/// pushes, no orientation control, not a benchmark controller); without, it pushes in random
/// directions (the frames of [`super::accuracy_report`]).
#[derive(Debug, Clone)]
pub struct ScriptedController {
    script: ScriptedPusher,
    aim_at_goal: bool,
    exterior: Vec<Point>,
    centroid: Point,
}

impl ScriptedController {
    /// Random pushes, seeded.
    pub fn random(seed: u64) -> ScriptedController {
        ScriptedController {
            script: ScriptedPusher::new(seed),
            aim_at_goal: false,
            exterior: Vec::new(),
            centroid: [0.0, 0.0],
        }
    }

    /// Pushes toward the goal, seeded (the seed only matters before the first push).
    pub fn toward_goal(seed: u64) -> ScriptedController {
        ScriptedController {
            aim_at_goal: true,
            ..ScriptedController::random(seed)
        }
    }
}

impl Controller for ScriptedController {
    fn reset(&mut self, spec: &TaskSpec) -> Result<(), ControlError> {
        // No episode until this reset succeeds (`act` checks the outline).
        self.exterior.clear();
        pushbench_control::controller::check_spec(spec)?;
        let shape = spec
            .shape
            .as_ref()
            .ok_or(ControlError::MissingSpec("the block shape"))?;
        self.exterior = shape.exterior.clone();
        let t = ShapeTemplate::new(shape.exterior.clone(), shape.holes.clone(), &[])?;
        self.centroid = t.centroid_px;
        self.script.target = None;
        if self.aim_at_goal {
            // Aim the centroid at where the goal pose puts it.
            let (s, c) = spec.goal[2].sin_cos();
            self.script.target = Some([
                spec.goal[0] + c * self.centroid[0] - s * self.centroid[1],
                spec.goal[1] + s * self.centroid[0] + c * self.centroid[1],
            ]);
            self.script.push_left = 0;
        }
        Ok(())
    }

    fn act(&mut self, obs: &Observation) -> Result<Action, ControlError> {
        match obs {
            Observation::State(_) if self.exterior.is_empty() => Err(ControlError::NotReset),
            Observation::State(s) => Ok(self.script.act(*s, &self.exterior, self.centroid)),
            Observation::Pixels(_) => Err(ControlError::WrongObservation("pixel")),
        }
    }
}
