# The documentation site: `make docs` builds it with --strict into site/ (a broken link, a missing
# page or a page left out of the nav fails the build). docs/ holds the written pages;
# tools/docs_pages.py adds the generated ones (reference/, results/) at build time.
site_name: pegbt
site_description: Behaviour trees in YAML for robotic peg-in-hole assembly, ticked against a MuJoCo cell
docs_dir: docs
site_dir: site
strict: true
theme:
  name: material
  features:
    - navigation.sections
    - navigation.indexes
    - content.code.copy
    - search.highlight
hooks:
  - tools/docs_pages.py
markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.highlight
  - pymdownx.superfences
  - pymdownx.snippets:
      # the changelog and the examples are files of the repository, included where they are
      base_path: ["."]
      check_paths: true
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
nav:
  - Home: index.md
  - Getting started:
      - Install and the two commands: getting-started/install.md
      - Your first tree: getting-started/first-tree.md
      - Your first test: getting-started/first-test.md
      - The environment and the lock: getting-started/environment.md
  - Tutorials:
      - Examples to grow from: tutorials/examples.md
      - Write a skill: tutorials/write-a-skill.md
      - Write a tree-level test: tutorials/tree-level-tests.md
      - Run a batch and read the report: tutorials/batch-report.md
      - Sweep a parameter: tutorials/sweep.md
      - Use the Gym environment: tutorials/gym.md
  - User guide:
      - Layout: guide/layout.md
      - Tree files: guide/tree-files.md
      - Blackboard entries: guide/blackboard-entries.md
      - The CLI: guide/cli.md
      - Cells: guide/cells.md
      - Capabilities, the task and observers: guide/capabilities.md
      - Skills shipped: guide/skills-shipped.md
      - Export to BehaviorTree.CPP / Groot2: guide/export.md
      - Shell completion: guide/completion.md
  # Pages written on other branches: each is a placeholder here until its branch is merged, and
  # this section is the one place to list a new guide.
  - Guides:
      - BehaviorTree.CPP: guide/btcpp.md
      - Groot2: guide/groot.md
      - Rerun: guide/rerun.md
      - Watching a run: guide/watching.md
      - Reports: guide/reports.md
  - How-to, by paper:
      - papers/index.md
      - "Like for like with the papers": papers/like-for-like.md
      - "000 like for like": papers/000-like-for-like.md
      - "003 like for like": papers/003-like-for-like.md
      - "000: tilted insertion from demonstrations": papers/000-assembly-angle.md
      - "001: four-stage perturbation insertion": papers/001-perturbation.md
      - "001: the write-up": perturbation_insertion.md
      - "001: in-hand reorientation": papers/001-in-hand.md
      - "001: the dual-arm cell": papers/001-dual-arm.md
      - "002: vision and force-guided adjustment": papers/002-vision.md
      - "003: exception strategies": papers/003-exception-strategies.md
      - "003: exception strategies, the write-up": exception_strategies.md
      - "003: learning from a demonstration": papers/003-lfd.md
      - "003: learning from a demonstration, the write-up": lfd.md
      - "004: six-state lock insertion": papers/004-lock-insertion.md
      - "004: the write-up": lock_insertion.md
      - "004: Table 2 on the inclined_lock cell": contact_state_table2_fig3.md
      - "Arm embodiments": papers/embodiments.md
  - Results:
      - results/index.md
      - "000: search and insertion": results/assembly_angle.md
      - "001: Table I, keyhole": results/perturbation_insertion.md
      - "001: Table I, the hand": results/keyhole_hand.md
      - "001: Table I, the dual-arm cell": results/dual_arm_keyhole.md
      - "002: Tables 1-3": results/vision_bls.md
      - "003: exception strategies": results/exception_strategies.md
      - "003: learning from a demonstration": results/lfd.md
      - "004: Table 5": results/lock_insertion.md
      - "004: Table 2": results/contact_state.md
      - "004: classifier inputs": results/contact_state_inputs.md
      - "004: the F/T rate": results/contact_state_rate.md
      - "Arms": results/embodiments.md
  - Benchmarks:
      - benchmarks.md
      - Throughput: throughput.md
  - Reference:
      - Skills and conditions: reference/skills.md
      - Cell parameters: reference/cell-params.md
      - Tree-file format: reference/tree-format.md
      - Command line: reference/cli.md
      - Results and trace schemas: reference/schemas.md
  - Design record: design.md
  - Changelog: changelog.md
