//! The arm camera's every-frame path of [`Perception`]: the same per-episode state, template,
//! tracker and [`Estimate`] as the planar path, with the perspective camera of the spec as
//! the variable part (the planar path runs unchanged when the spec has no camera).
//!
//! Per frame: classify the pixels ([`arm_segment`](super::arm_segment)), fit the tip near
//! its prediction and the block's top face warm from its prediction
//! ([`arm_fit`](super::arm_fit)); a fit the frame does not support (residual too high) falls
//! back to a global search over the visible top face. When the arm hides most of the block,
//! the fit is held by its prior and reported as coasted; a block hidden for longer than
//! [`ARM_MAX_COAST_FRAMES`] or never seen is an error. A hidden tip is predicted from the
//! commanded targets by the tracker's lag model.

use pushbench_sim::render::Rgb8Image;
use pushbench_sim::spec::{CameraSpec, TaskSpec};

use super::arm_fit::{
    SEARCH_STAGES, TIP_BOTTOM_MM, TIP_THICKNESS_MM, TipProblem, TopFaceProblem, TopFit,
    WARM_STAGES, inside_rails,
};
use super::arm_segment::ArmSegmentation;
use super::calibrate::to_body;
use super::perspective::PerspectiveCamera;
use super::template::angle_diff;
use super::{Estimate, Perception, state_of};
use crate::ControlError;

/// RMS label residual above which a warm-started block fit is not trusted (good fits are
/// about 0.1–0.25; a fit in the wrong place leaves whole pixels unexplained).
pub const ARM_RMS_LIMIT: f64 = 0.35;
/// RMS label residual a first-frame fit (no track) may have and still start the track.
pub const ARM_FIRST_RMS_LIMIT: f64 = 0.6;
/// Share of the top face that must be visible for a fit to count as a measurement; below
/// it the pose is mostly the prediction and the estimate is reported as coasted.
pub const ARM_MIN_VISIBLE: f64 = 0.35;
/// Weight of the tip fit against the prediction from the commanded targets.
pub const TIP_GAIN: f64 = 0.5;
/// Frames in a row the block may be hidden (coasted) before perception reports a failure.
pub const ARM_MAX_COAST_FRAMES: usize = 100;
/// A warm fit whose RMS label residual exceeds the last accepted fit's by this factor (plus
/// [`ARM_RMS_JUMP_ABS`]) is checked by a global search: a block struck and turned tens of
/// degrees in a step leaves the warm start in a wrong basin whose residual (0.30–0.34)
/// stays under [`ARM_RMS_LIMIT`], while the true pose fits at about 0.07.
pub const ARM_RMS_JUMP_FACTOR: f64 = 2.0;
/// The absolute part of the relative residual test, RMS.
pub const ARM_RMS_JUMP_ABS: f64 = 0.05;
/// A warm fit that moved the block more than this from the last tracked pose (px, the
/// angle counted at the block's radius) is checked by a global search: a block spun
/// 45–90° in a step lands a near-symmetric shape (the Q) on its half turn, which fits well
/// enough to pass every residual test.
pub const ARM_JUMP_PX: f64 = 30.0;

/// The arm camera's per-episode state.
#[derive(Debug, Clone)]
pub struct ArmView {
    /// The camera at the episode's frame size.
    pub camera: PerspectiveCamera,
    /// Block top height, mm.
    pub height_mm: f64,
    seg: ArmSegmentation,
    top: Vec<[f64; 2]>,
    floor: Vec<[f64; 2]>,
    upper: Vec<[f64; 2]>,
    lower: Vec<[f64; 2]>,
    /// Block frames coasted in a row.
    pub coasted_frames: usize,
    /// RMS label residual of the last accepted block fit.
    last_rms: Option<f64>,
    /// Where the tip was seen on the last frame that showed no block before any did (the arm
    /// standing over the block at reset), and how many such frames there were.
    hidden_start: Option<([f64; 2], usize)>,
}

impl ArmView {
    /// The view for frames of `width` × `height` px of the spec's camera.
    pub fn new(
        camera: &CameraSpec,
        height_mm: f64,
        width: usize,
        height: usize,
    ) -> Result<ArmView, ControlError> {
        if !(height_mm.is_finite() && height_mm > 0.0) {
            return Err(ControlError::Invalid(format!(
                "block_height must be positive, got {height_mm}"
            )));
        }
        let camera = PerspectiveCamera::from_spec(camera, width, height)?;
        Ok(ArmView {
            top: camera.plane_grid(height_mm),
            floor: camera.plane_grid(0.0),
            upper: camera.plane_grid(TIP_BOTTOM_MM + TIP_THICKNESS_MM),
            lower: camera.plane_grid(TIP_BOTTOM_MM),
            camera,
            height_mm,
            seg: ArmSegmentation::default(),
            coasted_frames: 0,
            last_rms: None,
            hidden_start: None,
        })
    }
}

/// Residual ratio within which candidate fits tie (and the one nearest the track wins): a
/// frame the flat block does not explain (tilted) leaves a near-symmetric O's residual within
/// 13 % over 30° of turn, and the fit held by the track is among them.
pub const ARM_TIE_FACTOR: f64 = 1.15;

/// The best of candidate fits: the lowest residual, ties (within [`ARM_TIE_FACTOR`]) to the
/// one nearest the track.
fn pick(cands: &[TopFit], prior: Option<[f64; 3]>, radius_px: f64) -> Option<TopFit> {
    let best = cands
        .iter()
        .filter(|f| f.rms.is_finite())
        .min_by(|a, b| a.rms.total_cmp(&b.rms))?;
    let Some(prior) = prior else {
        return Some(*best);
    };
    cands
        .iter()
        .filter(|f| f.rms.is_finite() && f.rms <= best.rms * ARM_TIE_FACTOR + 0.005)
        .min_by(|a, b| {
            let d = |f: &TopFit| {
                (f.pose[0] - prior[0]).hypot(f.pose[1] - prior[1])
                    + angle_diff(f.pose[2], prior[2]).abs() * radius_px
            };
            d(a).total_cmp(&d(b))
        })
        .copied()
}

/// Frames at the start of an episode the tip may move aside to uncover a block the arm hides
/// before perception gives up.
pub const REVEAL_FRAMES: usize = 30;
/// How far the tip moves aside (along x, toward the arena's centre line) to uncover the
/// block, px.
pub const REVEAL_STEP_PX: f64 = 100.0;

impl Perception {
    /// When the arm hid the block on every frame so far (no track yet): a target that moves
    /// the tip sideways, so the arm above it uncovers what lies behind (the arm reaches in
    /// from the far side, over the area behind the tip). `None` otherwise, or after
    /// [`REVEAL_FRAMES`] such frames.
    pub fn reveal_target(&self) -> Option<[f64; 2]> {
        let view = self.arm.as_ref()?;
        if self.tracker.block().is_some() {
            return None;
        }
        let (tip, n) = view.hidden_start?;
        if n > REVEAL_FRAMES {
            return None;
        }
        let dx = if tip[0] < 256.0 {
            REVEAL_STEP_PX
        } else {
            -REVEAL_STEP_PX
        };
        Some([(tip[0] + dx).clamp(0.0, 512.0), tip[1].clamp(0.0, 512.0)])
    }

    /// One frame of the arm camera (see the module docs).
    pub(super) fn observe_arm(
        &mut self,
        frame: &Rgb8Image,
        spec: &TaskSpec,
        camera: &CameraSpec,
    ) -> Result<Estimate, ControlError> {
        let height_mm = spec.block_height.ok_or(ControlError::MissingSpec(
            "block_height (the arm camera's block)",
        ))?;
        let template = self
            .template
            .clone()
            .ok_or(ControlError::MissingSpec("the block shape"))?;
        let mut view = match self.arm.take() {
            Some(v) if v.camera.width == frame.width && v.camera.height == frame.height => v,
            Some(v) => {
                let err = ControlError::Perception(format!(
                    "frame is {}×{}, the episode started at {}×{}",
                    frame.width, frame.height, v.camera.width, v.camera.height
                ));
                self.arm = Some(v);
                return Err(err);
            }
            None => ArmView::new(camera, height_mm, frame.width, frame.height)?,
        };
        let out = self.fit_arm_frame(&mut view, frame, &template);
        self.arm = Some(view);
        out
    }

    fn fit_arm_frame(
        &mut self,
        view: &mut ArmView,
        frame: &Rgb8Image,
        template: &super::template::ShapeTemplate,
    ) -> Result<Estimate, ControlError> {
        view.seg.update(frame)?;
        self.frames += 1;
        let tip_problem = TipProblem {
            seg: &view.seg,
            camera: &view.camera,
            upper: &view.upper,
            lower: &view.lower,
            radius_px: self.pusher_radius_px,
        };
        let tip_pred = self.tracker.predict_pusher();
        let tip_fit = tip_problem.fit(tip_pred);
        // The tip never leaves the arena's square by more than its radius (targets are
        // inside it): a prediction that runs off it is clamped back.
        let reach = [-self.pusher_radius_px, 512.0 + self.pusher_radius_px];
        // A 96-px frame shows the tip in 2–6 pixels: the fit is blended with the prediction
        // from the commanded targets (smooth, but it drifts alone).
        let agent = match (tip_fit.map(|t| t.position_px), tip_pred) {
            (Some(f), Some(p)) => [
                p[0] + TIP_GAIN * (f[0] - p[0]),
                p[1] + TIP_GAIN * (f[1] - p[1]),
            ],
            (Some(f), None) => f,
            (None, Some(p)) => p,
            (None, None) => return Err(ControlError::Perception("no pusher visible".into())),
        };
        let mut agent = agent.map(|v| v.clamp(reach[0], reach[1]));
        let problem = TopFaceProblem {
            seg: &view.seg,
            camera: &view.camera,
            top: &view.top,
            floor: &view.floor,
            template,
            height_mm: view.height_mm,
        };
        let pred = self.tracker.predict_block();
        let last = self.tracker.block();
        let good = |f: &TopFit| f.rms < ARM_RMS_LIMIT;
        // A warm fit is kept unless its residual is too high, much higher than the last
        // frame's, or it moved the block farther in a step than a push does.
        let trusted = |f: &TopFit| {
            let jumped = last.is_some_and(|b| {
                (f.pose[0] - b[0]).hypot(f.pose[1] - b[1])
                    + angle_diff(f.pose[2], b[2]).abs() * template.radius_px
                    > ARM_JUMP_PX
            });
            let worse = view
                .last_rms
                .is_some_and(|r| f.rms > ARM_RMS_JUMP_FACTOR * r + ARM_RMS_JUMP_ABS);
            good(f) && !jumped && !worse
        };
        let warm = pred.map(|p| problem.refine(p, &WARM_STAGES, Some(p)));
        let mut searched = false;
        let fit = match warm {
            Some(f) if trusted(&f) => Some(f),
            other => {
                searched = true;
                let mut cands = problem.global_search(3);
                cands.extend(other);
                // From the last tracked pose: freely, and warm, held by a prior toward it.
                // Where the frame leaves the pose loosely determined (a near-symmetric O
                // tilted against a rail: its residual within 0.03 over 30°), the held fit is
                // the explanation nearest the track, which `pick` prefers among ties.
                if let Some(b) = self.tracker.block() {
                    cands.push(problem.refine(b, &SEARCH_STAGES, None));
                    cands.push(problem.refine(b, &WARM_STAGES, Some(b)));
                }
                let best = pick(&cands, self.tracker.block(), template.radius_px);
                // With no track yet (the first frame: the arm may stand over the block at
                // reset), the best explanation of what is visible starts it; later frames
                // refine it, and its low visibility marks it coasted below.
                if pred.is_none() {
                    best.filter(|f| f.rms < ARM_FIRST_RMS_LIMIT)
                } else {
                    best.filter(good)
                }
            }
        };
        if let Some(f) = &fit {
            view.last_rms = Some(f.rms);
        }
        let (mut pose, rms, coasted) = match (fit, pred) {
            (Some(f), _) if f.visible >= ARM_MIN_VISIBLE => (f.pose, f.rms, false),
            (Some(f), _) => (f.pose, f.rms, true),
            (None, Some(p)) => (p, f64::INFINITY, true),
            (None, None) => {
                let n = view.hidden_start.map_or(0, |h| h.1) + 1;
                view.hidden_start = Some((agent, n));
                return Err(ControlError::Perception(
                    "no block visible on the arm camera".into(),
                ));
            }
        };
        if coasted {
            view.coasted_frames += 1;
            if view.coasted_frames > ARM_MAX_COAST_FRAMES {
                return Err(ControlError::Perception(format!(
                    "the block has been hidden for {} frames",
                    view.coasted_frames
                )));
            }
        } else {
            view.coasted_frames = 0;
        }
        if let Some(prev) = self.tracker.block() {
            pose[2] = prev[2] + angle_diff(pose[2], prev[2]);
        }
        // The rails hold the block: a fit beyond them is a lifted block's top face seen too far
        // away (pressed against a rail, the block tilts and lifts). The reported pose is moved
        // back; the track keeps the fit, so the next warm start is the frame's own.
        let reported = inside_rails(template, pose);
        // The tip cannot be inside the block: an estimate that is (noise) is moved out along
        // the outline's normal to touching.
        let ts = template.sample(to_body(reported, agent));
        let mut gap = ts.sd_px - self.pusher_radius_px;
        let gn = ts.grad_sd[0].hypot(ts.grad_sd[1]);
        if gap < 0.0 && gn > 1e-6 {
            let (s, c) = reported[2].sin_cos();
            let g = [ts.grad_sd[0] / gn, ts.grad_sd[1] / gn];
            let gw = [c * g[0] - s * g[1], s * g[0] + c * g[1]];
            agent = [agent[0] - gap * gw[0], agent[1] - gap * gw[1]];
            gap = 0.0;
        }
        self.tracker.update(agent, pose, gap < 3.0);
        Ok(Estimate {
            state: state_of(agent, reported),
            block_pose: reported,
            block_rms: rms,
            searched,
            coasted,
            pusher: None,
        })
    }
}
