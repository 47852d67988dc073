//! diffusion_policy's 9 block keypoints, for the T and for every letter.
//!
//! diffusion_policy (`PymunkKeypointManager.create_from_pusht_env`) picks the T's keypoints
//! once: it rasterises the block at pose (256, 300, 0) in a 512×512 image, takes the pixels
//! it covers in body coordinates (pixel index minus the body position), draws a first
//! pixel with `np.random.default_rng(0).choice(n)`, adds 8 more by farthest-point sampling
//! (Euclidean, first maximum wins), then adds `rng.uniform(0, 1, size=(9, 2))`. The
//! keypoint observation is those body-frame points moved to the block's pose
//! (`R(θ)·p + position`, skimage's `AffineTransform(translation, rotation)`).
//!
//! pushbench does the same with the same generator (numpy's `default_rng` bit for bit) for
//! every block, with one documented difference: the covered pixels are those whose index
//! point `(x, y)` lies inside the exact block footprint (holes excluded), instead of
//! pygame's drawn mask, which adds an outline. So the T's keypoints are the same kind of
//! points as diffusion_policy's but not bit-identical to them. Letters are placed at
//! (256, 256, 0) (their origin is their area centroid), the T at (256, 300, 0).

use std::sync::OnceLock;

use pushbench_planar::polygon::point_in_polygon;
use pushbench_sim::block::BlockGeometry;
use pushbench_sim::env::Task;
use pushbench_sim::geometry::Point;
use pushbench_sim::rng::NumpyRng;

/// Number of block keypoints (diffusion_policy's `n_block_kps`).
pub const N_KEYPOINTS: usize = 9;

/// The body-frame keypoints of a block.
pub type LocalKeypoints = [Point; N_KEYPOINTS];

/// The body-frame keypoints of a task's block (computed once per task, then cached).
pub fn local_keypoints(task: Task) -> Result<&'static LocalKeypoints, pushbench_sim::SimError> {
    static TEE: OnceLock<LocalKeypoints> = OnceLock::new();
    static LETTERS: [OnceLock<LocalKeypoints>; 26] = [const { OnceLock::new() }; 26];
    let block = pushbench_sim::block::for_task(task)?;
    Ok(match task {
        Task::PushT => TEE.get_or_init(|| compute(block, [256.0, 300.0])),
        Task::Alphabet(ch) => {
            let i = (ch as u8 - b'A') as usize;
            LETTERS[i].get_or_init(|| compute(block, [256.0, 256.0]))
        }
    })
}

/// The keypoints in world coordinates for a block pose `(x, y, θ)` (position = body origin).
pub fn world_keypoints(local: &LocalKeypoints, pose: [f64; 3]) -> [Point; N_KEYPOINTS] {
    let (s, c) = pose[2].sin_cos();
    local.map(|p| [c * p[0] - s * p[1] + pose[0], s * p[0] + c * p[1] + pose[1]])
}

fn in_footprint(block: &BlockGeometry, p: Point) -> bool {
    point_in_polygon(p, &block.exterior, &block.holes)
}

fn compute(block: &BlockGeometry, position: Point) -> LocalKeypoints {
    // The covered pixels in row-major order (numpy's boolean-mask order), in body coordinates.
    let mut coords: Vec<Point> = Vec::new();
    for y in 0..512 {
        for x in 0..512 {
            let local = [x as f64 - position[0], y as f64 - position[1]];
            if in_footprint(block, local) {
                coords.push(local);
            }
        }
    }
    let mut rng = NumpyRng::from_seed(0);
    let mut out = [[0.0; 2]; N_KEYPOINTS];
    if coords.is_empty() {
        return out;
    }
    // `rng.choice(n)` is `integers(0, n)`.
    let first = rng.integers(0, coords.len() as i64).unwrap_or(0) as usize;
    out[0] = coords[first];
    let mut min_dist: Vec<f64> = coords.iter().map(|&p| dist(p, out[0])).collect();
    for slot in out.iter_mut().skip(1) {
        let mut best = 0;
        for (i, &d) in min_dist.iter().enumerate() {
            if d > min_dist[best] {
                best = i;
            }
        }
        *slot = coords[best];
        for (d, &p) in min_dist.iter_mut().zip(&coords) {
            *d = d.min(dist(p, coords[best]));
        }
    }
    for p in out.iter_mut() {
        p[0] += rng.uniform(0.0, 1.0);
        p[1] += rng.uniform(0.0, 1.0);
    }
    out
}

fn dist(a: Point, b: Point) -> f64 {
    let dx = a[0] - b[0];
    let dy = a[1] - b[1];
    (dx * dx + dy * dy).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tee_keypoints_lie_on_the_block_and_spread() {
        let kp = local_keypoints(Task::PushT).unwrap();
        let block = pushbench_sim::block::for_task(Task::PushT).unwrap();
        for p in kp {
            // Within one pixel of a covered pixel (the uniform shift is < 1 px).
            let base = [p[0].floor(), p[1].floor()];
            assert!(in_footprint(block, base), "{p:?}");
        }
        let mut min = f64::INFINITY;
        for i in 0..N_KEYPOINTS {
            for j in 0..i {
                min = min.min(dist(kp[i], kp[j]));
            }
        }
        assert!(min > 20.0, "keypoints too close: {min}");
    }

    #[test]
    fn world_keypoints_follow_the_pose() {
        let kp = local_keypoints(Task::Alphabet('B')).unwrap();
        let w = world_keypoints(kp, [100.0, 200.0, std::f64::consts::FRAC_PI_2]);
        assert!((w[0][0] - (100.0 - kp[0][1])).abs() < 1e-9);
        assert!((w[0][1] - (200.0 + kp[0][0])).abs() < 1e-9);
    }
}
