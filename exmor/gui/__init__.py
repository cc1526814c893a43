"""The desktop window: a thin Qt layer over the session (the only package that imports Qt).

`exmor.gui.app.main` starts it; `SessionHost` is the window's one handle on the core, and
`SessionRunner` (Qt-free) runs a session on a worker thread.
"""
