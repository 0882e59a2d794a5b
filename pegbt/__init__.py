"""pegbt: behaviour trees in YAML for robotic peg-in-hole assembly, ticked against a MuJoCo cell.

Everything the distribution installs lives under this namespace. The repository keeps one folder
per layer at its top level and maps them onto it (pyproject.toml, `package-dir`):

    pegbt.core    core/    units, located YAML, declared fields, poses
    pegbt.skills  skills/  leaves, controllers, learned models, capability protocols, registry
    pegbt.sim     sim/     MuJoCo cells, their embodiments, sensors and task (the judge)
    pegbt.trees   trees/   tree files, loader, runner and observers, CLI, pytest plugin
"""

__version__ = "0.2.0"
