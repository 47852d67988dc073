//! Perturbed worlds (`pushbench_sim::perturb`): the nominal perturbation is gym_pusht's world
//! bit for bit, draws are reproducible and keep the reset draw, and every physical axis has
//! its physical effect.

use pushbench_planar::pusher::{PusherModel, PusherState};
use pushbench_sim::env::{Env, EnvConfig, Task};
use pushbench_sim::perturb::{Axis, Overrides, Perturbation, WorldChoice, WorldKind};
use pushbench_sim::spec::Visibility;

fn env(task: Task, p: Option<Perturbation>) -> Env {
    let mut e = Env::new(EnvConfig::benchmark(task)).unwrap();
    e.set_perturbation(p);
    e
}

fn with(axis_values: &[(Axis, f64)]) -> Perturbation {
    let mut p = Perturbation::nominal();
    for &(a, v) in axis_values {
        p.set(a, v);
    }
    p
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// A short scripted trajectory: toward the block, then a sweep through it.
fn actions(obs: [f64; 5]) -> Vec<[f64; 2]> {
    let (bx, by) = (obs[2], obs[3]);
    (0..40)
        .map(|i| {
            let t = f64::from(i) / 40.0;
            [bx + 80.0 * (1.0 - 2.0 * t), by + 60.0 * (t * 6.0).sin()]
        })
        .collect()
}

#[test]
fn the_nominal_perturbation_is_gym_pushts_world_bit_for_bit() {
    for task in [Task::PushT, Task::Alphabet('G'), Task::Alphabet('R')] {
        for seed in [0, 7, 63, 150] {
            let mut a = env(task, None);
            let mut b = env(task, Some(Perturbation::nominal()));
            let (oa, ia) = a.reset(Some(seed));
            let (ob, ib) = b.reset(Some(seed));
            assert_eq!(bits(&oa), bits(&ob), "{task:?} seed {seed}");
            assert_eq!(ia, ib);
            for act in actions(oa) {
                let (sa, sb) = (a.step(act).unwrap(), b.step(act).unwrap());
                assert_eq!(bits(&sa.obs), bits(&sb.obs), "{task:?} seed {seed}");
                assert_eq!(sa, sb);
            }
            // The spec too: the nominal values stated, nothing added.
            for vis in [Visibility::Full, Visibility::Shape, Visibility::Blind] {
                assert_eq!(a.task_spec(vis).unwrap(), b.task_spec(vis).unwrap());
            }
        }
    }
    assert_eq!(WorldChoice::nominal().perturbation(3), None);
}

#[test]
fn the_vision_axes_come_last_and_leave_every_earlier_draw_as_it_was() {
    // The first ten axes of seeds 0, 3 and 41 as drawn before the vision axes existed
    // (`rollout --world perturbed`'s first line at commit fbbed7b).
    let before: [(u64, [f64; 10]); 3] = [
        (
            0,
            [
                0.140041793227537,
                1.292948218810258,
                1.0868678284291424,
                0.10152032509018678,
                0.026886228543303883,
                1.1957109899035085,
                1.0068996834083028,
                2.0,
                1.0,
                0.5,
            ],
        ),
        (
            3,
            [
                0.004040746335290107,
                5.081110302204189,
                0.8906195161344422,
                0.29077003454443323,
                0.04732828981754389,
                1.2228385056869713,
                0.9927806989516593,
                2.0,
                1.0,
                0.5,
            ],
        ),
        (
            41,
            [
                0.0848657740317656,
                0.7173605891095677,
                1.2026860606125793,
                0.21981465302400433,
                0.01648000412655692,
                1.0068091034128044,
                1.2869909350278337,
                2.0,
                1.0,
                0.5,
            ],
        ),
    ];
    for (seed, values) in before {
        let p = Perturbation::draw(seed);
        for (axis, want) in Axis::ALL.iter().zip(values) {
            assert_eq!(
                p.get(*axis).to_bits(),
                want.to_bits(),
                "{} at seed {seed}",
                axis.name()
            );
        }
        let vision: Vec<&str> = Axis::VISION.iter().map(|a| a.name()).collect();
        assert_eq!(
            vision,
            [
                "camera_shift_x_px",
                "camera_shift_y_px",
                "camera_scale",
                "brightness_levels",
                "color_gain_r",
                "color_gain_g",
                "color_gain_b",
                "image_noise_levels"
            ],
            "the vision axes, the last ones"
        );
        assert!(!p.camera_is_nominal(), "seed {seed} draws a camera");
        assert_eq!(p.image_noise_levels, 3.0, "fixed, not drawn");
    }
    assert!(Perturbation::nominal().camera_is_nominal());
}

#[test]
fn a_draw_is_reproducible_differs_across_seeds_and_stays_in_range() {
    assert_eq!(Perturbation::draw(5), Perturbation::draw(5));
    assert_ne!(Perturbation::draw(5), Perturbation::draw(6));
    let mut latencies = [0usize; 3];
    for seed in 0..300 {
        let p = Perturbation::draw(seed);
        for axis in Axis::ALL {
            let info = axis.info();
            let v = p.get(axis);
            assert!(
                (info.draw[0]..=info.draw[1]).contains(&v),
                "{} = {v} at seed {seed}",
                info.name
            );
            assert_eq!(axis.check(v), Ok(v));
        }
        latencies[p.latency_steps as usize] += 1;
    }
    assert!(latencies.iter().all(|&n| n > 70), "{latencies:?}");
    // Fixing one axis leaves the others' draws alone.
    let fixed = Overrides::parse("pusher_friction=0").unwrap();
    let choice = WorldChoice {
        kind: WorldKind::Perturbed,
        overrides: fixed,
    };
    let p = choice.perturbation(9).unwrap();
    let mut want = Perturbation::draw(9);
    want.pusher_friction = 0.0;
    assert_eq!(p, want);
    // The nominal world with one axis set.
    let choice = WorldChoice {
        kind: WorldKind::Nominal,
        overrides: Overrides::parse("kp_factor=1.2").unwrap(),
    };
    assert_eq!(choice.perturbation(9), Some(with(&[(Axis::KpFactor, 1.2)])));
}

#[test]
fn a_perturbed_reset_keeps_the_nominal_start_state_and_goal() {
    for task in [Task::PushT, Task::Alphabet('B')] {
        for seed in 0..40 {
            let mut a = env(task, None);
            let mut b = env(task, Some(Perturbation::draw(seed)));
            let (oa, ia) = a.reset(Some(seed));
            let (ob, ib) = b.reset(Some(seed));
            assert_eq!(ia.goal_pose, ib.goal_pose);
            if ia.n_contacts > 0 {
                continue; // the settling substep pushed the block: its physics differ
            }
            for k in 0..5 {
                assert!(
                    (oa[k] - ob[k]).abs() < 1e-9,
                    "{task:?} {seed}: {oa:?} {ob:?}"
                );
            }
        }
    }
}

/// The T at (256, 300, 0) and the pusher just below its stem, pushed straight up.
fn push_up(p: Option<Perturbation>, dx_per_step: f64) -> [f64; 3] {
    let mut e = env(Task::PushT, p);
    e.reset_to_state([256.0, 436.0, 256.0, 300.0, 0.0], None)
        .unwrap();
    for _ in 0..4 {
        let a = e.world().agent_position();
        e.step([a[0] + dx_per_step, a[1] - 15.0]).unwrap();
    }
    e.world().block_pose()
}

/// The T at (256, 300, 0) with the pusher just above the middle of its bar's flat top,
/// pressing down while sliding right; returns the centre of gravity's x displacement, px.
fn slide_along_the_bar(p: Option<Perturbation>) -> f64 {
    let mut e = env(Task::PushT, p);
    e.reset_to_state([246.0, 284.0, 256.0, 300.0, 0.0], None)
        .unwrap();
    let cog_x = |e: &Env| {
        let [x, _, a] = e.world().block_pose();
        x + (-a.sin() * 45.0)
    };
    let before = cog_x(&e);
    for _ in 0..4 {
        let a = e.world().agent_position();
        e.step([a[0] + 6.0, a[1] + 10.0]).unwrap();
    }
    cog_x(&e) - before
}

#[test]
fn friction_drags_the_block_along_a_sliding_contact() {
    // Without friction the contact force is normal to the flat face (vertical): the centre
    // of gravity does not move sideways. With μ = 0.6 the sliding disc drags it along.
    let free = slide_along_the_bar(None);
    let rough = slide_along_the_bar(Some(with(&[(Axis::PusherFriction, 0.6)])));
    assert!(
        free.abs() < 0.5,
        "frictionless contact moved the block sideways: {free}"
    );
    assert!(
        rough > 2.0,
        "friction did not drag the block: {free} vs {rough}"
    );
}

#[test]
fn a_moved_centre_of_gravity_turns_a_centred_push() {
    let centred = push_up(None, 0.0);
    assert!(centred[2].abs() < 1e-6, "{centred:?}");
    // 15% of the T's 120 px width to the right: the push line passes left of the CoG, and the
    // block turns clockwise on screen (torque r × F = (−18, 75) × (0, −f) = 18·f > 0, y down).
    let right = with(&[(Axis::CogOffsetFrac, 0.15), (Axis::CogOffsetAngleRad, 0.0)]);
    let m = right.mass_properties(pushbench_sim::block::tee());
    assert_eq!(m.center_of_gravity, [18.0, 45.0]);
    assert_eq!(m.moment, 3000.0 + 18.0 * 18.0);
    assert_eq!(m.mass, 1.0);
    let turned = push_up(Some(right), 0.0);
    assert!(turned[2] > 0.01, "{turned:?}");
    let left = with(&[
        (Axis::CogOffsetFrac, 0.15),
        (Axis::CogOffsetAngleRad, std::f64::consts::PI),
    ]);
    let other = push_up(Some(left), 0.0);
    assert!(other[2] < -0.01, "{other:?}");
    // A larger moment turns the block less.
    let heavy = with(&[(Axis::CogOffsetFrac, 0.15), (Axis::MomentFactor, 1.4)]);
    let light = with(&[(Axis::CogOffsetFrac, 0.15), (Axis::MomentFactor, 0.7)]);
    let (h, l) = (push_up(Some(heavy), 0.0), push_up(Some(light), 0.0));
    assert!(h[2].abs() < l[2].abs(), "{h:?} {l:?}");
}

#[test]
fn gains_scale_the_pushers_response_as_the_pd_law_says() {
    let p = with(&[(Axis::KpFactor, 1.3), (Axis::KvFactor, 0.7)]);
    assert_eq!(p.pusher().gains(), [130.0, 14.0]);
    let start = [100.0, 100.0, 300.0, 300.0, 0.0];
    let target = [160.0, 80.0];
    let mut nominal = env(Task::PushT, None);
    let mut e = env(Task::PushT, Some(p));
    nominal.reset_to_state(start, None).unwrap();
    e.reset_to_state(start, None).unwrap();
    let s0 = PusherState {
        p: e.world().agent_position(),
        v: e.world().agent_velocity(),
    };
    e.step(target).unwrap();
    nominal.step(target).unwrap();
    let model = PusherModel::new([130.0, 14.0], 0.01, 10, 15.0);
    let want = model.step(s0, target);
    assert_eq!(e.world().agent_position(), want.p);
    assert_eq!(e.world().agent_velocity(), want.v);
    assert_ne!(e.world().agent_position(), nominal.world().agent_position());
    // The first substep's velocity from rest is kp·(target − p)·dt.
    let first = model.substep(s0, target);
    assert_eq!(first.v[0], 130.0 * (target[0] - s0.p[0]) * 0.01);
}

#[test]
fn damping_lets_the_block_slide_on_after_the_pusher_leaves() {
    let slide = |tau: f64| {
        let mut e = env(Task::PushT, Some(with(&[(Axis::BlockDampingTauS, tau)])));
        e.reset_to_state([256.0, 436.0, 256.0, 300.0, 0.0], None)
            .unwrap();
        for _ in 0..3 {
            let a = e.world().agent_position();
            e.step([a[0], a[1] - 25.0]).unwrap();
        }
        let v = e.block_velocity();
        let before = e.world().block_pose();
        // Pull the pusher back down, away from the block.
        let a = e.world().agent_position();
        e.step([a[0], a[1] + 60.0]).unwrap();
        (v, before[1] - e.world().block_pose()[1], e.block_velocity())
    };
    // gym_pusht's block stops dead: once the pusher has left, its velocity is 0.
    let (_, coast0, after0) = slide(0.0);
    assert_eq!(after0, [0.0; 3]);
    let tau = 0.05;
    let (v, coast, after) = slide(tau);
    assert!(v[1] < -10.0, "the pushed block had no velocity: {v:?}");
    // It coasts on (upward, −y) without contact, about v·τ·(1 − e⁻²), the velocity decaying
    // as exp(−t/τ): over the 0.1 s step by about e⁻² (the first substep still in contact).
    assert!(
        coast > coast0 + 0.5 * v[1].abs() * tau,
        "coast {coast} vs {coast0}"
    );
    let ratio = after[1] / v[1];
    assert!(
        ratio > 0.0 && ratio < (-1.5_f64).exp(),
        "decay {ratio} (v {v:?} -> {after:?})"
    );
    assert_eq!(
        with(&[(Axis::BlockDampingTauS, tau)]).space_damping(),
        (-1.0 / tau).exp()
    );
}

#[test]
fn full_states_the_drawn_physics_and_shape_withholds_it() {
    let p = Perturbation::draw(11);
    let e = env(Task::Alphabet('K'), Some(p));
    let full = e.task_spec(Visibility::Full).unwrap();
    let m = p.mass_properties(e.block());
    assert_eq!(full.mass, Some(m.mass));
    assert_eq!(full.moment, Some(m.moment));
    assert_eq!(full.center_of_gravity, Some(m.center_of_gravity));
    assert_eq!(full.friction, Some(p.pusher_friction));
    assert_eq!(full.pd_gains, Some(p.pusher().gains()));
    assert_eq!(full.block_damping_tau, Some(p.block_damping_tau_s));
    assert_eq!(full.validate(), Ok(()));
    let json = serde_json::to_string(&full).unwrap();
    assert!(
        !json.contains("latency") && !json.contains("noise"),
        "{json}"
    );
    for vis in [Visibility::Shape, Visibility::Blind] {
        let s = e.task_spec(vis).unwrap();
        assert_eq!(s.validate(), Ok(()));
        assert_eq!(
            (s.mass, s.moment, s.center_of_gravity, s.friction),
            (None, None, None, None)
        );
        assert_eq!((s.pd_gains, s.block_damping_tau, s.dt), (None, None, None));
    }
}

#[test]
fn every_drawn_centre_of_gravity_lies_inside_the_blocks_convex_hull() {
    // Non-uniform density can put the centre of gravity anywhere in the convex hull, nowhere
    // outside: the largest offset in every direction keeps it inside for every block.
    let blocks = std::iter::once(Task::PushT).chain(('A'..='Z').map(Task::Alphabet));
    for task in blocks {
        let block = pushbench_sim::block::for_task(task).unwrap();
        let hull = convex_hull(&block.exterior);
        for k in 0..72 {
            let angle = f64::from(k) * std::f64::consts::TAU / 72.0;
            let p = with(&[
                (Axis::CogOffsetFrac, 0.15),
                (Axis::CogOffsetAngleRad, angle),
            ]);
            let c = p.mass_properties(block).center_of_gravity;
            assert!(inside_convex(&hull, c), "{task:?} at {angle}: {c:?}");
        }
    }
}

fn cross(o: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
}

/// Andrew's monotone chain, counter-clockwise in the x-right/y-up sense.
fn convex_hull(points: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let mut p = points.to_vec();
    p.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let mut hull: Vec<[f64; 2]> = Vec::new();
    for pass in 0..2 {
        let start = hull.len();
        for &q in &p {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], q) <= 0.0
            {
                hull.pop();
            }
            hull.push(q);
        }
        hull.pop();
        if pass == 0 {
            p.reverse();
        }
    }
    hull
}

fn inside_convex(hull: &[[f64; 2]], c: [f64; 2]) -> bool {
    (0..hull.len()).all(|i| cross(hull[i], hull[(i + 1) % hull.len()], c) > 0.0)
}

#[test]
fn overrides_are_parsed_and_bad_ones_named() {
    let o = Overrides::parse("pusher_friction=0.3, latency_steps=2").unwrap();
    assert_eq!(
        o.values(),
        &[(Axis::PusherFriction, 0.3), (Axis::LatencySteps, 2.0)]
    );
    assert_eq!(o.to_string(), "pusher_friction=0.3,latency_steps=2");
    assert_eq!(Overrides::parse(&o.to_string()).unwrap(), o);
    assert!(Overrides::parse("").unwrap().is_empty());
    let err = |text: &str| Overrides::parse(text).unwrap_err().to_string();
    let e = err("friction=0.3");
    assert!(
        e.contains("unknown perturbation axis \"friction\"") && e.contains("pusher_friction"),
        "{e}"
    );
    let e = err("pusher_friction=0.9");
    assert!(
        e.contains("pusher_friction") && e.contains("out of range [0, 0.6]"),
        "{e}"
    );
    let e = err("kp_factor=nan");
    assert!(e.contains("kp_factor") && e.contains("finite"), "{e}");
    let e = err("kp_factor=inf");
    assert!(e.contains("finite"), "{e}");
    let e = err("kp_factor=fast");
    assert!(e.contains("not a number"), "{e}");
    let e = err("latency_steps=1.5");
    assert!(e.contains("whole number"), "{e}");
    let e = err("pusher_friction");
    assert!(e.contains("NAME=VALUE"), "{e}");
    let e = err("kp_factor=1,kp_factor=1.1");
    assert!(e.contains("more than once"), "{e}");
}
