#!/usr/bin/env python3
"""Build the seed corpus of the fuzz targets from domains/ (fuzz/README.md).

Usage: python3 fuzz/seed_corpus.py DOMAINS_DIR CORPUS_DIR

Writes CORPUS_DIR/<target>/<sha1 of the content>, the way libFuzzer names
corpus files, so a seed already there is not written twice:

  case_json          every case file in DOMAINS_DIR/**
  model_json         the model files listed in DOMAINS_DIR/models/index.json
  action_update      the action files listed there
  formula_roundtrip  the formulas of the model files, of the cases' checks
                     and histories, and fuzz/seeds/formulas.txt (one a line)
  case_structured    nothing: its input is arbitrary-drawn bytes, and
                     libFuzzer starts it from the empty input

Prints one line per target with the number of seeds.
"""

import hashlib
import json
import os
import sys
from pathlib import Path


def write(out: Path, data: bytes) -> bool:
    """Write one seed; False if the same content is there already."""
    out.mkdir(parents=True, exist_ok=True)
    path = out / hashlib.sha1(data).hexdigest()
    if path.exists():
        return False
    path.write_bytes(data)
    return True


def case_formulas(doc: dict) -> list:
    """The formulas of a case file: its checks and its history's explanations."""
    out = [c["formula"] for c in doc.get("checks", []) if isinstance(c, dict) and "formula" in c]
    for h in doc.get("history", []):
        if isinstance(h, dict) and isinstance(h.get("explain"), dict) and "formula" in h["explain"]:
            out.append(h["explain"]["formula"])
    return out


def main() -> int:
    if len(sys.argv) != 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    domains, corpus = Path(sys.argv[1]), Path(sys.argv[2])
    counts = {t: set() for t in ("case_json", "model_json", "action_update", "formula_roundtrip", "case_structured")}
    formulas = []

    models_dir = domains / "models"
    index = json.loads((models_dir / "index.json").read_text(encoding="utf-8"))
    for target, key in (("model_json", "models"), ("action_update", "actions")):
        for entry in index[key]:
            data = (models_dir / entry["file"]).read_bytes()
            write(corpus / target, data)
            counts[target].add(data)
            if key == "models":
                doc = json.loads(data)
                formulas += [f["formula"] for f in doc.get("formulas", [])]

    for path in sorted(domains.rglob("*.json")):
        if models_dir in path.parents or path.name in ("index.json", "case.schema.json"):
            continue
        data = path.read_bytes()
        doc = json.loads(data)
        if not isinstance(doc, dict) or "ego" not in doc:
            continue
        write(corpus / "case_json", data)
        counts["case_json"].add(data)
        formulas += case_formulas(doc)

    extra = Path(__file__).resolve().parent / "seeds" / "formulas.txt"
    for line in extra.read_text(encoding="utf-8").splitlines():
        if line.strip() and not line.startswith("#"):
            formulas.append(line)
    for f in formulas:
        data = f.encode("utf-8")
        write(corpus / "formula_roundtrip", data)
        counts["formula_roundtrip"].add(data)

    (corpus / "case_structured").mkdir(parents=True, exist_ok=True)
    for target, seeds in counts.items():
        print(f"{target}: {len(seeds)} seeds in {os.path.relpath(corpus / target)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
