"""Safe YAML reading for every file a user hands us (bearing YAML, sidecar, manifest, config).

:func:`structure_problem` walks the YAML *event* stream once — libyaml's C parser when PyYAML has
it — and stops at the first sign of hostile structure: nesting deeper than :data:`MAX_NESTING`
(the pure-Python scanner is quadratic in flow depth and the composer recursive, so a 5000-deep
``[[[…]]]`` hangs for seconds and then raises RecursionError), more than :data:`MAX_ALIASES`
aliases, or aliases of aliases nested deeper than :data:`MAX_ALIAS_DEPTH` (a "billion laughs").
It is cheap: bounded work per event, and it returns at the first problem.
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path
from typing import Any

#: Deepest nesting of mappings/sequences accepted. Our files need 4 (sidecar → bearing →
#: defect multiples); 32 leaves room for any hand-written document.
MAX_NESTING = 32
#: Most aliases accepted in one document.
MAX_ALIASES = 100
#: Deepest chain of aliases inside anchored nodes accepted.
MAX_ALIAS_DEPTH = 3


def _event_loader() -> Any:
    import yaml

    return getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def structure_problem(text: str) -> str | None:
    """Say what is hostile about a YAML text's structure, or None when it is fine.

    Parameters
    ----------
    text : str
        The YAML document(s).

    Returns
    -------
    str or None
        A short problem ("nested deeper than 32 levels at line 3", ...), None when the text
        nests and aliases within the limits. Syntax errors are left to the loader.

    Examples
    --------
    >>> structure_problem("n_balls: 9")
    >>> structure_problem("n_balls: " + "[" * 40 + "]" * 40)
    'nested deeper than 32 levels at line 1'
    """
    import yaml

    anchors: dict[str, int] = {}
    n_alias = 0
    # per open collection: [anchor, deepest alias chain inside it]
    stack: list[list[Any]] = []
    try:
        for ev in yaml.parse(text, Loader=_event_loader()):
            if isinstance(ev, yaml.AliasEvent):
                n_alias += 1
                if n_alias > MAX_ALIASES:
                    return f"more than {MAX_ALIASES} YAML aliases (refusing a possible bomb)"
                d = anchors.get(ev.anchor, 0) + 1
                if d > MAX_ALIAS_DEPTH:
                    return f"YAML aliases nested deeper than {MAX_ALIAS_DEPTH}"
                if stack:
                    stack[-1][1] = max(stack[-1][1], d)
            elif isinstance(ev, yaml.MappingStartEvent | yaml.SequenceStartEvent):
                stack.append([ev.anchor, 0])
                if len(stack) > MAX_NESTING:
                    line = ev.start_mark.line + 1 if ev.start_mark is not None else "?"
                    return f"nested deeper than {MAX_NESTING} levels at line {line}"
            elif isinstance(ev, yaml.MappingEndEvent | yaml.SequenceEndEvent):
                anchor, depth = stack.pop()
                if anchor:
                    anchors[anchor] = depth
                if stack:
                    stack[-1][1] = max(stack[-1][1], depth)
            elif isinstance(ev, yaml.ScalarEvent) and ev.anchor:
                anchors[ev.anchor] = 0
    except yaml.YAMLError as exc:
        # libyaml refuses very deep flow nesting itself ("exceeded maximum nesting depth")
        if "nesting depth" in str(getattr(exc, "problem", "")):
            mark = getattr(exc, "problem_mark", None)
            at = f" at line {mark.line + 1}" if mark is not None else ""
            return f"nested deeper than {MAX_NESTING} levels{at}"
        return None  # a syntax error: the loader names it with its line
    return None


def yaml_error_text(exc: Exception) -> str:
    """One-line description of a PyYAML error: its problem and line."""
    mark = getattr(exc, "problem_mark", None)
    problem = getattr(exc, "problem", None) or (str(exc).splitlines() or ["invalid"])[0]
    if mark is not None:
        return f"{problem} at line {mark.line + 1}"
    return str(problem)


def load_text(text: str) -> tuple[Any, str | None]:
    """Parse YAML safely: ``(document, None)``, or ``(None, problem)`` for hostile/invalid text.

    The problem is one short line (structure from :func:`structure_problem`, or the syntax error
    with its line); the caller adds the file name and raises its own error type.
    """
    import yaml

    problem = structure_problem(text)
    if problem is not None:
        return None, problem
    try:
        return yaml.load(text, Loader=_event_loader()), None  # libyaml: ~10x (issue 16)
    except yaml.YAMLError as exc:
        return None, f"not valid YAML ({yaml_error_text(exc)})"
    except RecursionError:  # pragma: no cover - structure_problem bounds the nesting
        return None, f"nested deeper than {MAX_NESTING} levels"


#: The parsed copies of the YAML files shipped in ``configs/`` (installed as
#: ``bearingdiag/_configs/``), made by ``scripts/make_parsed_configs.py``.
PARSED_NAME = "parsed.json"


def shipped_doc(path: Path, raw: bytes) -> Any:
    """The parsed document of a shipped YAML file from its JSON copy, or :data:`NOT_SHIPPED`.

    A plain ``analyze`` reads three shipped YAML files (the analysis configuration, the ISO
    10816 table, a catalog bearing); importing PyYAML and parsing them was ~15 ms of every
    CLI run (issue 16). ``parsed.json`` beside them holds each file's parse with the SHA-256 of
    its bytes: the copy is used only when ``raw`` hashes to the same value, so an edited file
    (or one not shipped) is parsed as usual.

    Parameters
    ----------
    path : Path
        The YAML file (``configs/NAME.yaml`` or ``configs/bearings/NAME.yaml``).
    raw : bytes
        Its content, as read.

    Returns
    -------
    Any
        A fresh copy of the document (callers may change it), or :data:`NOT_SHIPPED`.
    """
    import hashlib
    import json

    for root in (path.parent, path.parent.parent):
        table = _parsed_table(str(root / PARSED_NAME))
        if table is None:
            continue
        entry = table.get(path.relative_to(root).as_posix())
        if entry is not None and entry[0] == hashlib.sha256(raw).hexdigest():
            return json.loads(json.dumps(entry[1]))
        return NOT_SHIPPED
    return NOT_SHIPPED


#: What :func:`shipped_doc` returns for a file without a matching parsed copy.
NOT_SHIPPED: Any = object()


@lru_cache(maxsize=4)
def _parsed_table(twin: str) -> dict[str, tuple[str, Any]] | None:
    """{relative path: (sha256, document)} of a ``parsed.json``, None if absent or unreadable
    (then every file is parsed)."""
    import json

    try:
        with open(twin, encoding="utf-8") as fh:
            doc = json.load(fh)
        return {k: (str(v["sha256"]), v["doc"]) for k, v in doc["files"].items()}
    except (OSError, ValueError, KeyError, TypeError, AttributeError):
        return None


__all__ = [
    "MAX_ALIASES",
    "MAX_ALIAS_DEPTH",
    "MAX_NESTING",
    "NOT_SHIPPED",
    "PARSED_NAME",
    "load_text",
    "shipped_doc",
    "structure_problem",
    "yaml_error_text",
]
