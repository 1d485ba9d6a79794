"""Start a viser server for a Source and put the mode's view on it."""

from __future__ import annotations

import contextlib
import io
import logging
import os
from dataclasses import dataclass

from linkforge.errors import require
from linkforge.view.source import Source, ViewError

log = logging.getLogger(__name__)

INSTALL = "pip install 'linkforge[view]'"


@dataclass
class Session:
    server: object  # viser.ViserServer
    view: object  # DesignView, RobotView or ReplayView
    mode: str

    @property
    def url(self) -> str:
        return f"http://{self.host}:{self.server.get_port()}"

    @property
    def host(self) -> str:
        h = self.server.get_host()
        return "localhost" if h in ("0.0.0.0", "::") else h

    def close(self) -> None:
        try:
            self.view.close()
        finally:
            _stop(self.server)


def _port_free(host: str, port: int) -> bool:
    import socket

    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            s.bind((host, port))
        except OSError:
            return False
    return True


def start(source: Source, port: int = 8080, host: str = "127.0.0.1", cache_dir=None, **options) -> Session:
    """A running server showing `source`; the caller keeps it alive and closes it."""
    viser = require("viser", INSTALL)
    if not (0 < port < 65536):
        raise ViewError(f"port = {port} is invalid: it must lie in 1..65535")
    if not _port_free(host, port):  # viser would silently move to another port
        raise ViewError(f"port = {port} is in use on {host}: pass another --port")
    os.environ.setdefault("MUJOCO_GL", "osmesa")
    with contextlib.redirect_stdout(io.StringIO()):  # viser prints a banner; the CLI prints the URL itself
        server = viser.ViserServer(host=host, port=port, label=f"linkforge view: {source.mode}", verbose=False)
    try:
        from linkforge.view.scenekit import light_for_software_rendering

        light_for_software_rendering(server)
        if source.mode == "design":
            from linkforge.view.design_mode import DesignView

            view = DesignView(server, source.design, cache_dir=cache_dir, **options)
        elif source.mode == "robot":
            from linkforge.view.robot_mode import RobotView

            view = RobotView(server, source.path, source.design, **options)
        else:
            from linkforge.view.replay_mode import ReplayView

            view = ReplayView(server, source.path, cache_dir=cache_dir, **options)
    except BaseException:
        _stop(server)
        raise
    return Session(server, view, source.mode)


def _stop(server) -> None:
    with contextlib.redirect_stdout(io.StringIO()):  # viser says "Server stopped" on stdout
        server.stop()
