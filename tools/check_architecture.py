"""Architecture checks that import-linter's contracts do not express (run by ``make lint``).

1. No module inside the package imports the top-level ``airshipsim`` (its public API is for
   users; inside, each module imports what it uses from where it is defined).
2. No private name (``_x``) is imported from, or read off, another module.
3. No import cycle between modules at run time (imports under ``TYPE_CHECKING`` are not run;
   a package's ``__init__`` re-exporting its own modules does not count either: it is the
   package's table of contents).
4. Every public function, method and class is annotated: each parameter (but ``self``,
   ``cls``, ``*args`` and ``**kwargs``) and the return (but ``__init__``'s). Public means a
   name without a leading underscore, in a module and class without one (``__call__`` and
   ``__init__`` count as public). Functions nested in functions are not public.

Prints one line per finding, ``path:line: what``, and exits 1 if there is any.
"""

from __future__ import annotations

import ast
import sys
from pathlib import Path

import grimp

PACKAGE = "airshipsim"
ROOT = Path(__file__).resolve().parents[1] / "src" / PACKAGE


def _module_name(path: Path) -> str:
    parts = path.relative_to(ROOT.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _is_module(name: str) -> bool:
    relative = Path(*name.split(".")[1:]) if "." in name else Path()
    return (ROOT / relative).is_dir() or (ROOT / relative).with_suffix(".py").is_file()


def _resolve(node: ast.ImportFrom, module: str, is_package: bool) -> str:
    if not node.level:
        return node.module or ""
    base = module.split(".")
    base = base if is_package else base[:-1]
    base = base[: len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def _findings_in(path: Path) -> list[str]:
    module = _module_name(path)
    is_package = path.name == "__init__.py"
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    found = []
    imported_modules: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name == PACKAGE and module != PACKAGE:
                    found.append(f"{path}:{node.lineno}: imports the top-level {PACKAGE}")
                if alias.name.startswith(PACKAGE + ".") and alias.asname:
                    imported_modules.add(alias.asname)
        elif isinstance(node, ast.ImportFrom):
            source = _resolve(node, module, is_package)
            if not (source == PACKAGE or source.startswith(PACKAGE + ".")):
                continue
            for alias in node.names:
                if _is_module(f"{source}.{alias.name}"):
                    imported_modules.add(alias.asname or alias.name)
                    continue
                if source == PACKAGE and module != PACKAGE:
                    found.append(f"{path}:{node.lineno}: imports {alias.name!r} from {PACKAGE}")
                if alias.name.startswith("_") and not alias.name.startswith("__"):
                    found.append(
                        f"{path}:{node.lineno}: imports private {alias.name!r} from {source}"
                    )
    for node in ast.walk(tree):
        if (
            isinstance(node, ast.Attribute)
            and isinstance(node.value, ast.Name)
            and node.value.id in imported_modules
            and node.attr.startswith("_")
            and not node.attr.startswith("__")
        ):
            found.append(f"{path}:{node.lineno}: reads private {node.value.id}.{node.attr}")
    return found


_PUBLIC_DUNDERS = {"__init__", "__call__"}


def _is_public(name: str) -> bool:
    return not name.startswith("_") or name in _PUBLIC_DUNDERS


def _unannotated(path: Path) -> list[str]:
    if any(part.startswith("_") and part != "__init__.py" for part in path.parts[-2:]):
        return []
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    found = []

    def check(fn: ast.FunctionDef | ast.AsyncFunctionDef, owner: str) -> None:
        args = fn.args
        params = [*args.posonlyargs, *args.args, *args.kwonlyargs]
        if owner and params and params[0].arg in ("self", "cls"):
            params = params[1:]
        missing = [a.arg for a in params if a.annotation is None]
        if fn.returns is None and fn.name != "__init__":
            missing.append("return")
        if missing:
            found.append(f"{path}:{fn.lineno}: {owner}{fn.name} lacks annotations: {missing}")

    for node in tree.body:
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef) and _is_public(node.name):
            check(node, "")
        elif isinstance(node, ast.ClassDef) and not node.name.startswith("_"):
            for item in node.body:
                if isinstance(item, ast.FunctionDef | ast.AsyncFunctionDef) and _is_public(
                    item.name
                ):
                    check(item, node.name + ".")
    return found


def _cycles() -> list[str]:
    graph = grimp.build_graph(PACKAGE, exclude_type_checking_imports=True)
    packages = {m for m in graph.modules if (ROOT.parent / m.replace(".", "/")).is_dir()}

    def edges(m: str) -> set[str]:
        out = set(graph.find_modules_directly_imported_by(m))
        if m in packages:  # a package's own table of contents
            out = {i for i in out if not i.startswith(m + ".")}
        return out

    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    components = []
    counter = [0]

    def visit(v: str) -> None:
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on_stack.add(v)
        for w in edges(v):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                components.append(sorted(component))

    sys.setrecursionlimit(10_000)
    for m in sorted(graph.modules):
        if m not in index:
            visit(m)
    return [f"import cycle: {' <-> '.join(c)}" for c in components]


def main() -> int:
    findings = []
    for path in sorted(ROOT.rglob("*.py")):
        findings += _findings_in(path) + _unannotated(path)
    findings += _cycles()
    for line in findings:
        print(line)
    return 1 if findings else 0


if __name__ == "__main__":
    sys.exit(main())
