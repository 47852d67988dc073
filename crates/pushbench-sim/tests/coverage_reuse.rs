//! `Env::step` recomputes coverage only when the block moved; this checks that the value it
//! reports is bit for bit the coverage computed afresh from the world after every step, over
//! random episodes of every task (pushing, resting, sliding along walls).

use pushbench_sim::coverage::{overlap_area, pieces_area};
use pushbench_sim::env::{Env, EnvConfig, Task};
use pushbench_sim::letters::LETTERS;
use pushbench_sim::rng::NumpyRng;

#[test]
fn reported_coverage_is_fresh_coverage_after_every_step() {
    let tasks = std::iter::once(Task::PushT).chain(LETTERS.iter().map(|&c| Task::Alphabet(c)));
    let mut rng = NumpyRng::from_seed(19);
    let (mut steps, mut resting) = (0, 0);
    for (k, task) in tasks.enumerate() {
        let mut env = Env::new(EnvConfig {
            task,
            random_goal: k % 2 == 1,
            max_steps: None,
        })
        .unwrap();
        for episode in 0..3u64 {
            env.reset(Some(episode + 10 * k as u64));
            let mut last_pose = env.world().block_pose();
            for _ in 0..60 {
                // Mostly towards the block (pushes), sometimes anywhere (the block rests).
                let a = if rng.random() < 0.6 {
                    let [bx, by, _] = env.world().block_pose();
                    [bx + rng.uniform(-60.0, 60.0), by + rng.uniform(-60.0, 60.0)]
                } else {
                    [rng.uniform(0.0, 512.0), rng.uniform(0.0, 512.0)]
                };
                let step = env.step(a).unwrap();
                let goal = env.goal_pieces().to_vec();
                let fresh =
                    overlap_area(&goal, &env.world().block_world_pieces()) / pieces_area(&goal);
                assert_eq!(
                    step.info.coverage.to_bits(),
                    fresh.to_bits(),
                    "{task:?}: reported {} fresh {fresh}",
                    step.info.coverage
                );
                let pose = env.world().block_pose();
                if pose == last_pose {
                    resting += 1;
                }
                last_pose = pose;
                steps += 1;
            }
        }
    }
    assert!(
        resting >= 100,
        "only {resting} of {steps} steps left the block at rest"
    );
}
