"""regmorph's command line: one module per subcommand, registered in regmorph_cli.main."""

__all__ = ["__version__"]


def __getattr__(name):
    # The installed distribution's version (pyproject.toml is its one source), looked up
    # on first use: importlib.metadata costs about 0.1 s of every start-up otherwise.
    if name == "__version__":
        from importlib.metadata import version

        globals()["__version__"] = value = version("regmorph")
        return value
    raise AttributeError(f"module 'regmorph_cli' has no attribute {name!r}")
