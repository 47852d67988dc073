//! The arms worlds' calibrated perspective camera, from the spec's calibration only.
//!
//! The spec's `camera` gives a pinhole in OpenCV's axes (x right, y down, z forward):
//! intrinsics `fx, fy, cx, cy` (px, for the spec's image size) and the 4 × 4
//! `world_from_camera` in the table frame (m, z up). The renderer samples pixel `(col, row)`
//! at its centre, image point `(col + 0.5, row + 0.5)`. A pixel's ray meets a horizontal plane
//! `z = h` at one point: that is the table-plane homography (one per height) the arm
//! perception uses. Table points map to the planar arena frame (px, y down) as the arms world
//! defines it: 1 px = 1 mm, planar `(x, y)` = table `(256 + 1000 X, 256 − 1000 Y)`.

use pushbench_sim::geometry::Point;
use pushbench_sim::spec::CameraSpec;

use crate::ControlError;

/// Planar arena px of the table frame's origin (the arena centre).
pub const ARENA_CENTRE_PX: f64 = 256.0;
/// Arena px per table metre.
pub const PX_PER_M: f64 = 1000.0;

/// A calibrated pinhole camera at one image size.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PerspectiveCamera {
    /// Image width, px.
    pub width: usize,
    /// Image height, px.
    pub height: usize,
    /// Focal lengths `[fx, fy]`, image px.
    pub focal_px: [f64; 2],
    /// Principal point `[cx, cy]`, image px.
    pub centre_px: [f64; 2],
    /// Rotation camera → table (row-major).
    pub rotation: [[f64; 3]; 3],
    /// Camera centre in the table frame, m.
    pub eye_m: [f64; 3],
}

impl PerspectiveCamera {
    /// The spec's camera for frames of `width` × `height` px: intrinsics scaled from the
    /// spec's size (the same lens at another resolution). Errors on a camera that is not a
    /// rigid pose with positive focal lengths, or a frame of another aspect ratio.
    pub fn from_spec(
        spec: &CameraSpec,
        width: usize,
        height: usize,
    ) -> Result<PerspectiveCamera, ControlError> {
        let bad = |what: &str| ControlError::Invalid(format!("spec camera: {what}"));
        if spec.width == 0 || spec.height == 0 || width == 0 || height == 0 {
            return Err(bad("zero image size"));
        }
        let (sx, sy) = (
            width as f64 / spec.width as f64,
            height as f64 / spec.height as f64,
        );
        if (sx - sy).abs() > 1e-9 * sx {
            return Err(ControlError::Perception(format!(
                "frame is {width}×{height}, the spec's camera is {}×{}",
                spec.width, spec.height
            )));
        }
        let m = &spec.world_from_camera;
        let all = [spec.fx, spec.fy, spec.cx, spec.cy];
        if !all.iter().chain(m.iter().flatten()).all(|v| v.is_finite()) {
            return Err(bad("non-finite values"));
        }
        if spec.fx <= 0.0 || spec.fy <= 0.0 {
            return Err(bad("focal lengths must be positive"));
        }
        let rotation = [
            [m[0][0], m[0][1], m[0][2]],
            [m[1][0], m[1][1], m[1][2]],
            [m[2][0], m[2][1], m[2][2]],
        ];
        for a in 0..3 {
            for b in 0..3 {
                let dot: f64 = (0..3).map(|k| rotation[k][a] * rotation[k][b]).sum();
                let want = if a == b { 1.0 } else { 0.0 };
                if (dot - want).abs() > 1e-6 {
                    return Err(bad("world_from_camera is not a rotation"));
                }
            }
        }
        if m[3] != [0.0, 0.0, 0.0, 1.0] {
            return Err(bad("world_from_camera's last row must be 0 0 0 1"));
        }
        Ok(PerspectiveCamera {
            width,
            height,
            focal_px: [spec.fx * sx, spec.fy * sy],
            centre_px: [spec.cx * sx, spec.cy * sy],
            rotation,
            eye_m: [m[0][3], m[1][3], m[2][3]],
        })
    }

    /// The ray through image point `(u, v)` (px, continuous): its direction in the table
    /// frame (not normalised).
    fn ray(&self, u: f64, v: f64) -> [f64; 3] {
        let d = [
            (u - self.centre_px[0]) / self.focal_px[0],
            (v - self.centre_px[1]) / self.focal_px[1],
            1.0,
        ];
        let r = &self.rotation;
        [
            r[0][0] * d[0] + r[0][1] * d[1] + r[0][2] * d[2],
            r[1][0] * d[0] + r[1][1] * d[1] + r[1][2] * d[2],
            r[2][0] * d[0] + r[2][1] * d[1] + r[2][2] * d[2],
        ]
    }

    /// Where the ray through image point `(u, v)` meets the plane `z_mm` above the table, in
    /// planar arena px; `None` when it runs away from the plane.
    pub fn image_to_arena(&self, u: f64, v: f64, z_mm: f64) -> Option<Point> {
        let d = self.ray(u, v);
        let s = (z_mm / PX_PER_M - self.eye_m[2]) / d[2];
        if !(s > 0.0 && s.is_finite()) {
            return None;
        }
        let x = self.eye_m[0] + s * d[0];
        let y = self.eye_m[1] + s * d[1];
        Some([
            ARENA_CENTRE_PX + PX_PER_M * x,
            ARENA_CENTRE_PX - PX_PER_M * y,
        ])
    }

    /// Image point (px, continuous) of the arena point `p` (px) raised `z_mm` above the
    /// table; `None` behind the camera.
    pub fn arena_to_image(&self, p: Point, z_mm: f64) -> Option<[f64; 2]> {
        let w = [
            (p[0] - ARENA_CENTRE_PX) / PX_PER_M - self.eye_m[0],
            (ARENA_CENTRE_PX - p[1]) / PX_PER_M - self.eye_m[1],
            z_mm / PX_PER_M - self.eye_m[2],
        ];
        let r = &self.rotation;
        let c: [f64; 3] = std::array::from_fn(|k| r[0][k] * w[0] + r[1][k] * w[1] + r[2][k] * w[2]);
        if c[2] <= 1e-9 {
            return None;
        }
        Some([
            self.focal_px[0] * c[0] / c[2] + self.centre_px[0],
            self.focal_px[1] * c[1] / c[2] + self.centre_px[1],
        ])
    }

    /// Every pixel centre's ray on the plane `z_mm` (row-major, arena px; NaN where the ray
    /// misses the plane).
    pub fn plane_grid(&self, z_mm: f64) -> Vec<Point> {
        let mut out = Vec::with_capacity(self.width * self.height);
        for row in 0..self.height {
            for col in 0..self.width {
                let p = self.image_to_arena(col as f64 + 0.5, row as f64 + 0.5, z_mm);
                out.push(p.unwrap_or([f64::NAN, f64::NAN]));
            }
        }
        out
    }

    /// Pixel box `(col0, row0, col1, row1)` (inclusive) covering the arena box `lo..hi` (px)
    /// seen at heights `z_lo_mm..z_hi_mm`, clipped to the image; `None` when off-image.
    pub fn pixel_box(
        &self,
        lo: Point,
        hi: Point,
        z_lo_mm: f64,
        z_hi_mm: f64,
    ) -> Option<(usize, usize, usize, usize)> {
        let (mut u0, mut v0, mut u1, mut v1) = (
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        );
        for x in [lo[0], hi[0]] {
            for y in [lo[1], hi[1]] {
                for z in [z_lo_mm, z_hi_mm] {
                    let [u, v] = self.arena_to_image([x, y], z)?;
                    u0 = u0.min(u);
                    v0 = v0.min(v);
                    u1 = u1.max(u);
                    v1 = v1.max(v);
                }
            }
        }
        let (w, h) = (self.width as f64, self.height as f64);
        if u1 < 0.0 || v1 < 0.0 || u0 >= w || v0 >= h {
            return None;
        }
        let c0 = u0.floor().max(0.0) as usize;
        let r0 = v0.floor().max(0.0) as usize;
        let c1 = (u1.ceil().min(w - 1.0)) as usize;
        let r1 = (v1.ceil().min(h - 1.0)) as usize;
        Some((c0, r0, c1, r1))
    }

    /// Arena px per image pixel on the table near arena point `p` (the larger of the two
    /// directions): the resolution the fits' ramps are scaled to.
    pub fn pitch_px(&self, p: Point, z_mm: f64) -> f64 {
        let Some([u, v]) = self.arena_to_image(p, z_mm) else {
            return f64::INFINITY;
        };
        let a = self.image_to_arena(u, v, z_mm);
        let bx = self.image_to_arena(u + 1.0, v, z_mm);
        let by = self.image_to_arena(u, v + 1.0, z_mm);
        match (a, bx, by) {
            (Some(a), Some(bx), Some(by)) => (bx[0] - a[0])
                .hypot(bx[1] - a[1])
                .max((by[0] - a[0]).hypot(by[1] - a[1])),
            _ => f64::INFINITY,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The arms scene's camera at 96 px (eye (0, −0.62, 0.82) m looking at (0, 0.03, 0) m,
    /// fx = fy = 1.3 × width), built by hand from its definition.
    fn scene_camera() -> CameraSpec {
        let eye = [0.0, -0.62, 0.82];
        let at = [0.0, 0.03, 0.0];
        let f: [f64; 3] = std::array::from_fn(|k| at[k] - eye[k]);
        let n = (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt();
        let f = f.map(|v| v / n);
        // right = forward × z, down = forward × right.
        let r = [f[1], -f[0], 0.0];
        let rn = (r[0] * r[0] + r[1] * r[1]).sqrt();
        let r = r.map(|v| v / rn);
        let d = [
            f[1] * r[2] - f[2] * r[1],
            f[2] * r[0] - f[0] * r[2],
            f[0] * r[1] - f[1] * r[0],
        ];
        let m = [
            [r[0], d[0], f[0], eye[0]],
            [r[1], d[1], f[1], eye[1]],
            [r[2], d[2], f[2], eye[2]],
            [0.0, 0.0, 0.0, 1.0],
        ];
        CameraSpec {
            width: 96,
            height: 96,
            fx: 124.8,
            fy: 124.8,
            cx: 48.0,
            cy: 48.0,
            world_from_camera: m,
        }
    }

    #[test]
    fn plane_maps_invert_each_other_at_every_height() {
        let cam = PerspectiveCamera::from_spec(&scene_camera(), 96, 96).unwrap();
        for z in [0.0, 5.0, 15.0, 25.0] {
            for p in [[256.0, 256.0], [40.0, 470.0], [500.0, 12.0]] {
                let [u, v] = cam.arena_to_image(p, z).unwrap();
                let q = cam.image_to_arena(u, v, z).unwrap();
                assert!((q[0] - p[0]).abs() < 1e-9 && (q[1] - p[1]).abs() < 1e-9);
            }
        }
        // The optical axis goes through the look-at point (0, 0.03, 0) m: planar (256, 226).
        let c = cam.image_to_arena(48.0, 48.0, 0.0).unwrap();
        assert!(
            (c[0] - 256.0).abs() < 1e-9 && (c[1] - 226.0).abs() < 1e-9,
            "{c:?}"
        );
        // Higher planes are seen nearer the camera: a block top at 25 mm under the same pixel
        // lies toward the eye (planar +y).
        let top = cam.image_to_arena(48.0, 48.0, 25.0).unwrap();
        assert!(top[1] > c[1]);
    }

    #[test]
    fn a_double_size_frame_scales_the_intrinsics() {
        let spec = scene_camera();
        let small = PerspectiveCamera::from_spec(&spec, 96, 96).unwrap();
        let big = PerspectiveCamera::from_spec(&spec, 192, 192).unwrap();
        let a = small.arena_to_image([100.0, 300.0], 0.0).unwrap();
        let b = big.arena_to_image([100.0, 300.0], 0.0).unwrap();
        assert!((2.0 * a[0] - b[0]).abs() < 1e-9 && (2.0 * a[1] - b[1]).abs() < 1e-9);
        assert!(PerspectiveCamera::from_spec(&spec, 96, 64).is_err());
    }

    #[test]
    fn a_camera_that_is_not_a_rigid_pose_is_rejected() {
        let mut spec = scene_camera();
        spec.world_from_camera[0][0] *= 2.0;
        assert!(PerspectiveCamera::from_spec(&spec, 96, 96).is_err());
        let mut spec = scene_camera();
        spec.fx = -1.0;
        assert!(PerspectiveCamera::from_spec(&spec, 96, 96).is_err());
        let mut spec = scene_camera();
        spec.cy = f64::NAN;
        assert!(PerspectiveCamera::from_spec(&spec, 96, 96).is_err());
    }
}
