//! What the page shows of a 3-D arm: frames from the world's own renderer (the harness's
//! [`pushbench_harness::World::figure_frame`], the overview camera that shows the whole
//! arm, for the arena view; [`pushbench_harness::World::observation_frame`], the
//! calibrated 96 × 96 camera, beside it) as data URLs of a bounded size, and the overview
//! camera's map from the table to its image, so the page turns the pointer on the picture
//! into the planar action target (px), as in the planar task.
//!
//! The live arena view goes raw ([`rgb_data_url`]): the page copies its bytes onto a canvas
//! at once, where a PNG waited ~15 ms for the browser's image decoder (docs/serve.md,
//! Latency); the small camera frame and Browse's replay frames stay PNG.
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

/// Side of the live arena view (the overview camera), px: 320² RGB is 300 KB raw (400 KB in
/// base64; a PNG would be ~25 KB), at most 12.5 a second.
pub const VIEW_PX: usize = 320;
/// Side of a Browse replay's frames, px (one per replayed state, up to
/// [`MAX_REPLAY_FRAMES`]).
pub const REPLAY_VIEW_PX: usize = 192;
/// Most frames a Browse replay of an arm carries; longer episodes are sampled evenly.
pub const MAX_REPLAY_FRAMES: usize = 120;
/// Largest data URL sent for one frame, bytes (a frame over it is not sent: the page keeps
/// the previous one). 320² RGB stored raw is 307 KB; base64 makes 4/3 of that.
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

/// The prefix of a raw frame's data URL: the image's RGB bytes, row after row, in base64
/// (its size is the scene's; the live view is [`VIEW_PX`] square).
pub const RGB_URL_PREFIX: &str = "data:image/x-rgb8;base64,";

/// A frame's raw RGB bytes as a data URL ([`RGB_URL_PREFIX`]), None when it exceeds
/// [`MAX_FRAME_URL_BYTES`]: no encoding on the server, no image decoder on the page.
pub fn rgb_data_url(img: &Rgb8Image) -> Option<String> {
    let mut url = String::with_capacity(RGB_URL_PREFIX.len() + img.data.len().div_ceil(3) * 4);
    url.push_str(RGB_URL_PREFIX);
    base64::engine::general_purpose::STANDARD.encode_string(&img.data, &mut url);
    (url.len() <= MAX_FRAME_URL_BYTES).then_some(url)
}

/// A frame as a PNG data URL (fast compression: a live frame is encoded in ~1–3 ms), None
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

    /// A 3 × 2 frame of distinct bytes.
    fn small_frame() -> Rgb8Image {
        Rgb8Image {
            width: 3,
            height: 2,
            data: (0..18).map(|i| (i * 13) as u8).collect(),
        }
    }

    #[test]
    fn raw_frames_carry_the_frames_bytes_within_the_bound() {
        let img = small_frame();
        let url = rgb_data_url(&img).unwrap();
        let b64 = url.strip_prefix(RGB_URL_PREFIX).unwrap();
        let back = base64::engine::general_purpose::STANDARD
            .decode(b64)
            .unwrap();
        assert_eq!(back, img.data);
        // The live view fits; a frame over the bound is not sent.
        let side = |px: usize| Rgb8Image {
            width: px,
            height: px,
            data: vec![7; px * px * 3],
        };
        assert!(rgb_data_url(&side(VIEW_PX)).is_some());
        assert!(rgb_data_url(&side(400)).is_none());
    }

    #[test]
    fn frames_become_png_data_urls_that_decode_to_the_frame() {
        let img = small_frame();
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
