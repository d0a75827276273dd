"""`regmorph batch` keeps each input file's shape and curves for the next jobs of a worker
(io_svg/filecache.py): the outputs stay byte-identical to `regmorph morph`'s."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

import io_svg.inputs
from io_svg import filecache
from io_svg.filecache import LRU, per_file_caches
from regmorph_cli.batch import run_job
from regmorph_cli.main import main

ROOT = Path(__file__).resolve().parents[2]
ICONS = ROOT / "tests" / "data" / "icons"
BAD = ROOT / "tests" / "data" / "bad"
OK, CIRCLE = BAD / "ok-square.svg", BAD / "ok-circle.svg"
LEFT, RIGHT = ICONS / "mdi" / "arrow-left.svg", ICONS / "mdi" / "arrow-right.svg"
HEART, MOON = ICONS / "fontawesome" / "regular-heart.svg", ICONS / "fontawesome" / "regular-moon.svg"
OPTS = ["--frames", "7", "-q"]
LUCIDE_HEART, LUCIDE_HOUSE = ICONS / "lucide" / "heart.svg", ICONS / "lucide" / "house.svg"


def run(args):
    return CliRunner().invoke(main, args, catch_exceptions=False)


def results(stdout: str) -> dict:
    return {rec["job"]: rec for rec in map(json.loads, stdout.splitlines())}


@pytest.fixture
def reads(monkeypatch):
    """The (file, options) of every shape actually read (not taken from the cache)."""
    seen = []
    real = io_svg.inputs.read_shape

    def counting(src, **kw):
        seen.append((kw["name"], kw["select"], kw["subpath"], kw["strokes"]))
        return real(src, **kw)

    monkeypatch.setattr(io_svg.inputs, "read_shape", counting)
    return seen


def _morph(a, b, out, opts=OPTS):
    r = run(["morph", str(a), str(b), "-o", str(out), *opts])
    return r


@pytest.mark.parametrize("workers", ["1", "2"])
def test_reused_files_give_the_outputs_of_morph(tmp_path, workers):
    """The same pair twice, a file as the source of one job and the target of another, a file
    into itself, and another option of the same file: every output is morph's, byte for byte."""
    cases = [(LEFT, RIGHT, OPTS), (LEFT, RIGHT, OPTS), (RIGHT, HEART, OPTS), (HEART, LEFT, OPTS),
             (LEFT, LEFT, OPTS), (MOON, HEART, OPTS), (HEART, MOON, [*OPTS, "--fit", "bbox"]),
             (LEFT, RIGHT, [*OPTS, "--strokes", "outline"]), (MOON, RIGHT, OPTS),
             (LUCIDE_HEART, LUCIDE_HOUSE, OPTS), (LUCIDE_HOUSE, LUCIDE_HEART, OPTS)]  # outlined kept shapes
    (tmp_path / "batch").mkdir()
    (tmp_path / "morph").mkdir()
    lines = []
    for k, (a, b, opts) in enumerate(cases):
        lines.append(" ".join([str(a), str(b), str(tmp_path / "batch" / f"{k}.svg"), *opts]))
        assert _morph(a, b, tmp_path / "morph" / f"{k}.svg", opts).exit_code == 0
    (tmp_path / "jobs.txt").write_text("\n".join(lines))
    result = run(["batch", str(tmp_path / "jobs.txt"), "-j", workers])
    assert result.exit_code == 0, result.output
    for k in range(len(cases)):
        assert (tmp_path / "batch" / f"{k}.svg").read_bytes() == (tmp_path / "morph" / f"{k}.svg").read_bytes(), k


def test_each_file_is_read_once_per_worker(tmp_path, reads):
    """In one worker (-j 1) each (file, reading options) is read once, however many jobs use it."""
    pairs = [(LEFT, RIGHT), (RIGHT, LEFT), (LEFT, RIGHT), (HEART, LEFT), (RIGHT, HEART)]
    lines = [f"{a} {b} {tmp_path / f'{k}.svg'} --frames 3 -q" for k, (a, b) in enumerate(pairs)]
    lines.append(f"{LEFT} {RIGHT} {tmp_path / 'outline.svg'} --frames 3 -q --strokes outline")
    (tmp_path / "jobs.txt").write_text("\n".join(lines))
    result = run(["batch", str(tmp_path / "jobs.txt"), "-j", "1"])
    assert result.exit_code == 0, result.output
    assert sorted(reads) == sorted([(str(f), None, None, "auto") for f in (LEFT, RIGHT, HEART)]
                                   + [(str(f), None, None, "outline") for f in (LEFT, RIGHT)])
    # plain morph keeps nothing: two morphs of the same pair read both files twice
    reads.clear()
    for k in range(2):
        assert _morph(LEFT, RIGHT, tmp_path / f"m{k}.svg").exit_code == 0
    assert len(reads) == 4


def test_a_file_changed_between_jobs_is_read_again(tmp_path, reads):
    """The key is the file's bytes: a file rewritten between two jobs of one worker gives the
    new file's morph; back to the old bytes, the old shape is used again."""
    moving = tmp_path / "icon.svg"
    (tmp_path / "m").mkdir()
    outputs, misses = [], []
    with per_file_caches():
        for k, content in enumerate((LEFT, HEART, LEFT)):
            shutil.copyfile(content, moving)
            reads.clear()
            res = run_job([str(moving), str(RIGHT), "-o", str(tmp_path / f"{k}.svg"), *OPTS])
            assert res["status"] == 0, res
            misses.append(len(reads))
            outputs.append((tmp_path / f"{k}.svg").read_bytes())
            assert _morph(moving, RIGHT, tmp_path / "m" / f"{k}.svg").exit_code == 0
            assert outputs[-1] == (tmp_path / "m" / f"{k}.svg").read_bytes()
    assert outputs[0] != outputs[1] and outputs[0] == outputs[2]
    assert misses == [2, 1, 0]  # both files; the rewritten icon; nothing (the first bytes again)


def test_a_changed_file_between_two_batches(tmp_path):
    """Two batches over the same JOBS, the source rewritten in between: each writes what
    morph writes for the file as it then was."""
    moving = tmp_path / "icon.svg"
    (tmp_path / "jobs.txt").write_text(f"{moving} {RIGHT} {tmp_path / 'out.svg'} {' '.join(OPTS)}\n"
                                       f"{RIGHT} {moving} {tmp_path / 'back.svg'} {' '.join(OPTS)}\n")
    for content in (LEFT, MOON):
        shutil.copyfile(content, moving)
        assert run(["batch", str(tmp_path / "jobs.txt"), "-j", "2"]).exit_code == 0
        assert _morph(moving, RIGHT, tmp_path / "m.svg").exit_code == 0
        assert _morph(RIGHT, moving, tmp_path / "mb.svg").exit_code == 0
        assert (tmp_path / "out.svg").read_bytes() == (tmp_path / "m.svg").read_bytes()
        assert (tmp_path / "back.svg").read_bytes() == (tmp_path / "mb.svg").read_bytes()


@pytest.mark.parametrize("bound, expected", [(1, 6), (2, 4), (3, 3)])
def test_the_bound_is_honoured(tmp_path, reads, bound, expected):
    """At most ``bound`` shapes (and here two curves) are kept, least recently used dropped
    first: each job morphs a file into itself (its target a hit whatever the bound)."""
    files = [LEFT, RIGHT, LEFT, HEART, LEFT, RIGHT]
    with per_file_caches(shapes=bound, curves=2):
        for k, f in enumerate(files):
            res = run_job([str(f), str(f), "-o", str(tmp_path / f"{k}.svg"), "--frames", "3", "-q"])
            assert res["status"] == 0, res
            assert len(filecache._shapes) <= bound and len(filecache._curves) <= 2
    assert len(reads) == expected
    out = [(tmp_path / f"{k}.svg").read_bytes() for k in range(len(files))]
    assert out[0] == out[2] == out[4] and out[1] == out[5]  # read or taken from the cache: the same bytes
    assert filecache.stats() == {}  # nothing kept once the worker's jobs are done


def test_lru_bounds_count_and_size():
    cache = LRU(3, size=10)
    for k in range(5):
        cache.put(k, str(k), 2)
    assert len(cache) == 3 and cache.get(0) is None and cache.get(4) == "4"
    cache.get(2)  # now the most recent: 3 goes first
    cache.put("big", "x", 7)
    assert cache.get(3) is None and cache.get(2) == "2" and cache.used <= 10
    cache.put("huge", "y", 11)  # over the size bound alone: not kept, nothing dropped for it
    assert cache.get("huge") is None and cache.get("big") == "x"


def test_handed_out_curves_cannot_be_changed():
    """A cached curve's arrays are read-only: a job that changed one in place would fail
    instead of changing the next job's morph."""
    from svgpathtools import parse_path

    from io_svg.sample import _curves

    path = parse_path("M0 0 L10 0 L10 10 Q0 10 0 0 Z")
    with per_file_caches():
        first = _curves([dict(path0=path, path1=path)])[id(path)]
        again = parse_path("M0 0 L10 0 L10 10 Q0 10 0 0 Z")
        second = _curves([dict(path0=again, path1=again)])[id(again)]
        assert second is first
        assert filecache.stats()["curves"][:2] == (1, 1)
        with pytest.raises(ValueError):
            first.table_points[0] = 0
    assert first.turning.turning_number == 1
    fresh = _curves([dict(path0=path, path1=path)])[id(path)]  # outside: built anew, as morph does
    assert fresh is not first and np.array_equal(fresh.table_points, first.table_points)


@pytest.mark.parametrize("workers", ["1", "2"])
def test_a_bad_file_fails_every_job_that_uses_it(tmp_path, workers):
    """A file that cannot be read, used by three jobs (twice as source, once as target): each
    gets morph's own error line; the good jobs around them are written."""
    bad = BAD / "zero-area.svg"
    lines = [f"{bad} {OK} {tmp_path / 'a.svg'}", f"{OK} {CIRCLE} {tmp_path / 'b.svg'}",
             f"{bad} {CIRCLE} {tmp_path / 'c.svg'}", f"{CIRCLE} {bad} {tmp_path / 'd.svg'}"]
    (tmp_path / "jobs.txt").write_text("\n".join(f"{line} --frames 3" for line in lines))
    result = run(["batch", str(tmp_path / "jobs.txt"), "-j", workers])
    assert result.exit_code == 1
    res = results(result.stdout)
    expected = {}
    for j, (a, b) in {1: (bad, OK), 3: (bad, CIRCLE), 4: (CIRCLE, bad)}.items():
        r = _morph(a, b, tmp_path / "x.svg", ["--frames", "3"])
        assert r.exit_code == 1
        expected[j] = r.stderr.strip().splitlines()[-1]
    assert expected[1] == expected[3] == expected[4] and expected[1].startswith(f"Error: {bad}: ")
    assert {j: (r["status"], r["error"]) for j, r in res.items()} == {
        1: (1, expected[1]), 2: (0, None), 3: (1, expected[3]), 4: (1, expected[4])}
    assert sorted(p.name for p in tmp_path.glob("*.svg")) == ["b.svg"]


def test_results_come_in_job_order(tmp_path):
    """With two workers a slow first job finishes last, yet the JSON lines are in job order."""
    lines = [f"{HEART} {MOON} {tmp_path / 'slow.svg'} --frames 300 -q"]
    lines += [f"{OK} {CIRCLE} {tmp_path / f'{k}.svg'} --frames 3 --samples 24" for k in range(5)]
    (tmp_path / "jobs.txt").write_text("\n".join(lines))
    result = run(["batch", str(tmp_path / "jobs.txt"), "-j", "2"])
    assert result.exit_code == 0, result.output
    assert [json.loads(line)["job"] for line in result.stdout.splitlines()] == [1, 2, 3, 4, 5, 6]


def test_a_free_worker_takes_a_job_of_its_files():
    """Of the next AFFINITY_WINDOW jobs a worker takes the first with the most files it has
    used; the first job is passed over at most AFFINITY_WINDOW times in a row."""
    from regmorph_cli.batch import AFFINITY_WINDOW, Job, _Pool

    jobs = [Job(k, f"s{k % 3}.svg", f"t{k}.svg", f"o{k}.svg") for k in range(40)]
    order = {"next": 0, "passed": 0}
    pending = list(range(len(jobs)))
    assert _Pool._choose(jobs, pending, {}, order) == 0  # nothing used yet: the first job
    used = {"s2.svg": None}
    assert _Pool._choose(jobs, pending, used, order) == 2
    assert _Pool._choose(jobs, pending, {"s1.svg": None, "t7.svg": None}, order) == 7  # both files
    assert _Pool._choose(jobs, pending, used, order) == 5
    assert pending[:3] == [1, 3, 4] and order["passed"] == 3
    # a first job that no worker has files of: passed over AFFINITY_WINDOW times, then taken
    jobs = [Job(1, "other.svg", "other.svg", "o.svg")] + [Job(k, "s.svg", f"t{k}.svg", f"o{k}.svg") for k in range(2, 40)]
    order, pending = {"next": 0, "passed": 0}, list(range(len(jobs)))
    taken = [_Pool._choose(jobs, pending, {"s.svg": None}, order) for _ in range(AFFINITY_WINDOW + 2)]
    assert taken == [*range(1, AFFINITY_WINDOW + 1), 0, AFFINITY_WINDOW + 1]


def test_the_segment_bound_is_honoured(tmp_path, reads):
    """Shapes are kept up to MAX_SHAPE_SEGMENTS segments in all: with room for one of two
    icons, the second drops the first; a shape larger than the room alone is never kept."""
    from io_svg.read import read_shape

    sizes = {f: sum(len(p) for p in read_shape(str(f)).subpaths) for f in (LEFT, HEART)}
    room = max(sizes.values())
    with per_file_caches(shape_segments=room):
        for k, f in enumerate([LEFT, HEART, LEFT, LEFT]):
            assert run_job([str(f), str(f), "-o", str(tmp_path / f"{k}.svg"), "--frames", "3", "-q"])["status"] == 0
            assert filecache._shapes.used <= room
    assert [r[0] for r in reads] == [str(LEFT), str(HEART), str(LEFT)]
    reads.clear()
    with per_file_caches(shape_segments=min(sizes.values()) - 1):
        for k in range(2):
            assert run_job([str(LEFT), str(HEART), "-o", str(tmp_path / f"{k}.svg"), "-q"])["status"] == 0
        assert len(filecache._shapes) == 0
    assert len(reads) == 4


LUCIDE = ICONS / "lucide"
STROKED = [LUCIDE / f"{n}.svg" for n in ("heart", "house", "carrot", "users", "folder-dot", "wifi-cog")]


def _held_segments() -> int:
    """Segments of every path reachable from the kept shapes, outlined versions included."""
    paths = {}
    for shape, _ in filecache._shapes._items.values():
        for s in [shape, *shape.reading.built.values()]:
            paths.update((id(p), p) for p in s.subpaths)
    return sum(len(p) for p in paths.values())


def test_outlined_strokes_count_in_the_segment_bound():
    """Outlining a kept shape's strokes (a later job's --strokes auto) makes it hold 10-30
    times its centreline segments: the bound counts them, so it holds for stroked icon sets."""
    from io_svg.inputs import choose_strokes, read_input_shape

    def shape(f):
        return read_input_shape((f.name, f.read_bytes()))

    with per_file_caches():  # no bound reached: heart alone grows from 8 segments to 8 + 195
        heart, house = shape(LUCIDE / "heart.svg"), shape(LUCIDE / "house.svg")
        before = filecache._shapes.used
        a, _ = choose_strokes(heart, house, "outline")
        assert filecache._shapes.used == _held_segments() > before + sum(len(p) for p in a.subpaths) - 1
        assert a is not heart.reading.built[None]  # what a job gets is a copy
    bound = 600
    with per_file_caches(shape_segments=bound):
        for k, f in enumerate(STROKED):
            for g in STROKED[k + 1:k + 3]:
                for strokes in ("auto", "outline"):
                    choose_strokes(shape(f), shape(g), strokes)
                    assert filecache._shapes.used == _held_segments() <= bound, (f.name, g.name)
        assert len(filecache._shapes) > 0


def test_a_kept_curve_holds_only_its_own_arrays():
    """A kept curve of a drawing of many subpaths holds copies of its arrays, not views into
    the tables of all the job's curves; every one is read-only and counted."""
    from svgpathtools import parse_path

    from io_svg.sample import Curve, _curves

    d = " ".join(f"M{3 * k + 2} 0 A1 1 0 0 1 {3 * k} 0 A1 1 0 0 1 {3 * k + 2} 0 Z" for k in range(100))
    paths = parse_path(d).continuous_subpaths()
    with per_file_caches(curves=1):
        got = _curves([dict(path0=p, path1=p) for p in paths])
        kept = [c for c, _ in filecache._curves._items.values()]
        assert len(kept) == 1 and isinstance(kept[0], Curve) and kept[0] in got.values()
        c = kept[0]
        arrays = {}
        for holder in (c, c.segments, c.turning):
            for v in vars(holder).values():
                for a in (v if isinstance(v, tuple) else (v,)):
                    if isinstance(a, np.ndarray):
                        arrays[id(a)] = a
        assert len(arrays) >= 12
        for a in arrays.values():
            assert a.base is None or a.base.nbytes <= a.nbytes
            assert not a.flags.writeable
        assert filecache._curves.used == sum(a.nbytes for a in arrays.values()) < 20_000
    fresh = _curves([dict(path0=p, path1=p) for p in paths])  # outside a batch: the same numbers
    same = fresh[id(paths[-1])] if id(paths[-1]) in fresh else None
    assert same is not None and np.array_equal(same.F, got[id(paths[-1])].F)
