"""Wall time of `pegbt validate` on a 100-node tree, as a user runs it (a fresh process).

    python benchmarks/validate_speed.py [--runs 10] [--out FILE]

Target (issue 2): < 0.5 s, without importing torch or mujoco.
"""

from __future__ import annotations

import argparse
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from benchmarks._common import write_result

GROUP = """
    - fallback:
        - sequence:
            - skill: Wait
              with: {duration: "${pause}"}
              timeout: "1 s"
            - skill: SetBlackboard
              with: {key: done, value: true}
            - condition: CheckBlackboard
              with: {key: done, equals: true}
        - skill: Fail
          with: {reason: "gave up"}
"""  # 6 nodes


def tree_text(groups: int) -> str:
    header = "pegbt: 1\nname: big\nparams: {pause: '10 ms'}\nroot:\n  sequence:"
    return header + GROUP * groups + "    - skill: Succeed\n" * 3


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=10)
    parser.add_argument("--out")
    args = parser.parse_args()
    pegbt = shutil.which("pegbt") or str(Path(sys.executable).parent / "pegbt")
    with tempfile.TemporaryDirectory() as folder:
        file = Path(folder) / "big.yaml"
        file.write_text(tree_text(16))  # 1 root + 16 * 6 + 3 = 100 nodes
        out = subprocess.run([pegbt, "validate", str(file)], capture_output=True, text=True, check=True).stdout
        nodes = int(out.split("(")[1].split()[0])
        walls = []
        for _ in range(args.runs):
            start = time.perf_counter()
            subprocess.run([pegbt, "validate", str(file)], capture_output=True, check=True)
            walls.append(time.perf_counter() - start)
        probe = (
            f"import sys; from trees.cli import main; main(['validate', {str(file)!r}]);"
            "print('torch' in sys.modules, 'mujoco' in sys.modules)"
        )
        imports = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True)
    torch_loaded, mujoco_loaded = (w == "True" for w in imports.stdout.split()[-2:])
    result = {
        "nodes": nodes,
        "runs": args.runs,
        "wall_s_median": statistics.median(walls),
        "wall_s_max": max(walls),
        "imports_torch": torch_loaded,
        "imports_mujoco": mujoco_loaded,
        "target_wall_s": 0.5,
    }
    path = write_result("validate_speed", result, args.out)
    median = result["wall_s_median"]
    print(f"{path}: {nodes} nodes, median {median:.3f} s, torch {torch_loaded}, mujoco {mujoco_loaded}")


if __name__ == "__main__":
    main()
