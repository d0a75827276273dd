"""regmorph's command line: one module per subcommand, registered in regmorph_cli.main."""

from importlib.metadata import version

#: The installed distribution's version: pyproject.toml is its one source.
__version__ = version("regmorph")
