"""The session: the options of a run and the wiring that drives it."""
