//! The fixed, calibrated camera of the arms scene: a pinhole in OpenCV's convention (camera
//! frame x right, y down, z forward), intrinsics in pixels and the camera's pose in the table
//! frame. It looks at the arena from the near side and above, so the arm reaches in from the
//! image's top as the planar look's y axis runs.

use nalgebra::{Isometry3, Matrix3, Point3, Rotation3, Translation3, UnitQuaternion, Vector3};

/// Camera centre in the table frame, m (in front of the arena's near edge, above the table).
pub const EYE_M: [f64; 3] = [0.0, -0.62, 0.82];
/// The point the optical axis goes through, m (just beyond the arena centre).
pub const LOOK_AT_M: [f64; 3] = [0.0, 0.03, 0.0];
/// Focal length as a share of the image width (fx = fy = this × width): a horizontal
/// field of view of 42°.
pub const FOCAL_PER_WIDTH: f64 = 1.3;

/// The overview camera's centre, m: further back and higher, to show the arm whole.
pub const OVERVIEW_EYE_M: [f64; 3] = [1.15, -0.55, 0.85];
/// The overview camera's target, m.
pub const OVERVIEW_LOOK_AT_M: [f64; 3] = [0.0, 0.15, 0.15];
/// The overview camera's focal length per image width.
pub const OVERVIEW_FOCAL_PER_WIDTH: f64 = 1.1;

/// A calibrated pinhole camera.
#[derive(Debug, Clone, PartialEq)]
pub struct Camera {
    /// Image width, px.
    pub width: usize,
    /// Image height, px.
    pub height: usize,
    /// Focal length along x, px.
    pub fx: f64,
    /// Focal length along y, px.
    pub fy: f64,
    /// Principal point x, px.
    pub cx: f64,
    /// Principal point y, px.
    pub cy: f64,
    /// Camera frame → table frame (m).
    pub world_from_camera: Isometry3<f64>,
}

/// The camera's JSON form for the task spec: intrinsics (px) and the 4 × 4 row-major
/// `world_from_camera` (table frame, m); the spec's own type.
pub use pushbench_sim::spec::CameraSpec;

impl Camera {
    /// The scene's camera at `width` × `height` px: the calibrated one of the spec, which
    /// vision observations come from.
    pub fn scene(width: usize, height: usize) -> Camera {
        Camera::looking(EYE_M, LOOK_AT_M, FOCAL_PER_WIDTH, width, height)
    }

    /// A wider view that shows the whole arm (figures and videos; not an observation).
    pub fn overview(width: usize, height: usize) -> Camera {
        Camera::looking(
            OVERVIEW_EYE_M,
            OVERVIEW_LOOK_AT_M,
            OVERVIEW_FOCAL_PER_WIDTH,
            width,
            height,
        )
    }

    /// A camera at `eye` (m) looking at `at` (m), image x along the table's x, with focal
    /// length `focal_per_width` × width.
    pub fn looking(
        eye: [f64; 3],
        at: [f64; 3],
        focal_per_width: f64,
        width: usize,
        height: usize,
    ) -> Camera {
        let eye = Vector3::from(eye);
        let target = Vector3::from(at);
        let forward = (target - eye).normalize();
        let right = forward.cross(&Vector3::z()).normalize();
        let down = forward.cross(&right);
        let r = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[right, down, forward]));
        let f = focal_per_width * width as f64;
        Camera {
            width,
            height,
            fx: f,
            fy: f,
            cx: width as f64 / 2.0,
            cy: height as f64 / 2.0,
            world_from_camera: Isometry3::from_parts(
                Translation3::from(eye),
                UnitQuaternion::from_rotation_matrix(&r),
            ),
        }
    }

    /// A table point in the camera frame, m.
    pub fn to_camera(&self, p: &Point3<f64>) -> Point3<f64> {
        self.world_from_camera.inverse_transform_point(p)
    }

    /// Pixel coordinates (continuous, px) and depth (m) of a camera-frame point.
    pub fn project_camera(&self, c: &Point3<f64>) -> [f64; 3] {
        [
            self.fx * c.x / c.z + self.cx,
            self.fy * c.y / c.z + self.cy,
            c.z,
        ]
    }

    /// The JSON form.
    pub fn spec(&self) -> CameraSpec {
        let m = self.world_from_camera.to_homogeneous();
        let mut rows = [[0.0; 4]; 4];
        for (r, row) in rows.iter_mut().enumerate() {
            for (c, v) in row.iter_mut().enumerate() {
                *v = m[(r, c)];
            }
        }
        CameraSpec {
            width: self.width,
            height: self.height,
            fx: self.fx,
            fy: self.fy,
            cx: self.cx,
            cy: self.cy,
            world_from_camera: rows,
        }
    }
}
