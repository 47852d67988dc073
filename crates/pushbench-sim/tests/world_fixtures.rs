//! The Chipmunk world against trajectories recorded from gym_pusht 0.1.8: bit for bit.

use pushbench_sim::block::tee;
use pushbench_sim::coverage::coverage;
use pushbench_sim::world::World;
use serde_json::Value;

fn load(name: &str) -> Value {
    let path = format!("{}/../../fixtures/{name}", env!("CARGO_MANIFEST_DIR"));
    serde_json::from_str(&std::fs::read_to_string(&path).expect("fixture")).expect("json")
}

fn f(v: &Value) -> f64 {
    v.as_f64().expect("number")
}

fn fs(v: &Value) -> Vec<f64> {
    v.as_array().expect("array").iter().map(f).collect()
}

fn goal_pieces(world: &World) -> Vec<Vec<[f64; 2]>> {
    world.goal_pieces([256.0, 256.0, std::f64::consts::FRAC_PI_4])
}

/// Compares the world with one recorded snapshot; positions, velocities and angle exactly.
fn check(world: &World, snap: &Value, what: &str) {
    let pos = world.agent_position();
    let pose = world.block_pose();
    let obs = fs(&snap["obs"]);
    assert_eq!(
        [pos[0], pos[1], pose[0], pose[1]],
        [obs[0], obs[1], obs[2], obs[3]],
        "{what}: positions"
    );
    assert_eq!(pose[2], f(&snap["angle"]), "{what}: angle");
    let av = world.agent_velocity();
    assert_eq!(
        av.to_vec(),
        fs(&snap["agent_vel"]),
        "{what}: agent velocity"
    );
    let bv = world.block_velocity();
    assert_eq!(
        bv.to_vec(),
        fs(&snap["block_vel"]),
        "{what}: block velocity"
    );
    let cov = coverage(&world.block_world_pieces(), &goal_pieces(world));
    assert!(
        (cov - f(&snap["coverage"])).abs() <= 1e-9,
        "{what}: coverage {cov} vs {}",
        snap["coverage"]
    );
    if let Some(kp) = snap.get("keypoints") {
        let ours: Vec<f64> = world.keypoints().iter().flatten().copied().collect();
        assert_eq!(ours, fs(kp), "{what}: keypoints");
    }
}

#[test]
fn resets_match_gym_pusht() {
    let data = load("resets.json");
    let mut worst_cov = 0.0f64;
    for row in data["resets"].as_array().unwrap() {
        let mut world = World::new(tee());
        let s = fs(&row["state"]);
        world.set_state([s[0], s[1], s[2], s[3], s[4]]);
        check(&world, row, &format!("reset seed {}", row["seed"]));
        let cov = coverage(&world.block_world_pieces(), &goal_pieces(&world));
        worst_cov = worst_cov.max((cov - f(&row["coverage"])).abs());
    }
    println!("worst coverage difference over 200 resets: {worst_cov:e}");
}

#[test]
fn trajectories_match_gym_pusht_bit_for_bit() {
    let data = load("trajectories.json");
    let trajs = data["trajectories"].as_array().unwrap();
    assert!(trajs.len() >= 50);
    let (mut steps, mut contact_steps, mut moving_steps) = (0, 0, 0);
    for t in trajs {
        let mut world = World::new(tee());
        let s = fs(&t["state"]);
        world.set_state([s[0], s[1], s[2], s[3], s[4]]);
        check(&world, &t["start"], &format!("traj {} start", t["seed"]));
        for (i, (a, snap)) in t["actions"]
            .as_array()
            .unwrap()
            .iter()
            .zip(t["steps"].as_array().unwrap())
            .enumerate()
        {
            let a = fs(a);
            world.step([a[0], a[1]]);
            check(
                &world,
                snap,
                &format!("traj {} ({}) step {i}", t["seed"], t["kind"]),
            );
            let n_contacts = world.contact_points().div_ceil(1000);
            assert_eq!(
                n_contacts,
                snap["n_contacts"].as_u64().unwrap(),
                "n_contacts"
            );
            contact_steps += n_contacts;
            moving_steps += u64::from(fs(&snap["block_vel"]).iter().any(|v| *v != 0.0));
            steps += 1;
        }
    }
    assert!(steps >= 5000);
    // The fixtures must exercise contact, not just free pusher motion.
    assert!(
        contact_steps > 1000 && moving_steps > 1000,
        "{contact_steps} contact, {moving_steps} moving"
    );
    println!("{steps} steps, {contact_steps} with contacts, {moving_steps} with the block moving");
}

#[test]
fn reset_to_state_matches_gym_pusht() {
    let data = load("trajectories.json");
    for case in data["reset_to_state"].as_array().unwrap() {
        let s = fs(&case["state"]);
        let mut world = World::new(tee());
        world.set_state([s[0], s[1], s[2], s[3], s[4]]);
        check(&world, &case["start"], "reset_to_state start");
        for (a, snap) in case["actions"]
            .as_array()
            .unwrap()
            .iter()
            .zip(case["steps"].as_array().unwrap())
        {
            let a = fs(a);
            world.step([a[0], a[1]]);
            check(&world, snap, "reset_to_state step");
        }
    }
}
