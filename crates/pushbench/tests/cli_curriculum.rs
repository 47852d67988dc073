//! The curriculum: `practice` and `exam` append to the history, `history --plot` draws it.

mod common;

use common::{ok, pushbench, scratch};

#[test]
fn practice_and_exam_append_records_and_history_plots_them() {
    let dir = scratch("curriculum");
    let history = dir.join("history.jsonl").display().to_string();
    let out = dir.join("practice").display().to_string();
    ok(&[
        "practice",
        "--letters",
        "B,C",
        "--episodes",
        "2",
        "--controller",
        "hold",
        "--max-steps",
        "5",
        "--history",
        &history,
        "--out",
        &out,
    ]);
    ok(&[
        "exam",
        "--episodes",
        "1",
        "--controller",
        "hold",
        "--max-steps",
        "2",
        "--history",
        &history,
    ]);
    let text = std::fs::read_to_string(&history).unwrap();
    let records: Vec<serde_json::Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(records.len(), 2);
    assert_eq!(records[0]["kind"], "practice");
    assert_eq!(records[0]["letters"], serde_json::json!(["B", "C"]));
    assert_eq!(records[0]["episodes"], 4);
    assert_eq!(records[0]["controller"], "hold");
    assert!(
        records[0]["figures"]
            .as_array()
            .unwrap()
            .iter()
            .any(|f| f.as_str().unwrap().ends_with("tiles.png"))
    );
    assert!(records[0]["time"].as_str().unwrap().ends_with('Z'));
    assert_eq!(records[1]["kind"], "exam");
    assert_eq!(records[1]["episodes"], 26);
    assert_eq!(records[1]["success_rate"], 0.0);

    let plot = dir.join("curriculum.png").display().to_string();
    let listing = ok(&["history", "--history", &history, "--plot", &plot]);
    assert!(
        listing.contains("practice") && listing.contains("exam") && listing.contains("B C"),
        "{listing}"
    );
    assert_eq!(&std::fs::read(&plot).unwrap()[..4], b"\x89PNG");

    let missing = pushbench(
        &[
            "history",
            "--history",
            &dir.join("none.jsonl").display().to_string(),
        ],
        None,
    );
    assert_eq!(missing.status.code(), Some(2));
    std::fs::write(dir.join("bad.jsonl"), "{\"kind\": 1}\n").unwrap();
    let bad = pushbench(
        &[
            "history",
            "--history",
            &dir.join("bad.jsonl").display().to_string(),
        ],
        None,
    );
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(
        bad.status.code() == Some(2) && err.contains("line 1"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn practice_needs_letters() {
    let out = pushbench(&["practice"], None);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--letters"));
}

/// The seed column of a run's `episodes.csv`, with the letter of each row.
fn seeds_run(dir: &std::path::Path) -> Vec<(String, u64)> {
    let csv = std::fs::read_to_string(dir.join("episodes.csv")).unwrap();
    csv.lines()
        .skip(1)
        .map(|l| {
            let cols: Vec<&str> = l.split(',').collect();
            (cols[1].to_string(), cols[2].parse().unwrap())
        })
        .collect()
}

/// A curriculum must not practise on its exam: practice episodes run on seeds 1000000.., exams
/// on 0..N-1, and N is capped so the two can never meet.
#[test]
fn practice_seeds_are_disjoint_from_exam_seeds() {
    let dir = scratch("disjoint");
    let history = dir.join("history.jsonl").display().to_string();
    let run = |kind: &str, extra: &[&str]| {
        let out = dir.join(kind);
        let outs = out.display().to_string();
        let mut args = vec![kind];
        args.extend_from_slice(extra);
        args.extend_from_slice(&[
            "--episodes",
            "3",
            "--controller",
            "hold",
            "--max-steps",
            "1",
            "--history",
            &history,
            "--out",
            &outs,
            "--video",
            "none",
        ]);
        ok(&args);
        seeds_run(&out)
    };
    let practice = run("practice", &["--letters", "B,Q"]);
    let exam = run("exam", &[]);
    let letters = |v: &[(String, u64)]| {
        let mut l: Vec<String> = v.iter().map(|(l, _)| l.clone()).collect();
        l.dedup();
        l
    };
    assert_eq!(letters(&practice), ["B", "Q"]);
    assert_eq!(letters(&exam).len(), 26);
    for (_, seed) in &practice {
        assert!(
            (1_000_000..1_000_003).contains(seed),
            "practice seed {seed}"
        );
    }
    assert_eq!(practice.len(), 6);
    for (_, seed) in &exam {
        assert!(*seed < 3, "exam seed {seed}");
    }
    assert_eq!(exam.len(), 78);
    assert!(
        practice.iter().all(|p| exam.iter().all(|e| e.1 != p.1)),
        "no seed in both"
    );
    for kind in ["practice", "exam"] {
        let mut args = vec![kind, "--episodes", "1000001"];
        if kind == "practice" {
            args.extend_from_slice(&["--letters", "B"]);
        }
        let out = pushbench(&args, None);
        assert_eq!(out.status.code(), Some(2), "{kind}");
        assert!(String::from_utf8_lossy(&out.stderr).contains("--episodes"));
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
