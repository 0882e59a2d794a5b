"""pegbt: behaviour trees in YAML for robotic peg-in-hole assembly, ticked against a MuJoCo cell.

Everything the distribution installs lives under this namespace. The repository keeps one folder
per layer at its top level, and this folder holds a relative symlink to each, so that every tool
reads `pegbt.skills.base` as the file pegbt/skills/base.py (docs/design.md, "Layers"):

    pegbt.core    core/     units, located YAML, declared fields, poses, files, capability names
    pegbt.skills  skills/   leaves, controllers, learned models, capability protocols, registry
    pegbt.sim     sim/      MuJoCo cells, their embodiments, sensors and task (the judge)
    pegbt.trees   trees/    tree files, loader, runner and observers, CLI, pytest plugin
    pegbt.gym     gym_env/  a cell as a Gymnasium environment

`__version__` is the one version source: pyproject.toml reads it.
"""

__version__ = "0.2.0"
