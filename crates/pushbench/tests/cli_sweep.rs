//! `pushbench sweep`, run as a user would: every point is the eval of `--perturb AXIS=V`,
//! the files do not depend on `--jobs`, bad axes and values are clear errors.

mod common;

use common::{ok, pushbench, scratch, summary};
use serde_json::Value;

fn sweep(dir: &std::path::Path, extra: &[&str]) -> (Value, Vec<u8>) {
    let out = dir.display().to_string();
    let mut a = vec!["sweep", "--out", &out];
    a.extend_from_slice(extra);
    let text = ok(&a);
    assert!(text.contains("| axis | value | controller |"), "{text}");
    let json = std::fs::read(dir.join("sweep.json")).unwrap();
    (serde_json::from_slice(&json).unwrap(), json)
}

/// The width and height of a PNG, px.
fn png_size(path: &std::path::Path) -> (u32, u32) {
    let b = std::fs::read(path).unwrap();
    assert_eq!(&b[1..4], b"PNG");
    let be = |i: usize| u32::from_be_bytes([b[i], b[i + 1], b[i + 2], b[i + 3]]);
    (be(16), be(20))
}

#[test]
fn every_point_is_the_eval_of_its_value_and_jobs_do_not_matter() {
    let dir = scratch("sweep-points");
    let base = [
        "--axis",
        "kp_factor",
        "--values",
        "0.7,1.3",
        "--controller",
        "contact,hold",
        "--seeds",
        "0..3",
    ];
    let mut one = base.to_vec();
    one.extend(["--jobs", "1"]);
    let (s, bytes) = sweep(&dir.join("a"), &one);
    let mut two = base.to_vec();
    two.extend(["--jobs", "2"]);
    let (_, again) = sweep(&dir.join("b"), &two);
    assert_eq!(bytes, again, "sweep.json does not depend on --jobs");
    assert_eq!(s["axes"], serde_json::json!(["kp_factor"]));
    assert_eq!(s["controllers"], serde_json::json!(["contact", "hold"]));
    let points = s["points"].as_array().unwrap();
    assert_eq!(points.len(), 4);
    for p in points {
        let value = p["value"].as_f64().unwrap();
        let e = summary(&[
            "eval",
            "--controller",
            p["controller"].as_str().unwrap(),
            "--seeds",
            "0..3",
            "--perturb",
            &format!("kp_factor={value}"),
        ]);
        for key in [
            "episodes",
            "success_rate",
            "mean_steps",
            "mean_pushes",
            "mean_coverage",
        ] {
            assert_eq!(p[key], e[key], "{key} of {p}");
        }
        assert_eq!(p["failures"], e["failures"], "{p}");
    }
    assert_eq!(png_size(&dir.join("a/sweep.png")), (3 * 420, 44 + 280));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn without_an_axis_every_axis_is_swept_one_row_each() {
    let dir = scratch("sweep-grid");
    let (s, _) = sweep(
        &dir,
        &["--controller", "hold", "--seeds", "0", "--jobs", "2"],
    );
    let axes: Vec<&str> = s["axes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| a.as_str().unwrap())
        .collect();
    assert_eq!(
        axes.len(),
        10,
        "the camera axes only with --obs vision: {axes:?}"
    );
    assert_eq!(axes[0], "cog_offset_frac");
    let latency: Vec<f64> = s["points"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|p| p["axis"] == "latency_steps")
        .map(|p| p["value"].as_f64().unwrap())
        .collect();
    assert_eq!(latency, [0.0, 1.0, 2.0]);
    assert_eq!(png_size(&dir.join("sweep.png")), (3 * 420, 44 + 10 * 280));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_axes_and_values_are_clear_errors() {
    let dir = scratch("sweep-bad");
    let out = dir.display().to_string();
    let fails = |extra: &[&str]| {
        let mut a = vec!["sweep", "--out", &out, "--seeds", "0"];
        a.extend_from_slice(extra);
        let o = pushbench(&a, None);
        assert_eq!(o.status.code(), Some(2), "{extra:?} was accepted");
        String::from_utf8(o.stderr).unwrap()
    };
    let e = fails(&["--axis", "mass"]);
    assert!(e.contains("unknown perturbation axis \"mass\""), "{e}");
    let e = fails(&["--axis", "kp_factor", "--values", "0.7,2"]);
    assert!(e.contains("kp_factor: 2 is out of range [0.7, 1.3]"), "{e}");
    let e = fails(&["--axis", "latency_steps", "--values", "1,x"]);
    assert!(e.contains("\"x\" is not a number"), "{e}");
    let e = fails(&["--values", "1"]);
    assert!(e.contains("--axis"), "{e}");
    let e = fails(&["--axis", "kp_factor", "--controller", "nope"]);
    assert!(e.contains("nope"), "{e}");
    assert!(
        !dir.join("sweep.json").exists(),
        "nothing written on an error"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
