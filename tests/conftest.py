"""Helpers shared by tests in several folders."""

from __future__ import annotations

import signal


def sigint_as_from_a_terminal() -> None:
    """In the child, before exec (``preexec_fn``): SIGINT's default action, as a terminal's Ctrl-C finds
    it. A test runner started in the background ignores SIGINT, every process it starts inherits that,
    and Python then keeps it ignored (``pilot`` installs its own handler; the benches rely on Python's)."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def pytest_collection_modifyitems(items: list) -> None:
    """Modules with more slow tests run first (each module's tests stay together and in order, so that a
    module's fixtures are built once per worker). Under pytest-xdist the long end-to-end flights start on
    every core at once and the many short tests fill the end, instead of one core finishing a browser
    mission alone while the other waits."""
    def module(item) -> str:
        return item.nodeid.split("::")[0]

    slow: dict[str, int] = {}
    for item in items:
        slow[module(item)] = slow.get(module(item), 0) + (item.get_closest_marker("slow") is not None)
    items.sort(key=lambda item: -slow[module(item)])
