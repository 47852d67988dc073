//! End-to-end tests of `pushbench eval --world perturbed` and `--perturb`, run as a user would.

mod common;

use common::{deterministic, pushbench, scratch, summary};

const AXES: [&str; 18] = [
    "cog_offset_frac",
    "cog_offset_angle_rad",
    "moment_factor",
    "pusher_friction",
    "block_damping_tau_s",
    "kp_factor",
    "kv_factor",
    "latency_steps",
    "obs_noise_px",
    "obs_noise_deg",
    "camera_shift_x_px",
    "camera_shift_y_px",
    "camera_scale",
    "brightness_levels",
    "color_gain_r",
    "color_gain_g",
    "color_gain_b",
    "image_noise_levels",
];

#[test]
fn a_perturbed_eval_writes_the_drawn_values_and_records_the_world() {
    let dir = scratch("perturbed-eval");
    let out = dir.join("run");
    let outs = out.display().to_string();
    let args = [
        "eval",
        "--controller",
        "contact",
        "--seeds",
        "0..3",
        "--max-steps",
        "60",
        "--world",
        "perturbed",
        "--perturb",
        "latency_steps=1",
    ];
    let mut with_out = args.to_vec();
    with_out.extend(["--out", &outs, "--jobs", "2"]);
    let s = summary(&with_out);
    assert_eq!(s["config"]["world"], "perturbed");
    assert_eq!(s["config"]["perturb"], "latency_steps=1");
    let csv = std::fs::read_to_string(out.join("episodes.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    let header: Vec<&str> = lines[0].split(',').collect();
    assert!(
        lines[0]
            .starts_with("task,letter,seed,success,steps,pushes,final_coverage,failure,wall_ms,"),
        "{}",
        lines[0]
    );
    assert_eq!(header[9..], AXES);
    assert_eq!(lines.len(), 5);
    let mut frictions = Vec::new();
    for line in &lines[1..] {
        let cells: Vec<&str> = line.split(',').collect();
        assert_eq!(cells.len(), 9 + AXES.len(), "{line}");
        assert_eq!(cells[9 + 7], "1", "latency fixed: {line}");
        assert_eq!((cells[9 + 8], cells[9 + 9]), ("1", "0.5"), "{line}");
        let mu: f64 = cells[9 + 3].parse().unwrap();
        assert!((0.0..=0.6).contains(&mu), "{line}");
        frictions.push(cells[9 + 3].to_string());
    }
    frictions.dedup();
    assert_eq!(frictions.len(), 4, "every seed draws its own world");
    let states: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("final_states.json")).unwrap())
            .unwrap();
    let first = &states["episodes"][0]["perturbation"];
    assert_eq!(first["latency_steps"], 1);
    assert_eq!(first["pusher_friction"].to_string(), frictions[0]);
    // Deterministic across runs and --jobs.
    let mut one_job = args.to_vec();
    one_job.extend(["--jobs", "1"]);
    assert_eq!(deterministic(&summary(&one_job)), deterministic(&s));
    // `report` reads the folder back.
    let report = pushbench(&["report", &outs], None);
    assert!(
        report.status.success(),
        "{}",
        String::from_utf8_lossy(&report.stderr)
    );
    let text = String::from_utf8(report.stdout).unwrap();
    assert!(
        text.contains("World: perturbed, fixed latency_steps=1"),
        "{text}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_nominal_world_is_the_default_and_writes_the_old_columns() {
    let dir = scratch("nominal-eval");
    let outs = dir.display().to_string();
    let base = ["eval", "--controller", "contact", "--seeds", "0..2"];
    let mut a = base.to_vec();
    a.extend(["--out", &outs]);
    let s = summary(&a);
    assert_eq!(s["config"]["world"], "nominal");
    assert!(s["config"].get("perturb").is_none());
    let mut b = base.to_vec();
    b.extend(["--world", "nominal"]);
    assert_eq!(deterministic(&summary(&b)), deterministic(&s));
    let csv = std::fs::read_to_string(dir.join("episodes.csv")).unwrap();
    assert_eq!(
        csv.lines().next().unwrap(),
        "task,letter,seed,success,steps,pushes,final_coverage,failure,wall_ms"
    );
    let states = std::fs::read_to_string(dir.join("final_states.json")).unwrap();
    assert!(!states.contains("perturbation"), "{states}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_perturbations_are_clear_errors() {
    let fails = |extra: &[&str]| {
        let mut a = vec!["eval", "--controller", "hold", "--seeds", "0"];
        a.extend_from_slice(extra);
        let out = pushbench(&a, None);
        assert!(!out.status.success(), "{extra:?} was accepted");
        String::from_utf8(out.stderr).unwrap()
    };
    let e = fails(&["--perturb", "mass=2"]);
    assert!(e.contains("unknown perturbation axis \"mass\""), "{e}");
    let e = fails(&["--perturb", "kp_factor=2"]);
    assert!(e.contains("kp_factor: 2 is out of range [0.7, 1.3]"), "{e}");
    let e = fails(&["--perturb", "pusher_friction=NaN"]);
    assert!(e.contains("must be finite"), "{e}");
    let e = fails(&["--world", "mars"]);
    assert!(e.contains("mars"), "{e}");
    let e = fails(&["--world", "perturbed", "--embodiment", "franka"]);
    assert!(e.contains("planar only"), "{e}");
}
