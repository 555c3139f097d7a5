"""Remake ``configs/parsed.json``: the parsed copy of every YAML file shipped in ``configs/``.

A plain ``bearingdiag analyze`` reads the analysis configuration, the ISO 10816 table and a
catalog bearing; :func:`bearingdiag._yaml.shipped_doc` takes their documents from this file
(checked against the SHA-256 of each file's bytes) instead of importing PyYAML and parsing them
(issue 16). A file whose document JSON cannot hold exactly (non-string keys, dates, NaN) is
left out and parsed as usual. Rerun after editing any file under ``configs/``
(``tests/test_parsed_configs.py`` fails until then). Run: ``python scripts/make_parsed_configs.py``.
"""

from __future__ import annotations

import hashlib
import json
import sys
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
CONFIGS = ROOT / "configs"
sys.path.insert(0, str(ROOT))

from bearingdiag._yaml import PARSED_NAME, load_text  # noqa: E402


def same(a: Any, b: Any) -> bool:
    """Equal with the same types at every level (1 is not 1.0, True is not 1)."""
    if type(a) is not type(b):
        return False
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(same(a[k], b[k]) for k in a)
    if isinstance(a, list):
        return len(a) == len(b) and all(same(u, v) for u, v in zip(a, b, strict=True))
    return bool(a == b)


def parsed_copies(root: Path) -> tuple[dict[str, Any], list[str]]:
    """{relative path: {sha256, doc}} of every YAML file under ``root``, and those left out."""
    files, skipped = {}, []
    for p in sorted(root.rglob("*.yaml")):
        raw = p.read_bytes()
        doc, problem = load_text(raw.decode("utf-8-sig"))
        rel = p.relative_to(root).as_posix()
        if problem is None and same(json.loads(json.dumps(doc, allow_nan=False)), doc):
            files[rel] = {"sha256": hashlib.sha256(raw).hexdigest(), "doc": doc}
        else:
            skipped.append(rel)
    return files, skipped


def main() -> int:
    """Write ``configs/parsed.json`` and say what it holds."""
    files, skipped = parsed_copies(CONFIGS)
    out = CONFIGS / PARSED_NAME
    text = json.dumps({"made_by": "scripts/make_parsed_configs.py", "files": files}, indent=1)
    out.write_text(text + "\n", encoding="utf-8")
    print(f"{len(files)} files, {out.stat().st_size / 1024:.1f} KiB in {out.relative_to(ROOT)}")
    if skipped:
        print(f"left out (parsed as usual): {', '.join(skipped)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
