//! The contact controller's models against the real physics: the quasi-static model and the
//! digital twin (a private Chipmunk world) agree with each other and with gym_pusht's world,
//! and identification recovers the withheld mass distribution.

use pushbench_control::contact::model::{ModelState, QuasiStaticModel};
use pushbench_control::model::identify::{IdentifyConfig, ReplayFit, Sample};
use pushbench_control::model::shape::BlockShape;
use pushbench_planar::geometry::{add, rotate, scale, sub, to_world};
use pushbench_planar::push_model::{Inertia, push_arc};
use pushbench_planar::pusher::{PusherModel, PusherState};
use pushbench_sim::env::{Env, EnvConfig, Task};
use pushbench_sim::physics::{PhysicsWorld, WorldParts};
use pushbench_sim::spec::{TaskSpec, Visibility};

const TRUE: Inertia = Inertia {
    cog: [0.0, 45.0],
    inertia_ratio_px2: 3000.0,
};

fn tee_shape() -> BlockShape {
    let spec = TaskSpec::for_task(Task::PushT, Visibility::Full).unwrap();
    BlockShape::from_spec(spec.shape.as_ref().unwrap()).unwrap()
}

fn model(params: Inertia) -> QuasiStaticModel {
    QuasiStaticModel {
        shape: tee_shape(),
        params,
        pusher: PusherModel::gym_pusht(),
        friction: 0.0,
    }
}

/// A disc 3 px off the top face at offset `x_px`, pushed straight into it for a few steps.
fn push_top_face(x_px: f64) -> ([f64; 3], [f64; 3], [f64; 3]) {
    let pose = [256.0, 200.0, 0.3];
    let m = model(TRUE);
    let start = to_world(pose, [x_px, -18.0]);
    let dir = rotate([0.0, 1.0], pose[2]);
    let mut s = ModelState {
        pusher: PusherState {
            p: start,
            v: [0.0, 0.0],
        },
        pose,
        ..Default::default()
    };
    // The twin: a physics world built from the model's own parts (mass 1).
    let parts = WorldParts::in_arena(
        m.shape.pieces.clone(),
        1.0,
        m.params.inertia_ratio_px2,
        m.params.cog,
        m.pusher,
    );
    let mut twin = PhysicsWorld::build(&parts, pose, s.pusher);
    for k in 1..=6 {
        let a = add(start, scale(dir, 8.0 * k as f64));
        s = m.step(&s, a).0;
        twin.step(a);
    }
    // The real world, placed the same way (its set_state turns about the CoG, so shift).
    let mut env = Env::new(EnvConfig::benchmark(Task::PushT)).unwrap();
    let q = add(sub([pose[0], pose[1]], TRUE.cog), rotate(TRUE.cog, pose[2]));
    env.reset_to_state([start[0], start[1], q[0], q[1], pose[2]], Some(0))
        .unwrap();
    for k in 1..=6 {
        env.step(add(start, scale(dir, 8.0 * k as f64))).unwrap();
    }
    let o = env.obs();
    (s.pose, twin.block_pose(), [o[2], o[3], o[4]])
}

#[test]
fn centred_push_translates_offset_pushes_turn() {
    let (m0, t0, w0) = push_top_face(0.0);
    for p in [m0, t0, w0] {
        assert!(
            (p[2] - 0.3).abs() < 1e-3,
            "centred push turned the block: {p:?}"
        );
    }
    // Right of centre turns toward increasing angle, left of centre the other way, in all three.
    let (mr, tr, wr) = push_top_face(40.0);
    let (ml, tl, wl) = push_top_face(-40.0);
    for p in [mr, tr, wr] {
        assert!(p[2] > 0.3 + 0.01, "{p:?}");
    }
    for p in [ml, tl, wl] {
        assert!(p[2] < 0.3 - 0.01, "{p:?}");
    }
    // And they agree closely (the model replays Chipmunk's contact solve).
    for (a, b) in [(mr, wr), (tr, wr), (ml, wl), (m0, w0)] {
        assert!(
            (a[0] - b[0]).abs() < 0.5 && (a[1] - b[1]).abs() < 0.5 && (a[2] - b[2]).abs() < 0.01,
            "{a:?} vs {b:?}"
        );
    }
}

#[test]
fn arc_prediction_matches_stepping() {
    // Holding the contact fixed in the body frame traces the analytic arc.
    let pose = [200.0, 220.0, -0.4];
    let c = [30.0, 0.0];
    let a = push_arc(&TRUE, pose, c, [0.0, 1.0], 60.0);
    let mut b = pose;
    for _ in 0..600 {
        b = push_arc(&TRUE, b, c, [0.0, 1.0], 0.1);
    }
    for i in 0..3 {
        assert!((a[i] - b[i]).abs() < 1e-6);
    }
}

#[test]
fn identification_recovers_cog_and_inertia() {
    let shape = tee_shape();
    let prior = Inertia {
        cog: shape.area_centroid,
        inertia_ratio_px2: shape.uniform_inertia_ratio_px2,
    };
    let truth = model(TRUE);
    let mut id = ReplayFit::new(prior, [-60.0, 0.0, 60.0, 120.0], IdentifyConfig::default());
    // Pushes on the top face at several offsets, observed in the true model.
    for (i, x) in [-40.0, -20.0, 10.0, 35.0, 45.0, -30.0]
        .into_iter()
        .enumerate()
    {
        let pose = [250.0, 240.0, 0.2 * i as f64];
        let p = to_world(pose, [x, -15.2]);
        let dir = rotate([0.0, 1.0], pose[2]);
        let start = ModelState {
            pusher: PusherState {
                p,
                v: scale(dir, 100.0),
            },
            pose,
            ..Default::default()
        };
        let action = add(p, scale(dir, 25.0));
        let observed = truth.step(&start, action).0.pose;
        id.record(Sample {
            start,
            action,
            observed,
        });
    }
    for _ in 0..10 {
        id.refine(&truth, 3);
    }
    let e = id.estimate();
    assert!(
        (e.cog[0] - 0.0).abs() < 1.0 && (e.cog[1] - 45.0).abs() < 1.5,
        "{e:?}"
    );
    assert!((e.inertia_ratio_px2 / 3000.0 - 1.0).abs() < 0.05, "{e:?}");
}
