//! Perception on the arms' calibrated perspective camera against ground truth: frames of the
//! harness's scripted pusher driven by the true state through each arm (the arm occluding the
//! block and the tip), 96 × 96 as `--obs vision` sees them. Coasted frames (the block mostly
//! hidden) are counted and measured too; frames perception cannot read fail the test.

use pushbench_harness::Embodiment;
use pushbench_harness::perception::{AccuracyConfig, AccuracyReport, accuracy_report};

fn report(embodiment: Embodiment, seeds: u64, steps: usize, random_goal: bool) -> AccuracyReport {
    let mut cfg = AccuracyConfig::all_tasks(96, seeds, steps);
    cfg.embodiment = embodiment;
    cfg.random_goal = random_goal;
    cfg.timing = false;
    // The O is within 1.7 px of its half turn: at about 7–14 mm per image pixel the arm
    // camera cannot tell the two apart, and either is as good for coverage.
    cfg.near_symmetry_px = 2.0;
    let r = accuracy_report(&cfg).unwrap();
    println!("{}", r.markdown());
    r
}

fn check(r: &AccuracyReport) {
    for row in &r.rows {
        let a = &row.all;
        assert!(a.frames > 0, "{}: no frames", row.name);
        assert_eq!(
            row.failures, row.coasted.frames,
            "{}: frames perception could not read",
            row.name
        );
        // Fitted frames: about a fifth of an image pixel at the median (the worst letter,
        // the UR5e's O, measured 0.51 px and 1.02°).
        assert!(
            a.median_px <= 1.2 && a.median_deg <= 1.2,
            "{}: median {:.2} px {:.2}°",
            row.name,
            a.median_px,
            a.median_deg
        );
        assert!(
            a.max_px <= 15.0 && a.max_deg <= 15.0,
            "{}: worst {:.2} px {:.2}°",
            row.name,
            a.max_px,
            a.max_deg
        );
    }
    let o = &r.overall;
    assert!(
        o.median_px <= 0.6 && o.median_deg <= 0.5 && o.p99_px <= 6.0 && o.p99_deg <= 6.0,
        "overall: median {:.2} px {:.2}°, p99 {:.2} px {:.2}°",
        o.median_px,
        o.median_deg,
        o.p99_px,
        o.p99_deg
    );
    // The tip: 2–6 pixels of a 96-px frame, blended with the prediction.
    assert!(
        o.pusher_median_px <= 2.5 && o.pusher_p99_px <= 15.0,
        "tip: median {:.2} px, p99 {:.2} px",
        o.pusher_median_px,
        o.pusher_p99_px
    );
    // Coasted frames stay near the truth (the prediction holds the block in place).
    let c = &r.overall_coasted;
    assert!(
        c.frames == 0 || c.median_px <= 10.0,
        "coasted: median {:.2} px over {} frames",
        c.median_px,
        c.frames
    );
}

/// The T and every letter on the Panda's camera.
#[test]
fn franka_camera_accuracy_for_t_and_every_letter() {
    check(&report(Embodiment::Franka, 2, 30, false));
}

/// The T and every letter on the UR5e's camera, with random goals. The frames that once
/// failed it (docs/vision.md, "The arms' camera"): X struck and turned 44° in a step (a warm
/// fit in a wrong basin under the absolute residual limit: re-searched when the residual
/// doubles), Q spun 45–90° a step (its half turn: re-searched when the fit jumps), blocks
/// tilted against the far rail (the flat block's fit beyond the rail: moved back) and the O
/// tipped there (its turn loosely determined: the fit held by the track wins the tie).
#[test]
fn ur5e_camera_accuracy_for_t_and_every_letter() {
    check(&report(Embodiment::Ur5e, 2, 30, true));
}
