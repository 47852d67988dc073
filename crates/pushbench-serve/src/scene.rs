//! What the page needs to draw an episode in gym_pusht's look: the fixed geometry once per
//! episode ([`Scene`]), then one small state per step (the 5-value observation). An arm's
//! scene carries the same plan of the task (goal, block, arena) plus its overview camera
//! ([`crate::view::ArmView`]): the page shows the arm's frames and maps the pointer through it.
//!
//! The page places the block by transforming [`BlockView`]'s body-frame polygons with the
//! observed pose (`world = R(θ)·p + (x, y)`, y down), exactly as the world does; the colours
//! are gym_pusht's (goal LightGreen, block LightSlateGray with its lighter face, pusher
//! RoyalBlue, walls LightGray, action cross red).

use pushbench_harness::World;
use pushbench_planar::constants::{PUSHER_RADIUS_PX, WALL_RADIUS_PX, WALLS};
use pushbench_sim::env::Task;
use pushbench_sim::geometry::Point;
use pushbench_sim::render::light_color;
use pushbench_sim::render::{LIGHT_GRAY, LIGHT_GREEN, LIGHT_SLATE_GRAY, MARKER_RED, ROYAL_BLUE};
use pushbench_sim::spec::TaskSpec;
use serde::Serialize;

use crate::episode::EpisodeSettings;
use crate::view::ArmView;

/// The block's polygons in its body frame, px.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BlockView {
    /// Convex pieces (filled with the block's face colour).
    pub pieces: Vec<Vec<Point>>,
    /// Outline rings: each piece for the T (gym_pusht outlines both boxes), the exterior
    /// and holes for a letter.
    pub outlines: Vec<Vec<Point>>,
}

/// gym_pusht's colours, RGB.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Palette {
    /// Goal polygons.
    pub goal: [u8; 3],
    /// Block outline.
    pub block: [u8; 3],
    /// Block face (`light_color` of the block's).
    pub block_face: [u8; 3],
    /// Pusher rim.
    pub pusher: [u8; 3],
    /// Pusher face.
    pub pusher_face: [u8; 3],
    /// Walls.
    pub wall: [u8; 3],
    /// Action cross.
    pub marker: [u8; 3],
}

/// Everything fixed during an episode.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Scene {
    /// `planar`, `franka` or `ur5e`: the page draws the planar world from state and shows
    /// an arm's frames.
    pub embodiment: &'static str,
    /// `nominal`.
    pub world: &'static str,
    /// `push-t` or `alphabet`.
    pub task: &'static str,
    /// The letter of an alphabet task.
    pub letter: Option<char>,
    /// Reset seed.
    pub seed: u64,
    /// Goal pose, px, px, rad.
    pub goal: [f64; 3],
    /// The goal's convex pieces in world coordinates, px.
    pub goal_pieces: Vec<Vec<Point>>,
    /// The block in its body frame.
    pub block: BlockView,
    /// Wall segments, px.
    pub walls: Vec<[Point; 2]>,
    /// Wall radius, px.
    pub wall_radius: f64,
    /// Pusher disc radius, px.
    pub pusher_radius: f64,
    /// The arena drawn, `[x0, y0, x1, y1]` px.
    pub arena: [f64; 4],
    /// Success threshold on coverage.
    pub success_coverage: f64,
    /// Whether success needs coverage strictly above the threshold (Push-T) or at least it.
    pub success_strict: bool,
    /// Step limit.
    pub max_steps: u32,
    /// The task spec under the chosen visibility: what a controller is told.
    pub spec: TaskSpec,
    /// Colours.
    pub palette: Palette,
    /// An arm's overview camera (None for the planar world).
    pub view: Option<ArmView>,
}

fn rgb(c: [u8; 4]) -> [u8; 3] {
    [c[0], c[1], c[2]]
}

fn palette() -> Palette {
    let face = |c: [u8; 3]| rgb(light_color([c[0], c[1], c[2], 255]));
    Palette {
        goal: LIGHT_GREEN,
        block: LIGHT_SLATE_GRAY,
        block_face: face(LIGHT_SLATE_GRAY),
        pusher: ROYAL_BLUE,
        pusher_face: face(ROYAL_BLUE),
        wall: LIGHT_GRAY,
        marker: MARKER_RED,
    }
}

impl Scene {
    /// The scene of `world` (already reset) for an episode set up as `settings`.
    pub fn of(world: &mut World, settings: &EpisodeSettings) -> Result<Scene, String> {
        let task = world.config().task;
        let max_steps = world.config().max_steps.unwrap_or(task.default_max_steps());
        let goal = world.goal();
        let spec = world.spec(settings.visibility).map_err(|e| e.to_string())?;
        let (block, pieces, goal_pieces, view) = match world {
            World::Planar(env) => (
                env.block(),
                env.world().piece_vertices().to_vec(),
                env.goal_pieces().to_vec(),
                None,
            ),
            World::Arm(env) => (
                env.block(),
                env.block().pieces.clone(),
                env.goal_pieces().to_vec(),
                Some(ArmView::live()),
            ),
        };
        let outlines = match task {
            Task::PushT => pieces.clone(),
            Task::Alphabet(_) => std::iter::once(block.exterior.clone())
                .chain(block.holes.iter().cloned())
                .collect(),
        };
        Ok(Scene {
            embodiment: settings.embodiment.name(),
            world: settings.world.name(),
            task: task.kind_name(),
            letter: task.letter(),
            seed: settings.seed,
            goal,
            goal_pieces,
            block: BlockView { pieces, outlines },
            walls: WALLS.iter().map(|&(a, b)| [a, b]).collect(),
            wall_radius: WALL_RADIUS_PX,
            pusher_radius: PUSHER_RADIUS_PX,
            arena: pushbench_sim::env::ARENA,
            success_coverage: task.success_coverage(),
            success_strict: matches!(task, Task::PushT),
            max_steps,
            spec,
            palette: palette(),
            view,
        })
    }
}

/// Places body-frame point `p` at pose `[x, y, θ]` (what the page does with every vertex).
pub fn place(pose: [f64; 3], p: Point) -> Point {
    let (s, c) = pose[2].sin_cos();
    [c * p[0] - s * p[1] + pose[0], s * p[0] + c * p[1] + pose[1]]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::episode::{Mode, WorldKind, make_world};
    use pushbench_control::ObsKind;
    use pushbench_harness::Embodiment;
    use pushbench_sim::spec::Visibility;

    fn settings(task: Task) -> EpisodeSettings {
        EpisodeSettings {
            mode: Mode::Play,
            task,
            seed: 3,
            visibility: Visibility::Full,
            world: WorldKind::Nominal,
            embodiment: Embodiment::Planar,
            controller: "contact".into(),
            obs: ObsKind::State,
            speed: 1,
        }
    }

    /// The streamed observation places the body-frame pieces where the world has them.
    #[test]
    fn observation_pose_places_the_pieces_where_the_world_has_them() {
        for task in [Task::PushT, Task::Alphabet('B'), Task::Alphabet('Q')] {
            let mut world = make_world(task, WorldKind::Nominal, Embodiment::Planar).unwrap();
            world.reset(3).unwrap();
            for _ in 0..5 {
                world.step([300.0, 200.0]).unwrap();
            }
            let scene = Scene::of(&mut world, &settings(task)).unwrap();
            assert!(scene.view.is_none());
            let obs = world.obs();
            let World::Planar(env) = &world else {
                unreachable!()
            };
            let truth = env.world().block_world_pieces();
            assert_eq!(truth.len(), scene.block.pieces.len());
            for (piece, want) in scene.block.pieces.iter().zip(&truth) {
                for (p, w) in piece.iter().zip(want) {
                    let got = place([obs[2], obs[3], obs[4]], *p);
                    assert!((got[0] - w[0]).abs() < 1e-9 && (got[1] - w[1]).abs() < 1e-9);
                }
            }
            assert_eq!(scene.goal_pieces, env.goal_pieces());
            assert_eq!(scene.palette.block_face, [143, 163, 184]);
            assert_eq!(scene.palette.pusher_face, [78, 126, 255]);
        }
    }
}
