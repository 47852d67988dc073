//! Perception: the state `[agent_x, agent_y, block_x, block_y, block_angle]` from RGB frames
//! alone.
//!
//! Three phases, as in the paper's closed-loop pipeline:
//! - **once per episode** (first frame): calibrate the camera from the walls (and the goal
//!   when the shape is known) in [`calibrate`], find the goal pose from the green region in
//!   [`goal`], and under `blind` visibility recover the shape itself in [`shape_recovery`];
//! - **every frame**: unmix colours against the palette ([`segment`]), fit the pusher's disc
//!   ([`pusher`]), then fit the block's template ([`template`]) by coarse-to-fine colour
//!   residual minimisation ([`fit`]) warm-started by the tracker, with the pusher excused;
//! - **every push**: adapt the motion model that predicts the next frame ([`track`]).
//!
//! Nothing here reads the simulator: the input is the frame and the (redacted) task spec.
//! Its accuracy against ground truth is measured on the harness side, which sees the world
//! (`pushbench_harness::perception`, the `pushbench perception` command).

// Small fixed-size matrices and pixel windows are clearer indexed than zipped.
#![allow(clippy::needless_range_loop)]

pub mod arm_fit;
pub mod arm_segment;
pub mod arm_view;
pub mod basin;
pub mod calibrate;
pub mod contour;
pub mod fit;
pub mod goal;
pub mod palette;
pub mod perspective;
pub mod pusher;
pub mod render_check;
pub mod segment;
pub mod shape_recovery;
pub mod template;
pub mod track;

use std::sync::Arc;

use pushbench_planar::constants::PUSHER_RADIUS_PX;
use pushbench_sim::geometry::Point;
use pushbench_sim::render::Rgb8Image;
use pushbench_sim::spec::{ShapeSpec, TaskSpec};
use pushbench_sim::task::DEFAULT_GOAL;

use crate::ControlError;
use arm_view::ArmView;
use basin::BasinCheck;
use calibrate::{Calibration, Camera, arena_colour, calibrate, wall_distance};
use fit::{Appearance, FINE_RAMP_PX, Fit, FitProblem, coarse_to_fine, warm_schedule};
use goal::{GoalEstimate, estimate_goal};
use palette::{Rgb, WALL_REACH_PX};
use pusher::{PusherEstimate, drawn_radii};
use render_check::{RenderCheck, RenderProblem};
use segment::Segmentation;
use shape_recovery::{RecoveredShape, ShapeEvidence};
use template::{ShapeTemplate, angle_diff, turn_about_centroid};
use track::Tracker;

/// RMS colour residual above which a warm-started fit is not trusted and the block is
/// searched for globally.
pub const TRACK_RMS_LIMIT: f64 = 24.0;
/// Frames the pipeline may coast on its prediction before a failure is reported.
pub const MAX_LOST_FRAMES: usize = 5;

/// What perception reports for one frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Estimate {
    /// gym_pusht's state `[agent_x px, agent_y px, block_x px, block_y px, block_angle rad]`,
    /// angle in [0, 2π).
    pub state: [f64; 5],
    /// Block pose with the angle unwrapped (continuous across frames), px, px, rad.
    pub block_pose: [f64; 3],
    /// RMS colour residual of the block fit (0–255 units).
    pub block_rms: f64,
    /// Whether this frame needed a global search (first frame or lost track).
    pub searched: bool,
    /// Whether the estimate is a prediction (the frame could not be fitted).
    pub coasted: bool,
    /// The pusher fit, when the pusher was visible.
    pub pusher: Option<PusherEstimate>,
}

/// Per-episode perception state. Build once, [`Perception::reset`] per episode, then
/// [`Perception::observe`] every frame.
#[derive(Debug, Clone, Default)]
pub struct Perception {
    spec: Option<TaskSpec>,
    template: Option<Arc<ShapeTemplate>>,
    recovered: Option<RecoveredShape>,
    calibration: Option<Calibration>,
    goal: Option<GoalEstimate>,
    pusher_radius_px: f64,
    background: Vec<Rgb>,
    xs: Vec<f64>,
    ys: Vec<f64>,
    seg: Segmentation,
    excused: Vec<bool>,
    wall_zone: Vec<bool>,
    evidence: Option<ShapeEvidence>,
    gauge: [f64; 3],
    tracker: Tracker,
    basin: BasinCheck,
    render_check: RenderCheck,
    frames: usize,
    /// The arm camera's state (arms worlds: the spec has a camera).
    arm: Option<ArmView>,
}

impl Perception {
    /// An idle pipeline (reset it before the first frame).
    pub fn new() -> Perception {
        Perception::default()
    }

    /// Starts an episode: remembers the spec and forgets every frame-derived quantity.
    pub fn reset(&mut self, spec: &TaskSpec) -> Result<(), ControlError> {
        // A failed reset leaves no episode behind.
        self.spec = None;
        self.template = None;
        self.template = match &spec.shape {
            Some(_) => Some(ShapeTemplate::from_spec(spec)?),
            None => None,
        };
        // Where the spec withholds it, gym_pusht's (refined from the frame under `blind`).
        self.pusher_radius_px = spec.pusher_radius.unwrap_or(PUSHER_RADIUS_PX);
        self.spec = Some(spec.clone());
        self.recovered = None;
        self.evidence = None;
        self.gauge = [0.0; 3];
        self.calibration = None;
        self.goal = None;
        self.tracker = Tracker::new();
        self.basin = BasinCheck::default();
        self.frames = 0;
        self.wall_zone.clear();
        self.arm = None;
        Ok(())
    }

    /// The camera calibration of this episode (after the first frame).
    pub fn calibration(&self) -> Option<&Calibration> {
        self.calibration.as_ref()
    }

    /// The perceived goal (after the first frame).
    pub fn goal(&self) -> Option<&GoalEstimate> {
        self.goal.as_ref()
    }

    /// The shape template in use (the spec's, or the recovered one under `blind`).
    pub fn template(&self) -> Option<&ShapeTemplate> {
        self.template.as_deref()
    }

    /// The shape recovered from the frames under `blind` visibility.
    pub fn recovered(&self) -> Option<&RecoveredShape> {
        self.recovered.as_ref()
    }

    /// The recovered shape as a spec shape (for controllers that need a polygon); `None`
    /// when no shape was recovered (visibility other than `blind`, or before the first frame).
    pub fn recovered_shape_spec(&self) -> Result<Option<ShapeSpec>, ControlError> {
        self.recovered.as_ref().map(|r| r.shape_spec()).transpose()
    }

    /// The pusher radius in use, px.
    pub fn pusher_radius_px(&self) -> f64 {
        self.pusher_radius_px
    }

    /// The tracker (motion-model parameters, push count).
    pub fn tracker(&self) -> &Tracker {
        &self.tracker
    }

    /// Tells perception which target was commanded after the last frame (feeds the motion
    /// model's prediction of the next frame).
    pub fn note_action(&mut self, action: Point) {
        if action.iter().all(|v| v.is_finite()) {
            self.tracker.note_action(action);
        }
    }

    /// Estimates the state from one frame.
    ///
    /// Errors (never panics) on frames it cannot read: malformed buffers, a size other than
    /// the episode's first frame, no walls, no block, no pusher. After a good start it
    /// coasts on its prediction for up to [`MAX_LOST_FRAMES`] unreadable frames.
    pub fn observe(&mut self, frame: &Rgb8Image) -> Result<Estimate, ControlError> {
        let spec = self.spec.clone().ok_or(ControlError::NotReset)?;
        if let Some(camera) = spec.camera.as_ref() {
            return self.observe_arm(frame, &spec, camera);
        }
        self.seg.update(frame)?;
        if let Some(cal) = &self.calibration
            && (cal.camera.width != frame.width || cal.camera.height != frame.height)
        {
            return Err(ControlError::Perception(format!(
                "frame is {}×{}, the episode started at {}×{}",
                frame.width, frame.height, cal.camera.width, cal.camera.height
            )));
        }
        if self.calibration.is_none() {
            self.start_episode(&spec)?;
        }
        self.frames += 1;
        match self.fit_frame() {
            Ok(e) => Ok(e),
            Err(err) => {
                let (Some(b), Some(p)) =
                    (self.tracker.predict_block(), self.tracker.predict_pusher())
                else {
                    return Err(err);
                };
                if self.tracker.lost_frames >= MAX_LOST_FRAMES {
                    return Err(err);
                }
                self.tracker.coast();
                Ok(Estimate {
                    state: state_of(p, b),
                    block_pose: b,
                    block_rms: f64::INFINITY,
                    searched: false,
                    coasted: true,
                    pusher: None,
                })
            }
        }
    }

    fn start_episode(&mut self, spec: &TaskSpec) -> Result<(), ControlError> {
        let goal_landmark = self.template.as_deref().map(|t| (t, spec.goal));
        let cal = calibrate(&self.seg, goal_landmark)?;
        let (xs, ys) = cal.camera.sample_grid();
        self.xs = xs;
        self.ys = ys;
        if self.template.is_none() {
            let rec =
                shape_recovery::recover(&self.seg, &cal.camera, &self.xs, &self.ys, spec.goal)?;
            self.pusher_radius_px = rec.pusher_radius_px.unwrap_or(self.pusher_radius_px);
            self.template = Some(rec.template.clone());
            self.recovered = Some(rec);
        }
        let Some(template) = self.template.clone() else {
            return Err(ControlError::MissingSpec("the block shape"));
        };
        let goal = estimate_goal(
            &self.seg,
            &cal.camera,
            &self.xs,
            &self.ys,
            &template,
            spec.goal,
        )?;
        self.goal = Some(goal);
        self.calibration = Some(cal);
        self.basin = BasinCheck::for_template(&template);
        self.paint_background(&template);
        if self.recovered.is_some() {
            self.evidence = Some(ShapeEvidence::new(&template));
        }
        Ok(())
    }

    /// The background behind the block: walls, goal (as perceived) and white.
    fn paint_background(&mut self, template: &ShapeTemplate) {
        let Some(goal) = self.goal.as_ref().map(|g| g.pose) else {
            return;
        };
        let n = self.seg.width * self.seg.height;
        self.background.clear();
        self.background.reserve(n);
        for i in 0..n {
            let w = [self.xs[i % self.seg.width], self.ys[i / self.seg.width]];
            self.background
                .push(arena_colour(w, Some((template, goal)), FINE_RAMP_PX));
        }
    }

    /// Blind episodes: adds the frame to the shape evidence and, at the scheduled frames,
    /// rebuilds the template from it and re-anchors its body frame on the visible goal (a
    /// failed rebuild keeps the current template).
    ///
    /// The evidence stays in the body frame of the first recovery; `gauge` maps it to the
    /// current one (re-anchoring moves the current frame, never the evidence).
    fn gather_shape_evidence(&mut self, pose: [f64; 3], camera: &Camera, template: &ShapeTemplate) {
        let Some(ev) = self.evidence.as_mut() else {
            return;
        };
        let painted = [
            pose[0] + palette::BLOCK_DRAW_SHIFT_PX[0],
            pose[1] + palette::BLOCK_DRAW_SHIFT_PX[1],
            pose[2],
        ];
        let in_evidence_frame = template::compose(painted, self.gauge);
        ev.add(
            &self.seg,
            camera,
            &self.xs,
            &self.ys,
            in_evidence_frame,
            template.radius_px,
            &self.excused,
        );
        if !shape_recovery::REBUILD_AT_FRAMES.contains(&ev.frames) {
            return;
        }
        let Ok((ext, holes)) = ev.rebuild(template, self.gauge) else {
            return;
        };
        let to_current = |r: &[Point]| -> Vec<Point> {
            r.iter().map(|&v| fit::to_world(self.gauge, v)).collect()
        };
        let (mut ext, mut holes) = (
            to_current(&ext),
            holes.iter().map(|h| to_current(h)).collect::<Vec<_>>(),
        );
        let Ok(mut t) = ShapeTemplate::new(ext.clone(), holes.clone(), &[]) else {
            return;
        };
        let goal = self.spec.as_ref().map_or(DEFAULT_GOAL, |s| s.goal);
        if let Some(delta) =
            shape_recovery::reanchor(&self.seg, camera, &self.xs, &self.ys, &t, goal)
        {
            let moved = |r: &[Point]| -> Vec<Point> {
                r.iter().map(|&v| fit::to_world(delta, v)).collect()
            };
            ext = moved(&ext);
            holes = holes.iter().map(|h| moved(h)).collect();
            if let Ok(t2) = ShapeTemplate::new(ext, holes, &[]) {
                t = t2;
                self.gauge = template::compose(delta, self.gauge);
                let inv = template::invert(delta);
                self.tracker.regauge(|p| template::compose(p, inv));
            }
        }
        let t = Arc::new(t);
        if let Some(r) = self.recovered.as_mut() {
            r.template = t.clone();
            r.rebuilds += 1;
        }
        self.template = Some(t.clone());
        self.paint_background(&t);
    }

    fn fit_frame(&mut self) -> Result<Estimate, ControlError> {
        let cal = self.calibration.as_ref().ok_or(ControlError::NotReset)?;
        let camera = cal.camera;
        let nominal = cal.nominal;
        let template = self
            .template
            .clone()
            .ok_or(ControlError::MissingSpec("the block shape"))?;
        let pitch = camera.world_px_per_pixel();
        let block_mass: f64 = self.seg.block.iter().map(|&v| f64::from(v)).sum();
        let expected = template.area_px2 / (pitch * pitch);
        if block_mass < 0.15 * expected {
            return Err(ControlError::Perception(format!(
                "no block visible ({block_mass:.0} of {expected:.0} pixels)"
            )));
        }
        let pusher = pusher::locate(
            &self.seg,
            &camera,
            &self.xs,
            &self.ys,
            self.pusher_radius_px,
            self.tracker.predict_pusher(),
        );
        let pusher = match pusher {
            Ok(p) => Some(p),
            Err(e) if self.tracker.pusher().is_none() => return Err(e),
            Err(_) => None,
        };
        let pusher_drawn = pusher.map(|p| p.drawn_center_px).or_else(|| {
            self.tracker.predict_pusher().map(|p| {
                [
                    p[0] + palette::PUSHER_DRAW_SHIFT_PX,
                    p[1] + palette::PUSHER_DRAW_SHIFT_PX,
                ]
            })
        });
        self.excuse(&camera, pusher_drawn);
        let problem = FitProblem {
            seg: &self.seg,
            camera: &camera,
            xs: &self.xs,
            ys: &self.ys,
            template: &template,
            appearance: Appearance::Block {
                background: &self.background,
            },
            excused: &self.excused,
        };
        let mut searched = false;
        let warm = self
            .tracker
            .predict_block()
            .map(|p| problem.refine(p, &warm_schedule(pitch)));
        let fit: Fit = match warm {
            Some(f) if f.rms < TRACK_RMS_LIMIT => f,
            other => {
                searched = true;
                let mut cands = problem.global_search(&self.seg.block, 3);
                if let Some(f) = other {
                    cands.push(f);
                }
                if let Some(b) = self.tracker.block() {
                    cands.push(problem.refine(b, &coarse_to_fine(pitch)));
                }
                pick_basin(&cands, self.tracker.block(), &template)
                    .ok_or_else(|| ControlError::Perception("block fit failed".into()))?
            }
        };
        // Keep the angle continuous with the track.
        let mut pose = fit.pose;
        if let Some(prev) = self.tracker.block() {
            pose[2] = prev[2] + angle_diff(pose[2], prev[2]);
        }
        // A near-symmetric shape: weigh the rival basin (see `basin`). Only where the exact
        // likelihood can decide: the shape known (not recovered) and the camera nominal; a
        // recovered shape is only as good as the frames it came from, so its near-twin basin
        // is not a claim perception can settle (switching on the smooth model alone made a
        // recovered I flip half a turn on alternate frames).
        let mut rms = fit.rms;
        let exact_shape =
            spec_shape_for_render(self.spec.as_ref(), nominal).filter(|_| self.recovered.is_none());
        if let Some((shape, goal)) = exact_shape
            && rms < TRACK_RMS_LIMIT
            && self.basin.wants(pose, &template)
        {
            let rival = problem.refine(self.basin.rival(pose, &template), &warm_schedule(pitch));
            let triggered = self.basin.add(pose, rms, rival.rms);
            if (triggered || self.frames == 1) && rival.rms.is_finite() {
                let rp = RenderProblem {
                    seg: &self.seg,
                    camera: &camera,
                    shape,
                    radius_px: template.radius_px,
                    goal: *goal,
                    excused: &self.excused,
                };
                let (switch, _, _) =
                    render_check::rival_wins(&mut self.render_check, &rp, pose, rival.pose);
                self.basin.settle(switch);
                if switch {
                    let (c, turn) = (template.centroid_px, self.basin.turn_rad);
                    self.tracker.regauge(|p| turn_about_centroid(p, c, turn));
                    pose = rival.pose;
                    rms = rival.rms;
                }
            }
        }
        let agent = pusher
            .map(|p| p.position_px)
            .or_else(|| self.tracker.predict_pusher())
            .ok_or_else(|| ControlError::Perception("no pusher visible".into()))?;
        let gap = template.sd(calibrate::to_body(pose, agent)) - self.pusher_radius_px;
        self.tracker.update(agent, pose, gap < 3.0);
        if rms < TRACK_RMS_LIMIT {
            self.gather_shape_evidence(pose, &camera, &template);
        }
        Ok(Estimate {
            state: state_of(agent, pose),
            block_pose: pose,
            block_rms: rms,
            searched,
            coasted: false,
            pusher,
        })
    }

    /// Marks pixels the block fit must not explain: the pusher's disc (it may be painted over
    /// the block), the walls, contact marks and colours no palette blend explains.
    fn excuse(&mut self, camera: &Camera, pusher_drawn: Option<Point>) {
        let n = self.seg.width * self.seg.height;
        if self.wall_zone.len() != n {
            // The walls never move: their zone is computed once per episode.
            let pitch = camera.world_px_per_pixel();
            let zone = WALL_REACH_PX + 1.5 + pitch.min(3.0);
            self.wall_zone = (0..n)
                .map(|i| {
                    let w = [self.xs[i % self.seg.width], self.ys[i / self.seg.width]];
                    wall_distance(w) < zone
                })
                .collect();
        }
        self.excused.clear();
        self.excused.extend(
            (0..n).map(|i| {
                self.wall_zone[i] || self.seg.unexplained[i] || self.seg.contact[i] > 0.02
            }),
        );
        if let Some(c) = pusher_drawn {
            let (r_out, _) = drawn_radii(self.pusher_radius_px);
            let r = r_out + 2.5;
            if let Some((c0, r0, c1, r1)) =
                camera.pixel_box([c[0] - r, c[1] - r], [c[0] + r, c[1] + r])
            {
                for row in r0..=r1 {
                    for col in c0..=c1 {
                        if (self.xs[col] - c[0]).hypot(self.ys[row] - c[1]) < r {
                            self.excused[row * self.seg.width + col] = true;
                        }
                    }
                }
            }
        }
    }
}

/// Chooses among candidate fits: the lowest residual, unless several explain the frame about
/// equally well (a near-symmetric shape), in which case the one closest to the track.
fn pick_basin(cands: &[Fit], prior: Option<[f64; 3]>, template: &ShapeTemplate) -> Option<Fit> {
    let best = cands
        .iter()
        .filter(|f| f.rms.is_finite())
        .min_by(|a, b| a.rms.total_cmp(&b.rms))?;
    let Some(prior) = prior else {
        return Some(*best);
    };
    let tied = cands
        .iter()
        .filter(|f| f.rms.is_finite() && f.rms <= best.rms * 1.1 + 0.3);
    tied.min_by(|a, b| {
        let d = |f: &Fit| {
            (f.pose[0] - prior[0]).hypot(f.pose[1] - prior[1])
                + angle_diff(f.pose[2], prior[2]).abs() * template.radius_px
        };
        d(a).total_cmp(&d(b))
    })
    .copied()
}

/// The spec's shape and goal when a hypothesis can be re-rendered exactly: a letter block
/// seen through this world's nominal camera.
fn spec_shape_for_render(
    spec: Option<&TaskSpec>,
    nominal_camera: bool,
) -> Option<(&ShapeSpec, &[f64; 3])> {
    let spec = spec?;
    let shape = spec.shape.as_ref()?;
    (spec.task == "alphabet" && nominal_camera && !shape.pieces.is_empty())
        .then_some((shape, &spec.goal))
}

/// The 5-value state of a pusher position and block pose (angle wrapped to [0, 2π)).
pub fn state_of(agent: Point, block: [f64; 3]) -> [f64; 5] {
    let tau = 2.0 * std::f64::consts::PI;
    let mut th = block[2].rem_euclid(tau);
    if th >= tau {
        th = 0.0;
    }
    [agent[0], agent[1], block[0], block[1], th]
}
