# The same checks as CI (.ci/run), run from the locked venv (`make test` builds it), so no hook
# downloads anything: `.venv/bin/pre-commit install` once, then every commit is checked.
# The suite itself runs on push: `.venv/bin/pre-commit install --hook-type pre-push`.
repos:
  - repo: local
    hooks:
      - id: ruff-check
        name: ruff check
        entry: .venv/bin/ruff check --force-exclude
        language: system
        types: [python]
      - id: ruff-format
        name: ruff format --check
        entry: .venv/bin/ruff format --check --force-exclude
        language: system
        types: [python]
      - id: mypy
        name: mypy (the configured packages, whole)
        entry: .venv/bin/mypy
        language: system
        pass_filenames: false
        types: [python]
      - id: pytest
        name: make test
        entry: make test
        language: system
        pass_filenames: false
        stages: [pre-push]
