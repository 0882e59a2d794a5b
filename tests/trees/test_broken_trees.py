"""Every file under broken/ states the diagnostics it must produce in `# expect:` lines:
`# expect: [FILE:]LINE:COL: gist` (FILE relative to broken/, default the file itself)."""

from __future__ import annotations

import os
import re
from pathlib import Path

import pytest

from pegbt.core.diagnostics import InputError
from pegbt.trees.engine.loader import load_tree

BROKEN = Path(__file__).parent / "broken"
CASES = sorted(BROKEN.glob("*.yaml"))
_EXPECT = re.compile(r"^# expect: (?:(?P<file>[^:]+\.yaml):)?(?P<line>\d+):(?P<col>\d+): (?P<gist>.+)$")


def _shown(path: Path) -> str:
    return os.path.relpath(path, Path.cwd())


def test_the_corpus_is_large_enough() -> None:
    assert len(CASES) >= 20


@pytest.mark.parametrize("case", CASES, ids=[c.stem for c in CASES])
def test_broken_tree_reports_each_expected_problem(case: Path) -> None:
    expectations = [m for m in map(_EXPECT.match, case.read_text().splitlines()) if m]
    assert expectations, f"{case.name} has no '# expect:' lines"
    with pytest.raises(InputError) as caught:
        load_tree(_shown(case))
    reported = [str(d) for d in caught.value.diagnostics]
    for expect in expectations:
        file = _shown(BROKEN / expect["file"]) if expect["file"] else _shown(case)
        prefix = f"{os.path.normpath(file)}:{expect['line']}:{expect['col']}: "
        assert any(r.startswith(prefix) and expect["gist"] in r for r in reported), (
            f"expected {prefix}...{expect['gist']}...\nreported:\n" + "\n".join(reported)
        )
    assert len(reported) == len(expectations), "unexpected extra diagnostics:\n" + "\n".join(reported)
