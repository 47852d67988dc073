//! `pushbench eval --controller lerobot:PATH` where it cannot run: clear messages and exit
//! code 2, not a traceback. (The runs themselves, against lerobot-eval, are the parity tests
//! of crates/pushbench-py/run_lerobot_tests.sh, which need torch.)

mod common;

use std::process::{Command, Output};

use common::scratch;

/// Runs `pushbench ARGS` with `PUSHBENCH_PYTHON` set to `python`.
fn pushbench_with_python(args: &[&str], python: &str) -> Output {
    Command::new(env!("CARGO_BIN_EXE_pushbench"))
        .args(args)
        .env("PUSHBENCH_PYTHON", python)
        .output()
        .expect("spawn pushbench")
}

/// `pushbench eval` of a policy folder that does not exist, run in `python`.
fn eval_missing_policy(python: &str) -> Output {
    pushbench_with_python(
        &[
            "eval",
            "--controller",
            "lerobot:/no/such/policy",
            "--seeds",
            "0",
        ],
        python,
    )
}

/// Asserts a failed run with exit code 2, `needle` in its stderr and no Python traceback.
fn assert_clear_error(out: &Output, needle: &str) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains(needle), "expected {needle:?} in {err}");
    assert!(!err.contains("Traceback"), "{err}");
    assert!(out.stdout.is_empty(), "printed to stdout");
}

#[test]
fn lerobot_options_and_policies_are_checked_before_anything_runs() {
    let cases: &[(&[&str], &str)] = &[
        (
            &["eval", "--controller", "lerobot:", "--seeds", "0"],
            "needs the policy folder",
        ),
        (
            &[
                "eval",
                "--controller",
                "contact",
                "--batch-size",
                "3",
                "--seeds",
                "0",
            ],
            "apply to --controller lerobot:PATH only",
        ),
        (
            &[
                "eval",
                "--controller",
                "hold",
                "--device",
                "cpu",
                "--seeds",
                "0",
            ],
            "apply to --controller lerobot:PATH only",
        ),
        (
            &[
                "eval",
                "--controller",
                "lerobot:/no/such/policy",
                "--embodiment",
                "franka",
                "--seeds",
                "0",
            ],
            "planar world only",
        ),
    ];
    for (args, needle) in cases {
        // A Python that does not exist: none of these may get as far as starting it.
        assert_clear_error(&pushbench_with_python(args, "/no/such/python3"), needle);
    }
}

#[test]
fn a_missing_python_names_the_variable_to_set() {
    let out = eval_missing_policy("/no/such/python3");
    assert_clear_error(
        &out,
        "set PUSHBENCH_PYTHON to a Python with pushbench and lerobot",
    );
}

#[test]
fn a_python_without_the_package_says_how_to_install_it() {
    // A real Python with no site-packages (-S) and no user paths (-I): it has no pushbench.
    let dir = scratch("lerobot_python");
    let shim = dir.join("python");
    std::fs::write(&shim, "#!/bin/sh\nexec python3 -I -S \"$@\"\n").unwrap();
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&shim, std::fs::Permissions::from_mode(0o755)).unwrap();
    }
    let out = eval_missing_policy(shim.to_str().unwrap());
    assert_clear_error(&out, "has no pushbench package: install it");
    std::fs::remove_dir_all(&dir).unwrap();
}
