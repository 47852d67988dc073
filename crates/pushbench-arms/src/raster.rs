//! A small deterministic rasteriser: triangles in the table frame, a pinhole camera, a
//! z-buffer and flat Lambert shading from one fixed light. Pure f64 arithmetic in a fixed
//! order, one thread: the same scene gives the same bytes on every run.
//!
//! [`Mesh`] builds the triangles of the primitives the scene uses (boxes, cylinders,
//! capsules, convex prisms, flat polygons); [`Canvas`] draws them.

use nalgebra::{Isometry3, Point3, Vector3};
use pushbench_sim::render::Rgb8Image;

use crate::camera::Camera;

/// Direction toward the light (table frame): above, slightly in front and to the left.
pub const LIGHT_DIR: [f64; 3] = [-0.3, -0.45, 1.0];
/// Ambient share of the shading.
pub const AMBIENT: f64 = 0.45;
/// Background (beyond the table): a light grey, RGB.
pub const BACKGROUND_RGB: [u8; 3] = [226, 228, 232];
/// Nearest depth drawn, m.
const NEAR_M: f64 = 0.02;

/// A triangle with its colour (RGB, 0..1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tri {
    /// Corners.
    pub p: [Point3<f64>; 3],
    /// Colour, RGB 0..1.
    pub rgb: [f64; 3],
}

/// A list of triangles in some frame.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Mesh {
    /// The triangles.
    pub tris: Vec<Tri>,
}

impl Mesh {
    fn push(&mut self, a: Point3<f64>, b: Point3<f64>, c: Point3<f64>, rgb: [f64; 3]) {
        self.tris.push(Tri { p: [a, b, c], rgb });
    }

    /// A box of half extents `h` centred at the origin.
    pub fn cuboid(h: [f64; 3], rgb: [f64; 3]) -> Mesh {
        let mut m = Mesh::default();
        let v = |sx: f64, sy: f64, sz: f64| Point3::new(sx * h[0], sy * h[1], sz * h[2]);
        let faces = [
            [
                v(-1., -1., 1.),
                v(1., -1., 1.),
                v(1., 1., 1.),
                v(-1., 1., 1.),
            ],
            [
                v(-1., -1., -1.),
                v(-1., 1., -1.),
                v(1., 1., -1.),
                v(1., -1., -1.),
            ],
            [
                v(-1., -1., -1.),
                v(1., -1., -1.),
                v(1., -1., 1.),
                v(-1., -1., 1.),
            ],
            [
                v(-1., 1., -1.),
                v(-1., 1., 1.),
                v(1., 1., 1.),
                v(1., 1., -1.),
            ],
            [
                v(-1., -1., -1.),
                v(-1., -1., 1.),
                v(-1., 1., 1.),
                v(-1., 1., -1.),
            ],
            [
                v(1., -1., -1.),
                v(1., 1., -1.),
                v(1., 1., 1.),
                v(1., -1., 1.),
            ],
        ];
        for f in faces {
            m.push(f[0], f[1], f[2], rgb);
            m.push(f[0], f[2], f[3], rgb);
        }
        m
    }

    /// A cylinder of `radius` along z from −`half` to `half`, with caps, `n` sides.
    pub fn cylinder(radius: f64, half: f64, n: usize, rgb: [f64; 3]) -> Mesh {
        let mut m = Mesh::default();
        let ring = |z: f64| -> Vec<Point3<f64>> {
            (0..n)
                .map(|i| {
                    let a = std::f64::consts::TAU * i as f64 / n as f64;
                    Point3::new(radius * a.cos(), radius * a.sin(), z)
                })
                .collect()
        };
        let (lo, hi) = (ring(-half), ring(half));
        for i in 0..n {
            let j = (i + 1) % n;
            m.push(lo[i], lo[j], hi[j], rgb);
            m.push(lo[i], hi[j], hi[i], rgb);
            m.push(Point3::new(0.0, 0.0, half), hi[i], hi[j], rgb);
            m.push(Point3::new(0.0, 0.0, -half), lo[j], lo[i], rgb);
        }
        m
    }

    /// A capsule of `radius` along z, cylinder part from −`half` to `half`.
    pub fn capsule(radius: f64, half: f64, n: usize, rgb: [f64; 3]) -> Mesh {
        let mut m = Mesh::cylinder(radius, half, n, rgb);
        m.tris
            .retain(|t| t.p.iter().all(|p| p.x.abs() + p.y.abs() > 0.0));
        let rings = n / 4;
        for s in [1.0, -1.0] {
            for k in 0..rings {
                let a0 = std::f64::consts::FRAC_PI_2 * k as f64 / rings as f64;
                let a1 = std::f64::consts::FRAC_PI_2 * (k + 1) as f64 / rings as f64;
                let at = |i: usize, a: f64| {
                    let t = std::f64::consts::TAU * i as f64 / n as f64;
                    Point3::new(
                        radius * a.cos() * t.cos(),
                        radius * a.cos() * t.sin(),
                        s * (half + radius * a.sin()),
                    )
                };
                for i in 0..n {
                    let j = (i + 1) % n;
                    m.push(at(i, a0), at(j, a0), at(j, a1), rgb);
                    m.push(at(i, a0), at(j, a1), at(i, a1), rgb);
                }
            }
        }
        m
    }

    /// A convex polygon (table-frame xy, m) extruded from `z0` to `z1`.
    pub fn prism(poly: &[[f64; 2]], z0: f64, z1: f64, rgb: [f64; 3]) -> Mesh {
        let mut m = Mesh::default();
        let n = poly.len();
        let p = |i: usize, z: f64| Point3::new(poly[i][0], poly[i][1], z);
        for i in 1..n.saturating_sub(1) {
            m.push(p(0, z1), p(i, z1), p(i + 1, z1), rgb);
            m.push(p(0, z0), p(i + 1, z0), p(i, z0), rgb);
        }
        for i in 0..n {
            let j = (i + 1) % n;
            m.push(p(i, z0), p(j, z0), p(j, z1), rgb);
            m.push(p(i, z0), p(j, z1), p(i, z1), rgb);
        }
        m
    }

    /// A flat convex polygon at height `z` (a decal on the table).
    pub fn flat(poly: &[[f64; 2]], z: f64, rgb: [f64; 3]) -> Mesh {
        let mut m = Mesh::default();
        for i in 1..poly.len().saturating_sub(1) {
            m.push(
                Point3::new(poly[0][0], poly[0][1], z),
                Point3::new(poly[i][0], poly[i][1], z),
                Point3::new(poly[i + 1][0], poly[i + 1][1], z),
                rgb,
            );
        }
        m
    }

    /// This mesh moved by `pose`.
    pub fn transformed(&self, pose: &Isometry3<f64>) -> Mesh {
        Mesh {
            tris: self
                .tris
                .iter()
                .map(|t| Tri {
                    p: t.p.map(|p| pose * p),
                    rgb: t.rgb,
                })
                .collect(),
        }
    }
}

/// Colour and depth buffers of one frame.
#[derive(Debug, Clone)]
pub struct Canvas {
    width: usize,
    height: usize,
    depth: Vec<f64>,
    rgb: Vec<u8>,
    light: Vector3<f64>,
}

impl Canvas {
    /// A cleared canvas of `width` × `height` px.
    pub fn new(width: usize, height: usize) -> Canvas {
        let mut c = Canvas {
            width,
            height,
            depth: Vec::new(),
            rgb: Vec::new(),
            light: Vector3::from(LIGHT_DIR).normalize(),
        };
        c.clear();
        c
    }

    /// Clears to the background at infinite depth.
    pub fn clear(&mut self) {
        self.depth.clear();
        self.depth.resize(self.width * self.height, f64::INFINITY);
        self.rgb.clear();
        for _ in 0..self.width * self.height {
            self.rgb.extend_from_slice(&BACKGROUND_RGB);
        }
    }

    /// Draws the triangles of a table-frame mesh seen by `camera`.
    pub fn draw(&mut self, camera: &Camera, mesh: &Mesh) {
        for t in &mesh.tris {
            self.draw_tri(camera, t);
        }
    }

    fn shade(&self, t: &Tri, eye: &Point3<f64>) -> [u8; 3] {
        let n = (t.p[1] - t.p[0]).cross(&(t.p[2] - t.p[0]));
        let len = n.norm();
        let mut n = if len > 0.0 { n / len } else { Vector3::z() };
        // Light the side the camera sees.
        if n.dot(&(eye - t.p[0])) < 0.0 {
            n = -n;
        }
        let k = AMBIENT + (1.0 - AMBIENT) * n.dot(&self.light).max(0.0);
        t.rgb
            .map(|c| (c * k * 255.0).round().clamp(0.0, 255.0) as u8)
    }

    fn draw_tri(&mut self, camera: &Camera, t: &Tri) {
        let c = t.p.map(|p| camera.to_camera(&p));
        if c.iter().any(|p| p.z < NEAR_M) {
            return;
        }
        let s = c.map(|p| camera.project_camera(&p));
        let area =
            (s[1][0] - s[0][0]) * (s[2][1] - s[0][1]) - (s[1][1] - s[0][1]) * (s[2][0] - s[0][0]);
        if area.abs() < 1e-12 {
            return;
        }
        let eye = Point3::from(camera.world_from_camera.translation.vector);
        let color = self.shade(t, &eye);
        let min_x = s
            .iter()
            .map(|p| p[0])
            .fold(f64::INFINITY, f64::min)
            .floor()
            .max(0.0) as usize;
        let max_x = s
            .iter()
            .map(|p| p[0])
            .fold(f64::NEG_INFINITY, f64::max)
            .ceil()
            .min(self.width as f64) as usize;
        let min_y = s
            .iter()
            .map(|p| p[1])
            .fold(f64::INFINITY, f64::min)
            .floor()
            .max(0.0) as usize;
        let max_y = s
            .iter()
            .map(|p| p[1])
            .fold(f64::NEG_INFINITY, f64::max)
            .ceil()
            .min(self.height as f64) as usize;
        let inv_z = [1.0 / s[0][2], 1.0 / s[1][2], 1.0 / s[2][2]];
        for y in min_y..max_y {
            let py = y as f64 + 0.5;
            for x in min_x..max_x {
                let px = x as f64 + 0.5;
                let w0 = ((s[1][0] - px) * (s[2][1] - py) - (s[1][1] - py) * (s[2][0] - px)) / area;
                let w1 = ((s[2][0] - px) * (s[0][1] - py) - (s[2][1] - py) * (s[0][0] - px)) / area;
                let w2 = 1.0 - w0 - w1;
                if w0 < 0.0 || w1 < 0.0 || w2 < 0.0 {
                    continue;
                }
                // Perspective-correct depth: 1/z is affine in screen space.
                let z = 1.0 / (w0 * inv_z[0] + w1 * inv_z[1] + w2 * inv_z[2]);
                let i = y * self.width + x;
                if z < self.depth[i] {
                    self.depth[i] = z;
                    self.rgb[i * 3..i * 3 + 3].copy_from_slice(&color);
                }
            }
        }
    }

    /// The colour buffer as an image.
    pub fn image(&self) -> Rgb8Image {
        Rgb8Image::from_raw(self.width, self.height, self.rgb.clone())
            .expect("buffer sized at construction")
    }
}
