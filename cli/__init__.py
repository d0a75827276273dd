"""regmorph's command line: one module per subcommand, registered in cli.main."""

__version__ = "0.1.0"
