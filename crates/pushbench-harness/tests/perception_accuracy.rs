//! Perception against ground truth on frames generated on the fly by the harness's scripted
//! pusher (seeded, deterministic): pose errors per shape at 96 and 512 px, near-symmetric
//! shapes, and shape recovery under `blind`.

use pushbench_harness::perception::{AccuracyConfig, AccuracyReport, accuracy_report};
use pushbench_sim::env::Task;
use pushbench_sim::spec::Visibility;

/// The T, a letter with holes, a near-symmetric one and a wide one.
const FOUR_SHAPES: [Task; 4] = [
    Task::PushT,
    Task::Alphabet('B'),
    Task::Alphabet('O'),
    Task::Alphabet('W'),
];

fn check(report: &AccuracyReport, median_px: f64, median_deg: f64, p99_px: f64, p99_deg: f64) {
    check_errors(report, median_px, median_deg, p99_px, p99_deg);
    let c: usize = report.rows.iter().map(|r| r.contact.frames).sum();
    assert!(
        c * 4 >= report.overall.frames,
        "too few contact frames ({c})"
    );
    // The frames with the pusher touching the block (where occlusion is worst) on their own.
    for r in &report.rows {
        let c = &r.contact;
        assert!(
            c.frames == 0 || (c.median_px <= median_px && c.median_deg <= median_deg),
            "{}: in contact, median {:.2} px {:.2}°",
            r.name,
            c.median_px,
            c.median_deg
        );
    }
}

fn check_errors(
    report: &AccuracyReport,
    median_px: f64,
    median_deg: f64,
    p99_px: f64,
    p99_deg: f64,
) {
    println!("{}", report.markdown());
    for r in &report.rows {
        assert_eq!(r.failures, 0, "{}: unreadable frames", r.name);
        let a = &r.all;
        assert!(a.frames > 0, "{}: no frames", r.name);
        assert!(
            a.median_px <= median_px && a.median_deg <= median_deg,
            "{}: median {:.2} px {:.2}°",
            r.name,
            a.median_px,
            a.median_deg
        );
        assert!(
            a.max_px <= p99_px && a.max_deg <= p99_deg,
            "{}: worst {:.2} px {:.2}°",
            r.name,
            a.max_px,
            a.max_deg
        );
    }
}

/// The T and every letter at 96×96, pusher in contact in many frames: the medians and the
/// worst frame (stricter than the p99 target on this small set) within the targets.
#[test]
fn accuracy_at_96_for_t_and_every_letter() {
    let mut cfg = AccuracyConfig::all_tasks(96, 2, 20);
    cfg.timing = false;
    let report = accuracy_report(&cfg).unwrap();
    check(&report, 1.0, 0.5, 3.0, 2.0);
    assert!(report.overall.median_px <= 0.5 && report.overall.p99_px <= 1.5);
}

/// The same at 512×512 (the canvas itself) on a few shapes, with random goals.
#[test]
fn accuracy_at_512() {
    let mut cfg = AccuracyConfig::all_tasks(512, 1, 12);
    cfg.tasks = FOUR_SHAPES.to_vec();
    cfg.random_goal = true;
    cfg.timing = false;
    let report = accuracy_report(&cfg).unwrap();
    check_errors(&report, 1.0, 0.5, 3.0, 2.0);
}

/// The near-symmetric shapes (the O within 1.7 px of its half turn, the Z within 3.4 px) over
/// many episodes: no frame in the wrong basin, the p99 within the target. Before the basin
/// check, O seeds 4, 22 and 37 started (and stayed for a dozen frames) half a turn off.
#[test]
fn near_symmetric_shapes_are_not_flipped() {
    let mut cfg = AccuracyConfig::all_tasks(96, 48, 16);
    cfg.tasks = vec![Task::Alphabet('O'), Task::Alphabet('Z')];
    cfg.timing = false;
    let report = accuracy_report(&cfg).unwrap();
    println!("{}", report.markdown());
    for r in &report.rows {
        assert_eq!(r.symmetry_order, 1, "{}", r.name);
        assert!(
            r.all.max_deg < 10.0,
            "{}: a frame {:.1}° off",
            r.name,
            r.all.max_deg
        );
        assert!(
            r.all.median_deg <= 0.5 && r.all.p99_deg <= 2.0,
            "{}: median {:.2}°, p99 {:.2}°",
            r.name,
            r.all.median_deg,
            r.all.p99_deg
        );
    }
}

#[test]
fn recovers_the_shape_and_tracks_it() {
    let mut cfg = AccuracyConfig::all_tasks(96, 2, 16);
    cfg.tasks = FOUR_SHAPES.to_vec();
    cfg.visibility = Visibility::Blind;
    cfg.timing = false;
    let report = accuracy_report(&cfg).unwrap();
    println!("{}", report.markdown());
    for r in &report.rows {
        let q = r.shape.unwrap();
        assert_eq!(q.failures, 0, "{}: recovery failed", r.name);
        assert!(q.iou > 0.88 && q.mean_px < 1.5, "{}: {q:?}", r.name);
        assert!(
            r.all.median_px < 2.0 && r.all.median_deg < 1.0,
            "{}: median {:.2} px {:.2}°",
            r.name,
            r.all.median_px,
            r.all.median_deg
        );
        assert_eq!(r.failures, 0, "{}: unreadable frames", r.name);
    }
}
