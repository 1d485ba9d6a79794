"""`linkforge view [PATH]` (imported lazily by linkforge.cli)."""

from __future__ import annotations

import signal
import time
from pathlib import Path

import click


def _interrupt(signum, frame):
    raise KeyboardInterrupt


@click.command()
@click.argument("path", required=False, type=click.Path(path_type=Path))
@click.option("--port", type=click.IntRange(1, 65535), default=8080, show_default=True, help="HTTP/websocket port.")
@click.option("--host", default="127.0.0.1", show_default=True,
              help="Address to serve on (0.0.0.0 to reach it from other machines).")
@click.option("--terrain", default=None, help="Replay mode: terrain kind (flat, rough, ...; default: the policy's).")
def view(path, port, host, terrain):
    """Open a design, a build or a trained policy in the browser (viser) and serve until Ctrl-C.

    \b
    PATH is one of:
      (nothing)          the default Bennett design: the designer
      design.json        that design: the designer
      a build directory  the whole robot with its meshes: the inspector
      a run / policy     the policy walking in MuJoCo: the replay
    \b
    Example:
      linkforge view --port 8080
      linkforge view build/ --port 8081
      linkforge view examples/policies/bennett
    """
    from linkforge.view.server import start
    from linkforge.view.source import resolve

    src = resolve(path)
    opts = {"terrain": terrain} if src.mode == "replay" and terrain else {}
    if terrain and src.mode != "replay":
        from linkforge.view.source import ViewError

        raise ViewError(f"terrain = {terrain!r} applies to a policy replay only, not to the {src.mode} mode")
    session = start(src, port=port, host=host, **opts)
    signal.signal(signal.SIGTERM, _interrupt)  # a service manager's stop closes the server as Ctrl-C does
    click.echo(f"linkforge view ({src.mode}{': ' + str(path) if path else ''}): {session.url}")
    click.echo("press Ctrl-C to stop")
    try:
        while True:
            time.sleep(1.0)
    except KeyboardInterrupt:
        click.echo("stopped")
    finally:
        session.close()
