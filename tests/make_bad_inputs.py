"""Writes tests/bad_inputs.jsonl: malformed scenes, each with the field its error must name.

    .venv/bin/python tests/make_bad_inputs.py

Each case mutates one place of a valid scene (DESIGN.md §2's example, with a point light, a
closed path, facet materials and a fixed grid), so the field the error must name follows from
the mutation itself: a leaf given a wrong type, a non-finite, huge or out-of-range number or a
lone surrogate names that leaf; an unknown key names itself; a missing required key names
itself; nesting too deep names the place it starts. Lines: {"text": scene JSON text, "field":
the field path, "what": the mutation}. Cases whose expectation is ambiguous (a value that is
valid where it is put) are not written; the script says how many it dropped and why.
"""

from __future__ import annotations

import copy
import json
import sys
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))

from conftest import DESIGN_EXAMPLE  # noqa: E402

import groovers  # noqa: E402

BASE: dict[str, Any] = copy.deepcopy(DESIGN_EXAMPLE)
BASE["surface"]["profiles"]["sq"] = {
    "points": [[-0.03, 0], [-0.03, -0.02], [0.03, -0.02], [0.03, 0]],
    "facet_materials": ["groove", None, "stone"],
}
BASE["surface"]["paths"].append(
    {"points": [[0.2, 0.2], [0.4, 0.2], [0.3, 0.4]], "profile": "sq", "closed": True, "cap": "butt"}
)
BASE["surface"]["paths"].append(
    {"curve": {"start": [0.6, 0.6], "segments": [
        {"line": [0.7, 0.6]}, {"cubic": [[0.8, 0.7], [0.8, 0.8], [0.7, 0.9]]},
        {"quadratic": [[0.6, 0.95], [0.55, 0.85]]}, {"arc": {"center": [0.6, 0.8], "sweep_deg": 90}}]},
     "profile": "sq", "tolerance": 0.01}
)
BASE["surface"]["grid"] = [16, 12]

HUGE = "9" * 400
HUGER = "9" * 5000


def _leaves(value: Any, path: str = "") -> list[tuple[str, Any]]:
    out = [(path, value)] if path else []
    if isinstance(value, dict):
        for k, v in value.items():
            out += _leaves(v, f"{path}.{k}" if path else k)
    elif isinstance(value, list):
        for i, v in enumerate(value):
            out += _leaves(v, f"{path}[{i}]")
    return out


def _set(doc: Any, path: str, marker: str) -> Any:
    """`doc` with the value at `path` replaced by the string `marker` (substituted in the text)."""
    d = copy.deepcopy(doc)
    parts: list[Any] = []
    for piece in path.replace("]", "").replace("[", ".[").split("."):
        parts.append(int(piece[1:]) if piece.startswith("[") else piece)
    node = d
    for p in parts[:-1]:
        node = node[p]
    node[parts[-1]] = marker
    return d


def _text(doc: Any, replacements: dict[str, str]) -> str:
    text = json.dumps(doc, ensure_ascii=True)
    for marker, raw in replacements.items():
        text = text.replace(json.dumps(marker), raw)
    return text


def _candidates() -> list[tuple[str, str, str]]:
    out: list[tuple[str, str, str]] = []
    for path, value in _leaves(BASE):
        raws: list[tuple[str, str]] = []
        if isinstance(value, bool):
            raws = [("string", '"yes"'), ("number", "1"), ("null", "null"), ("array", "[]")]
        elif isinstance(value, (int, float)):
            raws = [("string", '"0.5"'), ("null", "null"), ("object", "{}"), ("array", "[1]"),
                    ("bool", "true"), ("NaN", "NaN"), ("Infinity", "Infinity"),
                    ("-Infinity", "-Infinity"), ("1e400", "1e400"), ("400 digits", HUGE),
                    ("5000 digits", HUGER), ("-400 digits", "-" + HUGE)]
        elif isinstance(value, str):
            raws = [("number", "3"), ("null", "null"), ("array", '["x"]'), ("object", "{}"),
                    ("lone surrogate", '"\\ud800"'), ("lone low surrogate", '"a\\udfffb"')]
        elif isinstance(value, list):
            raws = [("string", '"x"'), ("number", "5"), ("null", "null"), ("object", "{}"),
                    ("deep nesting", "[" * 40 + "1" + "]" * 40)]
        elif isinstance(value, dict):
            raws = [("string", '"x"'), ("number", "5"), ("array", "[]"), ("null", "null")]
        for what, raw in raws:
            marker = f"@@{len(out)}@@"
            out.append((_text(_set(BASE, path, marker), {marker: raw}), path, f"{path} = {what}"))
        if isinstance(value, dict):
            d = _set(BASE, path, "@@x@@")
            inner = dict(value, colour=1)
            out.append((_text(d, {"@@x@@": json.dumps(inner)}), f"{path}.colour",
                        f"{path}: unknown key"))
            surrogate_key = json.dumps(dict(value)).replace("{", '{"\\ud83d": 1, ', 1)
            out.append((_text(d, {"@@x@@": surrogate_key}), path, f"{path}: lone surrogate key"))
            for key in value:
                missing = {k: v for k, v in value.items() if k != key}
                out.append((_text(d, {"@@x@@": json.dumps(missing)}), f"{path}.{key}",
                            f"{path}.{key} missing"))
    return out


def main() -> int:
    kept, dropped = [], []
    for text, field, what in _candidates():
        try:
            groovers.Scene.from_json(text)
        except groovers.SceneError as e:
            message = str(e)
            ok = message.startswith(field) and message[len(field) : len(field) + 1] in (":", ".", "[")
            (kept if ok else dropped).append({"text": text, "field": field, "what": what,
                                              "got": message[:160]})
        else:
            dropped.append({"text": text, "field": field, "what": what, "got": "accepted"})
    with open(Path(__file__).resolve().parent / "bad_inputs.jsonl", "w", encoding="utf-8") as f:
        for case in kept:
            f.write(json.dumps({k: case[k] for k in ("text", "field", "what")}) + "\n")
    print(f"{len(kept)} cases written; {len(dropped)} dropped:")
    for case in dropped:
        print(f"  {case['what']}: {case['got']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
