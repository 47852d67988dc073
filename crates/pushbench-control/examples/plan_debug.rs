//! Debug helper: runs the planner on one state given on the command line
//! (`--state ax,ay,bx,by,theta`).
use pushbench_control::contact::contacts::ContactLibrary;
use pushbench_control::contact::planner::{self, Arena, PlannerConfig};
use pushbench_control::contact::shape::BlockShape;
use pushbench_planar::push_model::Inertia;
use pushbench_sim::env::Task;
use pushbench_sim::spec::{TaskSpec, Visibility};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let v: Vec<f64> = args[2].split(',').map(|x| x.parse().unwrap()).collect();
    let spec = TaskSpec::for_task(Task::PushT, Visibility::Full).unwrap();
    let shape = BlockShape::from_spec(spec.shape.as_ref().unwrap()).unwrap();
    let params = Inertia {
        cog: [0.0, 45.0],
        inertia_ratio_px2: 3000.0,
    };
    let lib = ContactLibrary::new(&shape, &params, 15.0);
    let arena = Arena {
        inner: [7.0, 7.0, 505.0, 505.0].map(|x: f64| x.min(504.0)),
        radius_px: 15.0,
    };
    let cfg = PlannerConfig::default();
    let pose = [v[2], v[3], v[4]];
    let pusher = [v[0], v[1]];
    let goal = [256.0, 256.0, std::f64::consts::FRAC_PI_4];
    println!(
        "choose: {:?}",
        planner::choose(&shape, &params, &lib, pose, goal, pusher, &arena, &cfg)
            .map(|p| (p.face, p.cost_s))
    );
    println!(
        "staged: {:?}",
        planner::staged(
            &shape,
            &params,
            &lib,
            pose,
            goal,
            pusher,
            &arena,
            &cfg,
            f64::INFINITY
        )
    );
    {
        let f = &lib.faces[0];
        let t = 12.0;
        let obs = planner::obstacle(&shape, pose, &arena, &cfg);
        let touching = pushbench_planar::geometry::to_world(pose, f.disc_center(t, 15.0, 0.0));
        let entry = planner::exit_point(&obs, pose, f, t, 15.0);
        println!(
            "touching {touching:.1?} entry {entry:.1?} box {:?}",
            arena.pusher_box(-0.5)
        );
        if let Some(e) = entry {
            let start = if obs.contains(pusher) {
                planner::escape_point(&shape, pose, pusher, &obs)
            } else {
                pusher
            };
            println!(
                "start {start:.1?} route {:?}",
                pushbench_control::contact::approach::plan(start, e, &obs, arena.pusher_box(-0.5))
            );
        }
    }
    for (i, f) in lib.faces.iter().enumerate() {
        let (lo, hi) = f.tau_range();
        for tau in [lo + 8.0, 0.0, hi - 8.0] {
            let t = f.t_for_tau(tau);
            println!(
                "face {i} tau {:.0} t {t:.0}: approach {:?} feasible path {}",
                f.tau(t),
                planner::approach_distance(&shape, pose, f, t, pusher, &arena, &cfg),
                planner::feasible_face_path(&shape, &params, f, pose, goal, &arena, &cfg).is_some()
            );
        }
    }
}
