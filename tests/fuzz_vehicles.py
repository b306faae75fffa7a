"""A seeded fuzzer of vehicle files: mutations of the bundled presets, each checked as
``airshipsim check`` checks a file, and the outcome classified.

Every mutated file either loads into a model whose mass matrix, forces and derived numbers
are finite, or is refused with one :class:`~airshipsim.vehicle.VehicleFileError` line. A
mutation of a *nonsense* kind (a number written as a string, a boolean for a number, a table
for a name, an unknown key, a file outside the vehicle's folder...) must be refused.

Outcomes: ``refused`` and ``accepted`` are good; ``traceback`` (any other exception),
``multiline`` (an error message of more than one line), ``leak`` (a message that echoes
another file's contents), ``non_finite`` (accepted with a non-finite quantity), ``nonsense``
(accepted although the mutation is nonsense) and ``slow`` (over :data:`TIME_LIMIT_S`) are
failures. ``python tests/fuzz_vehicles.py`` runs the whole set (``make fuzz``).
"""

from __future__ import annotations

import copy
import math
import sys
import tomllib
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
import tomli_w

SEED = 20261224
FULL_COUNT = 2799
TIME_LIMIT_S = 10.0
SECRET = "fuzz-secret-line: do not echo me"
GOOD = ("refused", "accepted")


@dataclass(frozen=True)
class Case:
    """One mutated vehicle file: its TOML text, what was done, and whether it is nonsense."""

    index: int
    preset: str
    mutation: str
    text: str
    nonsense: bool


def _presets() -> dict[str, dict[str, Any]]:
    folder = resources.files("airshipsim") / "presets"
    return {
        p.name[:-5]: tomllib.loads(p.read_text())
        for p in sorted(folder.iterdir(), key=lambda p: p.name)
        if p.name.endswith(".toml")
    }


def _leaves(tree: Any, path: tuple = ()) -> list[tuple[tuple, Any]]:
    """Every (path, value) of the scalars and the lists of scalars in a TOML tree."""
    out: list[tuple[tuple, Any]] = []
    if isinstance(tree, dict):
        for k, v in tree.items():
            if path == () and k == "source":
                continue  # free text: its own mutations below
            out += _leaves(v, (*path, k))
    elif isinstance(tree, list) and tree and all(isinstance(v, dict) for v in tree):
        for i, v in enumerate(tree):
            out += _leaves(v, (*path, i))
    else:
        out.append((path, tree))
    return out


def _set(tree: Any, path: tuple, value: Any) -> None:
    for k in path[:-1]:
        tree = tree[k]
    tree[path[-1]] = value


def _delete(tree: Any, path: tuple) -> None:
    for k in path[:-1]:
        tree = tree[k]
    del tree[path[-1]]


def _is_number(v: Any) -> bool:
    return isinstance(v, int | float) and not isinstance(v, bool)


def _numeric_list(v: Any) -> bool:
    """A non-empty list of numbers, or of such lists."""
    return (
        isinstance(v, list)
        and bool(v)
        and all(_is_number(x) or _numeric_list(x) for x in v)
        and _is_number(_first(v))
    )


def _first(v: Any) -> Any:
    while isinstance(v, list) and v:
        v = v[0]
    return v


def _mutate(
    tree: dict, rng: np.random.Generator, secret_file: str, touched: set[tuple]
) -> tuple[str, bool]:
    """Apply one random mutation in place; returns (description, nonsense). ``touched``
    collects the paths changed, which a later deletion leaves alone (it would undo them)."""
    leaves = _leaves(tree)
    kind = rng.choice(
        [
            "number",
            "number",
            "number",
            "string",
            "vector",
            "vector",
            "delete",
            "unknown_key",
            "duplicate",
            "special",
        ]
    )
    if kind == "number":
        numeric = [(p, v) for p, v in leaves if _is_number(v)]
        path, v = numeric[rng.integers(len(numeric))]
        choice = rng.integers(12)
        label = ".".join(map(str, path))
        new: Any
        if choice == 0:
            new, nonsense = 0, False
        elif choice == 1:
            new, nonsense = -abs(v) - 1.0, False
        elif choice == 2:
            new, nonsense = 1e300, False
        elif choice == 3:
            new, nonsense = 1e-300, False
        elif choice == 4:
            new, nonsense = v * 1e6, False
        elif choice == 5:
            new, nonsense = 10_000_000, False
        elif choice == 6:
            new, nonsense = math.nan, True
        elif choice == 7:
            new, nonsense = math.inf, True
        elif choice == 8:
            new, nonsense = str(v), True
        elif choice == 9:
            new, nonsense = bool(rng.integers(2)), True
        elif choice == 10:
            new, nonsense = [v, v], True
        else:
            new, nonsense = {"a": v}, True
        _set(tree, path, new)
        touched.add(path)
        return f"{label} = {new!r}", nonsense
    if kind == "string":
        strings = [(p, v) for p, v in leaves if isinstance(v, str)]
        path, v = strings[rng.integers(len(strings))]
        choice = rng.integers(5)
        new = [1.0, ["a"], {"a": 1}, "", "paper X"][choice]
        _set(tree, path, new)
        touched.add(path)
        return f"{'.'.join(map(str, path))} = {new!r}", choice in (0, 1, 2)
    if kind == "vector":
        vectors = [(p, v) for p, v in leaves if _numeric_list(v)]
        if not vectors:
            return _mutate(tree, rng, secret_file, touched)
        path, v = vectors[rng.integers(len(vectors))]
        arr = copy.deepcopy(v)
        flat_target = arr
        while isinstance(flat_target[0], list):
            flat_target = flat_target[rng.integers(len(flat_target))]
            if not isinstance(flat_target, list) or not flat_target:
                return _mutate(tree, rng, secret_file, touched)
        i = int(rng.integers(len(flat_target)))
        choice = rng.integers(6)
        label = ".".join(map(str, path))
        if choice == 0:
            flat_target[i] = str(flat_target[i])
            nonsense = True
        elif choice == 1:
            flat_target[i] = True
            nonsense = True
        elif choice == 2:
            arr = [str(x) for x in arr] if not isinstance(arr[0], list) else arr
            nonsense = not isinstance(v[0], list)
        elif choice == 3:
            flat_target[i] = 1e300
            nonsense = False
        elif choice == 4:
            flat_target[i] = -1e300
            nonsense = False
        else:
            flat_target.append(flat_target[-1])
            nonsense = False  # some keys take lists of any length
        _set(tree, path, arr)
        touched.add(path)
        return f"{label} = {arr!r}", nonsense
    if kind == "delete":
        untouched = [(p, v) for p, v in leaves if p not in touched]
        if not untouched:
            return _mutate(tree, rng, secret_file, touched)
        path, _ = untouched[rng.integers(len(untouched))]
        _delete(tree, path)
        return f"delete {'.'.join(map(str, path))}", False
    if kind == "unknown_key":
        tables = [p[:-1] for p, _ in leaves if len(p) > 1]
        path = tables[rng.integers(len(tables))] if tables else ()
        target = tree
        for k in path:
            target = target[k]
        target["colour_of_the_sky"] = 1.0
        return f"{'.'.join(map(str, path)) or 'top'}.colour_of_the_sky = 1.0", True
    if kind == "duplicate":
        arrays = [
            k for k, v in tree.items() if isinstance(v, list) and v and isinstance(v[0], dict)
        ]
        if not arrays:
            return _mutate(tree, rng, secret_file, touched)
        key = arrays[rng.integers(len(arrays))]
        tree[key].append(copy.deepcopy(tree[key][0]))
        return f"duplicate [[{key}]] #1", False
    return _special(tree, rng, secret_file, touched)


def _special(
    tree: dict, rng: np.random.Generator, secret_file: str, touched: set[tuple]
) -> tuple[str, bool]:
    """Targeted attacks: files outside the folder, sizes, names, provenance, the gas."""
    choice = rng.integers(9)
    if choice in (0, 1):
        path = secret_file if choice == 0 else "../../../../../../etc/passwd"
        table = {
            "model": "table",
            "parameters": {"file": path, "reference_area": 1.0, "reference_length": 1.0},
        }
        aero = tree.get("aerodynamics", [])
        tree["aerodynamics"] = [*(aero if isinstance(aero, list) else [aero]), table]
        return f"[[aerodynamics]] table file = {path!r}", True
    if choice == 2:
        tree["name"] = {"a": 1}
        return "name = {a = 1}", True
    if choice == 3:
        tree["source"] = "paper X" if rng.integers(2) else [1, 2]
        return f"source = {tree['source']!r}", True
    if choice == 4 and "fins" in tree:
        tree["fins"]["count"] = 100_000
        return "[fins] count = 100000", False
    if choice == 5:
        for table in tree.get("aerodynamics", []):
            if isinstance(table, dict) and table.get("model") == "hull_fin":
                table["n_strips"] = 10_000_000
                return "hull_fin n_strips = 10000000", False
    if choice == 6 and "gas" in tree:
        tree["gas"]["superheat"] = -400.0
        return "[gas] superheat = -400", True
    if choice == 7:
        aero = tree.get("aerodynamics")
        if isinstance(aero, list) and aero:
            aero[0]["model"] = ["a"]
            return "aerodynamics model = ['a']", True
    if choice == 8 and "envelope" in tree:
        env = tree["envelope"]
        shape = env.get("shape")
        if isinstance(shape, dict):
            key = next((k for k, v in shape.items() if _is_number(v)), None)
            if key is not None:
                shape[key] = 1e300 if rng.integers(2) else 1e-300
                return f"envelope shape {key} = {shape[key]!r}", False
    return _mutate(tree, rng, secret_file, touched)


def cases(count: int, secret_file: str, seed: int = SEED) -> list[Case]:
    """``count`` mutated files, the same for the same seed; the first few of ``FULL_COUNT``
    are the same files whatever ``count`` is (each case has its own generator)."""
    presets = _presets()
    names = sorted(presets)
    out = []
    for index in range(count):
        rng = np.random.default_rng([seed, index])
        preset = names[index % len(names)]
        tree = copy.deepcopy(presets[preset])
        touched: set[tuple] = set()
        done = [_mutate(tree, rng, secret_file, touched) for _ in range(1 + int(rng.integers(2)))]
        text = tomli_w.dumps(tree)
        if rng.integers(40) == 0:
            text = "\ufeff" + text  # a byte-order mark is not an error
            done.append(("byte-order mark", False))
        out.append(
            Case(index, preset, "; ".join(d for d, _ in done), text, any(n for _, n in done))
        )
    return out


class _Slow(Exception):
    """Raised by the alarm when one case runs past the time limit."""


def _alarm(signum: int, frame: Any) -> None:
    raise _Slow


def classify(case: Case, folder: Path, limit_s: float = TIME_LIMIT_S) -> tuple[str, str]:
    """Write the case into ``folder`` and check it as ``airshipsim check`` does; returns
    (outcome, message). A watchdog stops a case still running after ``limit_s`` [s]
    (``slow``): the sizes a file may ask for are bounded, so none should get there."""
    import signal

    from airshipsim.build import check_vehicle
    from airshipsim.vehicle import VehicleFileError

    path = folder / f"case{case.index:04d}.toml"
    path.write_text(case.text, encoding="utf-8")
    signal.signal(signal.SIGALRM, _alarm)
    signal.setitimer(signal.ITIMER_REAL, limit_s)
    try:
        check_vehicle(path)
    except _Slow:
        return "slow", f"stopped by the watchdog after {limit_s:g} s"
    except VehicleFileError as exc:
        message = str(exc)
        outcome = "refused"
        if "\n" in message:
            outcome = "multiline"
        if SECRET in message or "root:x:" in message:
            outcome = "leak"
    except Exception as exc:  # noqa: BLE001 - the fuzzer counts what escaped
        return "traceback", f"{type(exc).__name__}: {exc}"[:300]
    else:
        message = ""
        outcome = "nonsense" if case.nonsense else "accepted"
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
    return outcome, message[:300]


def _limit_memory(limit_bytes: int) -> None:
    """Worker initializer: an allocation beyond ``limit_bytes`` raises MemoryError (counted
    as a traceback) instead of exhausting the machine."""
    import resource

    resource.setrlimit(resource.RLIMIT_AS, (limit_bytes, limit_bytes))


def _classify_in_worker(job: tuple[Case, Path, float]) -> tuple[str, str]:
    return classify(*job)


def _secret(folder: Path) -> str:
    outside = folder.parent / "outside"
    outside.mkdir(exist_ok=True)
    secret = outside / "secret.csv"
    secret.write_text(SECRET + "\n")
    return str(secret)


def run(
    count: int,
    folder: Path,
    processes: int = 2,
    memory_limit: int = 6 << 30,
    limit_s: float = TIME_LIMIT_S,
) -> list[tuple[Case, str, str]]:
    """Generate ``count`` cases into ``folder/vehicles`` and classify each in ``processes``
    fresh worker processes, each limited to ``memory_limit`` bytes of address space."""
    import multiprocessing

    vehicles = folder / "vehicles"
    vehicles.mkdir(parents=True, exist_ok=True)
    secret = _secret(vehicles)
    todo = cases(count, secret)
    context = multiprocessing.get_context("spawn")
    with context.Pool(processes, initializer=_limit_memory, initargs=(memory_limit,)) as pool:
        jobs = [(c, vehicles, limit_s) for c in todo]
        outcomes = pool.map(_classify_in_worker, jobs, chunksize=8)
    return [(c, *o) for c, o in zip(todo, outcomes, strict=True)]


def main(argv: list[str]) -> int:
    """``python tests/fuzz_vehicles.py [COUNT] [FOLDER]``: prints the counts and every failure."""
    import tempfile

    count = int(argv[0]) if argv else FULL_COUNT
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(argv[1]) if len(argv) > 1 else Path(tmp)
        results = run(count, folder)
    tally: dict[str, int] = {}
    for _, outcome, _ in results:
        tally[outcome] = tally.get(outcome, 0) + 1
    print(
        f"{count} fuzzed vehicle files: " + ", ".join(f"{k} {v}" for k, v in sorted(tally.items()))
    )
    bad = [(c, o, m) for c, o, m in results if o not in GOOD]
    for c, o, m in bad:
        print(f"  {o}: case {c.index} ({c.preset}) {c.mutation}: {m}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
