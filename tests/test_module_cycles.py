"""No import cycles between the modules of any Rust crate (STYLE.md: if two modules need each
other, the shared part is a third module).

A module is a file (`src/a/b.rs` or `src/a/b/mod.rs` is `a::b`; `lib.rs` the crate root). Module
m uses module n where m's code names `crate::n::…`, `super::…` or `self::…` paths that resolve to
n, or where m is n's parent and re-exports from it (`pub use n::…`). A parent's `mod n;` is not a
use, nor is a test module's `use super::*`.
"""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CRATES = sorted(p.parent for p in ROOT.glob("crates/*/src")) + [ROOT / "benches"]

#: Cycles known and being removed elsewhere (the bake engineer's issue); listed so that no new
#: one can join them.
KNOWN = {("groovers-core", frozenset({"bake::grid", "geometry::segments"}))}

PATH = re.compile(r"\b(crate|super|self)((?:::[A-Za-z_][A-Za-z0-9_]*)+)")
CHILD_USE = re.compile(r"^\s*pub\s+use\s+([a-z_][a-z0-9_]*)::", re.MULTILINE)


def _modules(src: Path) -> dict[str, Path]:
    out = {}
    for f in src.rglob("*.rs"):
        rel = f.relative_to(src).with_suffix("")
        parts = list(rel.parts)
        if parts[-1] in ("mod", "lib"):
            parts = parts[:-1]
        out["::".join(parts)] = f
    return out


def _resolve(base: list[str], path: list[str], modules: dict[str, Path]) -> str | None:
    """The deepest module that `base` + `path` names a part of."""
    full = base + path
    for k in range(len(full), -1, -1):
        name = "::".join(full[:k])
        if name in modules:
            return name
    return None


def _graph(src: Path) -> dict[str, set[str]]:
    modules = _modules(src)
    graph: dict[str, set[str]] = {m: set() for m in modules}
    for name, f in modules.items():
        text = f.read_text().split("#[cfg(test)]")[0]
        text = re.sub(r"//.*", "", text)
        here = name.split("::") if name else []
        for kind, rest in PATH.findall(text):
            parts = rest.strip(":").split("::")
            if kind == "crate":
                target = _resolve([], parts, modules)
            elif kind == "super":
                target = _resolve(here[:-1], parts, modules)
            else:
                target = _resolve(here, parts, modules)
            if target is not None and target != name:
                graph[name].add(target)
        for child in CHILD_USE.findall(text):
            target = "::".join(here + [child])
            if target in modules:
                graph[name].add(target)
    return graph


def _cycles(graph: dict[str, set[str]]) -> list[frozenset[str]]:
    """The strongly connected components of more than one module (Tarjan's algorithm)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    out: list[frozenset[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = set()
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.add(w)
                if w == v:
                    break
            if len(component) > 1:
                out.append(frozenset(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def test_the_checker_finds_a_cycle() -> None:
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [frozenset("abc")]
    assert _cycles({"a": {"b"}, "b": set()}) == []


def test_no_crate_has_a_module_cycle() -> None:
    found = []
    for crate in CRATES:
        src = crate / "src" if (crate / "src").is_dir() else crate
        name = crate.name if crate.name != "benches" else "groovers-benches"
        graph = _graph(src)
        assert len(graph) >= 1, src
        for cycle in _cycles(graph):
            if (name, cycle) not in KNOWN:
                found.append((name, sorted(cycle)))
    assert found == []
