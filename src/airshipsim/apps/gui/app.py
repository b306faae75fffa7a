"""The Dash application: layout, callbacks of every view, background-job manager.

Why Dash: its figures are plotly's (the package's interactive plotting library, used by the
report too), background callbacks give long runs a progress bar and a cancel button with no
extra service (a ``diskcache`` folder and one process per job), and the page is plain HTML
that a real browser can drive in tests.
"""

from __future__ import annotations

import tempfile
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from dash import Dash

__all__ = ["create_app", "STYLE"]

STYLE = """
body { font-family: sans-serif; margin: 0 1em; }
.grid { display: flex; flex-wrap: wrap; gap: 0.6em 1.2em; align-items: flex-end; }
.field { display: flex; flex-direction: column; min-width: 12em; margin: 0.3em 0; }
.field label { font-size: 0.85em; color: #444; }
.upload { border: 2px dashed #999; padding: 0.8em; margin: 0.5em 0; cursor: pointer; }
.controls { display: flex; gap: 0.8em; align-items: center; margin: 0.8em 0; }
.message .error { color: #b00020; font-weight: bold; white-space: pre-wrap; }
.message .ok { color: #1b5e20; }
.summary { font-family: monospace; }
textarea { font-family: monospace; min-width: 22em; }
"""


def create_app(cache_dir: str | Path | None = None) -> Dash:
    """A Dash app of the GUI.

    Parameters
    ----------
    cache_dir : folder of the background-job cache (``diskcache``); default a new
        temporary folder.
    """
    import diskcache
    import multiprocess
    from dash import Dash, DiskcacheManager

    from airshipsim.apps.gui import cb_fleet, cb_record, cb_run, cb_trim, cb_vehicle
    from airshipsim.apps.gui.layout import make_layout
    from airshipsim.vehicle import preset_names

    # Jobs start from a fresh interpreter: forking this process, whose JAX runtime has
    # threads, can deadlock the child (JAX warns about os.fork for that reason).
    multiprocess.set_start_method("spawn", force=True)
    folder = Path(cache_dir) if cache_dir else Path(tempfile.mkdtemp(prefix="airshipsim-gui-"))
    manager = DiskcacheManager(diskcache.Cache(str(folder)))
    app = Dash(
        "airshipsim",
        title="airshipsim",
        background_callback_manager=manager,
        suppress_callback_exceptions=False,
    )
    app.layout = make_layout(preset_names())
    app.index_string = app.index_string.replace("</head>", f"<style>{STYLE}</style></head>")
    for view in (cb_vehicle, cb_run, cb_trim, cb_record, cb_fleet):
        view.register(app)
    return app
