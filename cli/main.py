"""The ``regmorph`` command: a click group whose subcommands load on demand.

Subcommands live in their own modules and are imported only when invoked, so
``regmorph --help`` and each command pay only for what they use.
Every :class:`morphcore.RegmorphError` becomes ``Error: FILE: message`` on
stderr with exit status 1; usage mistakes exit 2 (click's own handling).
"""

from __future__ import annotations

import importlib

import click

from . import __version__

#: name -> "module:attribute" of each subcommand.
COMMANDS = {
    "morph": "cli.morph:morph",
    "turning": "cli.turning:turning",
    "check": "cli.check:check",
    "compare": "cli.compare:compare",
    "blend": "cli.blend:blend",
    "batch": "cli.batch:batch",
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
        from morphcore.errors import RegmorphError

        try:
            return super().invoke(ctx)
        except RegmorphError as exc:
            # One line: the file, what is wrong and what to do.
            raise click.ClickException(" ".join(str(exc).split())) from None


@click.group(cls=LazyGroup, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, "--version", prog_name="regmorph")
def main():
    """Morph closed SVG curves so that every intermediate curve is regular.

    \b
    Example:
      regmorph morph a.svg b.svg -o out.svg
    """
