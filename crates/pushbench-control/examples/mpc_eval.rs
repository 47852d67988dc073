//! Evaluates the `mpc` controller with its own episode loop (the harness is separate).
//!
//! `cargo run --release -p pushbench-control --example mpc_eval -- --letters A,B --seeds 0..24
//! [--visibility full|shape] [--random-goal] [--push-t] [--jobs N] [--verbose]`
//!
//! Prints success, mean steps and pushes over successes, mean final coverage, a per-letter
//! table, p50/p99 of the time `act` takes, and every failure (letter, seed, final coverage).

use std::time::Instant;

use pushbench_control::mpc::{MpcConfig, MpcController};
use pushbench_control::{Controller, Observation};
use pushbench_sim::env::{Env, EnvConfig, Task};
use pushbench_sim::spec::{TaskSpec, Visibility};
use rayon::prelude::*;

/// CPU time of the calling thread, µs: what `act` costs on one core, whatever else the
/// machine is running.
fn thread_cpu_us() -> f64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: plain POSIX call writing into a valid timespec.
    unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    ts.tv_sec as f64 * 1e6 + ts.tv_nsec as f64 * 1e-3
}

struct Episode {
    task: Task,
    seed: u64,
    success: bool,
    steps: u32,
    pushes: u32,
    coverage: f64,
    act_us: Vec<f64>,
    cpu_us: Vec<f64>,
    error: Option<String>,
    /// Identified CoG error (px) and relative ρ² error at the end of the episode.
    ident: Option<(f64, f64)>,
}

fn run(task: Task, seed: u64, vis: Visibility, random_goal: bool, verbose: bool) -> Episode {
    let mut cfg = EnvConfig::benchmark(task);
    cfg.random_goal = random_goal;
    let mut env = Env::new(cfg).expect("valid task");
    env.reset(Some(seed));
    let mut out = Episode {
        task,
        seed,
        success: false,
        steps: 0,
        pushes: 0,
        coverage: env.coverage(),
        act_us: Vec::new(),
        cpu_us: Vec::new(),
        error: None,
        ident: None,
    };
    let spec = match TaskSpec::new(env.config(), env.goal(), vis) {
        Ok(s) => s,
        Err(e) => {
            out.error = Some(e.to_string());
            return out;
        }
    };
    let mut ctrl = if verbose {
        MpcController::with_config(MpcConfig {
            verbose: true,
            twin_candidates: 4,
            ..MpcConfig::default()
        })
    } else {
        MpcController::new()
    };
    if let Err(e) = ctrl.reset(&spec) {
        out.error = Some(e.to_string());
        return out;
    }
    loop {
        let t = Instant::now();
        let c0 = thread_cpu_us();
        let a = match ctrl.act(&Observation::State(env.obs())) {
            Ok(a) => a,
            Err(e) => {
                out.error = Some(e.to_string());
                break;
            }
        };
        out.act_us.push(t.elapsed().as_secs_f64() * 1e6);
        out.cpu_us.push(thread_cpu_us() - c0);
        let before = env.pushes();
        let step = match env.step(a) {
            Ok(s) => s,
            Err(e) => {
                out.error = Some(e.to_string());
                break;
            }
        };
        if verbose {
            let o = step.obs;
            eprintln!(
                "  t{:3} {:8} a [{:6.1},{:6.1}] p [{:6.1},{:6.1}] b [{:6.1},{:6.1},{:5.2}] gap {:6.2} cov {:.3}{}",
                env.steps(),
                ctrl.phase_name(),
                a[0],
                a[1],
                o[0],
                o[1],
                o[2],
                o[3],
                o[4],
                env.surface_gap(),
                step.info.coverage,
                if env.pushes() > before { " PUSH+" } else { "" }
            );
        }
        if step.terminated || step.truncated {
            out.success = step.terminated;
            break;
        }
    }
    if let (Some(est), Ok(g)) = (ctrl.inertia_estimate(), task.block()) {
        let dc = (est.cog[0] - g.center_of_gravity[0]).hypot(est.cog[1] - g.center_of_gravity[1]);
        let truth = g.moment / g.mass;
        out.ident = Some((dc, (est.inertia_ratio_px2 - truth).abs() / truth));
    }
    out.steps = env.steps();
    out.pushes = env.pushes();
    out.coverage = env.coverage();
    out
}

fn parse_seeds(s: &str) -> Vec<u64> {
    if let Some((a, b)) = s.split_once("..") {
        let (a, b): (u64, u64) = (a.parse().expect("seed"), b.parse().expect("seed"));
        (a..=b).collect()
    } else {
        s.split(',').map(|x| x.parse().expect("seed")).collect()
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut letters: Vec<char> = pushbench_sim::letters::LETTERS.to_vec();
    let mut seeds: Vec<u64> = (0..=24).collect();
    let mut vis = Visibility::Full;
    let mut random_goal = false;
    let mut push_t = false;
    let mut verbose = false;
    let mut jobs = 2;
    let mut i = 0;
    while i < args.len() {
        let next = || args.get(i + 1).cloned().unwrap_or_default();
        match args[i].as_str() {
            "--letters" => {
                letters = next().split(',').filter_map(|s| s.chars().next()).collect();
                i += 1;
            }
            "--seeds" => {
                seeds = parse_seeds(&next());
                i += 1;
            }
            "--visibility" => {
                vis = Visibility::parse(&next()).expect("visibility");
                i += 1;
            }
            "--jobs" => {
                jobs = next().parse().expect("jobs");
                i += 1;
            }
            "--random-goal" => random_goal = true,
            "--push-t" => push_t = true,
            "--verbose" => verbose = true,
            other => panic!("unknown argument {other}"),
        }
        i += 1;
    }
    let tasks: Vec<Task> = if push_t {
        vec![Task::PushT]
    } else {
        letters.iter().map(|&c| Task::Alphabet(c)).collect()
    };
    let work: Vec<(Task, u64)> = tasks
        .iter()
        .flat_map(|&t| seeds.iter().map(move |&s| (t, s)))
        .collect();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .expect("thread pool");
    let t0 = Instant::now();
    let eps: Vec<Episode> = pool.install(|| {
        work.par_iter()
            .map(|&(t, s)| run(t, s, vis, random_goal, verbose))
            .collect()
    });
    let wall = t0.elapsed().as_secs_f64();
    let name = |t: Task| t.letter().map(|c| c.to_string()).unwrap_or("T".into());
    println!("| task | success | mean steps | mean pushes | mean coverage |");
    println!("| :-: | --: | --: | --: | --: |");
    for &t in &tasks {
        let e: Vec<&Episode> = eps.iter().filter(|e| e.task == t).collect();
        let ok: Vec<&&Episode> = e.iter().filter(|e| e.success).collect();
        let mean = |f: &dyn Fn(&Episode) -> f64, v: &[&&Episode]| {
            v.iter().map(|e| f(e)).sum::<f64>() / v.len().max(1) as f64
        };
        let all: Vec<&&Episode> = e.iter().collect();
        println!(
            "| {} | {}/{} | {:.1} | {:.2} | {:.3} |",
            name(t),
            ok.len(),
            e.len(),
            mean(&|e| f64::from(e.steps), &ok),
            mean(&|e| f64::from(e.pushes), &ok),
            mean(&|e| e.coverage, &all)
        );
    }
    let ok: Vec<&Episode> = eps.iter().filter(|e| e.success).collect();
    let n = eps.len().max(1) as f64;
    let m = ok.len().max(1) as f64;
    let sorted = |f: &dyn Fn(&Episode) -> &Vec<f64>| {
        let mut v: Vec<f64> = eps.iter().flat_map(|e| f(e).iter().copied()).collect();
        v.sort_by(f64::total_cmp);
        v
    };
    let times = sorted(&|e| &e.act_us);
    let cpu = sorted(&|e| &e.cpu_us);
    let pct = |v: &[f64], q: f64| {
        v.get(((v.len() as f64 - 1.0) * q) as usize)
            .copied()
            .unwrap_or(0.0)
    };
    println!(
        "\nsuccess {}/{} ({:.1}%), mean steps {:.1} (all {:.1}), mean pushes {:.2}, mean coverage {:.4}",
        ok.len(),
        eps.len(),
        100.0 * ok.len() as f64 / n,
        ok.iter().map(|e| f64::from(e.steps)).sum::<f64>() / m,
        eps.iter().map(|e| f64::from(e.steps)).sum::<f64>() / n,
        ok.iter().map(|e| f64::from(e.pushes)).sum::<f64>() / m,
        eps.iter().map(|e| e.coverage).sum::<f64>() / n
    );
    println!(
        "act wall time: p50 {:.0} us, p99 {:.0} us, max {:.0} us; act CPU time: p50 {:.0} us, p99 {:.0} us, max {:.0} us; eval wall {:.1} s on {} jobs",
        pct(&times, 0.5),
        pct(&times, 0.99),
        times.last().copied().unwrap_or(0.0),
        pct(&cpu, 0.5),
        pct(&cpu, 0.99),
        cpu.last().copied().unwrap_or(0.0),
        wall,
        jobs
    );
    let ids: Vec<(f64, f64)> = eps.iter().filter_map(|e| e.ident).collect();
    if !ids.is_empty() {
        let k = ids.len() as f64;
        let mut cog: Vec<f64> = ids.iter().map(|x| x.0).collect();
        cog.sort_by(f64::total_cmp);
        println!(
            "identified mass distribution at episode end: CoG error mean {:.2} px (median {:.2}, max {:.2}), |ρ² error| mean {:.1}%",
            cog.iter().sum::<f64>() / k,
            cog[cog.len() / 2],
            cog.last().copied().unwrap_or(0.0),
            100.0 * ids.iter().map(|x| x.1).sum::<f64>() / k
        );
    }
    if let Some((e, k, c)) = eps
        .iter()
        .flat_map(|e| e.cpu_us.iter().enumerate().map(move |(k, c)| (e, k, *c)))
        .max_by(|a, b| a.2.total_cmp(&b.2))
    {
        println!(
            "slowest act: {} seed {} step {} ({:.0} us CPU)",
            name(e.task),
            e.seed,
            k,
            c
        );
    }
    for e in eps.iter().filter(|e| !e.success) {
        println!(
            "FAIL {} seed {} coverage {:.3} steps {} pushes {}{}",
            name(e.task),
            e.seed,
            e.coverage,
            e.steps,
            e.pushes,
            e.error
                .as_ref()
                .map(|s| format!(" error: {s}"))
                .unwrap_or_default()
        );
    }
}
