"""Everything installed lives under `pegbt`: the wheel holds only that namespace, works from a
fresh virtual environment, and no module of the project imports a layer by its folder name."""

from __future__ import annotations

import ast
import shutil
import subprocess
import sys
import sysconfig
import venv
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
LAYERS = ("core", "gym_env", "skills", "sim", "trees")
SOURCES = [p for folder in (*LAYERS, "pegbt", "tests", "benchmarks") for p in (ROOT / folder).rglob("*.py")]


@pytest.mark.parametrize("path", SOURCES, ids=lambda p: str(p.relative_to(ROOT)))
def test_no_import_by_folder_name(path: Path) -> None:
    """`import skills` would load a second copy of the package beside `pegbt.skills` when run
    from the repository, and fails once installed: every import names the namespace."""
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        names = [a.name for a in node.names] if isinstance(node, ast.Import) else []
        if isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names = [node.module]
        for name in names:
            assert name.split(".")[0] not in LAYERS, f"{path}:{node.lineno}: import {name}: write pegbt.{name}"


@pytest.fixture(scope="module")
def wheel(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The wheel, built from a copy of the checkout so that the build leaves nothing in it."""
    source, out = tmp_path_factory.mktemp("checkout") / "pegbt", tmp_path_factory.mktemp("wheel")
    leftovers = (".venv", ".git", "build", "*.egg-info", "__pycache__", ".*_cache", "out")
    shutil.copytree(ROOT, source, ignore=shutil.ignore_patterns(*leftovers))
    subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "--no-build-isolation", "-w", str(out), str(source)],
        check=True,
        capture_output=True,
    )
    (built,) = out.glob("pegbt-*.whl")
    return built


def test_wheel_installs_only_the_namespace(wheel: Path) -> None:
    names = zipfile.ZipFile(wheel).namelist()
    tops = {n.split("/")[0] for n in names if not n.split("/")[0].endswith(".dist-info")}
    assert tops == {"pegbt"}
    for data in ("pegbt/trees/lock_insertion.yaml", "pegbt/sim/cells/round_hole.yaml", "pegbt/gym/policy.yaml"):
        assert data in names
    assert "pegbt/skills/models/contact_state_1dcnn_gru.npz" in names
    assert not [n for n in names if n.endswith(".pt")]  # the model is numpy's: no torch file ships


def test_the_version_has_one_source(wheel: Path) -> None:
    """pyproject.toml reads the version from pegbt.__version__; the wheel's metadata carries it."""
    import pegbt

    assert wheel.name.startswith(f"pegbt-{pegbt.__version__}-")
    assert "version =" not in (ROOT / "pyproject.toml").read_text().split("[project.optional-dependencies]")[0]


def test_wheel_imports_and_runs_from_a_fresh_venv(wheel: Path, tmp_path: Path) -> None:
    """A fresh venv gets the wheel alone; the dependencies come from this environment through a
    .pth line (no download), whose own editable pegbt is then not importable ahead of it."""
    env = tmp_path / "venv"
    venv.create(env, with_pip=False)
    site = Path(
        sysconfig.get_path("purelib", vars={"base": str(env), "platbase": str(env)}),
    )
    with zipfile.ZipFile(wheel) as archive:
        archive.extractall(site)
    (site / "deps.pth").write_text(sysconfig.get_path("purelib") + "\n")
    python = env / "bin" / "python"
    script = (
        "import pegbt, pegbt.skills, pegbt.sim, pegbt.trees, pegbt.gym;"
        "from pegbt.skills.registry import SkillRegistry;"
        "from pegbt.trees.engine.loader import load_tree;"
        "import importlib.resources as r;"
        "tree = load_tree(str(r.files('pegbt.trees') / 'round_hole_insertion.yaml'), registry=SkillRegistry.default());"
        "print(pegbt.__file__); print(tree.node_count)"
    )
    out = subprocess.run([str(python), "-c", script], cwd=tmp_path, capture_output=True, text=True, check=False)
    assert out.returncode == 0, out.stderr
    where, nodes = out.stdout.split()
    assert Path(where).is_relative_to(site), where
    assert int(nodes) > 3
    for folder in LAYERS:  # nothing is installed under the folder names
        bare = subprocess.run([str(python), "-c", f"import {folder}"], cwd=tmp_path, capture_output=True, check=False)
        assert bare.returncode != 0, f"'import {folder}' works from the wheel's environment"
