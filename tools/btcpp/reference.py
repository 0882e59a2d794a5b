"""Make the golden file of BehaviorTree.CPP's outcomes (`make btcpp-golden BTCPP_SRC=...` runs it).

    python tools/btcpp/reference.py --runner BUILD/pegbt_btcpp_runner --commit SHA [--out FILE]
        [--show]

Exports every corpus tree (tests/btcpp_corpus/*.yaml and examples/logic.yaml) and every shipped
tree (trees/**/*.yaml), writes each export and its leaf models (`.models`) into a temporary
folder, runs the reference runner on them (the corpus ticked on the simulated clock, the shipped
trees loaded only: their robot leaves have no behaviour both sides share) and writes the golden
file: BT.CPP's outcome of each tree and the sha256 of the export it came from. `--show` prints
the comparison with pegbt's runs, the table of docs/guide/btcpp.md.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any

from pegbt.trees.interop.btcpp_reference import (
    CORPUS,
    GOLDEN,
    GOLDEN_FORMAT,
    PERIOD_MS,
    corpus_trees,
    differences,
    digest,
    exported,
    models,
    pegbt_outcome,
    shipped_trees,
)

ROOT = Path(__file__).resolve().parents[2]
TIMEOUT_S = 600  # the whole corpus takes about a second in the runner


def run_runner(runner: Path, files: list[Path], folder: Path, load_only: bool) -> dict[str, dict[str, Any]]:
    """Each tree's outcome in the runner, by its file relative to the repository."""
    xml_files = []
    for index, file in enumerate(files):
        text = exported(file)
        xml = folder / f"{index:03d}_{file.stem}.xml"
        xml.write_text(text)
        xml.with_suffix(".models").write_text(models(text))
        xml_files.append(str(xml))
    command = [str(runner), "--period-ms", str(PERIOD_MS), *(["--load-only"] if load_only else []), *xml_files]
    output = subprocess.run(command, check=True, capture_output=True, text=True, timeout=TIMEOUT_S).stdout
    outcomes = {}
    for file, line in zip(files, output.splitlines(), strict=True):
        outcome = json.loads(line)
        outcome.pop("file")
        outcome["export_sha256"] = digest(exported(file))
        outcomes[str(file.relative_to(ROOT))] = outcome
    return outcomes


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--runner", type=Path, required=True, help="the built pegbt_btcpp_runner")
    parser.add_argument("--commit", required=True, help="the BehaviorTree.CPP commit the runner is linked with")
    parser.add_argument("--version", default="4.10.0", help="its release")
    parser.add_argument("--out", type=Path, default=ROOT / CORPUS / GOLDEN)
    parser.add_argument("--show", action="store_true", help="print each corpus tree: match, or how it differs")
    args = parser.parse_args(argv)
    if not args.runner.is_file():
        print(f"reference.py: no runner at {args.runner} (tools/btcpp/build_btcpp.sh builds it)", file=sys.stderr)
        return 2
    with tempfile.TemporaryDirectory() as folder:
        corpus = run_runner(args.runner, corpus_trees(ROOT), Path(folder), load_only=False)
        shipped = run_runner(args.runner, shipped_trees(ROOT), Path(folder), load_only=True)
    golden = {
        "format": GOLDEN_FORMAT,
        "btcpp": {"version": args.version, "commit": args.commit},
        "period_ms": PERIOD_MS,
        "corpus": corpus,
        "shipped": shipped,
    }
    args.out.write_text(json.dumps(golden, indent=1) + "\n")
    if args.show:
        for name, outcome in corpus.items():
            found = differences(pegbt_outcome(ROOT / name), outcome)
            print(f"{name}: {'match' if not found else '; '.join(found)}")
        for name, outcome in shipped.items():
            print(f"{name}: load {outcome['load']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
