"""The plan-repository workflow as a CI job runs it: the action's own script, shards, merge."""

import json
import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import yaml

from grafcet2smv.plan.load import load_plan
from tests.report.github_sarif import github_problems

ROOT = Path(__file__).resolve().parents[2]
REPO = ROOT / "examples" / "plan-repo"
BIN = Path(sys.executable).parent


def action_script() -> str:
    action = yaml.safe_load((ROOT / "action.yml").read_text())
    steps = [s for s in action["runs"]["steps"] if s.get("id") == "verify"]
    assert len(steps) == 1 and "grafcet2smv verify" in steps[0]["run"]
    return steps[0]["run"]


def run_action(
    cwd: Path,
    sarif: str,
    args: str = "",
    plans: str = "plans/",
    shard: str = "",
    annotations: str = "false",
    summary: Path | None = None,
    stdout: list[str] | None = None,
) -> tuple[int, float]:
    out = cwd / "github_output"
    env = {
        **os.environ,
        "PATH": f"{BIN}{os.pathsep}{os.environ['PATH']}",
        "INPUT_PLANS": plans,
        "INPUT_BACKEND": "embedded",
        "INPUT_LIBRARY": "",
        "INPUT_ARGS": args,
        "INPUT_SHARD": shard,
        "INPUT_REPORT": sarif.replace(".sarif", ".json"),
        "INPUT_SARIF": sarif,
        "INPUT_ANNOTATIONS": annotations,
        "INPUT_SUMMARY": "true",
        "GITHUB_OUTPUT": str(out),
        "RUNNER_TEMP": str(cwd),
    }
    env.pop("GITHUB_STEP_SUMMARY", None)
    if summary is not None:
        env["GITHUB_STEP_SUMMARY"] = str(summary)
    t0 = time.perf_counter()
    res = subprocess.run(
        ["bash", "-c", action_script()],
        cwd=cwd,
        env=env,
        check=True,
        capture_output=True,
        text=True,
    )
    elapsed = time.perf_counter() - t0
    code = int(out.read_text().strip().split("=")[1])
    out.unlink()
    if stdout is not None:
        stdout.extend(res.stdout.splitlines())
    return code, elapsed


def copy_repo(tmp_path: Path) -> Path:
    dst = tmp_path / "repo"
    shutil.copytree(REPO, dst)
    return dst


def line_of(path: Path, text: str) -> int:
    return next(i for i, line in enumerate(path.read_text().splitlines(), start=1) if text in line)


def test_action_script_verifies_the_repo_with_sarif_on_the_plan_lines_and_the_cache(tmp_path):
    repo = copy_repo(tmp_path)
    code, _ = run_action(repo, "a.sarif")
    assert code == 1  # some plans violate properties
    sarif = json.loads((repo / "a.sarif").read_text())
    results = sarif["runs"][0]["results"]
    by_file: dict[str, list[dict]] = {}
    for r in results:
        loc = r["locations"][0]["physicalLocation"]
        by_file.setdefault(loc["artifactLocation"]["uri"], []).append(r)
    violated = {
        uri.split("/")[-1]
        for uri, rs in by_file.items()
        if any(r.get("kind", "fail") == "fail" for r in rs)
    }
    assert violated == {
        "mutual_wait.json",
        "same_dock.json",
        "shared_package.json",
        "missing_drop.json",
    }
    # the same-place violation points at the line of a command it concerns
    dock = repo / "plans" / "broken" / "same_dock.json"
    lines = {
        r["locations"][0]["physicalLocation"]["region"]["startLine"]
        for uri, rs in by_file.items()
        if uri.endswith("same_dock.json")
        for r in rs
        if "place" in r["ruleId"]
    }
    lp = load_plan(dock)
    expected = {lp.line_of((*lp.command_path(c), "id")) for c in ("ugv1_to_dock", "ugv2_to_dock")}
    assert lines and lines <= expected  # on the id of a command it concerns
    assert line_of(dock, '"ugv1_to_dock"') in lines or line_of(dock, '"ugv2_to_dock"') in lines
    # every result of every plan has a full region (GitHub code scanning requires one)
    assert github_problems(sarif) == []
    # second run: everything from the cache, same report
    code2, _ = run_action(repo, "b.sarif")
    assert code2 == 1
    assert (repo / "b.sarif").read_bytes() == (repo / "a.sarif").read_bytes()
    # and the verification itself served from the cache: every plan's progress line says so
    # (how much faster that is, bench/batch.py measures: about 1/10; not a timed test)
    warm = subprocess.run(
        [str(BIN / "grafcet2smv"), "verify", "plans/", "--format", "sarif", "-o", "c.sarif"],
        cwd=repo,
        capture_output=True,
        text=True,
    )
    assert warm.returncode == 1
    assert (repo / "c.sarif").read_bytes() == (repo / "a.sarif").read_bytes()
    progress = [ln for ln in warm.stderr.splitlines() if ln.startswith("verify: [")]
    counts = {ln.split("]")[0].removeprefix("verify: [") for ln in progress}
    assert counts == {f"{k}/{len(progress)}" for k in range(1, len(progress) + 1)}, warm.stderr
    assert len(progress) > 4 and all(ln.endswith("(cached)") for ln in progress), warm.stderr


def test_action_shards_upload_each_under_its_own_category_with_annotations_and_summary(tmp_path):
    repo = copy_repo(tmp_path)
    summary = repo / "summary.md"
    printed: list[str] = []
    categories = []
    for k in (1, 2):
        code, _ = run_action(
            repo, f"s{k}.sarif", shard=f"{k}/2", annotations="true", summary=summary, stdout=printed
        )
        sarif = json.loads((repo / f"s{k}.sarif").read_text())
        categories.append(sarif["runs"][0]["automationDetails"]["id"])
        assert json.loads((repo / f"s{k}.json").read_text())["shard"] == {"index": k, "count": 2}
    assert categories == ["grafcet2smv/shard-1-of-2/", "grafcet2smv/shard-2-of-2/"]
    # an annotation per finding of both shards, each at a plan file's line
    results = [
        r for k in (1, 2) for r in json.loads((repo / f"s{k}.sarif").read_text())["runs"][0]["results"]
    ]
    annotations = [line for line in printed if line.startswith("::")]
    assert len(annotations) == len(results) > 0
    assert all(re.match(r"^::(error|warning|notice) file=plans/[^,]+,line=\d+,", a) for a in annotations)
    text = summary.read_text()
    assert text.count("## grafcet2smv verify:") == 2 and "mutual\\_wait.json" in text
    # the two shard reports merge into one complete report; one of them alone does not
    assert cli(repo, "report", "merge", "s1.json", "s2.json", "-f", "sarif", "-o", "all.sarif") == 1
    assert "automationDetails" not in json.loads((repo / "all.sarif").read_text())["runs"][0]
    assert cli(repo, "report", "merge", "s1.json") == 2
    # the upload takes the category input (one analysis per shard when the SARIF has none)
    action = yaml.safe_load((ROOT / "action.yml").read_text())
    upload = next(s for s in action["runs"]["steps"] if "upload-sarif" in s.get("uses", ""))
    assert upload["with"]["category"] == "${{ inputs.category }}"
    assert action["inputs"]["category"]["default"] == "grafcet2smv"


def test_action_script_writes_no_sarif_for_an_unusable_option(tmp_path):
    repo = copy_repo(tmp_path)
    (repo / "x.sarif").write_text("{}")  # of an earlier run: must not be uploaded again
    code, _ = run_action(repo, "x.sarif", args="--engine nope")
    assert code == 2
    assert not (repo / "x.sarif").exists() and not (repo / "x.json").exists()


def strip_times(x):
    if isinstance(x, dict):
        return {k: strip_times(v) for k, v in x.items() if k != "time_s"}
    if isinstance(x, list):
        return [strip_times(v) for v in x]
    return x


def cli(repo: Path, *args: str) -> int:
    return subprocess.run(
        [str(BIN / "grafcet2smv"), *args], cwd=repo, capture_output=True, text=True
    ).returncode


def test_shards_cover_every_plan_once_and_merge_to_the_unsharded_report(tmp_path):
    repo = copy_repo(tmp_path)
    assert cli(repo, "verify", "plans/", "--no-cache", "-f", "json", "-o", "all.json") == 1
    for k in (1, 2):
        cli(
            repo,
            "verify",
            "plans/",
            "--no-cache",
            "--shard",
            f"{k}/2",
            "-f",
            "json",
            "-o",
            f"s{k}.json",
        )
    shards = [json.loads((repo / f"s{k}.json").read_text()) for k in (1, 2)]
    names = [p["path"] for s in shards for p in s["plans"]]
    everything = json.loads((repo / "all.json").read_text())
    assert (
        sorted(names) == sorted(p["path"] for p in everything["plans"])
        and len(names) == len(set(names)) == 12
    )
    assert all(s["plans"] for s in shards)  # both shards got work
    assert (
        cli(repo, "report", "merge", "s1.json", "s2.json", "-f", "json", "-o", "merged.json") == 1
    )
    merged = json.loads((repo / "merged.json").read_text())
    assert strip_times(merged) == strip_times(everything)
    # overlapping shards are refused
    assert cli(repo, "report", "merge", "s1.json", "s1.json") == 2


def test_changed_since_verifies_only_changed_plans(tmp_path):
    repo = copy_repo(tmp_path)
    git = lambda *a: subprocess.run(["git", *a], cwd=repo, check=True, capture_output=True)  # noqa: E731
    git("init", "-q")
    git("-c", "user.email=t@example.org", "-c", "user.name=t", "add", ".")
    git("-c", "user.email=t@example.org", "-c", "user.name=t", "commit", "-qm", "plans")
    assert (
        cli(
            repo,
            "verify",
            "plans/",
            "--no-cache",
            "--changed-since",
            "HEAD",
            "-f",
            "json",
            "-o",
            "none.json",
        )
        == 0
    )
    assert json.loads((repo / "none.json").read_text())["plans"] == []
    plan = repo / "plans" / "deliveries" / "convoy.json"
    plan.write_text(plan.read_text().replace('"convoy"', '"convoy-2"'))
    assert (
        cli(
            repo,
            "verify",
            "plans/",
            "--no-cache",
            "--changed-since",
            "HEAD",
            "-f",
            "json",
            "-o",
            "one.json",
        )
        == 0
    )
    assert [p["path"] for p in json.loads((repo / "one.json").read_text())["plans"]] == [
        "plans/deliveries/convoy.json"
    ]
