//! Block geometry as plain data: what becomes Chipmunk shapes, what coverage and rendering use.

use crate::SimError;
use crate::geometry::Point;
use crate::letters;
use crate::task::Task;

/// The rigid block to push: gym_pusht's T or one Push-Alphabet letter.
///
/// All coordinates are in the body frame, px, y down (screen coordinates). The body origin is
/// the pose that observations report: gym_pusht's local origin for the T, the area centroid
/// for letters.
#[derive(Debug, Clone, PartialEq)]
pub struct BlockGeometry {
    /// Name shown in reports: "T" for the Push-T tee, the capital for a letter.
    pub name: String,
    /// Outer outline, body frame, px.
    pub exterior: Vec<Point>,
    /// Hole outlines, body frame, px (empty for the T).
    pub holes: Vec<Vec<Point>>,
    /// Convex pieces whose union is the polygon, interiors disjoint; each becomes one Chipmunk
    /// poly shape, in this order (contact order decides results at walls).
    pub pieces: Vec<Vec<Point>>,
    /// Mass, kg-equivalent (1 everywhere, as in gym_pusht).
    pub mass: f64,
    /// Moment of inertia about the centre of gravity, mass·px².
    pub moment: f64,
    /// Centre of gravity in the body frame, px.
    pub center_of_gravity: Point,
}

/// The block of a task: gym_pusht's T, or the letter's (errors on a letter outside A–Z).
///
/// The true geometry and mass properties: for the world and the harness. A controller gets
/// them only through the task spec, redacted to its visibility level.
pub fn for_task(task: Task) -> Result<&'static BlockGeometry, SimError> {
    match task {
        Task::PushT => Ok(tee()),
        Task::Alphabet(ch) => letters::letter(ch),
    }
}

/// gym_pusht's T: the bar 120×30 px on top of a 30×90 px stem, scale 30.
///
/// Reproduces `PushTEnv.add_tee`: two boxes in that order, moment `2·moment_for_poly(1,
/// vertices1)` = 3000 (gym_pusht computes `inertia2` from `vertices1` too), centre of gravity
/// (0, 45) (the mean of the two boxes' centroids, not the area centroid).
pub fn tee() -> &'static BlockGeometry {
    static TEE: std::sync::OnceLock<BlockGeometry> = std::sync::OnceLock::new();
    TEE.get_or_init(build_tee)
}

fn build_tee() -> BlockGeometry {
    let scale = 30.0;
    let length = 4.0;
    let vertices1 = vec![
        [-length * scale / 2.0, scale],
        [length * scale / 2.0, scale],
        [length * scale / 2.0, 0.0],
        [-length * scale / 2.0, 0.0],
    ];
    let vertices2 = vec![
        [-scale / 2.0, scale],
        [-scale / 2.0, length * scale],
        [scale / 2.0, length * scale],
        [scale / 2.0, scale],
    ];
    let exterior = vec![
        [-60.0, 0.0],
        [60.0, 0.0],
        [60.0, 30.0],
        [15.0, 30.0],
        [15.0, 120.0],
        [-15.0, 120.0],
        [-15.0, 30.0],
        [-60.0, 30.0],
    ];
    BlockGeometry {
        name: "T".to_string(),
        exterior,
        holes: Vec::new(),
        pieces: vec![vertices1, vertices2],
        mass: 1.0,
        moment: 3000.0,
        center_of_gravity: [0.0, 45.0],
    }
}
