"""Atomic writes: a writer killed mid-write leaves a temporary file that the next write to
the same target removes; a live writer's temporary file is left alone."""

from __future__ import annotations

import os
import signal
import subprocess
import sys

from airshipsim.atomic import remove_stale_temporaries, write_text_atomic

KILLED_WRITER = """
import sys, time
from airshipsim.atomic import atomic_path
def slow(p):
    p.write_bytes(b"x" * 1_000_000)
    print("writing", flush=True)
    time.sleep(60)
atomic_path(sys.argv[1], slow)
"""


def test_the_next_write_removes_what_a_killed_writer_left(tmp_path):
    target = tmp_path / "run.parquet"
    child = subprocess.Popen(
        [sys.executable, "-c", KILLED_WRITER, str(target)], stdout=subprocess.PIPE, text=True
    )
    assert child.stdout is not None and child.stdout.readline().strip() == "writing"
    child.send_signal(signal.SIGKILL)
    child.wait()
    left = sorted(tmp_path.glob(".run.parquet.*.tmp"))
    assert len(left) == 1 and left[0].stat().st_size == 1_000_000
    assert not target.exists()
    # a live writer's file (this process) and another target's file stay
    live = tmp_path / f".run.parquet.{os.getpid()}.abc.tmp"
    live.write_text("in progress")
    other = tmp_path / ".other.csv.999999999.abc.tmp"
    other.write_text("not ours")
    write_text_atomic(target, "done")
    assert target.read_text() == "done"
    assert sorted(tmp_path.glob(".*.tmp")) == sorted([live, other])


def test_an_old_temporary_without_a_process_id_is_stale(tmp_path):
    target = tmp_path / "a.csv"
    old = tmp_path / ".a.csv.k3j4h5.tmp"
    young = tmp_path / ".a.csv.z9y8x7.tmp"
    for p in (old, young):
        p.write_text("x")
    os.utime(old, (0, 0))  # written in 1970
    assert remove_stale_temporaries(target) == [old]
    assert young.exists()
