"""`pushbench eval --controller lerobot:...` and `pushbench.evaluate` against lerobot-eval on
the real gym_pusht: the same per-episode success, steps, final coverage and pushes, and
lerobot's own per-episode rewards, for a diffusion policy and an ACT policy trained in the
test; then the alphabet, videos and broken checkpoints."""

from __future__ import annotations

import csv
import json
import shutil
import subprocess
import sys

import pytest

from conftest import (BATCH, BIN, EPISODES, SEED0, STEPS, lerobot_eval_args, pushbench_eval,
                      reference, run)

SEEDS = f"{SEED0}..{SEED0 + EPISODES - 1}"


def episodes_csv(out):
    with open(out / "episodes.csv", newline="") as f:
        return list(csv.DictReader(f))


def assert_same_episodes(ours, theirs):
    """ours: dicts with seed, success, steps, pushes, final_coverage; theirs: the reference."""
    assert [int(o["seed"]) for o in ours] == [t["seed"] for t in theirs]
    for o, t in zip(ours, theirs):
        where = f"seed {t['seed']}"
        assert str(o["success"]).lower() == str(t["success"]).lower(), where
        assert int(o["steps"]) == t["steps"], where
        assert int(o["pushes"]) == t["pushes"], where
        # The same exact overlap area, summed in another order (docs/python.md).
        assert float(o["final_coverage"]) == pytest.approx(t["final_coverage"], abs=1e-9), where


def assert_same_lerobot_numbers(ours, theirs):
    a = ours["per_task"][0]["metrics"]
    b = theirs["per_task"][0]["metrics"]
    assert a["successes"] == b["successes"]
    assert a["sum_rewards"] == pytest.approx(b["sum_rewards"], abs=1e-9)
    assert a["max_rewards"] == pytest.approx(b["max_rewards"], abs=1e-9)
    for k in ("pc_success", "avg_sum_reward", "avg_max_reward"):
        assert ours["overall"][k] == pytest.approx(theirs["overall"][k], abs=1e-9), k


@pytest.mark.parametrize("kind", ["diffusion", "act"])
def test_pushbench_eval_equals_lerobot_eval(kind, request, work):
    policy = request.getfixturevalue(kind)
    ref = reference(policy, work, kind)
    out = work / f"pushbench_{kind}"
    p = pushbench_eval(policy, out, "--seeds", SEEDS, "--max-steps", STEPS,
                       "--batch-size", BATCH, "--device", "cpu")
    assert p.returncode == 0, p.stderr[-5000:]
    summary = json.loads(p.stdout)
    assert summary["episodes"] == EPISODES
    assert summary["config"]["controller"] == f"lerobot:{policy}"
    assert_same_episodes(episodes_csv(out), ref["episodes"])
    assert_same_lerobot_numbers(json.loads((out / "eval_info.json").read_text()), ref["eval_info"])
    # The table of the report (printed by the test runner with -s or on failure).
    print(f"\n{kind}: pushbench {summary['success_rate']=}, {summary['mean_steps_all']=}, "
          f"{summary['mean_coverage']=}; lerobot-eval {ref['eval_info']['overall']}")


def test_the_reference_is_lerobot_eval_itself(diffusion, work):
    """The tapped run records without changing anything: the real `lerobot-eval` gives the
    same eval_info."""
    ref = reference(diffusion, work, "diffusion")
    out = work / "lerobot_eval_cli"
    run([BIN / "lerobot-eval", *lerobot_eval_args(diffusion, out)])
    cli = json.loads((out / "eval_info.json").read_text())
    a, b = cli["per_task"][0]["metrics"], ref["eval_info"]["per_task"][0]["metrics"]
    assert (a["sum_rewards"], a["max_rewards"], a["successes"]) == (
        b["sum_rewards"], b["max_rewards"], b["successes"])


def test_python_evaluate_equals_lerobot_eval(diffusion, work, tmp_path):
    import pushbench

    ref = reference(diffusion, work, "diffusion")
    s = pushbench.evaluate(str(diffusion), seeds=SEEDS, batch_size=BATCH, max_steps=STEPS,
                           device="cpu", out=tmp_path)
    assert_same_episodes(s["episode_results"], ref["episodes"])
    assert_same_lerobot_numbers(s["lerobot"], ref["eval_info"])
    assert json.loads((tmp_path / "eval_info.json").read_text())["overall"]["n_episodes"] == EPISODES


def test_alphabet_videos_and_figures(diffusion, work):
    out = work / "alphabet"
    p = pushbench_eval(diffusion, out, "--task", "alphabet", "--letters", "B,Q", "--seeds", "0..1",
                       "--max-steps", "6", "--video", "all", "--video-size", "64")
    assert p.returncode == 0, p.stderr[-5000:]
    summary = json.loads(p.stdout)
    assert sorted(summary["by_letter"]) == ["B", "Q"] and summary["episodes"] == 4
    rows = episodes_csv(out)
    assert [(r["letter"], r["seed"]) for r in rows] == [("B", "0"), ("B", "1"), ("Q", "0"), ("Q", "1")]
    assert all(int(r["steps"]) == 6 for r in rows)
    for name in ("summary.json", "episodes.csv", "final_states.json", "tiles.png", "letters.png",
                 "eval_info.json"):
        assert (out / name).is_file(), name
    gifs = sorted(f.name for f in (out / "videos").iterdir())
    assert gifs == ["alphabet_B_seed000.gif", "alphabet_B_seed001.gif",
                    "alphabet_Q_seed000.gif", "alphabet_Q_seed001.gif"]
    assert all((out / "videos" / g).read_bytes()[:6] == b"GIF89a" for g in gifs)


def broken_copies(diffusion, tmp_path):
    """Folders that are not loadable policies, and what the error must say."""
    cases = {}
    truncated = tmp_path / "truncated"
    shutil.copytree(diffusion, truncated)
    data = (truncated / "model.safetensors").read_bytes()
    (truncated / "model.safetensors").write_bytes(data[: len(data) // 3])
    cases[truncated] = "could not load the diffusion weights"
    garbled = tmp_path / "garbled"
    shutil.copytree(diffusion, garbled)
    (garbled / "config.json").write_text("{ not json")
    cases[garbled] = "is not valid JSON"
    no_stats = tmp_path / "no_stats"
    shutil.copytree(diffusion, no_stats)
    (no_stats / "policy_preprocessor.json").unlink()
    cases[no_stats] = "missing policy_preprocessor.json"
    cases[tmp_path / "nowhere"] = "no such policy folder"
    cases[diffusion.parent] = "did you mean"
    return cases


def test_broken_checkpoints_get_clear_errors(diffusion, tmp_path):
    import pushbench

    for folder, message in broken_copies(diffusion, tmp_path).items():
        with pytest.raises(pushbench.EvaluationError, match=message):
            pushbench.evaluate(str(folder), seeds="0..1", max_steps=2)
        p = pushbench_eval(folder, tmp_path / "out", "--seeds", "0..1", "--max-steps", "2")
        assert p.returncode != 0, folder
        assert message in p.stderr and "Traceback" not in p.stderr, p.stderr[-3000:]


def test_observation_kind_is_checked(diffusion):
    import pushbench

    with pytest.raises(pushbench.EvaluationError, match="takes camera images"):
        pushbench.evaluate(str(diffusion), obs_type="state", seeds="0", max_steps=2)


def test_eval_cli_without_lerobot_says_what_to_install(diffusion, tmp_path):
    """A Python without lerobot: a clear message, not an ImportError traceback."""
    code = ("import sys, builtins; real = builtins.__import__\n"
            "def imp(name, *a, **k):\n"
            "    if name.split('.')[0] in ('lerobot', 'torch'): raise ImportError('No module named ' + name)\n"
            "    return real(name, *a, **k)\n"
            "builtins.__import__ = imp\n"
            "from pushbench.eval_cli import main; sys.exit(main(sys.argv[1:]))")
    p = subprocess.run([sys.executable, "-c", code, "--policy", str(diffusion), "--seeds", "0",
                        "--max-steps", "2"], capture_output=True, text=True)
    assert p.returncode == 2 and "need the lerobot package" in p.stderr, p.stderr[-3000:]
