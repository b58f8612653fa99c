"""Helpers shared by tests in several folders."""

from __future__ import annotations

import signal


def sigint_as_from_a_terminal() -> None:
    """In the child, before exec (``preexec_fn``): SIGINT's default action, as a terminal's Ctrl-C finds
    it. A test runner started in the background ignores SIGINT, every process it starts inherits that,
    and Python then keeps it ignored (``pilot`` installs its own handler; the benches rely on Python's)."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)
