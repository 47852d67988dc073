//! The incremental renderer (sampled canvas, cached goal and walls, only what moved
//! redrawn and resampled) against the plain pipeline: every op drawn on a full white 512
//! canvas, `cv2.resize` of all of it, then the marker. Thousands of random states of every
//! task, many with the pusher in contact with the block or the block over a wall, rendered
//! one after another by one environment (so each frame starts from the previous one's
//! caches), at the observation size and at others, must match pixel for pixel.

use pushbench_sim::env::{Env, EnvConfig, Task};
use pushbench_sim::letters::LETTERS;
use pushbench_sim::render::{
    DrawOp, Layers, Renderer, Rgb8Image, draw_action_marker, draw_canvas, resize_linear,
};
use pushbench_sim::rng::NumpyRng;

/// The reference frame: the whole canvas, the whole resize, then the marker.
fn reference(ops: &[DrawOp], size: usize, marker: Option<[f64; 2]>) -> Rgb8Image {
    let mut img = resize_linear(&draw_canvas(ops), size, size);
    if let Some(a) = marker {
        draw_action_marker(&mut img, a);
    }
    img
}

fn differing(a: &Rgb8Image, b: &Rgb8Image) -> usize {
    assert_eq!((a.width, a.height), (b.width, b.height));
    a.data
        .chunks_exact(3)
        .zip(b.data.chunks_exact(3))
        .filter(|(p, q)| p != q)
        .count()
}

/// A random state: the block anywhere in (and a little beyond) the arena, often over a
/// wall; the pusher anywhere, or (half the time) touching or inside the block.
fn random_state(rng: &mut NumpyRng) -> [f64; 5] {
    let bx = rng.uniform(-10.0, 522.0);
    let by = rng.uniform(-10.0, 522.0);
    let angle = rng.uniform(-10.0, 10.0);
    let (ax, ay) = if rng.random() < 0.5 {
        (rng.uniform(-20.0, 532.0), rng.uniform(-20.0, 532.0))
    } else {
        let r = rng.uniform(0.0, 90.0);
        let t = rng.uniform(0.0, std::f64::consts::TAU);
        (bx + r * t.cos(), by + r * t.sin())
    };
    [ax, ay, bx, by, angle]
}

/// Runs `states` random states (each followed by a few random steps) through one
/// environment of `task`, comparing every frame at each of `sizes` with the reference.
/// Returns (frames compared, frames with contact markers, frames whose block overlaps a
/// wall's drawing).
fn check_task(task: Task, states: usize, seed: u128, sizes: &[usize]) -> (usize, usize, usize) {
    let mut rng = NumpyRng::from_seed(seed);
    let random_goal = rng.random() < 0.5;
    let mut env = Env::new(EnvConfig {
        task,
        random_goal,
        max_steps: None,
    })
    .unwrap();
    let (mut frames, mut contacts, mut walls) = (0, 0, 0);
    for i in 0..states {
        env.reset_to_state(random_state(&mut rng), Some(i as u64))
            .unwrap();
        let steps = (rng.random() * 3.0) as usize;
        for step in 0..=steps {
            if step > 0 {
                let a = [rng.uniform(-40.0, 552.0), rng.uniform(-40.0, 552.0)];
                env.step(a).unwrap();
            }
            let ops = env.draw_ops();
            if ops.iter().any(|op| matches!(op, DrawOp::Segment { .. })) {
                contacts += 1;
            }
            if block_near_wall(&ops) {
                walls += 1;
            }
            for &size in sizes {
                let marker = (rng.random() < 0.5).then(|| env.last_action()).flatten();
                let ours = env.frame(size, marker).clone();
                let d = differing(&ours, &reference(&ops, size, marker));
                assert_eq!(
                    d, 0,
                    "{task:?} state {i} step {step} at {size} px (marker {marker:?}): \
                     {d} pixels differ"
                );
                frames += 1;
            }
        }
    }
    (frames, contacts, walls)
}

/// Whether any block op reaches within 8 px of the canvas edge (where the walls are).
fn block_near_wall(ops: &[DrawOp]) -> bool {
    let near = |p: &[f64; 2]| p.iter().any(|&v| !(8.0..=504.0).contains(&v));
    ops.iter().any(|op| match op {
        DrawOp::Polygon { verts, .. } | DrawOp::FilledPolygon { verts, .. } => {
            verts.iter().any(near)
        }
        _ => false,
    })
}

#[test]
fn fast_frames_equal_full_frames_for_every_task() {
    let tasks: Vec<Task> = std::iter::once(Task::PushT)
        .chain(LETTERS.iter().map(|&c| Task::Alphabet(c)))
        .collect();
    let (mut frames, mut contacts, mut walls) = (0, 0, 0);
    for (k, &task) in tasks.iter().enumerate() {
        let states = if task == Task::PushT { 600 } else { 80 };
        let (f, c, w) = check_task(task, states, 1000 + k as u128, &[96]);
        frames += f;
        contacts += c;
        walls += w;
    }
    println!(
        "{frames} frames at 96 px: {contacts} with contacts, {walls} with the block by a wall"
    );
    assert!(frames >= 4000, "only {frames} frames");
    assert!(
        contacts >= 500,
        "only {contacts} frames with contact markers"
    );
    assert!(walls >= 300, "only {walls} frames with the block by a wall");
}

#[test]
fn fast_frames_equal_full_frames_at_other_sizes() {
    // Interleaved sizes share one renderer: 680 is the render() size, 256 an exact halving,
    // 512 a copy, the rest bilinear down and up.
    let sizes = [84, 680, 96, 256, 512, 97, 1];
    for (k, task) in [Task::PushT, Task::Alphabet('B'), Task::Alphabet('W')]
        .into_iter()
        .enumerate()
    {
        check_task(task, 25, 77 + k as u128, &sizes);
    }
}

#[test]
fn flat_frames_from_one_renderer_equal_fresh_ones() {
    // `Renderer::frame` on unrelated op lists one after another (nothing cached matches).
    let mut rng = NumpyRng::from_seed(5);
    let mut renderer = Renderer::new();
    for (k, task) in [Task::PushT, Task::Alphabet('Q')].into_iter().enumerate() {
        let mut env = Env::new(EnvConfig::benchmark(task)).unwrap();
        for i in 0..100 {
            env.reset_to_state(random_state(&mut rng), Some(i + k as u64))
                .unwrap();
            let ops = env.draw_ops();
            let size = if i % 3 == 0 { 680 } else { 96 };
            let ours = renderer.frame(&ops, size, Some([200.0, 300.0]));
            assert_eq!(
                differing(ours, &reference(&ops, size, Some([200.0, 300.0]))),
                0
            );
        }
    }
}

#[test]
fn layers_split_keeps_the_order() {
    let mut env = Env::new(EnvConfig::benchmark(Task::PushT)).unwrap();
    env.reset_to_state([256.0, 300.0, 256.0, 300.0, 0.7], Some(6))
        .unwrap();
    let ops = env.draw_ops();
    for (n_under, n_over) in [(0, 0), (2, 4), (5, 9), (100, 100)] {
        let layers = Layers::split(&ops, n_under, n_over);
        let joined: Vec<&DrawOp> = layers.iter().collect();
        assert_eq!(joined, ops.iter().collect::<Vec<_>>());
        assert!(
            layers
                .top
                .iter()
                .all(|op| matches!(op, DrawOp::Segment { .. }))
        );
    }
    let layers = Layers::split(&ops, 2, 4);
    assert_eq!(layers.under.len(), 2);
    assert!(!layers.top.is_empty(), "the overlap scene has contacts");
    assert!(
        layers
            .over
            .iter()
            .all(|op| matches!(op, DrawOp::FatSegment { .. }))
    );
}
