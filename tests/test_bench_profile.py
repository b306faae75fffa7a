"""bench/profile_fleet.py: kernels are mapped to the innermost phase scope and timed
exclusively (a kernel inside a ``cond`` is not counted twice). Synthetic traces and HLO, so
the answers are known exactly."""

from __future__ import annotations

import importlib.util
from pathlib import Path
from types import SimpleNamespace

import pytest

PATH = Path(__file__).resolve().parents[1] / "bench" / "profile_fleet.py"


@pytest.fixture(scope="module")
def profile_fleet():
    spec = importlib.util.spec_from_file_location("profile_fleet", PATH)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


HLO = "\n".join(
    [
        "ENTRY %main {",
        "  %fusion.1 = f64[1000]{0} fusion(%p), kind=kLoop, calls=%f1, metadata={op_name="
        '"jit(_fleet_loop)/while/body/pair_contacts/mul" stack_frame_id=3}',
        "  %cond.2 = (f64[1000]{0}) conditional(%c, %a, %b), metadata={op_name="
        '"jit(_fleet_loop)/while/controller/cond"}',
        "  %fusion.3 = f64[1000]{0} fusion(%q), kind=kLoop, calls=%f3, metadata={op_name="
        '"jit(_fleet_loop)/neighbour_list/cond/branch_1_fun/skin_check/sub"}',
        '  %copy.4 = f64[1000,13]{1,0} copy(%x), metadata={op_name="jit(_fleet_loop)/body/add"}',
        "  %copy.5 = f64[1000,13]{1,0} copy(%y)",
        "}",
    ]
)


def test_each_kernel_gets_its_innermost_phase(profile_fleet):
    phases = profile_fleet.op_phases(HLO)
    assert phases == {
        "fusion.1": "pair_contacts",
        "cond.2": "controller",
        "fusion.3": "skin_check",  # inside the neighbour-list cond: the inner scope wins
        "copy.4": "other",
    }  # copy.5 has no metadata: the caller counts it as "other"


def _event(name, start, duration):
    return SimpleNamespace(name=name, start_ns=start, duration_ns=duration)


def test_nested_kernels_are_timed_exclusively_over_worker_threads(profile_fleet):
    worker = SimpleNamespace(
        name="tf_XLAEigen/123",
        events=[
            _event("ThunkExecutor::Execute", 0, 1000),  # the executor, not a kernel
            _event("cond.2", 0, 100),
            _event("fusion.1", 10, 30),  # inside cond.2
            _event("fusion.3", 50, 20),  # inside cond.2
            _event("fusion.1", 200, 40),
        ],
    )
    other_worker = SimpleNamespace(
        name="tf_XLAEigen/456", events=[_event("end: fusion.1", 205, 25)]
    )
    python = SimpleNamespace(name="python", events=[_event("fusion.1", 0, 10_000)])
    profile = SimpleNamespace(planes=[SimpleNamespace(lines=[worker, other_worker, python])])
    ns, count = profile_fleet.exclusive_kernel_times(profile)
    assert ns == {"cond.2": 100 - 30 - 20, "fusion.1": 30 + 40 + 25, "fusion.3": 20}
    # a kernel's part on another thread adds its time, not another kernel
    assert count == {"cond.2": 1, "fusion.1": 2, "fusion.3": 1}
