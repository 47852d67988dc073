//! Push-Alphabet environments: the same seeded draws as Push-T, goal coverage, spec redaction,
//! randomized goals.

use pushbench_sim::env::{DEFAULT_GOAL, Env, EnvConfig, Task, WALL_INNER, random_goal};
use pushbench_sim::geometry::transform_point;
use pushbench_sim::letters::LETTERS;
use pushbench_sim::rng::NumpyRng;
use pushbench_sim::spec::{TaskSpec, Visibility};

#[test]
fn alphabet_resets_use_gym_pusht_draws() {
    for &ch in &LETTERS {
        let mut env = Env::new(EnvConfig::benchmark(Task::Alphabet(ch))).unwrap();
        for seed in 0..5u64 {
            let (obs, info) = env.reset(Some(seed));
            let mut rng = NumpyRng::from_seed(u128::from(seed));
            let drawn = pushbench_sim::env::draw_initial_state(&mut rng);
            // The pusher is kinematic with zero velocity: the settling substep leaves it put.
            assert_eq!([obs[0], obs[1]], [drawn[0], drawn[1]]);
            if info.n_contacts == 0 {
                // Origin = centre of mass, so setting the angle does not move the position.
                assert_eq!([obs[2], obs[3]], [drawn[2], drawn[3]], "{ch} seed {seed}");
                let expected = pushbench_sim::env::python_mod(drawn[4], std::f64::consts::TAU);
                assert!((obs[4] - expected).abs() < 1e-12);
            }
            assert_eq!(info.goal_pose, DEFAULT_GOAL);
        }
    }
}

#[test]
fn coverage_is_one_at_the_goal_and_falls_with_offset() {
    for &ch in &LETTERS {
        let mut env = Env::new(EnvConfig::benchmark(Task::Alphabet(ch))).unwrap();
        let [gx, gy, gt] = DEFAULT_GOAL;
        let mut last = f64::INFINITY;
        for dx in [0.0, 3.0, 9.0, 27.0] {
            let (_, info) = env
                .reset_to_state([30.0, 30.0, gx + dx, gy, gt], Some(0))
                .unwrap();
            if dx == 0.0 {
                assert!(
                    (info.coverage - 1.0).abs() < 1e-9,
                    "{ch}: coverage at goal {}",
                    info.coverage
                );
            }
            assert!(
                info.coverage < last,
                "{ch}: coverage not decreasing at dx={dx}"
            );
            last = info.coverage;
        }
    }
}

#[test]
fn alphabet_success_is_at_least_ninety_percent_and_push_t_strictly_above_95() {
    assert!(Task::Alphabet('A').is_success(0.90));
    assert!(!Task::Alphabet('A').is_success(0.8999));
    assert!(!Task::PushT.is_success(0.95));
    assert!(Task::PushT.is_success(0.9500001));
    assert_eq!(Task::Alphabet('Q').default_max_steps(), 720);
    assert_eq!(Task::PushT.default_max_steps(), 300);
}

#[test]
fn unknown_letters_are_errors() {
    for bad in ['a', '1', 'Ä', ' '] {
        assert!(
            Env::new(EnvConfig::benchmark(Task::Alphabet(bad))).is_err(),
            "{bad:?}"
        );
    }
}

#[test]
fn spec_redaction_by_visibility() {
    let full =
        serde_json::to_value(TaskSpec::for_task(Task::Alphabet('B'), Visibility::Full).unwrap())
            .unwrap();
    for key in [
        "task",
        "letter",
        "visibility",
        "goal",
        "success_coverage",
        "max_steps",
        "arena",
        "shape",
        "pusher_radius",
        "mass",
        "moment",
        "center_of_gravity",
        "friction",
        "pd_gains",
        "dt",
        "substeps",
    ] {
        assert!(full.get(key).is_some(), "full spec lacks {key}");
    }
    assert_eq!(full["shape"]["holes"].as_array().unwrap().len(), 2);
    let shape =
        serde_json::to_value(TaskSpec::for_task(Task::Alphabet('B'), Visibility::Shape).unwrap())
            .unwrap();
    assert!(shape.get("shape").is_some() && shape.get("pusher_radius").is_some());
    for key in [
        "mass",
        "moment",
        "center_of_gravity",
        "friction",
        "pd_gains",
        "dt",
        "substeps",
    ] {
        assert!(shape.get(key).is_none(), "shape spec leaks {key}");
    }
    let blind =
        serde_json::to_value(TaskSpec::for_task(Task::Alphabet('B'), Visibility::Blind).unwrap())
            .unwrap();
    for key in ["letter", "shape", "pusher_radius", "mass", "moment"] {
        assert!(blind.get(key).is_none(), "blind spec leaks {key}");
    }
    // Nothing in it names the letter: a name is a lookup away from the shape.
    assert_eq!(blind["task"], "alphabet");
    assert!(!blind.to_string().contains("\"B\""), "{blind}");
    let withheld: TaskSpec = serde_json::from_value(blind.clone()).unwrap();
    withheld.validate().unwrap();
    let mut named = withheld.clone();
    named.letter = Some("B".into());
    let e = named.validate().unwrap_err().to_string();
    assert!(e.contains("blind withholds the letter"), "{e}");
    assert_eq!(shape["letter"], "B", "shape names it");
    for key in ["goal", "success_coverage", "max_steps", "arena"] {
        assert!(
            blind.get(key).is_some(),
            "blind spec lacks the task's {key}"
        );
    }
    let t =
        serde_json::to_value(TaskSpec::for_task(Task::PushT, Visibility::Full).unwrap()).unwrap();
    assert_eq!(t["task"], "push-t");
    assert!(t.get("letter").is_none());
    assert_eq!(t["center_of_gravity"], serde_json::json!([0.0, 45.0]));
    assert_eq!(t["moment"], 3000.0);
    // The JSON round-trips.
    let back: TaskSpec = serde_json::from_value(full.clone()).unwrap();
    assert_eq!(serde_json::to_value(&back).unwrap(), full);
    assert_eq!(back.task().unwrap(), Task::Alphabet('B'));
}

#[test]
fn random_goals_are_deterministic_inside_the_arena_and_varied() {
    let mut seen = Vec::new();
    for &ch in &LETTERS {
        let block = pushbench_sim::block::for_task(Task::Alphabet(ch)).unwrap();
        for seed in 0..10u64 {
            let g = random_goal(block, u128::from(seed));
            assert_eq!(g, random_goal(block, u128::from(seed)));
            for &v in &block.exterior {
                let p = transform_point(g, v);
                assert!(
                    p[0] > WALL_INNER[0] + 39.0 && p[0] < WALL_INNER[1] - 39.0,
                    "{ch} {seed}: {p:?}"
                );
                assert!(
                    p[1] > WALL_INNER[0] + 39.0 && p[1] < WALL_INNER[1] - 39.0,
                    "{ch} {seed}: {p:?}"
                );
            }
            seen.push(g);
        }
    }
    seen.dedup();
    assert!(seen.len() > 200);
    // Through the environment: the goal follows the seed, and the reset draw is gym_pusht's.
    let mut env = Env::new(EnvConfig {
        task: Task::Alphabet('R'),
        random_goal: true,
        max_steps: Some(720),
    })
    .unwrap();
    let (obs_a, info_a) = env.reset(Some(3));
    let (obs_b, info_b) = env.reset(Some(3));
    assert_eq!((obs_a, info_a.goal_pose), (obs_b, info_b.goal_pose));
    assert_ne!(info_a.goal_pose, DEFAULT_GOAL);
    let mut fixed = Env::new(EnvConfig::benchmark(Task::Alphabet('R'))).unwrap();
    assert_eq!(fixed.reset(Some(3)).0, obs_a);
}

#[test]
fn short_soak_stays_finite_for_every_task() {
    let mut rng = NumpyRng::from_seed(77);
    for task in std::iter::once(Task::PushT).chain(LETTERS.iter().map(|&c| Task::Alphabet(c))) {
        let mut env = Env::new(EnvConfig {
            task,
            random_goal: false,
            max_steps: None,
        })
        .unwrap();
        env.reset(Some(1));
        for _ in 0..400 {
            let s = env
                .step([rng.uniform(0.0, 512.0), rng.uniform(0.0, 512.0)])
                .unwrap();
            assert!(s.obs.iter().all(|v| v.is_finite()) && s.info.coverage.is_finite());
            assert!((0.0..=1.0 + 1e-12).contains(&s.info.coverage));
        }
    }
}
