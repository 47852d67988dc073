//! The exact likelihood of a block pose: re-render the hypothesis with the world's own
//! renderer and compare it with the frame pixel for pixel.
//!
//! The colour model of [`super::fit`] is smooth, which is what a fit needs, but it is an
//! approximation (about 5–10 levels RMS even at the true pose), and the two half-turn poses
//! of a near-symmetric shape (the O) differ by less than that on a single frame. The
//! renderer is the camera's true model: at the true pose it reproduces the frame exactly
//! (0 RMS, pusher and walls excused). Its output is piecewise constant in the pose (pygame
//! rounds vertices to pixels), so each hypothesis is polished by a derivative-free pattern
//! search before the residuals are compared. This is the camera model only: the hypothesis
//! is drawn from the spec's shape and the estimated pose, never from simulator state.

use pushbench_sim::geometry::Point;
use pushbench_sim::render::{DrawOp, LIGHT_SLATE_GRAY, Renderer, light_color};
use pushbench_sim::spec::ShapeSpec;

use super::calibrate::Camera;
use super::fit::to_world;
use super::segment::Segmentation;

/// Which of two poses the frame supports, by their polished exact residuals: `true` when
/// `rival` explains it better than `tracked`. When the tracked pose reproduces the frame the
/// rival gets a single search (it cannot do better than exact), otherwise both get every
/// restart. Returns the decision and the two residuals.
pub fn rival_wins(
    check: &mut RenderCheck,
    p: &RenderProblem,
    tracked: [f64; 3],
    rival: [f64; 3],
) -> (bool, f64, f64) {
    let all = RESTART_ANGLES_RAD.len();
    let (_, t) = check.polish(p, tracked, all);
    let (_, r) = check.polish(p, rival, if t <= EXACT_RMS { 1 } else { all });
    (r < t, t, r)
}

/// Largest pattern-search step, px (angle steps are the same arc at the shape's radius).
pub const SEARCH_STEP_PX: f64 = 0.8;
/// Smallest pattern-search step, px.
pub const SEARCH_MIN_STEP_PX: f64 = 0.05;
/// Renders one pattern search may spend.
pub const SEARCH_BUDGET: usize = 120;
/// A residual this low means the hypothesis reproduces the frame (a wrong basin of the O
/// stays above 4 levels): the search stops there.
pub const EXACT_RMS: f64 = 0.5;
/// Angle offsets of the restarts, rad: the smooth fit's angle of a nearly round shape can be
/// off by a few degrees, farther than one search walks.
pub const RESTART_ANGLES_RAD: [f64; 7] = [0.0, 0.012, -0.012, 0.025, -0.025, 0.04, -0.04];

/// What a hypothesis is compared against.
#[derive(Debug, Clone, Copy)]
pub struct RenderProblem<'a> {
    /// The frame (its colours).
    pub seg: &'a Segmentation,
    /// Camera of the episode (nominal: the frame is this world's 512-px canvas resized).
    pub camera: &'a Camera,
    /// The block's shape (body frame, with its convex pieces).
    pub shape: &'a ShapeSpec,
    /// Radius of the shape about its body origin, px.
    pub radius_px: f64,
    /// Goal pose `[x px, y px, θ rad]` (the goal is painted under the block).
    pub goal: [f64; 3],
    /// Pixels to leave out (pusher, walls, contact marks), row-major.
    pub excused: &'a [bool],
}

/// A renderer kept between frames (it allocates only on first use).
#[derive(Debug, Clone, Default)]
pub struct RenderCheck {
    renderer: Renderer,
    ops: Vec<DrawOp>,
}

impl RenderCheck {
    /// RMS colour difference (0–255 units per channel) between the frame and the scene
    /// rendered with the block at `pose`, over the block's neighbourhood.
    pub fn residual(&mut self, p: &RenderProblem, pose: [f64; 3]) -> f64 {
        let size = p.camera.width;
        if size != p.camera.height || size == 0 {
            return f64::INFINITY;
        }
        self.scene(p, pose);
        let img = self.renderer.frame(&self.ops, size, None);
        let r = p.radius_px + 6.0;
        let Some((c0, r0, c1, r1)) = p
            .camera
            .pixel_box([pose[0] - r, pose[1] - r], [pose[0] + r, pose[1] + r])
        else {
            return f64::INFINITY;
        };
        let (mut sse, mut n) = (0.0f64, 0usize);
        for row in r0..=r1 {
            for col in c0..=c1 {
                let i = row * size + col;
                if p.excused[i] {
                    continue;
                }
                let o = p.seg.rgb[i];
                let m = img.pixel(col, row);
                for k in 0..3 {
                    let d = f64::from(o[k]) - f64::from(m[k]);
                    sse += d * d;
                }
                n += 1;
            }
        }
        if n == 0 {
            return f64::INFINITY;
        }
        (sse / (3.0 * n as f64)).sqrt()
    }

    /// The best residual near `pose`: pattern searches from `pose` and from up to
    /// `restarts − 1` turned restarts ([`RESTART_ANGLES_RAD`]) until one reproduces the frame
    /// ([`EXACT_RMS`]). Returns the best pose and its residual.
    pub fn polish(
        &mut self,
        p: &RenderProblem,
        pose: [f64; 3],
        restarts: usize,
    ) -> ([f64; 3], f64) {
        let mut best = (pose, f64::INFINITY);
        for da in RESTART_ANGLES_RAD.into_iter().take(restarts.max(1)) {
            let found = self.pattern_search(p, [pose[0], pose[1], pose[2] + da]);
            if found.1 < best.1 {
                best = found;
            }
            if best.1 <= EXACT_RMS {
                break;
            }
        }
        best
    }

    /// One pattern search on [`RenderCheck::residual`]: axis and diagonal moves, halving the
    /// step when none improves.
    pub fn pattern_search(&mut self, p: &RenderProblem, pose: [f64; 3]) -> ([f64; 3], f64) {
        const MOVES: [[f64; 3]; 14] = [
            [1.0, 0.0, 0.0],
            [-1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, -1.0, 0.0],
            [0.0, 0.0, 1.0],
            [0.0, 0.0, -1.0],
            [0.7, 0.7, 0.0],
            [-0.7, -0.7, 0.0],
            [0.7, -0.7, 0.0],
            [-0.7, 0.7, 0.0],
            [0.7, 0.0, 0.7],
            [-0.7, 0.0, -0.7],
            [0.0, 0.7, 0.7],
            [0.0, -0.7, -0.7],
        ];
        let arc = p.radius_px.max(1.0);
        let mut best = (pose, self.residual(p, pose));
        let mut used = 1;
        let mut step = SEARCH_STEP_PX;
        while step >= SEARCH_MIN_STEP_PX && used < SEARCH_BUDGET && best.1 > EXACT_RMS {
            let mut improved = false;
            for m in MOVES {
                if used >= SEARCH_BUDGET {
                    break;
                }
                let q = [
                    best.0[0] + m[0] * step,
                    best.0[1] + m[1] * step,
                    best.0[2] + m[2] * step / arc,
                ];
                let v = self.residual(p, q);
                used += 1;
                if v < best.1 {
                    best = (q, v);
                    improved = true;
                }
            }
            if !improved {
                step *= 0.5;
            }
        }
        best
    }

    /// The scene of a hypothesis: white canvas, goal, block (face pieces, then the outline
    /// along the true boundary), as the world draws a letter block.
    fn scene(&mut self, p: &RenderProblem, pose: [f64; 3]) {
        let world = |q: [f64; 3], r: &[Point]| -> Vec<Point> {
            r.iter().map(|&v| to_world(q, v)).collect()
        };
        self.ops.clear();
        for piece in &p.shape.pieces {
            self.ops.push(DrawOp::GoalPolygon {
                verts: world(p.goal, piece),
            });
        }
        let c = [
            LIGHT_SLATE_GRAY[0],
            LIGHT_SLATE_GRAY[1],
            LIGHT_SLATE_GRAY[2],
            255,
        ];
        for piece in &p.shape.pieces {
            self.ops.push(DrawOp::FilledPolygon {
                verts: world(pose, piece),
                fill: light_color(c),
            });
        }
        for ring in std::iter::once(&p.shape.exterior).chain(&p.shape.holes) {
            let w = world(pose, ring);
            for i in 0..w.len() {
                self.ops.push(DrawOp::FatSegment {
                    a: w[i],
                    b: w[(i + 1) % w.len()],
                    radius: 2.0,
                    fill: c,
                });
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use pushbench_sim::env::{Env, EnvConfig, Task};
    use pushbench_sim::spec::{TaskSpec, Visibility};

    /// An O frame with the pusher far from the block, and the problem of re-rendering it.
    fn o_frame(pose: [f64; 3]) -> (Segmentation, Camera, TaskSpec) {
        let config = EnvConfig::benchmark(Task::Alphabet('O'));
        let mut env = Env::new(config.clone()).unwrap();
        env.reset_to_state([60.0, 60.0, pose[0], pose[1], pose[2]], Some(0))
            .unwrap();
        let spec = TaskSpec::new(&config, env.goal(), Visibility::Full).unwrap();
        let mut seg = Segmentation::default();
        seg.update(&env.render(96, false)).unwrap();
        (seg, Camera::nominal(96, 96), spec)
    }

    #[test]
    fn the_true_pose_reproduces_the_frame_and_the_half_turn_does_not() {
        let truth = [270.3, 301.7, 0.4];
        let (seg, camera, spec) = o_frame(truth);
        let excused = vec![false; 96 * 96];
        let p = RenderProblem {
            seg: &seg,
            camera: &camera,
            shape: spec.shape.as_ref().unwrap(),
            radius_px: 72.0,
            goal: spec.goal,
            excused: &excused,
        };
        let mut check = RenderCheck::default();
        assert_eq!(check.residual(&p, truth), 0.0);
        // Half a degree off already shows.
        assert!(check.residual(&p, [truth[0], truth[1], truth[2] + 0.009]) > 0.5);
        // From a slightly wrong start, the true basin polishes to (near) exact; the
        // half-turned O never gets there.
        let start = [truth[0] + 0.3, truth[1] - 0.2, truth[2] + 0.006];
        let turned = [truth[0], truth[1], truth[2] + std::f64::consts::PI];
        let (wins, t, r) = rival_wins(&mut check, &p, start, turned);
        assert!(!wins && t <= EXACT_RMS && r > 3.0, "{t} {r}");
        let (wins, _, _) = rival_wins(&mut check, &p, turned, start);
        assert!(wins);
    }
}
