"""`regmorph batch`: many morphs in one run, each exactly as `regmorph morph` would do it."""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner

import regmorph_cli.batch
from regmorph_cli.main import main

from .limited import wait_until_writing

ROOT = Path(__file__).resolve().parents[2]
SAMPLES = ROOT / "samples"
ICONS = ROOT / "tests" / "data" / "icons"
BAD = ROOT / "tests" / "data" / "bad"
OK, CIRCLE = BAD / "ok-square.svg", BAD / "ok-circle.svg"
STAR, PENTAGON = SAMPLES / "bootstrap-star-fill.svg", SAMPLES / "bootstrap-pentagon-fill.svg"
REGMORPH = [sys.executable, "-c", "from regmorph_cli.main import main; main()"]
SUMMARY = re.compile(r"^batch: (\d+) jobs?: (\d+) ok, (\d+) failed, (\d+) skipped in [0-9.]+ s "
                     r"\((\d+) workers?\)$")


def run(args, **kw):
    return CliRunner().invoke(main, args, catch_exceptions=False, **kw)


def results(stdout: str) -> dict:
    """The JSON result lines, by job (line number)."""
    out = {}
    for line in stdout.splitlines():
        rec = json.loads(line)
        assert rec["job"] not in out, f"job {rec['job']} reported twice"
        out[rec["job"]] = rec
    return out


def summary(result) -> tuple:
    m = SUMMARY.match(result.stderr.strip().splitlines()[-1])
    assert m, result.stderr
    return tuple(int(g) for g in m.groups())


#: Pairs of real icons that morph with morph's defaults (tests/data/icons).
ICON_PAIRS = [
    (ICONS / "mdi" / "arrow-left.svg", ICONS / "mdi" / "arrow-right.svg"),
    (ICONS / "fontawesome" / "regular-heart.svg", ICONS / "fontawesome" / "regular-moon.svg"),
    (ICONS / "adwaita" / "actions-edit-redo-symbolic.svg",
     ICONS / "adwaita" / "actions-edit-undo-symbolic.svg"),
]


def test_mixed_good_and_bad_jobs(tmp_path):
    """Good jobs are written, each bad one gets morph's own error line, exit 1."""
    bad = tmp_path / "missing.svg"
    jobs = [
        f"{STAR} {PENTAGON} {tmp_path / 'a.svg'} --frames 12",
        f"{BAD / 'open-path.svg'} {OK} {tmp_path / 'b.svg'} --strokes centerline",
        "# a comment line, and a blank one",
        "",
        f"{OK} {CIRCLE} '{tmp_path / 'c d.svg'}' --frames 5 --report {tmp_path / 'c.json'}",
        f"{bad} {OK} {tmp_path / 'e.svg'}",
        f"{OK} {CIRCLE} {tmp_path / 'f.svg'} --fram 5",
        f"{OK} {CIRCLE}",
        json.dumps({"source": str(OK), "target": str(CIRCLE), "output": str(tmp_path / "g.svg"),
                    "options": ["--frames", "4"]}),
    ]
    (tmp_path / "jobs.txt").write_text("\n".join(jobs) + "\n")
    result = run(["batch", str(tmp_path / "jobs.txt"), "-j", "2"])
    assert result.exit_code == 1
    res = results(result.stdout)
    assert sorted(res) == [1, 2, 5, 6, 7, 8, 9]
    assert {j: r["status"] for j, r in res.items()} == {1: 0, 2: 1, 5: 0, 6: 1, 7: 2, 8: 2, 9: 0}
    morph_open = run(["morph", str(BAD / "open-path.svg"), str(OK), "-o", str(tmp_path / "x.svg"),
                      "--strokes", "centerline"])
    assert res[2]["error"] == morph_open.stderr.strip().splitlines()[-1]
    assert res[6]["error"] == f"Error: {bad}: no such file; check the path"
    assert res[7]["error"] == "Error: No such option '--fram'. Did you mean '--frames'?"
    assert res[8]["error"] == f"Error: {tmp_path / 'jobs.txt'}:8: a job needs SOURCE TARGET OUTPUT, not 2 words"
    for j in (1, 5, 9):
        assert res[j]["error"] is None and res[j]["seconds"] > 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.svg", "c d.svg", "c.json", "g.svg",
                                                         "jobs.txt"]
    assert summary(result) == (7, 3, 4, 0, 2)


@pytest.mark.parametrize("workers", ["1", "2"])
def test_outputs_are_byte_identical_to_morph(tmp_path, workers):
    (tmp_path / "batch").mkdir()
    (tmp_path / "morph").mkdir()
    cases = [(a, b, "x.svg", ["--frames", "9"]) for a, b in ICON_PAIRS]
    cases += [(STAR, PENTAGON, "f_%02d.svg", ["--frames", "4", "--easing", "ease-in-out"]),
              (SAMPLES / "dejavusans-O.svg", SAMPLES / "dejavuserif-O.svg", "o.svg",
               ["--loop", "pingpong", "--precision", "4"])]
    lines = []
    for k, (a, b, out, opts) in enumerate(cases):
        lines.append(" ".join([str(a), str(b), str(tmp_path / "batch" / f"{k}-{out}"), *opts]))
        r = run(["morph", str(a), str(b), "-o", str(tmp_path / "morph" / f"{k}-{out}"), *opts])
        assert r.exit_code == 0, r.output
    (tmp_path / "jobs.txt").write_text("\n".join(lines))
    result = run(["batch", str(tmp_path / "jobs.txt"), "-j", workers])
    assert result.exit_code == 0, result.output
    names = sorted(p.name for p in (tmp_path / "morph").iterdir())
    assert names == sorted(p.name for p in (tmp_path / "batch").iterdir())
    assert len(names) == 3 + 4 + 1
    for name in names:
        assert (tmp_path / "batch" / name).read_bytes() == (tmp_path / "morph" / name).read_bytes()


@pytest.mark.parametrize("n", [1, 2, 3, 5])
def test_shards_cover_every_job_exactly_once(tmp_path, n):
    """Over shards 1/N ... N/N every job runs once (comments do not count as jobs)."""
    lines = []
    for k in range(7):
        lines += [f"# job {k}", f"{OK} {CIRCLE} {tmp_path / f'{k}.svg'} --frames 3 --samples 24"]
    (tmp_path / "jobs.txt").write_text("\n".join(lines))
    seen = []
    for i in range(1, n + 1):
        result = run(["batch", str(tmp_path / "jobs.txt"), "-j", "1", "--shard", f"{i}/{n}"])
        assert result.exit_code == 0
        jobs = sorted(results(result.stdout))
        assert len(jobs) in (7 // n, 7 // n + 1)
        seen += jobs
    assert sorted(seen) == [2 * k + 2 for k in range(7)]
    assert sorted(p.name for p in tmp_path.glob("*.svg")) == sorted(f"{k}.svg" for k in range(7))


def test_skip_existing_runs_only_what_is_missing(tmp_path):
    out = tmp_path
    lines = [f"{OK} {CIRCLE} {out / 'a.svg'} --frames 3",
             f"{OK} {CIRCLE} {out / 'b.svg'} --frames 3 --report {out / 'b.json'}",
             f"{OK} {CIRCLE} {out / 'c_%d.svg'} --frames 3",
             f"{OK} {CIRCLE} {out / 'd.svg'} --frames 3"]
    (tmp_path / "jobs.txt").write_text("\n".join(lines))
    first = run(["batch", str(tmp_path / "jobs.txt"), "-j", "1", "--skip-existing"])
    assert first.exit_code == 0
    assert [r["skipped"] for r in results(first.stdout).values()] == [False] * 4
    kept = (out / "a.svg").stat().st_mtime_ns
    (out / "b.json").unlink()  # the output is there but its report is not: run again
    (out / "c_1.svg").unlink()  # one frame of a sequence is missing: run again
    (out / "d.svg").unlink()
    again = run(["batch", str(tmp_path / "jobs.txt"), "-j", "1", "--skip-existing"])
    assert again.exit_code == 0
    res = results(again.stdout)
    assert {j: r["skipped"] for j, r in res.items()} == {1: True, 2: False, 3: False, 4: False}
    assert res[1]["status"] == 0
    assert (out / "a.svg").stat().st_mtime_ns == kept
    assert (out / "b.json").exists() and (out / "c_1.svg").exists() and (out / "d.svg").exists()
    assert summary(again) == (4, 3, 0, 1, 1)
    # Without the flag every job runs again.
    assert [r["skipped"] for r in results(run(["batch", str(tmp_path / "jobs.txt"), "-j", "1"])
                                          .stdout).values()] == [False] * 4


def test_jobs_from_stdin_and_json_lines(tmp_path):
    text = "\n".join([
        json.dumps({"source": str(OK), "target": str(CIRCLE), "output": str(tmp_path / "a.svg"),
                    "options": "--frames 3 --duration 1"}),
        '{"source": "a.svg"',
        json.dumps({"source": str(OK), "target": str(CIRCLE)}),
        json.dumps({"source": str(OK), "target": str(CIRCLE), "output": "x.svg", "frames": 3}),
    ])
    result = run(["batch", "-", "-j", "1"], input=text)
    assert result.exit_code == 1
    res = results(result.stdout)
    assert res[1]["status"] == 0 and (tmp_path / "a.svg").exists()
    assert res[2]["error"].startswith("Error: <stdin>:2: not valid JSON (")
    assert res[3]["error"] == "Error: <stdin>:3: a JSON job needs output as strings"
    assert res[4]["error"] == ("Error: <stdin>:4: unknown key 'frames'; the keys are source, "
                               "target, output, options")


@pytest.mark.parametrize("line, error", [
    ("- {ok} out.svg", "a batch job cannot read standard input; give a file"),
    ("{ok} {ok} -", "a batch job cannot write to standard output (it holds the results); give a file"),
    ("{ok} {ok} out.svg -o other.svg", "the output is the third word of a job; drop -o"),
    ("{ok} {ok} out.svg --help", "--help is not a job option; see regmorph morph --help"),
    ("{ok} {ok} 'out.svg", "No closing quotation"),
])
def test_job_lines_batch_cannot_run(tmp_path, line, error):
    (tmp_path / "jobs.txt").write_text(line.format(ok=OK))
    result = run(["batch", str(tmp_path / "jobs.txt"), "-j", "1"])
    assert result.exit_code == 1
    (rec,) = results(result.stdout).values()
    assert rec["status"] == 2
    assert rec["error"] == f"Error: {tmp_path / 'jobs.txt'}:1: {error}"
    assert list(tmp_path.iterdir()) == [tmp_path / "jobs.txt"]


def test_report_to_stdout_is_refused(tmp_path):
    (tmp_path / "jobs.txt").write_text(f"{OK} {CIRCLE} {tmp_path / 'a.svg'} --report -")
    result = run(["batch", str(tmp_path / "jobs.txt"), "-j", "1"])
    (rec,) = results(result.stdout).values()
    assert rec["error"] == "Error: a batch job cannot write its report to standard output; give a file"


@pytest.mark.parametrize("args, message", [
    (["--shard", "3/2"], "Invalid value for --shard: '3/2': I must be between 1 and N"),
    (["--shard", "x"], "Invalid value for --shard: 'x' is not I/N (such as 1/4)"),
    (["-j", "0"], "Invalid value for '-j' / '--jobs': 0 is not in the range 1<=x<=1024."),
])
def test_batch_usage_errors_exit_2(tmp_path, args, message):
    (tmp_path / "jobs.txt").write_text(f"{OK} {CIRCLE} {tmp_path / 'a.svg'}")
    result = run(["batch", str(tmp_path / "jobs.txt"), *args])
    assert result.exit_code == 2
    assert result.stderr.strip().splitlines()[-1] == f"Error: {message}"
    assert result.stdout == ""


def test_exit_codes(tmp_path):
    (tmp_path / "ok.txt").write_text(f"{OK} {CIRCLE} {tmp_path / 'a.svg'} --frames 3")
    (tmp_path / "empty.txt").write_text("# nothing to do\n")
    one = run(["batch", str(tmp_path / "ok.txt"), "-j", "2"])
    assert one.exit_code == 0
    assert summary(one) == (1, 1, 0, 0, 1)  # one job: one worker started, and the summary says so
    empty = run(["batch", str(tmp_path / "empty.txt")])
    assert empty.exit_code == 0 and empty.stdout == ""
    assert summary(empty)[:4] == (0, 0, 0, 0)
    missing = run(["batch", str(tmp_path / "nope.txt")])
    assert missing.exit_code == 2
    assert "No such file or directory" in missing.stderr.strip().splitlines()[-1]


def test_a_dead_worker_fails_only_its_job(tmp_path, monkeypatch):
    """A worker killed in the middle of a job (here: exits at once) fails that job; the rest run."""
    real = regmorph_cli.batch.run_job

    def dying(args, *rest):
        if args[3].endswith("dies.svg"):
            os._exit(7)
        return real(args, *rest)

    monkeypatch.setattr(regmorph_cli.batch, "run_job", dying)  # the forked workers inherit it
    if regmorph_cli.batch._context().get_start_method() != "fork":
        pytest.skip("the patched job reaches the workers by fork only")
    lines = [f"{OK} {CIRCLE} {tmp_path / name} --frames 3"
             for name in ("a.svg", "dies.svg", "b.svg", "c.svg")]
    (tmp_path / "jobs.txt").write_text("\n".join(lines))
    result = run(["batch", str(tmp_path / "jobs.txt"), "-j", "2"])
    assert result.exit_code == 1
    res = results(result.stdout)
    assert {j: r["status"] for j, r in res.items()} == {1: 0, 2: 1, 3: 0, 4: 0}
    assert res[2]["error"] == (f"Error: {OK}: the worker process died (status 7) while running "
                               "this job; no output was written")
    assert sorted(p.name for p in tmp_path.glob("*.svg")) == ["a.svg", "b.svg", "c.svg"]


def _env():
    env = dict(os.environ)
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    return env


def _signalled(tmp_path, workers: str, ready, sig, group: bool = False):
    """Run the batch of ``tmp_path/jobs.txt``, send ``sig`` once ``ready(proc)`` returns (to
    its process group when ``group``); the process, its stdout and stderr."""
    proc = subprocess.Popen(REGMORPH + ["batch", str(tmp_path / "jobs.txt"), "-j", workers],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=_env(), cwd=tmp_path,
                            start_new_session=group)
    try:
        ready(proc)
        if group:
            os.killpg(proc.pid, sig)
        else:
            proc.send_signal(sig)
        stdout, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    return proc, stdout, err


@pytest.mark.parametrize("group, workers, sig", [(False, "2", signal.SIGINT), (True, "2", signal.SIGINT),
                                                 (False, "1", signal.SIGINT), (False, "2", signal.SIGTERM)],
                         ids=["batch-only", "process-group", "in-process", "sigterm"])
def test_ctrl_c_leaves_no_partial_file(tmp_path, group, workers, sig):
    """SIGINT to the batch alone, or to its whole process group as Ctrl-C in a terminal sends
    it, interrupts every job: no frame, no temporary file, exit 130."""
    out = tmp_path / "frames"
    out.mkdir()
    lines = [f"{OK} {CIRCLE} {out / f'j{k}_%04d.svg'} --frames 800 --samples 200 -q" for k in range(4)]
    (tmp_path / "jobs.txt").write_text("\n".join(lines))
    proc, stdout, err = _signalled(tmp_path, workers, lambda proc: wait_until_writing(proc, out, "the batch"),
                                   sig, group)
    assert proc.returncode == 128 + sig
    lines = err.decode().strip().splitlines()
    assert lines[-1] == f"Error: interrupted ({sig.name}); existing outputs were left as they were"
    assert re.match(rf"^batch: 4 jobs, interrupted after 0: 0 ok, 0 failed, 0 skipped in [0-9.]+ s "
                    rf"\({workers} workers?\)$", lines[-2])
    assert b"Traceback" not in err
    assert stdout == b""
    assert os.listdir(out) == []


def test_each_file_is_fsynced_and_each_folder_once(tmp_path, monkeypatch):
    """No partial file even after a crash: every output is fsync'ed before its rename, as by
    morph; the folder (which only makes the new names durable) once, when the jobs are done."""
    import io_svg.atomic

    synced = []
    real = os.fsync

    def fsync(fd):
        synced.append(os.readlink(f"/proc/self/fd/{fd}"))
        return real(fd)

    if not os.path.exists("/proc/self/fd"):
        pytest.skip("needs /proc to name the synced files")
    monkeypatch.setattr(io_svg.atomic.os, "fsync", fsync)
    lines = [f"{OK} {CIRCLE} {tmp_path / f'{k}.svg'} --frames 3" for k in range(4)]
    (tmp_path / "jobs.txt").write_text("\n".join(lines))
    result = run(["batch", str(tmp_path / "jobs.txt"), "-j", "1"])
    assert result.exit_code == 0
    assert len(synced) == 5 and synced[-1] == str(tmp_path)
    assert all(Path(p).parent == tmp_path and Path(p).name.startswith(".regmorph-") for p in synced[:4])


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM, signal.SIGHUP], ids=lambda s: s.name)
def test_finished_results_are_printed_on_an_interrupt(tmp_path, sig):
    """Results are printed in job order, so the fast jobs after a slow first one wait: when
    Ctrl-C, SIGTERM or SIGHUP ends the batch, their lines are printed before it exits."""
    import time

    frames = tmp_path / "frames"
    frames.mkdir()
    fast = [tmp_path / f"{k}.svg" for k in range(3)]
    lines = [f"{OK} {CIRCLE} {frames / 'f_%04d.svg'} --frames 3000 --samples 200 -q"]
    lines += [f"{OK} {CIRCLE} {f} --frames 3 --samples 24" for f in fast]
    (tmp_path / "jobs.txt").write_text("\n".join(lines))

    def fast_done(proc):
        deadline = time.monotonic() + 60
        while not all(f.exists() for f in fast) and time.monotonic() < deadline and proc.poll() is None:
            time.sleep(0.01)
        time.sleep(0.5)  # the last fast result reaches the batch (it waits for job 1)
        assert proc.poll() is None, "the batch ended before it could be interrupted"

    proc, stdout, err = _signalled(tmp_path, "2", fast_done, sig)
    assert proc.returncode == 128 + sig
    got = [json.loads(line) for line in stdout.decode().splitlines()]
    assert [(r["job"], r["status"]) for r in got] == [(2, 0), (3, 0), (4, 0)]
    lines = err.decode().strip().splitlines()
    assert lines[-1] == f"Error: interrupted ({sig.name}); existing outputs were left as they were"
    assert re.match(r"^batch: 4 jobs, interrupted after 3: 3 ok, 0 failed, 0 skipped in [0-9.]+ s \(2 workers\)$",
                    lines[-2])
    assert os.listdir(frames) == []
