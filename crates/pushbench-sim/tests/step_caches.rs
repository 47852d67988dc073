//! The caches a step keeps change no result: the coverage's clipping buffers reused across
//! calls, and the libm shortcuts Chipmunk's stepping code is built with
//! (`csrc/chipmunk_math.h`: `pow`, `cos` and `sin` remember their last argument per thread,
//! shared by every space on the thread).

use pushbench_planar::polygon::convex_hull;
use pushbench_sim::coverage::{OverlapScratch, overlap_area, overlap_area_with};
use pushbench_sim::env::{Env, EnvConfig, Step, Task};
use pushbench_sim::geometry::Point;
use pushbench_sim::letters::LETTERS;
use pushbench_sim::rng::NumpyRng;

/// A random convex polygon (3 to 8 hull vertices) within `r` px of `c`.
fn convex(rng: &mut NumpyRng, c: Point, r: f64) -> Vec<Point> {
    loop {
        let n = 3 + (rng.random() * 10.0) as usize;
        let pts: Vec<Point> = (0..n)
            .map(|_| [c[0] + rng.uniform(-r, r), c[1] + rng.uniform(-r, r)])
            .collect();
        let hull = convex_hull(&pts);
        if hull.len() >= 3 {
            return hull;
        }
    }
}

#[test]
fn reused_clipping_buffers_give_the_fresh_bits() {
    let mut rng = NumpyRng::from_seed(1919);
    let mut scratch = OverlapScratch::default();
    let (mut overlapping, mut apart) = (0, 0);
    for _ in 0..5_000 {
        // Piece sets of 1–3 pieces (hulls of 3–8 vertices: odd and even clip pass counts),
        // near each other or not, so the buffers go from large to empty results and back.
        let pieces = |rng: &mut NumpyRng| -> Vec<Vec<Point>> {
            let k = 1 + (rng.random() * 3.0) as usize;
            let c = [rng.uniform(0.0, 120.0), rng.uniform(0.0, 120.0)];
            (0..k)
                .map(|_| {
                    let d = [rng.uniform(-30.0, 30.0), rng.uniform(-30.0, 30.0)];
                    let r = rng.uniform(2.0, 40.0);
                    convex(rng, [c[0] + d[0], c[1] + d[1]], r)
                })
                .collect()
        };
        let a = pieces(&mut rng);
        let b = pieces(&mut rng);
        let fresh = overlap_area(&a, &b);
        let reused = overlap_area_with(&a, &b, &mut scratch);
        assert_eq!(reused.to_bits(), fresh.to_bits(), "{a:?} {b:?}");
        if fresh > 0.0 {
            overlapping += 1;
        } else {
            apart += 1;
        }
    }
    assert!(overlapping > 1_000 && apart > 500, "{overlapping} {apart}");
}

/// Every task (fixed and random goals), each with its own action stream.
fn envs() -> Vec<(Env, NumpyRng)> {
    std::iter::once(Task::PushT)
        .chain(LETTERS.iter().map(|&c| Task::Alphabet(c)))
        .enumerate()
        .map(|(k, task)| {
            let mut env = Env::new(EnvConfig {
                task,
                random_goal: k % 2 == 1,
                max_steps: None,
            })
            .unwrap();
            env.reset(Some(k as u64));
            (env, NumpyRng::from_seed(k as u128 + 500))
        })
        .collect()
}

/// Everything a step reports, as bits.
fn bits(s: &Step) -> Vec<u64> {
    let i = &s.info;
    let mut v: Vec<u64> = s.obs.iter().map(|x| x.to_bits()).collect();
    v.extend(i.vel_agent.iter().chain(&i.block_pose).map(|x| x.to_bits()));
    v.extend([
        s.reward.to_bits(),
        i.coverage.to_bits(),
        i.n_contacts,
        u64::from(i.pushes),
        u64::from(i.escaped),
    ]);
    v
}

/// One step of `env` toward the block (a push) or anywhere (the block rests).
fn random_step(env: &mut Env, rng: &mut NumpyRng) -> Vec<u64> {
    let a = if rng.random() < 0.6 {
        let [bx, by, _] = env.world().block_pose();
        [bx + rng.uniform(-70.0, 70.0), by + rng.uniform(-70.0, 70.0)]
    } else {
        [rng.uniform(0.0, 512.0), rng.uniform(0.0, 512.0)]
    };
    bits(&env.step(a).unwrap())
}

#[test]
fn worlds_stepped_in_turn_on_one_thread_step_as_each_alone() {
    const STEPS: usize = 150;
    // Each world alone, on a thread of its own (a fresh libm memo).
    let mut alone: Vec<std::vec::IntoIter<Vec<u64>>> = envs()
        .into_iter()
        .map(|(mut env, mut rng)| {
            std::thread::spawn(move || {
                (0..STEPS)
                    .map(|_| random_step(&mut env, &mut rng))
                    .collect::<Vec<_>>()
            })
            .join()
            .unwrap()
            .into_iter()
        })
        .collect();
    // All 27 in turn on this thread: every substep's angles and pow arguments follow another
    // world's, so a memo that leaked between spaces would show.
    let mut together = envs();
    let mut resting = 0;
    for t in 0..STEPS {
        for (k, (env, rng)) in together.iter_mut().enumerate() {
            let before = env.world().block_pose();
            let got = random_step(env, rng);
            let want = alone[k].next().unwrap();
            assert_eq!(got, want, "world {k} ({:?}) step {t}", env.task());
            resting += usize::from(env.world().block_pose() == before);
        }
    }
    let total = STEPS * together.len();
    assert!(
        resting > total / 10 && resting < total * 9 / 10,
        "{resting} of {total} steps left the block at rest"
    );
}
