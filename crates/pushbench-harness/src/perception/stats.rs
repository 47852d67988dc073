//! Error statistics of perception against ground truth: pose errors modulo a shape's
//! symmetry, their quantiles, and how close a recovered shape is to the true one.

use pushbench_control::perception::template::{ShapeTemplate, angle_diff, exact_sd};

/// Error statistics over a set of frames.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ErrorStats {
    /// Frames.
    pub frames: usize,
    /// Block position error, median, px.
    pub median_px: f64,
    /// Block position error, 99th percentile, px.
    pub p99_px: f64,
    /// Block position error, max, px.
    pub max_px: f64,
    /// Block angle error, median, deg.
    pub median_deg: f64,
    /// Block angle error, 99th percentile, deg.
    pub p99_deg: f64,
    /// Block angle error, max, deg.
    pub max_deg: f64,
    /// Pusher position error, median, px.
    pub pusher_median_px: f64,
    /// Pusher position error, 99th percentile, px.
    pub pusher_p99_px: f64,
}

/// How close a recovered shape is to the true one (both in the body frame).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ShapeQuality {
    /// Area intersection over union.
    pub iou: f64,
    /// Mean distance of the recovered outline from the true one, px.
    pub mean_px: f64,
    /// Largest distance of the recovered outline from the true one, px.
    pub max_px: f64,
    /// Episodes in which recovery failed.
    pub failures: usize,
}

/// The mean quality over episodes (the largest outline distance is the max), with the
/// number of failed recoveries.
pub(crate) fn mean_quality(v: &[ShapeQuality], failures: usize) -> ShapeQuality {
    let n = v.len().max(1) as f64;
    ShapeQuality {
        iou: v.iter().map(|q| q.iou).sum::<f64>() / n,
        mean_px: v.iter().map(|q| q.mean_px).sum::<f64>() / n,
        max_px: v.iter().map(|q| q.max_px).fold(0.0, f64::max),
        failures,
    }
}

/// Compares a recovered template with the true one.
pub fn shape_quality(recovered: &ShapeTemplate, truth: &ShapeTemplate) -> ShapeQuality {
    let mut dists = Vec::new();
    for ring in std::iter::once(&recovered.exterior).chain(&recovered.holes) {
        for i in 0..ring.len() {
            let (a, b) = (ring[i], ring[(i + 1) % ring.len()]);
            for k in 0..4 {
                let t = k as f64 / 4.0;
                let p = [a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t];
                dists.push(exact_sd(&truth.exterior, &truth.holes, p).abs());
            }
        }
    }
    let bb = [
        truth.bbox_px[0].min(recovered.bbox_px[0]) - 2.0,
        truth.bbox_px[1].min(recovered.bbox_px[1]) - 2.0,
        truth.bbox_px[2].max(recovered.bbox_px[2]) + 2.0,
        truth.bbox_px[3].max(recovered.bbox_px[3]) + 2.0,
    ];
    let (mut inter, mut union) = (0usize, 0usize);
    let step = 0.5;
    let mut y = bb[1];
    while y < bb[3] {
        let mut x = bb[0];
        while x < bb[2] {
            let a = truth.sd([x, y]) < 0.0;
            let b = recovered.sd([x, y]) < 0.0;
            inter += usize::from(a && b);
            union += usize::from(a || b);
            x += step;
        }
        y += step;
    }
    ShapeQuality {
        iou: inter as f64 / union.max(1) as f64,
        mean_px: dists.iter().sum::<f64>() / dists.len().max(1) as f64,
        max_px: dists.iter().copied().fold(0.0, f64::max),
        failures: 0,
    }
}

/// Per-frame errors collected for [`ErrorStats`].
#[derive(Default)]
pub(crate) struct Samples {
    pos: Vec<f64>,
    ang: Vec<f64>,
    pusher: Vec<f64>,
}

impl Samples {
    pub(crate) fn push(&mut self, pos: f64, ang_deg: f64, pusher: f64) {
        self.pos.push(pos);
        self.ang.push(ang_deg);
        self.pusher.push(pusher);
    }

    pub(crate) fn extend(&mut self, o: &Samples) {
        self.pos.extend_from_slice(&o.pos);
        self.ang.extend_from_slice(&o.ang);
        self.pusher.extend_from_slice(&o.pusher);
    }

    pub(crate) fn stats(&self) -> ErrorStats {
        let q = |v: &[f64], p: f64| quantile(v, p);
        ErrorStats {
            frames: self.pos.len(),
            median_px: q(&self.pos, 0.5),
            p99_px: q(&self.pos, 0.99),
            max_px: q(&self.pos, 1.0),
            median_deg: q(&self.ang, 0.5),
            p99_deg: q(&self.ang, 0.99),
            max_deg: q(&self.ang, 1.0),
            pusher_median_px: q(&self.pusher, 0.5),
            pusher_p99_px: q(&self.pusher, 0.99),
        }
    }
}

/// Quantile `p` in [0, 1] of `v` (nearest rank); 0 for an empty set.
pub fn quantile(v: &[f64], p: f64) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let k = ((p * s.len() as f64).ceil() as usize).clamp(1, s.len()) - 1;
    s[k]
}

/// Error of an estimate against the truth: (position px, angle deg), comparing modulo the
/// template's true symmetry.
pub fn pose_error(template: &ShapeTemplate, est: [f64; 3], truth: [f64; 3]) -> (f64, f64) {
    pose_error_under(template, est, truth, template.symmetry.order)
}

/// As [`pose_error`], modulo a given symmetry order.
pub fn pose_error_under(
    template: &ShapeTemplate,
    est: [f64; 3],
    truth: [f64; 3],
    order: usize,
) -> (f64, f64) {
    let e = template.equivalent_under(est, truth[2], order);
    (
        (e[0] - truth[0]).hypot(e[1] - truth[1]),
        angle_diff(e[2], truth[2]).abs().to_degrees(),
    )
}
