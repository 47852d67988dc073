//! The environment against gym_pusht 0.1.8: seeded resets, rewards, termination, n_contacts.

use pushbench_sim::env::{Env, EnvConfig, Task};
use serde_json::Value;

fn load(name: &str) -> Value {
    let path = format!("{}/../../fixtures/{name}", env!("CARGO_MANIFEST_DIR"));
    serde_json::from_str(&std::fs::read_to_string(&path).expect("fixture")).expect("json")
}

fn fs(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

fn raw_env() -> Env {
    Env::new(EnvConfig {
        task: Task::PushT,
        random_goal: false,
        max_steps: None,
    })
    .unwrap()
}

#[test]
fn seeded_resets_are_gym_pusht_resets() {
    let data = load("resets.json");
    let mut env = raw_env();
    for row in data["resets"].as_array().unwrap() {
        let seed = row["seed"].as_u64().unwrap();
        let (obs, info) = env.reset(Some(seed));
        assert_eq!(obs.to_vec(), fs(&row["obs"]), "seed {seed}: observation");
        assert_eq!(
            info.n_contacts,
            row["n_contacts"].as_u64().unwrap(),
            "seed {seed}: n_contacts"
        );
        assert!(
            (info.coverage - row["coverage"].as_f64().unwrap()).abs() <= 1e-9,
            "seed {seed}: coverage"
        );
        assert!(!info.is_success);
        assert_eq!(info.pushes, 0);
    }
}

#[test]
fn seedless_resets_continue_the_generator() {
    let data = load("resets.json");
    let mut env = raw_env();
    env.reset(Some(7));
    for expected in data["continued_after_seed_7"].as_array().unwrap() {
        let (obs, _) = env.reset(None);
        let s = fs(expected);
        // The observation is the drawn state after one settling substep: agent exact.
        assert_eq!([obs[0], obs[1]], [s[0], s[1]]);
        assert_eq!(env.world().block_pose()[2], s[4]);
    }
}

#[test]
fn steps_give_gym_pusht_rewards_and_termination() {
    let data = load("trajectories.json");
    let mut env = raw_env();
    let mut terminated_seen = 0;
    for t in data["trajectories"].as_array().unwrap() {
        env.reset(Some(t["seed"].as_u64().unwrap()));
        for (a, snap) in t["actions"]
            .as_array()
            .unwrap()
            .iter()
            .zip(t["steps"].as_array().unwrap())
        {
            let a = fs(a);
            let step = env.step([a[0], a[1]]).unwrap();
            assert_eq!(step.obs.to_vec(), fs(&snap["obs"]));
            let reward = snap["reward"].as_f64().unwrap();
            assert!(
                (step.reward - reward).abs() <= 1e-9,
                "reward {} vs {reward}",
                step.reward
            );
            assert_eq!(step.terminated, snap["terminated"].as_bool().unwrap());
            assert_eq!(step.info.n_contacts, snap["n_contacts"].as_u64().unwrap());
            assert!(!step.truncated);
            terminated_seen += usize::from(step.terminated);
        }
    }
    println!("{terminated_seen} terminated steps");
}

#[test]
fn step_limit_truncates() {
    let mut env = Env::new(EnvConfig::benchmark(Task::PushT)).unwrap();
    env.reset(Some(0));
    let mut last = None;
    for _ in 0..300 {
        last = Some(env.step([256.0, 256.0]).unwrap());
    }
    assert!(last.unwrap().truncated);
}

#[test]
fn bad_actions_are_errors_that_change_nothing() {
    let mut env = raw_env();
    env.reset(Some(3));
    let before = (env.obs(), env.info(), env.steps());
    for bad in [
        [f64::NAN, 1.0],
        [1.0, f64::INFINITY],
        [f64::NEG_INFINITY, 0.0],
        [2.0e6, 0.0],
    ] {
        assert!(env.step(bad).is_err(), "{bad:?} accepted");
        assert_eq!((env.obs(), env.info(), env.steps()), before);
    }
    assert!(
        env.reset_to_state([1.0, 2.0, f64::NAN, 4.0, 0.0], None)
            .is_err()
    );
}

#[test]
fn same_seed_and_actions_give_identical_episodes() {
    let run = || {
        let mut env = raw_env();
        env.reset(Some(42));
        let mut trace = Vec::new();
        let mut rng = pushbench_sim::rng::NumpyRng::from_seed(9);
        for _ in 0..200 {
            let a = [rng.uniform(0.0, 512.0), rng.uniform(0.0, 512.0)];
            let s = env.step(a).unwrap();
            trace.push((s.obs, s.reward, s.info.pushes, s.info.coverage));
        }
        trace
    };
    assert_eq!(run(), run());
}

#[test]
fn ten_thousand_step_soaks_end_where_gym_pusht_ends() {
    let data = load("soaks.json");
    let mut env = raw_env();
    let mut footprint_only = 0;
    for soak in data["soaks"].as_array().unwrap() {
        let seed = soak["seed"].as_u64().unwrap();
        env.reset(Some(seed));
        let mut rng = pushbench_sim::rng::NumpyRng::from_seed(u128::from(1000 + seed));
        let mut escaped_at = None;
        for i in 0..10_000u64 {
            let a = [rng.uniform(0.0, 512.0), rng.uniform(0.0, 512.0)];
            let step = env.step(a).unwrap();
            if step.info.escaped && escaped_at.is_none() {
                escaped_at = Some(i);
            }
        }
        let pose = env.world().block_pose();
        assert_eq!(
            [pose[0], pose[1]].to_vec(),
            fs(&soak["final"]),
            "soak seed {seed}"
        );
        // The fixture's escape step is gym_pusht's footprint (its shapes' vertices placed by
        // pymunk) against the same 2 px tolerance: the first step flagged must be that one.
        assert_eq!(
            escaped_at,
            soak["escaped_at"].as_u64(),
            "soak seed {seed}: first escaped step"
        );
        assert_eq!(env.escaped(), escaped_at.is_some(), "soak seed {seed}");
        footprint_only +=
            u32::from(soak["escaped_at"].is_u64() && soak["cog_escaped_at"].is_null());
    }
    // The fixture holds soaks whose centre of gravity never left while part of the block did:
    // the cases a centre-of-gravity test misses.
    assert!(footprint_only > 0, "no soak distinguishes the definitions");
}

#[test]
fn a_block_partly_through_a_wall_is_escaped_though_its_centre_of_gravity_is_inside() {
    // Issue 15's case: the T at angle π/2 with its origin at x ≈ 538 has its top bar
    // (x ∈ [508, 538]) beyond the right wall's inner face (504) while its centre of gravity
    // (45 px along the stem: x ≈ 493) is inside. reset_to_state turns the block about its
    // centre of gravity (gym_pusht's legacy order), so the state names x = 493.
    let mut env = raw_env();
    let (obs, info) = env
        .reset_to_state(
            [100.0, 100.0, 493.0, 256.0, std::f64::consts::FRAC_PI_2],
            Some(0),
        )
        .unwrap();
    let cog = env
        .world()
        .block_local_to_world(env.block().center_of_gravity);
    assert!(cog[0] < 504.0, "centre of gravity inside: {cog:?}");
    assert!(obs[2] > 530.0, "the top bar is through the wall: {obs:?}");
    assert!(
        info.escaped,
        "top bar beyond the right wall must be flagged"
    );
    let step = env.step([100.0, 100.0]).unwrap();
    assert!(step.info.escaped, "the flag stays for the episode");
}

#[test]
fn the_escape_tolerance_is_two_px_beyond_a_wall_inner_face() {
    use pushbench_sim::env::{ESCAPE_TOLERANCE_PX, WALL_INNER, footprint_escaped};
    assert_eq!(ESCAPE_TOLERANCE_PX, 2.0);
    let square = |x0: f64, y0: f64, side: f64| {
        vec![vec![
            [x0, y0],
            [x0 + side, y0],
            [x0 + side, y0 + side],
            [x0, y0 + side],
        ]]
    };
    // Inside, and touching each face up to exactly 2 px beyond it: not escaped.
    assert!(!footprint_escaped(&square(100.0, 100.0, 50.0)));
    assert!(!footprint_escaped(&square(
        WALL_INNER[1] + 2.0 - 50.0,
        100.0,
        50.0
    )));
    assert!(!footprint_escaped(&square(
        WALL_INNER[0] - 2.0,
        100.0,
        50.0
    )));
    assert!(!footprint_escaped(&square(
        100.0,
        WALL_INNER[0] - 2.0,
        50.0
    )));
    assert!(!footprint_escaped(&square(
        100.0,
        WALL_INNER[1] + 2.0 - 50.0,
        50.0
    )));
    // One vertex a hair more than 2 px beyond any face: escaped.
    let eps = 1e-9;
    assert!(footprint_escaped(&square(
        WALL_INNER[1] + 2.0 + eps - 50.0,
        100.0,
        50.0
    )));
    assert!(footprint_escaped(&square(
        WALL_INNER[0] - 2.0 - eps,
        100.0,
        50.0
    )));
    assert!(footprint_escaped(&square(
        100.0,
        WALL_INNER[0] - 2.0 - eps,
        50.0
    )));
    assert!(footprint_escaped(&square(
        100.0,
        WALL_INNER[1] + 2.0 + eps - 50.0,
        50.0
    )));
    assert!(footprint_escaped(&[vec![[f64::NAN, 100.0]]]));
}

#[test]
fn a_block_outside_the_walls_is_flagged_escaped() {
    let mut env = raw_env();
    let (_, info) = env
        .reset_to_state([100.0, 100.0, 256.0, 256.0, 0.0], Some(0))
        .unwrap();
    assert!(!info.escaped);
    // The T's centre of gravity is 45 px below its origin: origin at y = 480 puts it at 525.
    let (_, info) = env
        .reset_to_state([100.0, 100.0, 256.0, 480.0, 0.0], Some(0))
        .unwrap();
    assert!(info.escaped);
    let step = env.step([100.0, 100.0]).unwrap();
    assert!(step.info.escaped, "the flag stays for the episode");
    let (_, info) = env.reset(Some(0));
    assert!(!info.escaped, "a reset clears it");
}

#[test]
fn a_seeded_reset_overlapping_a_wall_is_not_an_escape() {
    use pushbench_sim::env::wall_penetration_px;
    // gym_pusht's draw for seed 63 puts part of the T more than 2 px inside a wall; with
    // the pusher held still, Chipmunk pushes it out and nothing escapes.
    let mut env = raw_env();
    let (obs, info) = env.reset(Some(63));
    let depth = wall_penetration_px(&env.world().block_world_pieces());
    assert!(
        depth > 2.0,
        "seed 63 should start overlapping a wall: {depth}"
    );
    assert!(!info.escaped);
    for _ in 0..50 {
        assert!(!env.step([obs[0], obs[1]]).unwrap().info.escaped);
    }
    let after = wall_penetration_px(&env.world().block_world_pieces());
    assert!(after <= 2.0, "the wall pushed it out: {after}");
    // The same state given to reset_to_state is escaped at once.
    let state = {
        let mut e = raw_env();
        e.reset(Some(63)).0
    };
    let (_, info) = env.reset_to_state(state, None).unwrap();
    assert_eq!(
        info.escaped,
        wall_penetration_px(&env.world().block_world_pieces()) > 2.0
    );
    assert_eq!(wall_penetration_px(&[vec![[f64::NAN, 0.0]]]), f64::INFINITY);
    assert_eq!(wall_penetration_px(&[vec![[1.0, 300.0]]]), 6.0);
}
