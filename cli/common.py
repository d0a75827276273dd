"""Helpers shared by the subcommands: reading inputs, one place for `-`."""

from __future__ import annotations

import math
import os
import re
import sys

import click

from morphcore.errors import InputError, LimitError, RegmorphError

__all__ = ["read_input", "read_stdin", "check_vertex_limit", "UsageProblem", "FiniteFloatRange",
           "quiet_option", "check_frame_pattern", "MAX_PATTERN_WIDTH", "LimitedInt", "SAMPLES",
           "require_raster_usage", "require_stdout", "check_certified", "cli_message", "PARAMETER_FLAGS",
           "check_part_limit", "SAMPLES_HELP", "given_options"]


#: ``--samples`` help, the same for every command that samples curves.
SAMPLES_HELP = ("A fixed count of uniform samples per curve instead of the default adaptive "
                "sampling (each polygon within 1/1600 of the drawing's size of its curve); corners, "
                "knots and the vertices that keep turning numbers and corner signs are always added.")


class UsageProblem(click.ClickException):
    """The command line alone is wrong: ``Error: OPTION: message`` on stderr, exit status 2.

    The rule (README, "Exit codes"): a mistake that no input file could fix
    (an option's value outside its range or above its limit, options that
    conflict, an output name of the wrong kind, outputs that collide with each
    other or with an input, raster output without the raster extra) exits 2;
    what is learned from reading the inputs or from the work exits 1.
    """

    exit_code = 2

    def __init__(self, message: str, source: str | None = None) -> None:
        super().__init__(" ".join((f"{source}: {message}" if source else message).split()))


class FiniteFloatRange(click.FloatRange):
    """A :class:`click.FloatRange` that refuses NaN and infinities (exit 2)."""

    name = "finite float range"

    def convert(self, value, param, ctx):
        rv = click.FloatRange.convert(self, value, param, ctx)
        if not math.isfinite(rv):
            self.fail(f"{value!r} is not a finite number", param, ctx)
        return rv


class LimitedInt(click.IntRange):
    """An integer of at least ``min`` and at most a stated limit (above it: exit 2, with the limit).

    ``limit`` is an int or ``"module:NAME"`` of the constant that states it,
    imported only when the option is given (so that ``--help`` stays light).
    """

    name = "limited integer"

    def __init__(self, min: int, limit: int | str, what: str) -> None:
        super().__init__(min, None)
        self.limit, self.what = limit, what

    def convert(self, value, param, ctx):
        rv = click.IntRange.convert(self, value, param, ctx)
        limit = self.limit
        if isinstance(limit, str):
            import importlib

            module, name = limit.split(":")
            limit = getattr(importlib.import_module(module), name)
        if rv > limit:
            raise UsageProblem(f"{rv} {self.what} is above the limit of {limit}",
                               source=param.opts[-1] if param is not None and param.opts else None)
        return rv


#: ``--samples``: at least 3, at most io_svg.sample.MAX_SAMPLES.
SAMPLES = LimitedInt(3, "io_svg.sample:MAX_SAMPLES", "samples")


def require_raster_usage(output: str):
    """The raster modules, or exit 2 naming the extra: raster output without it is a usage mistake."""
    from io_svg.raster import require_raster

    try:
        return require_raster(source=output)
    except InputError as exc:
        raise UsageProblem(exc.message, source=output) from None


def require_stdout() -> None:
    """For commands whose result is standard output: a closed one (``>&-``) is an error, exit 1."""
    if sys.stdout is None:
        raise InputError("standard output is closed; this command prints its result there", source="-")


def given_options(ctx: click.Context) -> frozenset:
    """The names of the options given on the command line (or the environment), not left at
    their defaults."""
    from click.core import ParameterSource

    return frozenset(name for name in ctx.params
                     if ctx.get_parameter_source(name) not in (ParameterSource.DEFAULT, None))


def quiet_option(f):
    """``-q/--quiet``: no notes or progress on stderr (errors still go there)."""
    return click.option("-q", "--quiet", is_flag=True, help="No notes or progress on stderr.")(f)


#: Widest field a frame pattern may ask for (``%.999999999d`` would allocate gigabytes).
MAX_PATTERN_WIDTH = 32
_PATTERN_FIELD = re.compile(r"%(?P<flags>[-+ 0#]*)(?P<width>\d*)(?:\.(?P<prec>\d*))?(?P<conv>[diouxX])")


def check_frame_pattern(pattern: str) -> None:
    """Refuse a printf frame pattern that is not one integer field of sensible width (exit 2).

    Only ``%d``-style fields (``d i u o x X``, with flags, a width and a
    precision up to :data:`MAX_PATTERN_WIDTH`) and ``%%`` are allowed, so
    neither ``%c`` (a NUL byte in a file name) nor ``%.999999999d`` gets to
    Python's ``%`` operator.
    """
    fields = 0
    rest = pattern.replace("%%", "")
    for m in _PATTERN_FIELD.finditer(rest):
        fields += 1
        for part in ("width", "prec"):
            if m.group(part) and int(m.group(part)) > MAX_PATTERN_WIDTH:
                raise UsageProblem(f"the frame pattern's field {m.group(0)!r} is wider than "
                                   f"{MAX_PATTERN_WIDTH} digits; use %04d", source=pattern)
    if fields != 1 or _PATTERN_FIELD.sub("", rest).count("%"):
        raise UsageProblem("a frame pattern needs exactly one integer field such as %04d", source=pattern)


#: Inputs up to this size are checked for XML safety as soon as they are read,
#: before the heavy SVG modules load, so that a bomb is refused at once.
EARLY_CHECK_BYTES = 1 << 20


def read_input(path: str):
    """``(name, bytes)`` for ``-`` and for small files, else the path as given.

    A small input is read here and parsed once by the safe XML parser: an
    entity bomb, an external entity or malformed XML is refused at once, before
    svgpathtools and scipy are imported. The reader then takes those bytes
    (and parses them again into its own tree; the parse is cheap at this size).
    """
    if path == "-":
        data = read_stdin()
        _early_check(data, "<stdin>")
        return ("<stdin>", data)
    if not os.path.exists(path):
        raise InputError("no such file; check the path", source=path)
    if os.path.isfile(path) and os.path.getsize(path) <= EARLY_CHECK_BYTES:
        try:
            with open(path, "rb") as fh:
                data = fh.read()
        except OSError:
            return path  # the reader reports it with its own message
        _early_check(data, path)
        return (path, data)  # the reader takes the bytes read here: one read per file
    return path


def read_stdin() -> bytes:
    """Standard input's bytes, at most the file limit + 1 (so that a larger input is refused).

    ``regmorph morph - b.svg < /dev/zero`` stops after 20 MB with the file-size
    limit instead of growing without bound; a closed standard input (``<&-``)
    is an input error, not a traceback.
    """
    from io_svg.xmlsafe import MAX_FILE_BYTES, check_size

    stream = getattr(sys.stdin, "buffer", None)
    if stream is None:
        raise InputError("standard input is closed; give a file name instead of -", source="<stdin>")
    chunks, size = [], 0
    try:
        while size <= MAX_FILE_BYTES:
            chunk = stream.read(min(1 << 20, MAX_FILE_BYTES + 1 - size))
            if not chunk:
                break
            chunks.append(chunk)
            size += len(chunk)
    except (OSError, ValueError) as err:  # EBADF, or a closed file object
        raise InputError(f"cannot read standard input ({getattr(err, 'strerror', None) or err}); "
                         f"give a file name instead of -", source="<stdin>") from None
    data = b"".join(chunks)
    check_size(data, "<stdin>")
    return data


def _early_check(data: bytes, name: str) -> None:
    if len(data) <= EARLY_CHECK_BYTES:
        from io_svg.xmlsafe import parse_xml  # light: defusedxml and the standard library

        parse_xml(data, name)




def check_vertex_limit(frames: int, vertices: int, limit: int, source: str, what: str = "") -> None:
    """Refuse ``frames`` frames of ``vertices`` vertices above ``limit`` (LimitError, with the limit)."""
    total = frames * vertices
    if total > limit:
        raise LimitError(
            f"{frames} frames of {vertices} vertices is {total} vertices, above the limit "
            f"of {limit}{what}; use fewer --frames or --samples",
            source=source,
        )


def check_part_limit(parts: int, source: str, what: str) -> None:
    """Refuse more than io_svg.outline.MAX_SUBPATHS subpath morphs in one run (LimitError):
    ``parts`` counts each subpath once per method (compare) or per input (blend)."""
    from io_svg import outline

    if parts > outline.MAX_SUBPATHS:
        raise LimitError(f"{what}: {parts} subpath morphs, above the limit of {outline.MAX_SUBPATHS}; "
                         f"--select a part of the drawing", source=source)


def check_certified(certificates, times, source: str) -> None:
    """A regmorph frame that fails its certificate is a bug: say so, naming t (RegmorphError)."""
    import json

    import numpy as np

    if not certificates.all_regular:
        bad = int(np.flatnonzero(~certificates.regular)[0])
        raise RegmorphError(
            f"frame at t = {times[bad]:.4g} failed its regularity certificate "
            f"({json.dumps(certificates.frame(bad))}); this is a bug, please report it",
            source=source,
        )


#: Library messages name parameters (for notebook users); the CLI names its flags.
PARAMETER_FLAGS = {
    "pass allow_flips=True": "use --allow-flips",
    "allow_flips=True": "--allow-flips",
}


def cli_message(text: str) -> str:
    """A library error message on one line, with parameters replaced by the CLI's flags."""
    for parameter, flag in PARAMETER_FLAGS.items():
        text = text.replace(parameter, flag)
    return " ".join(text.split())
