"""`python -m exmor` runs the command-line entry point."""

from exmor.cli import main

raise SystemExit(main())
