"""Where chunks run: in this process, in a process pool, or on a Dask cluster.

A backend maps ``Sweep.run_chunk`` over chunk numbers and yields ``(k, DataFrame or
exception)`` as chunks finish, in any order. Retries, files and resuming are the runner's
(``runner.run_sweep``), so every backend behaves the same.
"""

from __future__ import annotations

import concurrent.futures as cf
import multiprocessing
from typing import TYPE_CHECKING, cast

if TYPE_CHECKING:
    from collections.abc import Iterable, Iterator

    import pandas as pd
    from dask.distributed import Client

    from airshipsim.scale.sweep import Sweep

    # ``(chunk number, its table or the exception it raised)``, as chunks finish
    ChunkResults = Iterator[tuple[int, pd.DataFrame | Exception]]

__all__ = ["LocalBackend", "DaskBackend", "as_backend"]


def _run_chunk(sweep: Sweep, k: int) -> pd.DataFrame:
    return sweep.run_chunk(k)


class LocalBackend:
    """Batched JAX in this process (``processes=0``, default), or a pool of ``processes``
    worker processes (spawned; each compiles the chunk function once)."""

    name = "local"

    def __init__(self, processes: int = 0):
        if not isinstance(processes, int) or processes < 0:
            raise ValueError(f"LocalBackend: processes must be an integer >= 0: {processes!r}")
        self.processes = processes

    def map(self, sweep: Sweep, chunks: Iterable[int]) -> ChunkResults:
        if self.processes == 0:
            for k in chunks:
                try:
                    yield k, sweep.run_chunk(k)
                except Exception as exc:  # reported and retried by the runner
                    yield k, exc
            return
        context = multiprocessing.get_context("spawn")  # JAX is not fork-safe
        with cf.ProcessPoolExecutor(self.processes, mp_context=context) as pool:
            futures = {pool.submit(_run_chunk, sweep, k): k for k in chunks}
            for future in cf.as_completed(futures):
                k = futures[future]
                try:
                    yield k, future.result()
                except Exception as exc:
                    yield k, exc


class DaskBackend:
    """Chunks as tasks on a Dask distributed cluster.

    The sweep is sent once to every worker (``Client.scatter(broadcast=True)``); results
    come back to this process, which writes the files, so workers need no shared disk. The
    scheduler reruns the tasks of a worker that dies (up to its ``allowed-failures``); a
    task that still fails is reported and retried by the runner.

    Parameters
    ----------
    client : dask.distributed.Client or str
        A client, or a scheduler address (``"tcp://host:8786"``) to connect to.
    """

    name = "dask"

    def __init__(self, client: Client | str):
        from dask.distributed import Client

        self._own = not isinstance(client, Client)
        self.client: Client = Client(client) if self._own else cast("Client", client)

    def map(self, sweep: Sweep, chunks: Iterable[int]) -> ChunkResults:
        from dask.distributed import as_completed

        chunks = list(chunks)
        if not chunks:
            return
        remote = self.client.scatter(sweep, broadcast=True, hash=False)
        tag = sweep.fingerprint()
        futures = {
            self.client.submit(
                _run_chunk, remote, k, key=f"{tag}-chunk-{k}-{id(remote)}", pure=False
            ): k
            for k in chunks
        }
        for future in as_completed(futures):
            k = futures[future]
            try:
                yield k, future.result()
            except Exception as exc:
                yield k, exc
            finally:
                future.release()

    def close(self) -> None:
        if self._own:
            self.client.close()


def as_backend(
    backend: LocalBackend | DaskBackend | Client | str | None,
) -> LocalBackend | DaskBackend:
    """``None``/``"local"`` -> LocalBackend; a Client or ``"tcp://..."`` -> DaskBackend."""
    if backend is None or backend == "local":
        return LocalBackend()
    if isinstance(backend, LocalBackend | DaskBackend):
        return backend
    if isinstance(backend, str) and "://" in backend:
        return DaskBackend(backend)
    try:
        from dask.distributed import Client
    except ImportError:
        Client = ()  # type: ignore[misc, assignment]  # isinstance of () is False
    if isinstance(backend, Client):
        return DaskBackend(backend)
    raise ValueError(
        f"backend must be 'local', a LocalBackend, a DaskBackend, a dask Client or a "
        f"scheduler address 'tcp://host:port', got {backend!r}"
    )
