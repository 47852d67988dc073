//! Blind visibility: the block's shape recovered from the first frame.
//!
//! The frame shows the shape twice: the block itself (painted over everything but the pusher,
//! so nearly complete) and the goal region (the same polygon at the spec's goal pose, partly
//! hidden when the block lies on it). The block gives the outline; the goal gives the body
//! frame, because the goal pose in the spec is expressed in the block's own body convention
//! (the T's origin at the top middle of its bar, a letter's at its centroid). So:
//! 1. contour the block's painted region (marching squares on the unmixed block fraction),
//!    undo the rasteriser's shift and erode by the outline's reach: the outline in the world;
//! 2. register that provisional shape onto the visible green (coarse angle search and the
//!    goal fit, pixels hidden by block or pusher excused): where the goal pose puts it;
//! 3. map the outline through the inverse goal pose into the body frame, simplify it,
//!    triangulate it into convex pieces, and build the template the fits use.
//!
//! The pusher radius comes from the area of its disc.

use std::sync::Arc;

use pushbench_planar::geometry::Point;
use pushbench_planar::polygon::{
    convex_pieces, signed_area, simplify_ring, simplify_rings, with_negative_area,
    with_positive_area,
};
use pushbench_sim::spec::ShapeSpec;

use super::calibrate::wall_distance;
use super::calibrate::{Camera, to_body};
use super::contour::{fraction_contours, iso_contours, nest, nest_all, regularize_ring};
use super::fit::{Appearance, FitProblem, to_world};
use super::goal::goal_occluders;
use super::palette::{
    BLOCK_DRAW_SHIFT_PX, BLOCK_REACH_PX, GOAL_DRAW_SHIFT_PX, GOAL_REACH_PX, WALL_REACH_PX,
};
use super::segment::Segmentation;
use super::template::ShapeTemplate;
use crate::ControlError;

/// Simplification tolerance of the recovered outline, px (the letters were simplified at 2).
pub const RECOVERY_SIMPLIFY_PX: f64 = 0.75;
/// Corner-picking tolerance of the first frame's outline regularisation, px: above the
/// staircase a 96-px contour leaves along slanted edges.
pub const REGULARIZE_PX: f64 = 3.0;
/// The same for outlines rebuilt from many frames (their staircase is averaged out).
pub const REGULARIZE_EVIDENCE_PX: f64 = 1.5;
/// Simplification tolerance of the polygon handed to a controller, px (the letters' own).
pub const SPEC_SIMPLIFY_PX: f64 = 2.0;
/// Grid step of the eroded outline's contouring, px.
pub const RECOVERY_GRID_PX: f64 = 1.0;

/// A shape recovered from a frame.
#[derive(Debug, Clone)]
pub struct RecoveredShape {
    /// Template built from the recovered polygon (body frame).
    pub template: Arc<ShapeTemplate>,
    /// Pusher radius measured from its disc, px.
    pub pusher_radius_px: Option<f64>,
    /// RMS colour residual of the registration onto the goal region.
    pub registration_rms: f64,
    /// The block's pose in the first frame as the registration implies it.
    pub first_pose: [f64; 3],
    /// Times the shape was rebuilt from evidence gathered over later frames.
    pub rebuilds: usize,
}

impl RecoveredShape {
    /// The recovered polygon as a spec shape for a controller, made as the letters themselves
    /// are: simplified by the topology-preserving Douglas–Peucker at [`SPEC_SIMPLIFY_PX`] (so
    /// faces are few and long), small holes dropped, and cut into convex pieces (earcut merged
    /// by Hertel–Mehlhorn). Fails only on an outline that crosses itself.
    pub fn shape_spec(&self) -> Result<ShapeSpec, ControlError> {
        let t = &self.template;
        let rings: Vec<Vec<Point>> = std::iter::once(with_positive_area(&t.exterior))
            .chain(t.holes.iter().map(|h| with_negative_area(h)))
            .collect();
        let invalid = |e: pushbench_planar::polygon::PolygonError| {
            ControlError::Perception(format!("recovered outline: {e}"))
        };
        let mut simple = simplify_rings(&rings, SPEC_SIMPLIFY_PX).map_err(invalid)?;
        let holes: Vec<Vec<Point>> = simple
            .split_off(1)
            .into_iter()
            .filter(|h| signed_area(h).abs() > 20.0)
            .collect();
        let exterior = simple.swap_remove(0);
        let pieces = convex_pieces(&exterior, &holes).map_err(invalid)?;
        Ok(ShapeSpec {
            exterior,
            holes,
            pieces,
        })
    }
}

/// Image-space rings of a fraction image, converted to world px with the rasteriser's
/// `shift` undone.
fn world_rings(
    field: &[f32],
    seg: &Segmentation,
    camera: &Camera,
    shift: [f64; 2],
) -> Vec<Vec<Point>> {
    let pitch = camera.world_px_per_pixel();
    let tent = if pitch > 1.0 { 1.0 } else { 0.5 * pitch };
    fraction_contours(field, seg.width, seg.height, pitch, tent)
        .into_iter()
        .map(|r| {
            r.into_iter()
                .map(|u| {
                    let w = camera.to_world(u);
                    [w[0] - shift[0], w[1] - shift[1]]
                })
                .collect()
        })
        .collect()
}

/// Recovers the block's shape from the first frame (see the module docs). `goal` is the
/// spec's goal pose.
pub fn recover(
    seg: &Segmentation,
    camera: &Camera,
    xs: &[f64],
    ys: &[f64],
    goal: [f64; 3],
) -> Result<RecoveredShape, ControlError> {
    let pitch = camera.world_px_per_pixel();
    // 1. The painted block region, eroded by the outline's reach.
    // The pusher may cut the block in two (a disc across the T's stem): every piece counts
    // for the outline; the largest alone gives the provisional shape that is registered.
    let rings = world_rings(&seg.block, seg, camera, BLOCK_DRAW_SHIFT_PX);
    let mut block_view = region_templates(rings, 4.0 * pitch * pitch);
    block_view.sort_by(|a, b| b.area_px2.total_cmp(&a.area_px2));
    let Some(painted) = block_view.first() else {
        return Err(ControlError::Perception(
            "shape recovery: no block visible".into(),
        ));
    };
    let [x0, y0, x1, y1] = painted.bbox_px;
    let (nx, ny) = (
        ((x1 - x0) / RECOVERY_GRID_PX).ceil() as usize + 3,
        ((y1 - y0) / RECOVERY_GRID_PX).ceil() as usize + 3,
    );
    let gx = |i: usize| x0 - RECOVERY_GRID_PX + i as f64 * RECOVERY_GRID_PX;
    let gy = |j: usize| y0 - RECOVERY_GRID_PX + j as f64 * RECOVERY_GRID_PX;
    let field: Vec<f32> = (0..nx * ny)
        .map(|k| (-(painted.sd([gx(k % nx), gy(k / nx)]) + BLOCK_REACH_PX)) as f32)
        .collect();
    let eroded: Vec<Vec<Point>> = iso_contours(&field, nx, ny, 0.0)
        .into_iter()
        .map(|r| {
            r.into_iter()
                .map(|g| {
                    [
                        x0 - RECOVERY_GRID_PX + g[0] * RECOVERY_GRID_PX,
                        y0 - RECOVERY_GRID_PX + g[1] * RECOVERY_GRID_PX,
                    ]
                })
                .collect()
        })
        .collect();
    let (ext, holes) = nest(eroded, 50.0)
        .ok_or_else(|| ControlError::Perception("shape recovery: the block is too thin".into()))?;
    // Provisional body frame: the outline's area centroid, world axes.
    let straight = |r: Vec<Point>| with_positive_area(&regularize_ring(&r, REGULARIZE_PX));
    let provisional = ShapeTemplate::new(
        straight(ext),
        holes.into_iter().map(straight).collect(),
        &[],
    )?;
    let c = provisional.centroid_px;
    let shift =
        |r: &[Point]| -> Vec<Point> { r.iter().map(|p| [p[0] - c[0], p[1] - c[1]]).collect() };
    let prov = ShapeTemplate::new(
        shift(&provisional.exterior),
        provisional.holes.iter().map(|h| shift(h)).collect(),
        &[],
    )?;
    // 2. Register it onto the goal region.
    let mut excused = Vec::new();
    goal_occluders(seg, &mut excused);
    let problem = FitProblem {
        seg,
        camera,
        xs,
        ys,
        template: &prov,
        appearance: Appearance::Goal,
        excused: &excused,
    };
    let fits = problem.global_search(&seg.goal, 4);
    let best = fits
        .into_iter()
        .filter(|f| f.rms.is_finite())
        .min_by(|a, b| a.rms.total_cmp(&b.rms))
        .ok_or_else(|| {
            ControlError::Perception("shape recovery: the goal region could not be matched".into())
        })?;
    // The block's first pose: provisional frame at c with angle 0, seen from the body frame.
    // world = c + body_prov, body_prov = registration⁻¹(goal(body)).
    let origin = to_body(best.pose, to_world(goal, [0.0, 0.0]));
    let first_pose = [origin[0] + c[0], origin[1] + c[1], goal[2] - best.pose[2]];
    // 3. Fuse both views on a body-frame grid: the block view through that pose and the goal
    //    view through the spec's goal pose, each only where nothing hid it (the pusher may
    //    sit on the block, a wall may cut it, the block may lie on the goal).
    // The visible green may come in fragments: one template per fragment, the union's
    // distance is the smallest.
    let goal_view = region_templates(
        world_rings(&seg.goal, seg, camera, GOAL_DRAW_SHIFT_PX),
        2.0 * pitch * pitch,
    );
    let pusher = pusher_disc(seg, xs, ys);
    let hidden_goal = |w: Point| -> bool {
        let u = camera.to_image(w);
        let (cx, cy) = (u[0].round() as isize, u[1].round() as isize);
        for dy in -1..=1 {
            for dx in -1..=1 {
                let (x, y) = (cx + dx, cy + dy);
                if x < 0 || y < 0 || x >= seg.width as isize || y >= seg.height as isize {
                    return true;
                }
                if excused[y as usize * seg.width + x as usize] {
                    return true;
                }
            }
        }
        false
    };
    let hidden_block = |w: Point| -> bool {
        let u = camera.to_image(w);
        let outside = u[0] < 0.0
            || u[1] < 0.0
            || u[0] > (seg.width - 1) as f64
            || u[1] > (seg.height - 1) as f64;
        let near_pusher = pusher.is_some_and(|(c, r)| (w[0] - c[0]).hypot(w[1] - c[1]) < r + 4.0);
        outside || near_pusher || wall_distance(w) < WALL_REACH_PX + 3.0
    };
    // The grid covers what either view shows, in the body frame.
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    let seen = block_view
        .iter()
        .flat_map(|t| t.exterior.iter().map(|&w| to_body(first_pose, w)))
        .chain(
            goal_view
                .iter()
                .flat_map(|t| t.exterior.iter().map(|&w| to_body(goal, w))),
        );
    for v in seen {
        lo = [lo[0].min(v[0]), lo[1].min(v[1])];
        hi = [hi[0].max(v[0]), hi[1].max(v[1])];
    }
    let m = 8.0;
    let (bx, by) = (lo[0] - m, lo[1] - m);
    let gw = ((hi[0] - lo[0] + 2.0 * m) / RECOVERY_GRID_PX).ceil() as usize + 1;
    let gh = ((hi[1] - lo[1] + 2.0 * m) / RECOVERY_GRID_PX).ceil() as usize + 1;
    let cell = |k: usize| {
        [
            bx + (k % gw) as f64 * RECOVERY_GRID_PX,
            by + (k / gw) as f64 * RECOVERY_GRID_PX,
        ]
    };
    let fused: Vec<f32> = (0..gw * gh)
        .map(|k| {
            let b = cell(k);
            let wb = to_world(first_pose, b);
            let from_block = union_sd(&block_view, wb).unwrap_or(f64::INFINITY) + BLOCK_REACH_PX;
            let wg = to_world(goal, b);
            let from_goal = if hidden_goal(wg) {
                None
            } else {
                union_sd(&goal_view, wg).map(|d| d + GOAL_REACH_PX)
            };
            let sd = match (hidden_block(wb), from_goal) {
                (false, Some(g)) => 0.5 * (from_block + g),
                (true, Some(g)) => g,
                (_, None) => from_block,
            };
            (-sd) as f32
        })
        .collect();
    let rings: Vec<Vec<Point>> = iso_contours(&fused, gw, gh, 0.0)
        .into_iter()
        .map(|r| {
            r.into_iter()
                .map(|g| [bx + g[0] * RECOVERY_GRID_PX, by + g[1] * RECOVERY_GRID_PX])
                .collect()
        })
        .collect();
    let (ext, holes) = nest(rings, 50.0).ok_or_else(|| {
        ControlError::Perception("shape recovery: the fused outline vanished".into())
    })?;
    let exterior = straight(ext);
    let holes: Vec<Vec<Point>> = holes
        .into_iter()
        .map(straight)
        .filter(|h| signed_area(h).abs() > 20.0)
        .collect();
    let template = Arc::new(ShapeTemplate::new(exterior, holes, &[])?);
    Ok(RecoveredShape {
        template,
        pusher_radius_px: pusher_radius(seg, pitch),
        registration_rms: best.rms,
        first_pose,
        rebuilds: 0,
    })
}

/// One template per region (outer ring and the holes in it) of a painted area that may come
/// in pieces: a block the pusher cuts in two, a goal the block lies across. Rings are lightly
/// simplified (0.2 px) first.
fn region_templates(rings: Vec<Vec<Point>>, min_area_px2: f64) -> Vec<ShapeTemplate> {
    let fine = |r: Vec<Point>| with_positive_area(&simplify_ring(&r, 0.2));
    nest_all(rings, min_area_px2)
        .into_iter()
        .filter_map(|(e, h)| {
            ShapeTemplate::new(fine(e), h.into_iter().map(fine).collect(), &[]).ok()
        })
        .collect()
}

/// Signed distance to the union of `views` (the smallest of theirs), px; None without views.
fn union_sd(views: &[ShapeTemplate], w: Point) -> Option<f64> {
    views.iter().map(|t| t.sd(w)).min_by(f64::total_cmp)
}

/// The pusher's painted disc, roughly: centroid of its fraction and radius from its area.
fn pusher_disc(seg: &Segmentation, xs: &[f64], ys: &[f64]) -> Option<(Point, f64)> {
    let (mut sx, mut sy, mut sw) = (0.0f64, 0.0f64, 0.0f64);
    for (i, &p) in seg.pusher.iter().enumerate() {
        if p > 0.02 {
            let w = f64::from(p);
            sx += w * xs[i % seg.width];
            sy += w * ys[i / seg.width];
            sw += w;
        }
    }
    if sw < 1.0 {
        return None;
    }
    let pitch = (xs.get(1).copied().unwrap_or(1.0) - xs[0]).abs().max(1e-9);
    let r = (sw * pitch * pitch / std::f64::consts::PI).sqrt();
    Some(([sx / sw, sy / sw], r))
}

/// The pusher's radius from the area of its painted disc (when it is whole), px.
fn pusher_radius(seg: &Segmentation, pitch: f64) -> Option<f64> {
    let touching = seg
        .pusher
        .iter()
        .zip(&seg.block)
        .any(|(&p, &b)| p > 0.02 && b > 0.02);
    if touching {
        return None;
    }
    let area: f64 = seg.pusher.iter().map(|&p| f64::from(p)).sum::<f64>() * pitch * pitch;
    (area > 20.0).then(|| (area / std::f64::consts::PI).sqrt())
}

/// Frames after which a blind episode rebuilds its shape from the accumulated evidence.
pub const REBUILD_AT_FRAMES: [usize; 4] = [6, 16, 40, 100];
/// How far beyond the first recovery the evidence grid reaches, px: a first outline that
/// missed part of the block (hidden in the first frame) can still grow into it.
pub const EVIDENCE_MARGIN_PX: f64 = 30.0;
/// Cell of the body-frame evidence grid, px.
pub const EVIDENCE_CELL_PX: f64 = 1.0;

/// Evidence about the block's painted region gathered over many frames, in the body frame.
///
/// Every tracked frame maps each pixel near the block through the fitted pose into the body
/// frame and adds its unmixed block fraction there. The block lands on the pixel grid at a
/// new sub-pixel phase whenever it moves, so the average converges to the painted region at
/// a resolution far finer than one frame's: the 0.5 level of the mean fraction is the painted
/// outline, which eroded by the outline's reach is the shape.
#[derive(Debug, Clone, PartialEq)]
pub struct ShapeEvidence {
    origin: Point,
    nx: usize,
    ny: usize,
    weight: Vec<f32>,
    sum: Vec<f32>,
    /// Frames added.
    pub frames: usize,
}

impl ShapeEvidence {
    /// An empty grid covering `template` with a margin.
    pub fn new(template: &ShapeTemplate) -> ShapeEvidence {
        let m = EVIDENCE_MARGIN_PX;
        let [x0, y0, x1, y1] = template.bbox_px;
        let nx = ((x1 - x0 + 2.0 * m) / EVIDENCE_CELL_PX).ceil() as usize + 1;
        let ny = ((y1 - y0 + 2.0 * m) / EVIDENCE_CELL_PX).ceil() as usize + 1;
        ShapeEvidence {
            origin: [x0 - m, y0 - m],
            nx,
            ny,
            weight: vec![0.0; nx * ny],
            sum: vec![0.0; nx * ny],
            frames: 0,
        }
    }

    /// Adds one frame: `painted_pose` is where the block is painted (true pose plus the
    /// rasteriser's shift); `excused` pixels are skipped.
    #[allow(clippy::too_many_arguments)]
    pub fn add(
        &mut self,
        seg: &Segmentation,
        camera: &Camera,
        xs: &[f64],
        ys: &[f64],
        painted_pose: [f64; 3],
        radius_px: f64,
        excused: &[bool],
    ) {
        let r = radius_px + EVIDENCE_MARGIN_PX + 2.0;
        let Some((c0, r0, c1, r1)) = camera.pixel_box(
            [painted_pose[0] - r, painted_pose[1] - r],
            [painted_pose[0] + r, painted_pose[1] + r],
        ) else {
            return;
        };
        for row in r0..=r1 {
            for col in c0..=c1 {
                let i = row * seg.width + col;
                if excused[i] {
                    continue;
                }
                let b = to_body(painted_pose, [xs[col], ys[row]]);
                let fx = (b[0] - self.origin[0]) / EVIDENCE_CELL_PX;
                let fy = (b[1] - self.origin[1]) / EVIDENCE_CELL_PX;
                if !(fx >= 0.0 && fy >= 0.0) {
                    continue;
                }
                let (ix, iy) = (fx as usize, fy as usize);
                if ix + 1 >= self.nx || iy + 1 >= self.ny {
                    continue;
                }
                let (tx, ty) = ((fx - ix as f64) as f32, (fy - iy as f64) as f32);
                let a = seg.block[i];
                for (k, w) in [
                    (iy * self.nx + ix, (1.0 - tx) * (1.0 - ty)),
                    (iy * self.nx + ix + 1, tx * (1.0 - ty)),
                    ((iy + 1) * self.nx + ix, (1.0 - tx) * ty),
                    ((iy + 1) * self.nx + ix + 1, tx * ty),
                ] {
                    self.weight[k] += w;
                    self.sum[k] += w * a;
                }
            }
        }
        self.frames += 1;
    }

    /// The outline the evidence shows, in the evidence's own body frame: cells without
    /// evidence take the expected fraction of `current`, a template in the frame that
    /// `to_current` maps the evidence frame to. Returns the exterior and the holes.
    pub fn rebuild(
        &self,
        current: &ShapeTemplate,
        to_current: [f64; 3],
    ) -> Result<(Vec<Point>, Vec<Vec<Point>>), ControlError> {
        let cell = |k: usize| {
            [
                self.origin[0] + (k % self.nx) as f64 * EVIDENCE_CELL_PX,
                self.origin[1] + (k / self.nx) as f64 * EVIDENCE_CELL_PX,
            ]
        };
        let field: Vec<f32> = (0..self.nx * self.ny)
            .map(|k| {
                if self.weight[k] > 0.5 {
                    self.sum[k] / self.weight[k]
                } else {
                    let sd = current.sd(to_world(to_current, cell(k)));
                    super::palette::ramp(BLOCK_REACH_PX - sd, 1.2).0 as f32
                }
            })
            .collect();
        let to_body = |g: Point| {
            [
                self.origin[0] + g[0] * EVIDENCE_CELL_PX,
                self.origin[1] + g[1] * EVIDENCE_CELL_PX,
            ]
        };
        let rings: Vec<Vec<Point>> = iso_contours(&field, self.nx, self.ny, 0.5)
            .into_iter()
            .map(|r| r.into_iter().map(to_body).collect())
            .collect();
        let (ext, holes) = nest(rings, 20.0)
            .ok_or_else(|| ControlError::Perception("shape evidence: no outline".into()))?;
        let fine = |r: Vec<Point>| with_positive_area(&simplify_ring(&r, 0.2));
        let painted = ShapeTemplate::new(fine(ext), holes.into_iter().map(fine).collect(), &[])?;
        let eroded: Vec<f32> = (0..self.nx * self.ny)
            .map(|k| (-(painted.sd(cell(k)) + BLOCK_REACH_PX)) as f32)
            .collect();
        let rings: Vec<Vec<Point>> = iso_contours(&eroded, self.nx, self.ny, 0.0)
            .into_iter()
            .map(|r| r.into_iter().map(to_body).collect())
            .collect();
        let (ext, holes) = nest(rings, 50.0)
            .ok_or_else(|| ControlError::Perception("shape evidence: too thin".into()))?;
        let simple =
            |r: Vec<Point>| with_positive_area(&regularize_ring(&r, REGULARIZE_EVIDENCE_PX));
        let exterior = simple(ext);
        let holes: Vec<Vec<Point>> = holes
            .into_iter()
            .map(simple)
            .filter(|h| signed_area(h).abs() > 20.0)
            .collect();
        Ok((exterior, holes))
    }
}

/// Re-anchors a rebuilt outline on the goal region of the current frame: the rigid motion
/// `Δ = goal⁻¹ ∘ fit` that moves the outline's body frame onto the one the goal pose is
/// expressed in. `None` when too little of the goal is visible to be sure (or the fit is
/// implausible).
pub fn reanchor(
    seg: &Segmentation,
    camera: &Camera,
    xs: &[f64],
    ys: &[f64],
    template: &ShapeTemplate,
    goal: [f64; 3],
) -> Option<[f64; 3]> {
    let mut excused = Vec::new();
    goal_occluders(seg, &mut excused);
    let pitch = camera.world_px_per_pixel();
    let visible: f64 = seg.goal.iter().map(|&g| f64::from(g)).sum::<f64>() * pitch * pitch;
    if visible < REANCHOR_MIN_VISIBLE * template.area_px2 {
        return None;
    }
    let problem = FitProblem {
        seg,
        camera,
        xs,
        ys,
        template,
        appearance: Appearance::Goal,
        excused: &excused,
    };
    let fit = problem.refine(goal, &super::fit::coarse_to_fine(pitch));
    let delta = super::template::compose(super::template::invert(goal), fit.pose);
    let plausible = delta[0].hypot(delta[1]) < 6.0 && delta[2].abs() < 0.05 && fit.rms < 25.0;
    plausible.then_some(delta)
}

/// Share of the goal that must be visible for a re-anchoring.
pub const REANCHOR_MIN_VISIBLE: f64 = 0.6;
