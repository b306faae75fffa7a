"""``airshipsim gui``: serve the browser GUI on localhost."""

from __future__ import annotations

import socket

import typer

from airshipsim.apps.cli.common import app, enable_compilation_cache, fail


@app.command()
def gui(
    port: int = typer.Option(8050, help="TCP port to listen on."),
    host: str = typer.Option("127.0.0.1", help="Address to bind (keep localhost unless shared)."),
    debug: bool = typer.Option(False, help="Dash debug mode (reloader off)."),
) -> None:
    """Serve the browser GUI at http://HOST:PORT (Ctrl-C stops it).

    Example: ``airshipsim gui --port 8050`` then open http://127.0.0.1:8050.
    """
    if not 0 < port < 65536:
        fail(f"--port {port}: must be in 1..65535")
    try:
        with socket.socket() as probe:
            probe.bind((host, port))
    except OSError as exc:
        fail(f"cannot serve on {host}:{port}: {exc.strerror or exc}")
    enable_compilation_cache()
    from airshipsim.apps.gui import create_app

    served = create_app()
    typer.echo(f"airshipsim gui: serving on http://{host}:{port}", err=True)
    served.run(host=host, port=port, debug=debug, use_reloader=False)
