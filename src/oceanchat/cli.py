"""The ``oceanchat`` command line.

Each layer contributes its commands from its own ``commands.py``; this module only assembles them
and turns :class:`~oceanchat.core.errors.OceanChatError` into a one-line message with exit code 2.
"""

from __future__ import annotations

import sys

import typer

from oceanchat.core.errors import OceanChatError

app = typer.Typer(
    name="oceanchat",
    help="Pilot an autonomous underwater vehicle in natural language, in a simulated ocean.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)


def _register() -> None:
    """Attach each layer's commands (imported lazily so `--help` stays fast)."""
    import importlib

    for module_name in (
        "oceanchat.executive.commands",
        "oceanchat.world.commands",
        "oceanchat.vehicle.commands",
        "oceanchat.sim.commands",
        "oceanchat.tasks.commands",
        "oceanchat.language.commands",
        "oceanchat.bench.commands",
        "oceanchat.web.commands",
    ):
        try:
            module = importlib.import_module(module_name)
        except ModuleNotFoundError as exc:
            if exc.name == module_name:
                continue  # that layer has no commands yet
            raise
        module.register(app)


def main(argv: list[str] | None = None) -> int:
    """Entry point of the `oceanchat` script."""
    _register()
    try:
        app(args=argv, standalone_mode=False)
    except OceanChatError as exc:
        typer.secho(f"error: {exc}", err=True, fg=typer.colors.RED)
        return 2
    except typer.Exit as exc:
        return int(exc.exit_code or 0)
    except typer.Abort:
        typer.secho("aborted", err=True)
        return 130
    except Exception as exc:  # click usage errors
        import click

        if isinstance(exc, click.ClickException):
            exc.show()
            return 2
        raise
    return 0


if __name__ == "__main__":
    sys.exit(main())
