//! Pose fits on an arm camera frame: the block from its top face, the tip from its disc.
//!
//! The arms renderer samples each pixel at its centre with no anti-aliasing, so a pixel's
//! class is a point sample of the scene along its ray. For the block's top face (the plane
//! `z = block_height`) that sample is exact geometry: a pixel shows the top face exactly when
//! its ray meets that plane inside the block's polygon at the pose, unless something higher
//! (the arm, the stick, a rail) hides it. Lower things never do: a ray that meets the tip, the
//! goal or a side face has crossed the top plane outside the polygon. So the fit compares the
//! template's signed distance at each pixel's top-plane point with the pixel's label (top
//! face 1; arena, goal, side face or tip 0; anything else unknown and excused), through the
//! same ramp as the planar fit, coarse to fine in the ramp's width (wide ramps: wide basin;
//! the last stage about half an image pixel at the block). The tip is a vertical cylinder
//! (bottom 5 mm above the table, 10 mm thick): a pixel shows it when its ray, between the two
//! planes, passes within the tip's radius of its axis; the block and the arm may hide it.
//!
//! A weak prior toward the tracker's prediction holds the directions the visible part does
//! not constrain (an arm over half the block), so occluded frames degrade to the prediction
//! instead of drifting.

use pushbench_planar::constants::{WALL_INNER, WALL_LINES_PX};
use pushbench_sim::geometry::Point;

use super::arm_segment::{ArmSegmentation, PixelClass};
use super::fit::solve3;
use super::palette::ramp;
use super::perspective::PerspectiveCamera;
use super::template::ShapeTemplate;

/// Height of the tip disc's bottom face above the table, mm (the arms worlds' stick).
pub const TIP_BOTTOM_MM: f64 = 5.0;
/// Thickness of the tip disc, mm.
pub const TIP_THICKNESS_MM: f64 = 10.0;
/// Weight of the prior toward the prediction, per px² (data terms are 0..1 per pixel).
pub const PRIOR_WEIGHT: f64 = 0.01;

/// A pixel's label for the block's top face: 1 shown, 0 not shown, `None` unknown (hidden).
#[inline]
fn top_label(c: PixelClass) -> Option<f64> {
    match c {
        PixelClass::BlockTop => Some(1.0),
        PixelClass::Arena | PixelClass::Goal | PixelClass::BlockSide | PixelClass::Tip => Some(0.0),
        PixelClass::Other => None,
    }
}

/// A pixel's label for the block's silhouette (top or side face): 1 shown, 0 not shown,
/// `None` unknown (the tip stops the ray part way; the arm may hide anything).
#[inline]
fn silhouette_label(c: PixelClass) -> Option<f64> {
    match c {
        PixelClass::BlockTop | PixelClass::BlockSide => Some(1.0),
        PixelClass::Arena | PixelClass::Goal => Some(0.0),
        PixelClass::Tip | PixelClass::Other => None,
    }
}

/// Whether arena point `p` is beyond a wall's centre line (px): the block never is (the
/// rails hold it), whatever the pixel shows there.
#[inline]
fn beyond_walls(p: Point) -> [bool; 4] {
    let [lo, hi] = WALL_LINES_PX;
    [p[0] < lo, p[0] > hi, p[1] < lo, p[1] > hi]
}

/// Points along a pixel's ray from the top plane to the table at which the silhouette
/// (the prism seen from the camera) is tested.
pub const SILHOUETTE_SAMPLES: usize = 6;

/// A pixel's label for the tip: 1 shown, 0 not shown, `None` unknown (the block or the arm
/// may hide it).
#[inline]
fn tip_label(c: PixelClass) -> Option<f64> {
    match c {
        PixelClass::Tip => Some(1.0),
        PixelClass::Arena | PixelClass::Goal => Some(0.0),
        _ => None,
    }
}

/// A fitted block pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TopFit {
    /// Pose `[x px, y px, θ rad]`.
    pub pose: [f64; 3],
    /// RMS label residual over the pixels used at the last stage (0..1).
    pub rms: f64,
    /// Share of the top face's pixels at the pose whose label is known (not hidden).
    pub visible: f64,
    /// Labelled pixels used at the last stage.
    pub pixels: usize,
}

/// The block fit of one frame.
#[derive(Debug, Clone, Copy)]
pub struct TopFaceProblem<'a> {
    /// The classified frame.
    pub seg: &'a ArmSegmentation,
    /// The camera.
    pub camera: &'a PerspectiveCamera,
    /// Each pixel's ray on the top-face plane, arena px (row-major).
    pub top: &'a [Point],
    /// Each pixel's ray on the table plane, arena px (row-major).
    pub floor: &'a [Point],
    /// The block's shape.
    pub template: &'a ShapeTemplate,
    /// Height of the top face, mm.
    pub height_mm: f64,
}

impl TopFaceProblem<'_> {
    /// Image px per arena px scale near `pose`: the pitch (arena px per image pixel).
    pub fn pitch(&self, pose: [f64; 3]) -> f64 {
        self.camera
            .pitch_px([pose[0], pose[1]], self.height_mm)
            .clamp(1.0, 50.0)
    }

    /// The signed distances that decide pixel `i` at `pose` (body frame by `sc`): the top-plane
    /// point's, and the smallest along the ray down to the table (the silhouette), with the
    /// body point each was taken at.
    #[inline]
    fn distances(&self, i: usize, pose: [f64; 3], sc: (f64, f64)) -> ((f64, Point), (f64, Point)) {
        let (s, c) = sc;
        let body = |q: Point| {
            let d = [q[0] - pose[0], q[1] - pose[1]];
            [c * d[0] + s * d[1], -s * d[0] + c * d[1]]
        };
        let (a, b) = (self.top[i], self.floor[i]);
        let bt = body(a);
        let top = (self.template.sd(bt), bt);
        let mut sil = top;
        for k in 1..SILHOUETTE_SAMPLES {
            let t = k as f64 / (SILHOUETTE_SAMPLES - 1) as f64;
            let bk = body([a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]);
            let d = self.template.sd(bk);
            if d < sil.0 {
                sil = (d, bk);
            }
        }
        (top, sil)
    }

    /// Pixel `i`'s labels (top face, silhouette): from its class, and 0 where the ray meets
    /// the plane (top) or runs wholly (silhouette) beyond a wall, where no block can be (so
    /// the fit cannot slide the block into the rails' and the table's unexplained pixels).
    #[inline]
    fn labels(&self, i: usize) -> (Option<f64>, Option<f64>) {
        let class = self.seg.class[i];
        let (a, b) = (beyond_walls(self.top[i]), beyond_walls(self.floor[i]));
        let top = if a.iter().any(|&x| x) {
            Some(0.0)
        } else {
            top_label(class)
        };
        let sil = if (0..4).any(|k| a[k] && b[k]) {
            Some(0.0)
        } else {
            silhouette_label(class)
        };
        (top, sil)
    }

    /// Labelled pixels within `band` px of the outline at `pose` (top plane or silhouette),
    /// and the counts of silhouette pixels at the pose and of those with a known label.
    fn pixel_set(&self, pose: [f64; 3], band: f64, out: &mut Vec<u32>) -> (usize, usize) {
        out.clear();
        let r = self.template.radius_px + band;
        let (mut inside, mut inside_known) = (0, 0);
        let Some((c0, r0, c1, r1)) = self.camera.pixel_box(
            [pose[0] - r, pose[1] - r],
            [pose[0] + r, pose[1] + r],
            0.0,
            self.height_mm,
        ) else {
            return (0, 0);
        };
        let sc = pose[2].sin_cos();
        let w = self.seg.width;
        for row in r0..=r1 {
            for col in c0..=c1 {
                let i = row * w + col;
                if !(self.top[i][0].is_finite() && self.floor[i][0].is_finite()) {
                    continue;
                }
                let (tl, sl) = self.labels(i);
                if tl.is_none() && sl.is_none() {
                    continue;
                }
                let ((st, _), (ss, _)) = self.distances(i, pose, sc);
                if ss < 0.0 {
                    inside += 1;
                    inside_known += usize::from(sl.is_some());
                }
                if (tl.is_some() && st.abs() <= band) || (sl.is_some() && ss.abs() <= band) {
                    out.push(i as u32);
                }
            }
        }
        (inside, inside_known)
    }

    /// Cost, gradient and Gauss–Newton matrix of the label residual at `pose` (ramp `h`),
    /// with the prior toward `prior` (position px; angle scaled by the radius).
    fn normal(
        &self,
        pixels: &[u32],
        pose: [f64; 3],
        h: f64,
        prior: Option<[f64; 3]>,
    ) -> (f64, f64, [[f64; 3]; 3], [f64; 3]) {
        let (s, c) = pose[2].sin_cos();
        let (mut cost, mut sse) = (0.0, 0.0);
        let mut hm = [[0.0; 3]; 3];
        let mut g = [0.0; 3];
        for &i in pixels {
            let i = i as usize;
            let (tl, sl) = self.labels(i);
            let ((st, bt), (ss, bs)) = self.distances(i, pose, (s, c));
            for (label, sd, b) in [(tl, st, bt), (sl, ss, bs)] {
                let Some(label) = label else { continue };
                let (p, dp) = ramp(-sd, h);
                let r = p - label;
                cost += r * r;
                sse += r * r;
                if dp == 0.0 {
                    continue;
                }
                let gs = self.template.sample(b).grad_sd;
                // d(sd)/d(pose): position −R(θ)g, angle g·(b_y, −b_x); d(p) = −dp·d(sd).
                let dsd = [
                    -(c * gs[0] - s * gs[1]),
                    -(s * gs[0] + c * gs[1]),
                    gs[0] * b[1] - gs[1] * b[0],
                ];
                let j = dsd.map(|v| -dp * v);
                for a in 0..3 {
                    g[a] += j[a] * r;
                    for bb in 0..3 {
                        hm[a][bb] += j[a] * j[bb];
                    }
                }
            }
        }
        if let Some(pr) = prior {
            let rad = self.template.radius_px;
            let w = [PRIOR_WEIGHT, PRIOR_WEIGHT, PRIOR_WEIGHT * rad * rad];
            for a in 0..3 {
                let e = pose[a] - pr[a];
                cost += w[a] * e * e;
                g[a] += w[a] * e;
                hm[a][a] += w[a];
            }
        }
        (cost, sse, hm, g)
    }

    /// Refines `pose0` through ramps of `stages` half widths (in pitches, widest first),
    /// pulled weakly toward `prior`.
    pub fn refine(&self, pose0: [f64; 3], stages: &[f64], prior: Option<[f64; 3]>) -> TopFit {
        let mut pose = pose0;
        let mut pixels = Vec::new();
        let mut fit = TopFit {
            pose,
            rms: f64::INFINITY,
            visible: 0.0,
            pixels: 0,
        };
        for &stage in stages {
            let pitch = self.pitch(pose);
            let h = stage * pitch;
            let band = h + pitch;
            for _repeat in 0..2 {
                let start = pose;
                self.pixel_set(pose, band, &mut pixels);
                if pixels.len() < 4 {
                    return fit;
                }
                let (mut cost, mut sse, mut hm, mut g) = self.normal(&pixels, pose, h, prior);
                let mut lambda = 1e-3;
                for _ in 0..10 {
                    let mut accepted = false;
                    for _ in 0..6 {
                        let mut m = hm;
                        for a in 0..3 {
                            m[a][a] += lambda * hm[a][a].max(1e-9) + 1e-12;
                        }
                        let Some(delta) = solve3(m, g) else { break };
                        let cand = [pose[0] - delta[0], pose[1] - delta[1], pose[2] - delta[2]];
                        let (cc, cs, ch, cg) = self.normal(&pixels, cand, h, prior);
                        if cc <= cost {
                            let small = delta[0].abs() + delta[1].abs() < 0.01
                                && delta[2].abs() * self.template.radius_px < 0.01;
                            pose = cand;
                            (cost, sse, hm, g) = (cc, cs, ch, cg);
                            lambda = (lambda * 0.3).max(1e-7);
                            accepted = !small;
                            break;
                        }
                        lambda *= 8.0;
                    }
                    if !accepted {
                        break;
                    }
                }
                fit.pose = pose;
                fit.rms = (sse / (2 * pixels.len()) as f64).sqrt();
                fit.pixels = pixels.len();
                let moved = (pose[0] - start[0]).hypot(pose[1] - start[1])
                    + (pose[2] - start[2]).abs() * self.template.radius_px;
                if moved < 0.5 * pitch {
                    break;
                }
            }
        }
        let mut scratch = Vec::new();
        let (inside, known) = self.pixel_set(fit.pose, 0.0, &mut scratch);
        fit.visible = known as f64 / inside.max(1) as f64;
        fit
    }

    /// Top-face pixels' top-plane points.
    fn top_points(&self) -> Vec<Point> {
        self.seg
            .class
            .iter()
            .zip(self.top)
            .filter(|(c, q)| **c == PixelClass::BlockTop && q[0].is_finite())
            .map(|(_, q)| *q)
            .collect()
    }

    /// Number of top-face pixels in the frame.
    pub fn top_pixels(&self) -> usize {
        self.seg
            .class
            .iter()
            .filter(|c| **c == PixelClass::BlockTop)
            .count()
    }

    /// Global search: 72 angles with the template's centroid on the top-face pixels'
    /// centroid, the `keep` best local minima refined through the whole schedule.
    pub fn global_search(&self, keep: usize) -> Vec<TopFit> {
        let pts = self.top_points();
        if pts.len() < 3 {
            return Vec::new();
        }
        let n = pts.len() as f64;
        let m = [
            pts.iter().map(|p| p[0]).sum::<f64>() / n,
            pts.iter().map(|p| p[1]).sum::<f64>() / n,
        ];
        let cb = self.template.centroid_px;
        let steps = 72;
        let mut pixels = Vec::new();
        let scores: Vec<([f64; 3], f64)> = (0..steps)
            .map(|k| {
                let th = std::f64::consts::TAU * k as f64 / steps as f64;
                let (s, c) = th.sin_cos();
                let pose = [
                    m[0] - (c * cb[0] - s * cb[1]),
                    m[1] - (s * cb[0] + c * cb[1]),
                    th,
                ];
                let pitch = self.pitch(pose);
                let h = 2.0 * pitch;
                self.pixel_set(pose, h + pitch, &mut pixels);
                let (_, sse, _, _) = self.normal(&pixels, pose, h, None);
                (pose, sse / pixels.len().max(1) as f64)
            })
            .collect();
        let mut minima: Vec<&([f64; 3], f64)> = (0..steps)
            .filter(|&k| {
                let (a, b) = (scores[(k + steps - 1) % steps].1, scores[(k + 1) % steps].1);
                scores[k].1 <= a && scores[k].1 <= b
            })
            .map(|k| &scores[k])
            .collect();
        minima.sort_by(|a, b| a.1.total_cmp(&b.1));
        minima
            .iter()
            .take(keep)
            .map(|(p, _)| self.refine(*p, &SEARCH_STAGES, None))
            .collect()
    }
}

/// How far beyond the rails' inner faces a fitted outline may reach, px. Measured on the
/// UR5e's accuracy frames (`tests/perception_arms.rs`): true poses of blocks pressed against
/// a rail reach up to 6 px beyond its inner face (contact softness, tilts up to 5°), while
/// the flat block's fits of the same frames reached 11–17 px beyond.
pub const RAIL_ALLOWANCE_PX: f64 = 6.0;

/// `pose` translated the least that keeps the block's outline within [`RAIL_ALLOWANCE_PX`]
/// of the rails' inner faces: the rails (higher than the block) hold it, and a fit beyond
/// them is the one view's ambiguity between a top face lifted by a tilt against a rail and
/// one farther away (the ray's planar point moves with its height). An outline wider than
/// the arena is left alone.
pub fn inside_rails(template: &ShapeTemplate, pose: [f64; 3]) -> [f64; 3] {
    let (s, c) = pose[2].sin_cos();
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    for b in &template.exterior {
        let w = [c * b[0] - s * b[1], s * b[0] + c * b[1]];
        for k in 0..2 {
            lo[k] = lo[k].min(pose[k] + w[k]);
            hi[k] = hi[k].max(pose[k] + w[k]);
        }
    }
    let (wall_lo, wall_hi) = (
        WALL_INNER[0] - RAIL_ALLOWANCE_PX,
        WALL_INNER[1] + RAIL_ALLOWANCE_PX,
    );
    let mut out = pose;
    for k in 0..2 {
        let (under, over) = ((wall_lo - lo[k]).max(0.0), (hi[k] - wall_hi).max(0.0));
        if under > 0.0 && over > 0.0 {
            continue;
        }
        out[k] += under - over;
    }
    out
}

/// Ramp half widths (in pitches) of a fit from a far start.
pub const SEARCH_STAGES: [f64; 4] = [2.0, 1.0, 0.6, 0.4];
/// Ramp half widths (in pitches) of a fit warm-started from the prediction.
pub const WARM_STAGES: [f64; 2] = [0.8, 0.4];

/// The tip fit of one frame.
#[derive(Debug, Clone, Copy)]
pub struct TipProblem<'a> {
    /// The classified frame.
    pub seg: &'a ArmSegmentation,
    /// The camera.
    pub camera: &'a PerspectiveCamera,
    /// Each pixel's ray on the tip's top plane, arena px.
    pub upper: &'a [Point],
    /// Each pixel's ray on the tip's bottom plane, arena px.
    pub lower: &'a [Point],
    /// The tip's radius, px.
    pub radius_px: f64,
}

/// Distance from `c` to the segment `a..b` and its gradient in `c`.
#[inline]
fn segment_distance(c: Point, a: Point, b: Point) -> (f64, Point) {
    let ab = [b[0] - a[0], b[1] - a[1]];
    let l2 = ab[0] * ab[0] + ab[1] * ab[1];
    let t = if l2 > 0.0 {
        (((c[0] - a[0]) * ab[0] + (c[1] - a[1]) * ab[1]) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let q = [a[0] + t * ab[0], a[1] + t * ab[1]];
    let d = [c[0] - q[0], c[1] - q[1]];
    let n = d[0].hypot(d[1]);
    if n > 1e-9 {
        (n, [d[0] / n, d[1] / n])
    } else {
        (0.0, [0.0, 0.0])
    }
}

/// A fitted tip.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TipFit {
    /// Centre, arena px.
    pub position_px: Point,
    /// Tip pixels near the fit.
    pub pixels: usize,
    /// RMS label residual (0..1).
    pub rms: f64,
}

impl TipProblem<'_> {
    /// Tip pixels' mid-plane points.
    fn tip_points(&self) -> Vec<Point> {
        self.seg
            .class
            .iter()
            .enumerate()
            .filter(|(i, c)| **c == PixelClass::Tip && self.upper[*i][0].is_finite())
            .map(|(i, _)| {
                let (a, b) = (self.upper[i], self.lower[i]);
                [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0]
            })
            .collect()
    }

    /// Fits the tip near `guess` (the prediction; without one, the tip pixels' centroid),
    /// `None` when fewer than two tip pixels are near.
    pub fn fit(&self, guess: Option<Point>) -> Option<TipFit> {
        let pts = self.tip_points();
        let start = match guess {
            Some(g) => {
                // Only the tip pixels near the prediction count (a second blue blob is not it).
                let near: Vec<&Point> = pts
                    .iter()
                    .filter(|p| (p[0] - g[0]).hypot(p[1] - g[1]) < 4.0 * self.radius_px + 40.0)
                    .collect();
                if near.len() < 2 {
                    return None;
                }
                let n = near.len() as f64;
                [
                    near.iter().map(|p| p[0]).sum::<f64>() / n,
                    near.iter().map(|p| p[1]).sum::<f64>() / n,
                ]
            }
            None => {
                if pts.len() < 2 {
                    return None;
                }
                let n = pts.len() as f64;
                [
                    pts.iter().map(|p| p[0]).sum::<f64>() / n,
                    pts.iter().map(|p| p[1]).sum::<f64>() / n,
                ]
            }
        };
        let mut c = start;
        let mut last = None;
        for stage in [1.0, 0.6, 0.4] {
            let pitch = self
                .camera
                .pitch_px(c, TIP_BOTTOM_MM + TIP_THICKNESS_MM)
                .clamp(1.0, 50.0);
            let h = stage * pitch;
            let reach = self.radius_px + h + 2.0 * pitch;
            let (c0, r0, c1, r1) = self.camera.pixel_box(
                [c[0] - reach, c[1] - reach],
                [c[0] + reach, c[1] + reach],
                TIP_BOTTOM_MM,
                TIP_BOTTOM_MM + TIP_THICKNESS_MM,
            )?;
            let w = self.seg.width;
            let set: Vec<(usize, f64)> = (r0..=r1)
                .flat_map(|row| (c0..=c1).map(move |col| row * w + col))
                .filter_map(|i| {
                    let l = tip_label(self.seg.class[i])?;
                    self.upper[i][0].is_finite().then_some((i, l))
                })
                .collect();
            let ones = set.iter().filter(|s| s.1 > 0.5).count();
            if ones < 2 {
                return None;
            }
            let eval = |c: Point| {
                let (mut sse, mut g, mut hm) = (0.0, [0.0; 2], [[0.0; 2]; 2]);
                for &(i, l) in &set {
                    let (d, gd) = segment_distance(c, self.upper[i], self.lower[i]);
                    let (p, dp) = ramp(self.radius_px - d, h);
                    let r = p - l;
                    sse += r * r;
                    let j = [-dp * gd[0], -dp * gd[1]];
                    for a in 0..2 {
                        g[a] += j[a] * r;
                        for b in 0..2 {
                            hm[a][b] += j[a] * j[b];
                        }
                    }
                }
                (sse, g, hm)
            };
            let (mut sse, mut g, mut hm) = eval(c);
            let mut lambda = 1e-3;
            for _ in 0..20 {
                let mut accepted = false;
                for _ in 0..6 {
                    let m00 = hm[0][0] * (1.0 + lambda) + 1e-9;
                    let m11 = hm[1][1] * (1.0 + lambda) + 1e-9;
                    let det = m00 * m11 - hm[0][1] * hm[1][0];
                    if det.abs() < 1e-15 {
                        break;
                    }
                    let dx = (m11 * g[0] - hm[0][1] * g[1]) / det;
                    let dy = (m00 * g[1] - hm[1][0] * g[0]) / det;
                    let cand = [c[0] - dx, c[1] - dy];
                    let (cs, cg, ch) = eval(cand);
                    if cs <= sse {
                        accepted = dx.abs() + dy.abs() > 0.01;
                        c = cand;
                        (sse, g, hm) = (cs, cg, ch);
                        lambda = (lambda * 0.3).max(1e-7);
                        break;
                    }
                    lambda *= 8.0;
                }
                if !accepted {
                    break;
                }
            }
            last = Some(TipFit {
                position_px: c,
                pixels: ones,
                rms: (sse / set.len().max(1) as f64).sqrt(),
            });
        }
        last
    }
}
