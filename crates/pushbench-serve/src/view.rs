//! What the page shows of a 3-D arm: frames from the world's own renderer (the harness's
//! [`pushbench_harness::World::figure_frame`], the overview camera that shows the whole
//! arm, for the arena view; [`pushbench_harness::World::observation_frame`], the
//! calibrated 96 × 96 camera, beside it) as data URLs of a bounded size, and the overview
//! camera's map from the table to its image, so the page turns the pointer on the picture
//! into the planar action target (px), as in the planar task.
//!
//! PNG it is, for the live view too: fast compression encodes a 320² view in ~0.3 ms to
//! ~25 KB, and the browser decodes it off its main thread within the wait for the next
//! animation frame; raw RGB (300 KB in base64) drew no sooner (docs/serve.md, Latency;
//! `benches/arm_frames.rs`).
//!
//! The planar world is drawn by the page from state ([`crate::scene`]); only the arms need
//! pictures, since a canvas drawing of the plane cannot show an arm.

use base64::Engine;
use image::ImageEncoder;
use image::codecs::png::{CompressionType, FilterType, PngEncoder};
use nalgebra::Point3;
use pushbench_arms::camera::Camera;
use pushbench_arms::frames::planar_to_table;
use pushbench_sim::render::Rgb8Image;
use serde::Serialize;

use crate::episode::CAMERA_SIZE_PX;

/// Side of the live arena view (the overview camera), px: 320² RGB is 300 KB raw, a PNG of
/// ~15–40 KB (the scene is mostly flat colour), at most 12.5 a second.
pub const VIEW_PX: usize = 320;
/// Side of a Browse replay's frames, px (one per replayed state, up to
/// [`MAX_REPLAY_FRAMES`]).
pub const REPLAY_VIEW_PX: usize = 192;
/// Most frames a Browse replay of an arm carries; longer episodes are sampled evenly.
pub const MAX_REPLAY_FRAMES: usize = 120;
/// Largest PNG data URL sent for one frame, bytes (a frame over it is not sent: the page
/// keeps the previous one). 320² RGB stored raw is 307 KB; base64 makes 4/3 of that.
pub const MAX_FRAME_URL_BYTES: usize = 512 * 1024;

/// The overview camera of an arms scene as the page needs it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ArmView {
    /// Side of the view's frames, px.
    pub view_px: usize,
    /// Side of the calibrated camera's frames, px.
    pub camera_px: usize,
    /// The homography from the planar arena (px, on the table top) to the view's image (px),
    /// row-major: `[x y w]ᵀ = H · [u v 1]ᵀ`, image point `(x / w, y / w)`.
    pub table_to_image: [[f64; 3]; 3],
}

impl ArmView {
    /// The live view's overview camera.
    pub fn live() -> ArmView {
        ArmView {
            view_px: VIEW_PX,
            camera_px: CAMERA_SIZE_PX,
            table_to_image: table_homography(&Camera::overview(VIEW_PX, VIEW_PX)),
        }
    }
}

/// The homography from planar px on the table top (z = 0) to `camera`'s image, px.
///
/// A table point is affine in the planar point, the camera frame is an isometry of the table
/// frame, and the pinhole divides by depth: `H = K · [c(1,0) − c(0,0) | c(0,1) − c(0,0) |
/// c(0,0)]`, where `c(u, v)` is the planar point in the camera frame.
pub fn table_homography(camera: &Camera) -> [[f64; 3]; 3] {
    let c = |u: f64, v: f64| {
        let p = planar_to_table([u, v]);
        camera.to_camera(&Point3::new(p[0], p[1], p[2]))
    };
    let o = c(0.0, 0.0);
    let du = c(1.0, 0.0) - o;
    let dv = c(0.0, 1.0) - o;
    let cols = [[du.x, du.y, du.z], [dv.x, dv.y, dv.z], [o.x, o.y, o.z]];
    let k = [
        [camera.fx, 0.0, camera.cx],
        [0.0, camera.fy, camera.cy],
        [0.0, 0.0, 1.0],
    ];
    let mut h = [[0.0; 3]; 3];
    for (r, row) in h.iter_mut().enumerate() {
        for (col, v) in row.iter_mut().enumerate() {
            *v = (0..3).map(|i| k[r][i] * cols[col][i]).sum();
        }
    }
    h
}

/// Applies homography `h` to the planar point `p`, px.
pub fn apply(h: &[[f64; 3]; 3], p: [f64; 2]) -> [f64; 2] {
    let v = [p[0], p[1], 1.0];
    let r: Vec<f64> = h
        .iter()
        .map(|row| row.iter().zip(v).map(|(a, b)| a * b).sum())
        .collect();
    [r[0] / r[2], r[1] / r[2]]
}

/// A frame as a PNG data URL (fast compression: a live view is encoded in ~0.3 ms), None
/// when it cannot be encoded or exceeds [`MAX_FRAME_URL_BYTES`].
pub fn png_data_url(img: &Rgb8Image) -> Option<String> {
    let mut png = Vec::new();
    PngEncoder::new_with_quality(&mut png, CompressionType::Fast, FilterType::Sub)
        .write_image(
            &img.data,
            img.width as u32,
            img.height as u32,
            image::ExtendedColorType::Rgb8,
        )
        .ok()?;
    let url = format!(
        "data:image/png;base64,{}",
        base64::engine::general_purpose::STANDARD.encode(png)
    );
    (url.len() <= MAX_FRAME_URL_BYTES).then_some(url)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_homography_projects_table_points_as_the_camera_does() {
        let cam = Camera::overview(VIEW_PX, VIEW_PX);
        let h = table_homography(&cam);
        for p in [[0.0, 0.0], [256.0, 256.0], [512.0, 40.0], [100.0, 480.0]] {
            let t = planar_to_table(p);
            let want = cam.project_camera(&cam.to_camera(&Point3::new(t[0], t[1], t[2])));
            let got = apply(&h, p);
            assert!(
                (got[0] - want[0]).abs() < 1e-9 && (got[1] - want[1]).abs() < 1e-9,
                "{p:?}: {got:?} vs {want:?}"
            );
        }
        // The arena is in view: its corners land inside the image.
        for p in [[0.0, 0.0], [512.0, 0.0], [0.0, 512.0], [512.0, 512.0]] {
            let q = apply(&h, p);
            assert!((0.0..VIEW_PX as f64).contains(&q[0]), "{p:?} -> {q:?}");
            assert!((0.0..VIEW_PX as f64).contains(&q[1]), "{p:?} -> {q:?}");
        }
    }

    #[test]
    fn frames_become_png_data_urls_that_decode_to_the_frame() {
        let img = Rgb8Image {
            width: 3,
            height: 2,
            data: (0..18).map(|i| (i * 13) as u8).collect(),
        };
        let url = png_data_url(&img).unwrap();
        let b64 = url.strip_prefix("data:image/png;base64,").unwrap();
        let png = base64::engine::general_purpose::STANDARD
            .decode(b64)
            .unwrap();
        let back = image::load_from_memory(&png).unwrap().to_rgb8();
        assert_eq!((back.width(), back.height()), (3, 2));
        assert_eq!(back.into_raw(), img.data);
    }
}
