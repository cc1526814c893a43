"""The `exmor` subcommands, one module each: its arguments (`add_parser`) and what it
does. `exmor.cli` only builds the parser from them and dispatches.

`SUMMARIES` gives each command's one-line help here, where importing costs nothing: the
command line builds only the command it runs in full (`exmor check` need not load the
twin, the maps and the fuzzy engine) and lists the others by these lines.
"""

SUMMARIES: dict[str, str] = {
    "ports": "list the serial ports found on this machine",
    "check": "check rule files and fuzzy controllers and show every problem",
    "run": "run one experiment headless, on the twin or on a robot",
    "compare": "run students' controller files on the twin and rank them",
    "calibrate": "measure an IR calibration profile (raw value to mm per sensor)",
    "twin": "serve the robot's twin on a pseudo-terminal",
    "gui": "open the window (the default when no command is given)",
    "replay": "look back at a recorded run (a run log) in a window",
}
"""The commands in the order `exmor --help` lists them."""
