//! What the camera sees of an arms world: the scene's triangles (built once from the MuJoCo
//! model and the block's polygon) posed by the current state, drawn by [`crate::raster`].
//!
//! Static: the table, the arena's white surface, the goal region in the planar look's green,
//! the rails (and the Panda's stand). Moving: every arm geom at MuJoCo's pose, and the block's
//! prisms (from the task's polygon pieces) at the block body's pose: so the arm occludes what
//! it hides, as a real camera sees it.

use std::sync::Arc;

use mujoco_rs::prelude::*;
use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion};
use pushbench_planar::constants::ARENA;
use pushbench_planar::geometry::Point;
use pushbench_sim::block::BlockGeometry;
use pushbench_sim::render::Rgb8Image;

use crate::camera::Camera;
use crate::frames::{planar_to_table, planar_vector_to_table};
use crate::raster::{Canvas, Mesh};
use crate::scene::{ARENA_RGBA, BLOCK_RGBA, GOAL_RGBA, SceneParams};

/// Sides of a tessellated cylinder or capsule.
const SIDES: usize = 16;
/// Heights of the table decals above the table top, m: the arena surface and the goal.
const ARENA_DECAL_M: f64 = 0.0003;
const GOAL_DECAL_M: f64 = 0.0006;

fn rgb(c: [f64; 4]) -> [f64; 3] {
    [c[0], c[1], c[2]]
}

fn pose(pos: [f64; 3], mat: [f64; 9]) -> Isometry3<f64> {
    let r = Rotation3::from_matrix_unchecked(Matrix3::from_row_slice(&mat));
    Isometry3::from_parts(
        Translation3::from(pos),
        UnitQuaternion::from_rotation_matrix(&r),
    )
}

fn geom_mesh(kind: MjtGeomBase, size: [f64; 3], color: [f64; 3]) -> Option<Mesh> {
    match kind {
        MjtGeomBase::mjGEOM_BOX => Some(Mesh::cuboid(size, color)),
        MjtGeomBase::mjGEOM_CYLINDER => Some(Mesh::cylinder(size[0], size[1], SIDES, color)),
        MjtGeomBase::mjGEOM_CAPSULE => Some(Mesh::capsule(size[0], size[1], SIDES, color)),
        MjtGeomBase::mjGEOM_SPHERE => Some(Mesh::capsule(size[0], 0.0, SIDES, color)),
        _ => None,
    }
}

/// The scene's triangles.
#[derive(Debug, Clone)]
pub struct SceneView {
    static_mesh: Mesh,
    goal_mesh: Mesh,
    moving: Vec<(usize, Mesh)>,
    block_body: usize,
    block_mesh: Mesh,
}

impl SceneView {
    /// Builds the triangles of `model` (block body `block_body` drawn from `block`'s pieces).
    pub fn new(
        model: &MjModel,
        block: &BlockGeometry,
        block_body: usize,
        params: &SceneParams,
    ) -> SceneView {
        let mut static_mesh = Mesh::default();
        let mut moving = Vec::new();
        let types = model.geom_type();
        let sizes = model.geom_size();
        let colors = model.geom_rgba();
        let bodies = model.geom_bodyid();
        let pos = model.geom_pos();
        let quat = model.geom_quat();
        for g in 0..types.len() {
            let body = bodies[g] as usize;
            if body == block_body {
                continue;
            }
            let c = colors[g].map(f64::from);
            let Some(mesh) = geom_mesh(types[g], sizes[g], [c[0], c[1], c[2]]) else {
                continue;
            };
            if body == 0 {
                let q = quat[g];
                let p = Isometry3::from_parts(
                    Translation3::from(pos[g]),
                    UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
                        q[0], q[1], q[2], q[3],
                    )),
                );
                static_mesh.tris.extend(mesh.transformed(&p).tris);
            } else {
                moving.push((g, mesh));
            }
        }
        // The arena's white surface inside the rails' outer edges.
        let arena: Vec<[f64; 2]> = [
            [ARENA[0], ARENA[1]],
            [ARENA[2], ARENA[1]],
            [ARENA[2], ARENA[3]],
            [ARENA[0], ARENA[3]],
        ]
        .iter()
        .map(|&p| {
            let t = planar_to_table(p);
            [t[0], t[1]]
        })
        .collect();
        static_mesh
            .tris
            .extend(Mesh::flat(&arena, ARENA_DECAL_M, rgb(ARENA_RGBA)).tris);
        let mut block_mesh = Mesh::default();
        for piece in &block.pieces {
            let poly: Vec<[f64; 2]> = piece.iter().map(|&v| planar_vector_to_table(v)).collect();
            block_mesh
                .tris
                .extend(Mesh::prism(&poly, 0.0, params.block_height_m, rgb(BLOCK_RGBA)).tris);
        }
        SceneView {
            static_mesh,
            goal_mesh: Mesh::default(),
            moving,
            block_body,
            block_mesh,
        }
    }

    /// Sets the goal region: the goal's convex pieces in the planar frame (px).
    pub fn set_goal(&mut self, goal_pieces_px: &[Vec<Point>]) {
        let mut mesh = Mesh::default();
        for piece in goal_pieces_px {
            let poly: Vec<[f64; 2]> = piece
                .iter()
                .map(|&p| {
                    let t = planar_to_table(p);
                    [t[0], t[1]]
                })
                .collect();
            mesh.tris
                .extend(Mesh::flat(&poly, GOAL_DECAL_M, rgb(GOAL_RGBA)).tris);
        }
        self.goal_mesh = mesh;
    }

    /// Draws the current state of `data` as `camera` sees it.
    pub fn draw(&self, data: &MjData<Arc<MjModel>>, camera: &Camera, canvas: &mut Canvas) {
        canvas.clear();
        canvas.draw(camera, &self.static_mesh);
        canvas.draw(camera, &self.goal_mesh);
        let gp = data.geom_xpos();
        let gm = data.geom_xmat();
        for (g, mesh) in &self.moving {
            canvas.draw(camera, &mesh.transformed(&pose(gp[*g], gm[*g])));
        }
        let b = self.block_body;
        canvas.draw(
            camera,
            &self
                .block_mesh
                .transformed(&pose(data.xpos()[b], data.xmat()[b])),
        );
    }

    /// Renders a frame at the camera's size.
    pub fn render(&self, data: &MjData<Arc<MjModel>>, camera: &Camera) -> Rgb8Image {
        let mut canvas = Canvas::new(camera.width, camera.height);
        self.draw(data, camera, &mut canvas);
        canvas.image()
    }
}
