"""The ``regmorph`` command: a click group whose subcommands load on demand.

Subcommands live in their own modules and are imported only when invoked, so
``regmorph --help`` and each command pay only for what they use.
Every :class:`morphcore.RegmorphError` becomes ``Error: FILE: message`` on
stderr with exit status 1; usage mistakes exit 2 (click's own handling, and
:class:`regmorph_cli.common.UsageProblem`). Ctrl-C exits 130; SIGTERM, SIGHUP and
SIGQUIT exit 128 + the signal's number (143, 129, 131) after the same
clean-up: temporary files are removed and existing outputs are left as they
were (``io_svg.atomic``).
"""

from __future__ import annotations

import contextlib
import importlib
import signal

import click

from .common import cli_message

#: name -> "module:attribute" of each subcommand.
COMMANDS = {
    "morph": "regmorph_cli.morph:morph",
    "turning": "regmorph_cli.turning:turning",
    "check": "regmorph_cli.check:check",
    "compare": "regmorph_cli.compare:compare",
    "blend": "regmorph_cli.blend:blend",
    "batch": "regmorph_cli.batch:batch",
}


class LazyGroup(click.Group):
    """A group that imports a subcommand's module only when it is used."""

    def list_commands(self, ctx):
        return sorted(COMMANDS)

    def get_command(self, ctx, name):
        target = COMMANDS.get(name)
        if target is None:
            return None
        module, attr = target.split(":")
        return getattr(importlib.import_module(module), attr)

    def invoke(self, ctx):
        with command_errors():
            return super().invoke(ctx)


@contextlib.contextmanager
def command_errors():
    """What the group does around every command (``regmorph batch`` around each job too): a
    RegmorphError becomes click's one-line error, Ctrl-C and the terminating signals end
    the run with 128 + the signal after saying so."""
    from morphcore.errors import RegmorphError

    previous = _terminate_cleanly()
    try:
        yield
    except RegmorphError as exc:
        # One line: the file, what is wrong and what to do.
        raise click.ClickException(cli_message(str(exc))) from None
    except KeyboardInterrupt:
        click.echo("Error: interrupted (SIGINT); existing outputs were left as they were", err=True)
        raise SystemExit(128 + signal.SIGINT) from None
    except Terminated as exc:
        click.echo(f"Error: interrupted ({signal.Signals(exc.signum).name}); existing outputs were left "
                   f"as they were", err=True)
        raise SystemExit(128 + exc.signum) from None
    finally:
        for sig, handler in previous.items():
            with contextlib.suppress(ValueError, OSError, TypeError):
                signal.signal(sig, handler)


class Terminated(BaseException):
    """SIGTERM, SIGHUP or SIGQUIT arrived: unwinds like Ctrl-C so that clean-up runs."""

    def __init__(self, signum: int) -> None:
        super().__init__(signum)
        self.signum = signum


#: Signals that end a run like Ctrl-C does (clean-up first), exit 128 + number.
TERMINATING = tuple(getattr(signal, name) for name in ("SIGTERM", "SIGHUP", "SIGQUIT") if hasattr(signal, name))


def _raise_terminated(signum, frame):
    raise Terminated(signum)


def _terminate_cleanly() -> dict:
    """Turn the terminating signals into :class:`Terminated` (main thread only); the old handlers."""
    previous = {}
    for sig in TERMINATING:
        with contextlib.suppress(ValueError, OSError):  # not the main thread: leave them be
            previous[sig] = signal.signal(sig, _raise_terminated)
    return previous


@click.group(cls=LazyGroup, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(None, "--version", package_name="regmorph", prog_name="regmorph")  # looked up on use
def main():
    """Morph closed SVG curves so that every intermediate curve is regular.

    \b
    Example:
      regmorph morph a.svg b.svg -o out.svg
    """
