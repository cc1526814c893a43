"""`python -m exmor` runs the command-line entry point."""

from exmor.cli import entry

raise SystemExit(entry())
