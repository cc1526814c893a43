"""The `exmor` subcommands, one module each: its arguments (`add_parser`) and what it
does. `exmor.cli` only builds the parser from them and dispatches."""
