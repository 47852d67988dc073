//! `pushbench results`: its rows are the README's results table, row for row, and a row it
//! cannot measure here is printed as skipped with the reason.

mod common;

use common::{ok, pushbench};

/// The first two cells (task and input, controller) of every row of the README's table.
fn readme_rows() -> Vec<String> {
    let path = format!("{}/../../README.md", env!("CARGO_MANIFEST_DIR"));
    let readme = std::fs::read_to_string(path).unwrap();
    let header =
        "| task, input | controller | episodes | success | mean steps | mean pushes | coverage |";
    let start = readme
        .find(header)
        .expect("the README has the results table");
    readme[start..]
        .lines()
        .skip(2)
        .take_while(|l| l.starts_with('|'))
        .map(|l| {
            let cells: Vec<&str> = l.split(" | ").collect();
            format!("{}, {}", cells[0].trim_start_matches("| "), cells[1])
        })
        .collect()
}

#[test]
fn the_rows_are_the_readme_table() {
    let listed = ok(&["results", "--list"]);
    let rows: Vec<&str> = listed.lines().collect();
    let readme = readme_rows();
    assert_eq!(rows.len(), readme.len(), "{listed}");
    for (row, want) in rows.iter().zip(&readme) {
        let (command, label) = row.split_once("  # ").expect("command  # label");
        assert_eq!(label, want);
        assert!(
            command.starts_with("pushbench eval ")
                || command.starts_with("python tools/run_on_gym_pusht.py "),
            "{command}"
        );
    }
}

#[test]
fn a_row_without_gym_pusht_is_skipped_with_the_reason() {
    let out = ok(&[
        "results",
        "--only",
        "real gym_pusht's",
        "--python",
        "/nonexistent/python",
    ]);
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), 3, "{out}");
    assert!(lines[0].starts_with("| task, input |"));
    assert!(
        lines[2].starts_with(
            "| Push-T, vision from the real gym_pusht's 96×96 frames | `contact` | - | skipped: "
        ),
        "{}",
        lines[2]
    );
    let none = pushbench(&["results", "--only", "no such row"], None);
    assert_eq!(none.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&none.stderr).contains("matches no row"));
}
