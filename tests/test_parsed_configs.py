"""The parsed copies of the shipped YAML files (``configs/parsed.json``, issue 16).

A plain analysis takes the documents of the shipped configuration, ISO table and catalog
bearing from ``parsed.json`` instead of importing PyYAML: the copies must be what PyYAML
parses from the files as they are now, and an edited file must be parsed again.
"""

from __future__ import annotations

import importlib.util
import json
import subprocess
import sys
from pathlib import Path

import numpy as np

from bearingdiag._yaml import NOT_SHIPPED, PARSED_NAME, load_text, shipped_doc
from bearingdiag.bearing.geometry import load_bearing, safe_load_yaml
from bearingdiag.io import write_wav

REPO = Path(__file__).resolve().parents[1]
CONFIGS = REPO / "configs"


def _script():
    spec = importlib.util.spec_from_file_location(
        "make_parsed_configs", REPO / "scripts" / "make_parsed_configs.py"
    )
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_parsed_json_is_what_pyyaml_parses_from_every_shipped_file_now():
    mod = _script()
    files, skipped = mod.parsed_copies(CONFIGS)
    assert not skipped, f"not representable in JSON, so parsed on every run: {skipped}"
    shipped = json.loads((CONFIGS / PARSED_NAME).read_text(encoding="utf-8"))["files"]
    assert shipped.keys() == files.keys(), "remake: python scripts/make_parsed_configs.py"
    for rel, entry in files.items():
        assert shipped[rel]["sha256"] == entry["sha256"], f"{rel}: remake parsed.json"
        assert mod.same(shipped[rel]["doc"], entry["doc"]), rel
        assert mod.same(shipped_doc(CONFIGS / rel, (CONFIGS / rel).read_bytes()), entry["doc"])


def test_an_edited_or_unshipped_file_is_parsed_again(tmp_path):
    path = CONFIGS / "bearings" / "skf-6205.yaml"
    raw = path.read_bytes()
    assert shipped_doc(path, raw + b"\n# edited\n") is NOT_SHIPPED
    own = tmp_path / "skf-6205.yaml"
    own.write_bytes(raw.replace(b"n_elements: 9", b"n_elements: 8"))
    assert shipped_doc(own, own.read_bytes()) is NOT_SHIPPED
    assert load_bearing(own).n_elements == 8 and load_bearing("skf-6205").n_elements == 9
    # the copy handed out is a fresh one: a caller's change does not leak into the next read
    doc = safe_load_yaml(path)
    doc["n_elements"] = 1
    assert safe_load_yaml(path) == load_text(raw.decode("utf-8"))[0]


def test_a_plain_analysis_does_not_import_pyyaml(tmp_path):
    # white noise: no fault, so no severity simulation (whose sidecar-free run is not the point)
    x = 0.1 * np.random.default_rng(0).standard_normal(100_000)
    wav = write_wav(tmp_path / "r.wav", x, 50_000.0, unit="g")
    code = (
        "import sys\nfrom bearingdiag.cli import main\n"
        f"try:\n    main(['analyze', {str(wav)!r}, '-b', 'skf-6205', '--rpm', '1797', '--json'])\n"
        "except SystemExit as e:\n    assert e.code == 0, e.code\n"
        "print('yaml imported:', 'yaml' in sys.modules)\n"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert r.stdout.strip().splitlines()[-1] == "yaml imported: False"
