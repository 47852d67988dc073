//! One vision episode, traced: the perceived state next to the true one, and the shape
//! perception hands the controller (recovered from the frames under `blind`).
//!
//!     cargo run --release -p pushbench-control --example vision_trace -- T 128 contact blind 10
//!     cargo run --release -p pushbench-control --example vision_trace -- I 7 mpc blind 20
//!
//! Arguments: task (`T` or a letter), seed, controller, visibility, print every N steps.
//! With `CONTACT_DEBUG=1` the contact controller also prints its decisions, with
//! `MPC_VERBOSE=1` the MPC its plans.

use pushbench_control::mpc::{MpcConfig, MpcController};
use pushbench_control::vision::VisionController;
use pushbench_control::{Controller, ObsKind, Observation, registry};
use pushbench_planar::geometry::Point;
use pushbench_planar::polygon::signed_area;
use pushbench_sim::env::{Env, EnvConfig, Task};
use pushbench_sim::spec::{TaskSpec, Visibility};

fn rounded(ring: &[Point]) -> Vec<[f64; 2]> {
    ring.iter().map(|p| [p[0].round(), p[1].round()]).collect()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let arg = |i: usize, default: &str| args.get(i).cloned().unwrap_or(default.to_string());
    let task = match arg(1, "T").as_str() {
        "T" => Task::PushT,
        l => Task::Alphabet(l.chars().next().ok_or("empty task")?),
    };
    let seed: u64 = arg(2, "0").parse()?;
    let controller = arg(3, "contact");
    let visibility = Visibility::parse(&arg(4, "blind"))?;
    let every: usize = arg(5, "10").parse()?;

    let config = EnvConfig::benchmark(task);
    let mut env = Env::new(config.clone())?;
    env.reset(Some(seed));
    let spec = TaskSpec::new(&config, env.goal(), visibility)?;
    let truth = TaskSpec::new(&config, env.goal(), Visibility::Full)?;
    let truth_shape = truth.shape.as_ref().ok_or("no true shape")?;
    let inner: Box<dyn Controller> =
        if controller == "mpc" && std::env::var_os("MPC_VERBOSE").is_some() {
            Box::new(MpcController::with_config(MpcConfig {
                twin_candidates: 4,
                verbose: true,
                ..MpcConfig::default()
            }))
        } else {
            registry::make(&controller, ObsKind::State)?
        };
    let mut v = VisionController::new(inner);
    v.reset(&spec)?;
    println!(
        "true shape: area {:.0} px², exterior {:?}",
        signed_area(&truth_shape.exterior).abs(),
        rounded(&truth_shape.exterior)
    );
    let mut shown = None;
    for step in 0..config.max_steps.unwrap_or(300) as usize {
        let obs = env.obs();
        let action = v.act(&Observation::Pixels(env.render(96, false)))?;
        if let Some(shape) = v.inner_spec().ok().flatten().and_then(|s| s.shape) {
            let now = rounded(&shape.exterior);
            if shown.as_ref() != Some(&now) {
                println!(
                    "{step:3} perceived shape (the controller keeps the first): area {:.0} px², exterior {now:?}",
                    signed_area(&shape.exterior).abs()
                );
                shown = Some(now);
            }
        }
        let e = v.last_estimate().ok_or("no estimate")?.state;
        if step % every.max(1) == 0 {
            println!(
                "{step:3} true [{:.1} {:.1} | {:.1} {:.1} {:.3}]  seen [{:.1} {:.1} | {:.1} {:.1} {:.3}]  coverage {:.3}  action [{:.0} {:.0}]",
                obs[0],
                obs[1],
                obs[2],
                obs[3],
                obs[4],
                e[0],
                e[1],
                e[2],
                e[3],
                e[4],
                env.coverage(),
                action[0],
                action[1]
            );
        }
        if env.step(action)?.terminated {
            println!("success after {} steps", step + 1);
            break;
        }
    }
    println!("final coverage {:.3}", env.coverage());
    Ok(())
}
