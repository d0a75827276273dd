"""``regmorph batch JOBS``: many morphs in one run, paying Python's start-up once.

JOBS (a file, or ``-`` for standard input) holds one job per line::

    SOURCE TARGET OUTPUT [MORPH OPTIONS ...]

shell-quoted (``shlex``), with blank lines and ``#`` comments ignored, or a JSON
object per line: ``{"source": ..., "target": ..., "output": ..., "options":
[...]}`` (``options`` a list of words or one shell-quoted string). A job's
options are parsed by the ``morph`` command's own click parser, so they are
exactly ``morph``'s, and each job runs through the same entry point as
``regmorph morph SOURCE TARGET -o OUTPUT OPTIONS``: the files are
byte-identical to that command's.

Jobs run in ``-j N`` worker processes (default: the cores this process may
use), started once each; a free worker takes the next job, or one of the few
after it whose files it has read already (each worker keeps every input file's
shape and curves for its next jobs, :mod:`io_svg.filecache`). Every job's
result is one JSON line on standard output, in job order; one summary line goes
to standard error. A failing job never stops the others and
leaves no file (each morph writes its files as one atomic group); the batch
exits 1 if any job failed, 130 on Ctrl-C (every worker is interrupted, so no
partial or temporary file is left).

Each output file is fsync'ed before its rename, as by ``morph`` (no partial file
even after a crash of the machine); the folders' fsyncs, which only make the new
names durable, are done once per folder when each worker ends instead of once
per job (:func:`io_svg.atomic.folder_syncs_deferred`).
"""

from __future__ import annotations

import contextlib
import io
import json
import multiprocessing
import os
import shlex
import signal
import sys
import time
from collections import OrderedDict
from dataclasses import dataclass, field
from multiprocessing.connection import wait

import click

__all__ = ["batch", "Job", "read_jobs", "run_job"]

#: How many of the next jobs a free worker looks at to find one whose files it has read
#: already (their shapes and curves are in its caches); a job is passed over at most
#: this many times in a row, so that none waits long to be sent. (Results are emitted in
#: job order: a finished job's line waits for every job before it, a slow one included.)
AFFINITY_WINDOW = 8
#: Seconds the workers get to clean up after an interrupt before SIGTERM.
INTERRUPT_GRACE_S = 10.0
#: Modules every job needs, imported before the workers fork (each then pays nothing).
#: Not scipy.spatial (about 0.45 s, most of a batch's start-up): a compound job
#: imports it where it needs it (once per worker), a one-contour job never does.
PRELOAD = ("regmorph_cli.morph", "regmorph_cli.network_opts", "regmorph_cli.outputs", "regmorph_cli.report", "regmorph_cli.stream",
           "regmorph_cli.parts", "regmorph_cli.collisions", "regmorph_cli.progress",
           "io_svg.inputs", "io_svg.fit", "io_svg.stroke_outline", "io_svg.write", "io_svg.clearance",
           "io_svg.vertex_clearance", "io_svg.numbers",
           "io_svg.raster", "io_svg.atomic", "io_svg.filecache", "morphcore.pipeline", "morphcore.nesting_repair",
           "difflib")  # click's suggestions for a mistyped option


@dataclass
class Job:
    """One line of JOBS: its line number, and either morph's arguments or why not."""

    line: int
    source: str | None = None
    target: str | None = None
    output: str | None = None
    options: list = field(default_factory=list)
    error: str | None = None  # a usage error found while reading the line

    @property
    def args(self) -> list:
        """The arguments of ``regmorph morph`` for this job."""
        return [self.source, self.target, "--output", self.output, *self.options]  # long: click tries a short one as long first

    def result(self, status: int, error: str | None = None, seconds: float = 0.0,
               notes: list | None = None, skipped: bool = False) -> dict:
        return {"job": self.line, "source": self.source, "target": self.target,
                "output": self.output, "status": status, "error": error,
                "skipped": skipped, "seconds": round(seconds, 6), "notes": notes or []}


def read_jobs(text: str, name: str = "JOBS") -> list[Job]:
    """The jobs of a JOBS text (see the module notes); bad lines become jobs with an error."""
    jobs = []
    for number, raw in enumerate(text.splitlines(), start=1):
        stripped = raw.strip()
        if not stripped or stripped.startswith("#"):
            continue
        job = Job(number)
        try:
            if stripped.startswith("{"):
                _read_json_job(job, stripped)
            else:
                words = shlex.split(stripped, comments=True)
                if len(words) < 3:
                    raise ValueError(f"a job needs SOURCE TARGET OUTPUT, not {len(words)} "
                                     f"word{'s' if len(words) != 1 else ''}")
                job.source, job.target, job.output = words[:3]
                job.options = words[3:]
            _check_job(job)
        except ValueError as exc:
            job.error = f"Error: {name}:{number}: {exc}"
        jobs.append(job)
    return jobs


def _read_json_job(job: Job, text: str) -> None:
    try:
        obj = json.loads(text)
    except json.JSONDecodeError as exc:
        raise ValueError(f"not valid JSON ({exc.msg} at column {exc.colno})") from None
    if not isinstance(obj, dict):
        raise ValueError("a JSON job should be an object with source, target and output")
    missing = [k for k in ("source", "target", "output") if not isinstance(obj.get(k), str)]
    if missing:
        raise ValueError(f"a JSON job needs {', '.join(missing)} as strings")
    unknown = sorted(set(obj) - {"source", "target", "output", "options"})
    if unknown:
        raise ValueError(f"unknown key {unknown[0]!r}; the keys are source, target, output, options")
    options = obj.get("options", [])
    if isinstance(options, str):
        options = shlex.split(options)
    if not isinstance(options, list) or not all(isinstance(o, (str, int, float)) for o in options):
        raise ValueError("options should be a list of words or one string")
    job.source, job.target, job.output = obj["source"], obj["target"], obj["output"]
    job.options = [str(o) for o in options]


def _check_job(job: Job) -> None:
    """What a batch cannot run: standard input/output, help, a second output."""
    if "-" in (job.source, job.target):
        raise ValueError("a batch job cannot read standard input; give a file")
    if job.output == "-":
        raise ValueError("a batch job cannot write to standard output (it holds the results); "
                         "give a file")
    for word in job.options:
        if word in ("-h", "--help"):
            raise ValueError(f"{word} is not a job option; see regmorph morph --help")
        if word in ("-o", "--output") or word.startswith("--output="):
            raise ValueError("the output is the third word of a job; drop -o")


def _outputs(ctx: click.Context) -> list[str]:
    """Every file a parsed job writes (output or its frames, report, filmstrip)."""
    from .morph import MAX_FRAMES
    from .outputs import frame_names, output_kind, resolve_animation

    p = ctx.params
    names = [p["output"]]
    if output_kind(p["output"]) in ("frames", "png"):
        anim_keys = ("fps", "easing", "loop", "precision", "raster_width", "filmstrip",
                     "filmstrip_frames")
        anim = resolve_animation(ctx, p["output"], p["frames"], p["duration"],
                                 {k: p.get(k) for k in anim_keys}, max_frames=MAX_FRAMES)
        names = frame_names(p["output"], anim.frames)
    names += [p[k] for k in ("report", "filmstrip") if p.get(k)]
    return names


def _done(ctx: click.Context) -> bool:
    """True when every file the job writes exists already (``--skip-existing``)."""
    try:
        return all(os.path.exists(name) for name in _outputs(ctx))
    except (click.ClickException, ValueError):
        return False  # the job itself reports what is wrong


def run_job(args: list, skip_existing: bool = False) -> dict:
    """Run ``regmorph morph ARGS`` in this process, as the ``regmorph`` command does.

    The arguments are parsed once, by morph's own parser, and the command runs
    inside the group's error handling (:func:`regmorph_cli.main.command_errors`).
    With ``skip_existing`` a job whose files all exist is not run (``"skipped"``).

    Returns ``{"status", "error", "seconds", "notes", "skipped"}``: the exit status
    morph would have, its ``Error:`` line, the wall time and the lines it printed
    on stderr (notes). Ctrl-C propagates as KeyboardInterrupt (after the morph's
    atomic group removed its temporary files).
    """
    from .main import command_errors
    from .main import main as app
    from .morph import morph

    captured = io.StringIO()
    status, error, skipped = 0, None, False
    t0 = time.perf_counter()
    try:
        with contextlib.redirect_stderr(captured), contextlib.redirect_stdout(io.StringIO()), \
                click.Context(app, info_name="regmorph", **app.context_settings) as top, command_errors():
            with morph.make_context("morph", list(args), parent=top) as ctx:
                if ctx.params.get("report") == "-":
                    raise click.UsageError("a batch job cannot write its report to standard output; give a file")
                skipped = skip_existing and _done(ctx)
                if not skipped:
                    morph.invoke(ctx)
    except click.ClickException as exc:  # RegmorphError (via command_errors) and usage errors
        status, error = exc.exit_code, f"Error: {exc.format_message()}"
    except click.exceptions.Exit as exc:
        status = exc.exit_code
    except click.Abort:  # click's form of KeyboardInterrupt
        raise KeyboardInterrupt from None
    except SystemExit as exc:  # the group ends an interrupted command with 128 + the signal
        code = exc.code if isinstance(exc.code, int) else 1
        if code == 128 + signal.SIGINT:
            raise KeyboardInterrupt from None
        if code > 128:
            from .main import Terminated

            raise Terminated(code - 128) from None
        raise
    except Exception as exc:  # a bug: this job fails, the batch goes on
        status = 1
        error = (f"Error: {args[0]}: internal error ({type(exc).__name__}: {exc}); "
                 "this is a bug, please report it")
    seconds = 0.0 if skipped else time.perf_counter() - t0
    notes = [line for line in captured.getvalue().splitlines() if line.strip() and line != error]
    return {"status": status, "error": error, "seconds": seconds, "notes": notes, "skipped": skipped}


@contextlib.contextmanager
def _job_state():
    """What a process running many jobs keeps: each output folder fsync'ed once, when it
    ends; each input file's shape and curves computed once (io_svg.filecache)."""
    from io_svg.atomic import folder_syncs_deferred
    from io_svg.filecache import per_file_caches

    with folder_syncs_deferred(), per_file_caches():
        yield


def _worker(conn, skip_existing: bool = False) -> None:
    """A worker process: run the jobs sent over ``conn`` until it sends None."""
    try:
        for module in PRELOAD:  # spawned workers import once here; forked ones have them
            with contextlib.suppress(ImportError):
                __import__(module)
        with _job_state():
            while True:
                args = conn.recv()
                if args is None:
                    return
                conn.send(run_job(args, skip_existing))
    except (KeyboardInterrupt, EOFError, BrokenPipeError):
        sys.exit(128 + signal.SIGINT)
    except BaseException as exc:
        from .main import Terminated

        if isinstance(exc, Terminated):  # SIGTERM from the batch: the job has cleaned up
            sys.exit(128 + exc.signum)
        raise


def _context():
    methods = multiprocessing.get_all_start_methods()
    return multiprocessing.get_context("fork" if "fork" in methods else "spawn")


def _cores() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:
        return os.cpu_count() or 1


class _Pool:
    """Worker processes that each run one job at a time; a dead worker fails its job only."""

    def __init__(self, size: int, skip_existing: bool = False) -> None:
        self.size = size
        self.skip_existing = skip_existing
        self.mp = _context()
        if self.mp.get_start_method() == "fork":
            for module in PRELOAD:  # imported once, shared by every forked worker
                with contextlib.suppress(ImportError):
                    __import__(module)
        self.busy: dict = {}  # connection -> (process, job)
        self.idle: list = []

    def _start(self):
        # A forked child flushes the standard streams it inherits: flush them first
        # so that no result line is written twice.
        sys.stdout.flush()
        sys.stderr.flush()
        parent, child = self.mp.Pipe()
        proc = self.mp.Process(target=_worker, args=(child, self.skip_existing), daemon=True)
        proc.start()
        child.close()
        return proc, parent

    def run(self, jobs, emit) -> None:
        """Run ``jobs``, calling ``emit(job, result)`` for each in job order (a result
        that finishes early waits for the jobs before it; all are emitted on an interrupt).

        A free worker takes, of the next :data:`AFFINITY_WINDOW` jobs, the first whose
        files it has used most recently (its per-file caches hold them,
        :mod:`io_svg.filecache`); a job passed over that many times is taken next.
        """
        from io_svg.filecache import MAX_SHAPES

        pending = list(range(len(jobs)))  # indices of the jobs not sent yet, in job order
        finished: dict = {}  # index -> result, until the jobs before it are emitted
        order = {"next": 0, "passed": 0}

        def done(k, res):
            finished[k] = res
            while order["next"] in finished:
                i = order["next"]
                emit(jobs[i], finished.pop(i))
                order["next"] += 1

        workers = [self._start() for _ in range(min(self.size, len(jobs)))]
        self.idle = workers
        files: dict = {}  # connection -> OrderedDict of the files its worker used, most recent last
        try:
            while pending or self.busy:
                while pending and self.idle:
                    proc, conn = self.idle.pop()
                    used = files.setdefault(conn, OrderedDict())
                    k = self._choose(jobs, pending, used, order)
                    job = jobs[k]
                    conn.send(job.args)
                    for name in (job.source, job.target):
                        used[name] = None
                        used.move_to_end(name)
                    while len(used) > MAX_SHAPES:
                        used.popitem(last=False)
                    self.busy[conn] = (proc, k)
                ready = wait([*self.busy, *(p.sentinel for p, _ in self.busy.values())])
                for conn in list(self.busy):
                    proc, k = self.busy[conn]
                    if conn in ready or proc.sentinel in ready:
                        try:
                            res = conn.recv() if conn.poll() else None
                        except (EOFError, OSError):
                            res = None
                        del self.busy[conn]
                        if res is None:  # the worker died in the middle of the job
                            proc.join()
                            conn.close()
                            files.pop(conn, None)
                            done(k, _died(jobs[k], proc.exitcode))
                            if pending:
                                self.idle.append(self._start())
                            continue
                        done(k, res)
                        self.idle.append((proc, conn))
        except BaseException:
            for k in sorted(finished):  # what finished is reported, even out of order
                emit(jobs[k], finished.pop(k))
            self._interrupt()
            raise
        for proc, conn in self.idle:
            with contextlib.suppress(OSError):
                conn.send(None)
            proc.join()

    @staticmethod
    def _choose(jobs, pending: list, used, order: dict) -> int:
        """The index of the job a worker that used ``used`` takes next (removed from ``pending``)."""
        best, score = 0, -1
        for pos, k in enumerate(pending[:AFFINITY_WINDOW]):
            mine = (jobs[k].source in used) + (jobs[k].target in used)
            if mine > score:
                best, score = pos, mine
                if mine == 2:
                    break
        if best and order["passed"] >= AFFINITY_WINDOW:
            best = 0  # the first job has waited long enough
        order["passed"] = order["passed"] + 1 if best else 0
        return pending.pop(best)

    def _interrupt(self) -> None:
        """Interrupt every worker (their morphs remove their temporary files), then reap them."""
        procs = [p for p, _ in self.busy.values()] + [p for p, _ in self.idle]
        for proc in procs:
            if proc.is_alive():
                with contextlib.suppress(OSError):
                    os.kill(proc.pid, signal.SIGINT)
        deadline = time.monotonic() + INTERRUPT_GRACE_S
        for proc in procs:
            proc.join(max(0.0, deadline - time.monotonic()))
            if proc.is_alive():
                proc.terminate()  # SIGTERM: an open atomic group still cleans up
                proc.join()


def _died(job: Job, code) -> dict:
    how = f"signal {-code}" if code is not None and code < 0 else f"status {code}"
    return {"status": 1, "error": f"Error: {job.source}: the worker process died ({how}) "
                                  "while running this job; no output was written",
            "seconds": 0.0, "notes": []}


def _shard(text: str | None):
    if text is None:
        return None
    try:
        i, n = (int(part) for part in text.split("/"))
    except ValueError:
        raise click.BadParameter(f"{text!r} is not I/N (such as 1/4)", param_hint="--shard") from None
    if not 1 <= i <= n:
        raise click.BadParameter(f"{text!r}: I must be between 1 and N", param_hint="--shard")
    return i, n


@click.command("batch")
@click.argument("jobs_file", metavar="JOBS", type=click.File("r", encoding="utf-8"))
@click.option("-j", "--jobs", "workers", type=click.IntRange(1, 1024), default=None, metavar="N",
              help="Worker processes [default: the cores]; 1 runs the jobs in this process.")
@click.option("--shard", metavar="I/N", default=None,
              help="Run only jobs I, I+N, I+2N, ... (1 <= I <= N, counting jobs, not lines).")
@click.option("--skip-existing", is_flag=True,
              help="Skip jobs whose output (and report and filmstrip) already exist.")
def batch(jobs_file, workers, shard, skip_existing):
    """Run many morphs in one process: one job per line of JOBS (a file, or -).

    A line is SOURCE TARGET OUTPUT followed by any options of `regmorph morph`,
    shell-quoted, or a JSON object {"source", "target", "output", "options"}.
    Each job's result is a JSON line on stdout; a summary goes to stderr. Exit
    status 1 if any job failed.

    \b
    Examples:
      regmorph batch jobs.txt -j 2
      regmorph batch jobs.txt --shard 3/8 --skip-existing
      printf 'a.svg b.svg out.svg --frames 30\\n' | regmorph batch -
    """
    part = _shard(shard)
    started = time.perf_counter()
    name = getattr(jobs_file, "name", "JOBS")
    name = "<stdin>" if name == "<stdin>" or name == "-" else name
    jobs = read_jobs(jobs_file.read(), name)
    if part is not None:
        jobs = [job for k, job in enumerate(jobs) if k % part[1] == part[0] - 1]
    counts = {"ok": 0, "failed": 0, "skipped": 0}

    def emit(job, res):
        skipped = res.get("skipped", False)
        counts["skipped" if skipped else "ok" if res["status"] == 0 else "failed"] += 1
        line = job.result(res["status"], res["error"], res["seconds"], res["notes"], skipped=skipped)
        click.echo(json.dumps(line))
        sys.stdout.flush()

    # Jobs are parsed where they run (once each, by morph's parser): a usage error
    # in a job's options is that job's result, like any other failure.
    runnable = []
    for job in jobs:
        if job.error:
            emit(job, {"status": 2, "error": job.error, "seconds": 0.0, "notes": []})
        else:
            runnable.append(job)
    size = workers or _cores()
    shown = min(size, max(len(runnable), 1))  # the pool starts no more workers than jobs: say what ran
    try:
        if size == 1:
            with _job_state():
                for job in runnable:
                    emit(job, run_job(job.args, skip_existing))
        else:
            _Pool(size, skip_existing).run(runnable, emit)
    except BaseException as exc:  # Ctrl-C or a terminating signal: the group prints it, exits 128 + n
        if not isinstance(exc, Exception):
            click.echo(_summary(counts, len(jobs), started, shown, interrupted=True), err=True)
        raise
    click.echo(_summary(counts, len(jobs), started, shown), err=True)
    if counts["failed"]:
        raise click.exceptions.Exit(1)


def _summary(counts, total, started, size, interrupted=False) -> str:
    done = counts["ok"] + counts["failed"] + counts["skipped"]
    head = f"batch: {total} job{'s' if total != 1 else ''}"
    if interrupted:
        head += f", interrupted after {done}"
    return (f"{head}: {counts['ok']} ok, {counts['failed']} failed, {counts['skipped']} skipped "
            f"in {time.perf_counter() - started:.2f} s ({size} worker{'s' if size != 1 else ''})")
