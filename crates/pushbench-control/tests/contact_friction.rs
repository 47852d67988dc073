//! The contact controller's replay model with Coulomb friction between the disc and the
//! block, against the real physics: gym_pusht's world with the perturbed `pusher_friction`
//! (Chipmunk's own friction solve), for pushes at several offsets and angles; μ withheld
//! (visibility `shape`) is identified from the pushes, from a frictionless prior.

use pushbench_control::contact::{self, model::ModelState, model::QuasiStaticModel};
use pushbench_control::model::identify::{FrictionConfig, FrictionFit, Sample};
use pushbench_control::model::shape::BlockShape;
use pushbench_control::{Controller, Observation};
use pushbench_planar::friction_push::friction_push;
use pushbench_planar::geometry::{add, rotate, scale, sub, to_world, wrap_angle};
use pushbench_planar::geometry::{norm, to_body};
use pushbench_planar::push_model::Inertia;
use pushbench_planar::pusher::{PusherModel, PusherState};
use pushbench_sim::env::{Env, EnvConfig, Task};
use pushbench_sim::perturb::Perturbation;
use pushbench_sim::spec::{TaskSpec, Visibility};

const TRUE: Inertia = Inertia {
    cog: [0.0, 45.0],
    inertia_ratio_px2: 3000.0,
};

fn model(friction: f64) -> QuasiStaticModel {
    let spec = TaskSpec::for_task(Task::PushT, Visibility::Full).unwrap();
    QuasiStaticModel {
        shape: BlockShape::from_spec(spec.shape.as_ref().unwrap()).unwrap(),
        params: TRUE,
        pusher: PusherModel::gym_pusht(),
        friction,
    }
}

/// The model state of a disc at rest at `p` and the block at `pose`.
fn at_rest(p: [f64; 2], pose: [f64; 3]) -> ModelState {
    let pusher = PusherState { p, v: [0.0, 0.0] };
    ModelState {
        pusher,
        pose,
        ..Default::default()
    }
}

/// A disc 3 px off the top face at offset `x_px`, driven for `steps` control steps of
/// `step_px` along the inward normal turned by `angle_rad`: the block pose after it in the
/// model with friction `model_mu` and in the real world with pusher friction `mu`.
fn push(
    x_px: f64,
    angle_rad: f64,
    step_px: f64,
    steps: usize,
    mu: f64,
    model_mu: f64,
) -> ([f64; 3], [f64; 3]) {
    let pose = [256.0, 200.0, 0.3];
    let m = model(model_mu);
    let start = to_world(pose, [x_px, -18.0]);
    let dir = rotate([0.0, 1.0], pose[2] + angle_rad);
    let mut s = at_rest(start, pose);
    let mut env = world(mu);
    let q = add(sub([pose[0], pose[1]], TRUE.cog), rotate(TRUE.cog, pose[2]));
    env.reset_to_state([start[0], start[1], q[0], q[1], pose[2]], Some(0))
        .unwrap();
    for k in 1..=steps {
        let a = add(start, scale(dir, step_px * k as f64));
        s = m.step(&s, a).0;
        env.step(a).unwrap();
    }
    let o = env.obs();
    (s.pose, [o[2], o[3], o[4]])
}

/// Largest position (px) and angle (rad) difference over a grid of pushes.
fn worst(mu: f64, model_mu: f64) -> (f64, f64) {
    let mut worst: (f64, f64) = (0.0, 0.0);
    for x in [-40.0, -15.0, 0.0, 20.0, 45.0] {
        for angle in [-0.6, -0.3, 0.0, 0.25, 0.5] {
            for (step_px, steps) in [(8.0, 8), (30.0, 4)] {
                let (m, w) = push(x, angle, step_px, steps, mu, model_mu);
                let dp = (m[0] - w[0]).hypot(m[1] - w[1]);
                let da = wrap_angle(m[2] - w[2]).abs();
                worst = (worst.0.max(dp), worst.1.max(da));
            }
        }
    }
    worst
}

#[test]
fn friction_replay_matches_the_real_world() {
    for mu in [0.15, 0.3, 0.6] {
        let (dp, da) = worst(mu, mu);
        let (dp0, da0) = worst(mu, 0.0);
        eprintln!(
            "mu {mu}: friction model {dp:.2e} px {da:.2e} rad, frictionless {dp0:.2e} px {da0:.2e} rad"
        );
        // Measured: ≤ 2e-7 px and 1.5e-9 rad (rounding; the solve is replayed exactly).
        assert!(dp < 1e-5 && da < 1e-7, "mu {mu}: {dp} px, {da} rad");
        // The frictionless model is far off: friction is what the replay adds.
        assert!(dp0 > 5.0 && da0 > 0.05, "mu {mu}: {dp0} px, {da0} rad");
    }
}

/// The world of the nominal Push-T with pusher friction `mu`.
fn world(mu: f64) -> Env {
    let mut env = Env::new(EnvConfig::benchmark(Task::PushT)).unwrap();
    let mut p = Perturbation::nominal();
    p.pusher_friction = mu;
    env.set_perturbation(Some(p));
    env
}

#[test]
fn the_fit_recovers_mu_from_real_pushes() {
    for mu in [0.1, 0.3, 0.6] {
        // As in the controller: the samples' starts are the replay's guesses (with their
        // warm-start impulses) under the current estimate, from a frictionless start.
        let mut m = model(0.0);
        let mut fit = FrictionFit::new(FrictionConfig::default());
        // Angled pushes on the top face, observed in the real world, one sample per step; the
        // steep ones slide even at μ = 0.6 (tan 0.8 > 1), the others stick for larger μ.
        for (i, (x, angle)) in [(-30.0, 0.4), (10.0, -0.8), (35.0, 0.3), (-10.0, 0.8)]
            .into_iter()
            .enumerate()
        {
            let pose = [250.0, 240.0, 0.25 * i as f64];
            let start = to_world(pose, [x, -16.0]);
            let dir = rotate([0.0, 1.0], pose[2] + angle);
            let mut env = world(mu);
            let q = add(sub([pose[0], pose[1]], TRUE.cog), rotate(TRUE.cog, pose[2]));
            env.reset_to_state([start[0], start[1], q[0], q[1], pose[2]], Some(0))
                .unwrap();
            let mut s = at_rest(start, pose);
            for k in 1..=5 {
                let a = add(start, scale(dir, 10.0 * k as f64));
                let o = env.step(a).unwrap().obs;
                let observed = [o[2], o[3], o[4]];
                fit.record(Sample {
                    start: s,
                    action: a,
                    observed,
                });
                // The next start: the observed state (the pusher velocity from the model).
                s = m.step(&s, a).0;
                s.pusher.p = [o[0], o[1]];
                s.pose = observed;
                fit.refine(&m, &TRUE, 2);
                m.friction = fit.estimate();
            }
        }
        let e = fit.estimate();
        eprintln!("mu {mu}: estimate {e}");
        // Measured: within 0.003 of the truth.
        assert!((e - mu).abs() < 0.02, "mu {mu}: estimate {e}");
    }
}

#[test]
fn shape_visibility_identifies_mu_and_solves() {
    for (seed, mu) in [(0, 0.2), (3, 0.45), (5, 0.6)] {
        let mut env = world(mu);
        let (mut obs, _) = env.reset(Some(seed));
        let spec = env.task_spec(Visibility::Shape).unwrap();
        assert_eq!(spec.friction, None);
        let mut ctrl = contact::new();
        ctrl.reset(&spec).unwrap();
        assert_eq!(ctrl.friction(), Some(0.0));
        let solved = loop {
            let a = ctrl.act(&Observation::State(obs)).unwrap();
            let st = env.step(a).unwrap();
            obs = st.obs;
            if st.terminated || st.truncated {
                break st.terminated;
            }
        };
        let e = ctrl.friction().unwrap();
        eprintln!(
            "seed {seed} mu {mu}: solved {solved} in {} steps, estimate {e}",
            env.steps()
        );
        assert!(solved, "seed {seed}, mu {mu}");
        // Measured: within 0.013 of the truth.
        assert!((e - mu).abs() < 0.05, "seed {seed} mu {mu}: estimate {e}");
    }
}

#[test]
fn the_closed_form_push_matches_the_replay() {
    // A disc pushing the top face at an angle: the replay's last substep (Chipmunk's
    // iterated, warm-started solve) against the closed-form sticking/sliding push.
    let (mut worst_v, mut worst_w, mut slid, mut stuck) = (0.0f64, 0.0f64, 0, 0);
    for mu in [0.0, 0.15, 0.3, 0.6] {
        let m = model(mu);
        for x in [-35.0, 0.0, 25.0] {
            for angle in [-0.7, -0.2, 0.3, 0.6] {
                let pose = [256.0, 200.0, 0.3];
                let start = to_world(pose, [x, -16.0]);
                let dir = rotate([0.0, 1.0], pose[2] + angle);
                let mut s = at_rest(start, pose);
                for k in 1..=6 {
                    s = m.step(&s, add(start, scale(dir, 12.0 * k as f64))).0;
                }
                let body = to_body(s.pose, s.pusher.p);
                let (_, q) = m.shape.signed_distance(body);
                let n_body = scale(sub(q, body), 1.0 / norm(sub(q, body)));
                let r = rotate(sub(q, TRUE.cog), s.pose[2]);
                let n = rotate(n_body, s.pose[2]);
                let p = friction_push(r, n, s.pusher.v, mu, TRUE.inertia_ratio_px2);
                if p.sticking {
                    stuck += 1;
                } else {
                    slid += 1;
                }
                worst_v = worst_v.max(norm(sub(p.v_cog, s.block_v)) / norm(s.block_v));
                worst_w = worst_w.max((p.omega_rad_s - s.block_w).abs());
            }
        }
    }
    eprintln!(
        "closed form vs replay: CoG velocity {worst_v:.2e} (relative), ω {worst_w:.2e} rad/s; {stuck} sticking, {slid} sliding"
    );
    assert!(stuck > 0 && slid > 0);
    // Measured: 3.2e-7 relative and 1.6e-7 rad/s.
    assert!(worst_v < 1e-5 && worst_w < 1e-5, "{worst_v} {worst_w}");
}
