# The documentation site: `make docs` builds it into site/ (offline, strict: a warning is an error).
site_name: aemadm-arena
site_description: AE-MADM (Hu & Xu, IEEE Access 2020) and its experiments as Gymnasium/PettingZoo benchmarks
docs_dir: docs
site_dir: site
strict: true
use_directory_urls: false  # pages as .html files: they open from file:// too (search needs a server)

theme:
  name: material
  font: false  # no web fonts: nothing is loaded from the network
  features:
    - navigation.sections
    - navigation.top
    - search.highlight
    - content.code.copy

hooks:
  - docs/site_hooks.py

plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [.]
          options:
            show_source: false
            show_root_toc_entry: true
            docstring_style: null
            heading_level: 3
            show_root_heading: true
            show_root_full_path: false
            show_signature_annotations: true
            separate_signature: true

markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.highlight
  - pymdownx.superfences
  - pymdownx.snippets:
      base_path: [.]
      check_paths: true

validation:
  omitted_files: info
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn

exclude_docs: |
  /*.py
  /benchmarks/*.txt
  results/**/*.npz
  results/**/*.sqlite

not_in_nav: |
  /results/**/*.md
  /envs/*.md

nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Environments:
      - Overview: envs/index.md
      - Tank arena: envs/tank_arena.md
      - Tank arena v1: envs/tank_arena_v1.md
      - TankDuel: envs/tank_duel.md
      - Migration: envs/migration.md
      - WMR visual servoing: envs/wmr_servo.md
  - Agents: agents.md
  - Tournaments: tournaments.md
  - Evaluation suite: evaluation.md
  - Training deep baselines: training.md
  - Interop:
      - Overview: interop/index.md
      - Stable-Baselines3: interop/sb3.md
      - SuperSuit: interop/supersuit.md
      - Tianshou: interop/tianshou.md
      - TorchRL: interop/torchrl.md
      - RLlib: interop/rllib.md
      - AgileRL: interop/agilerl.md
  - Command line: cli.md
  - API: api.md
  - Results:
      - Current results: results/index.md
      - Results history: results/history.md
      - Hyperparameter searches: results/searches.md
      - Development history: HISTORY.md
      - Errata: ERRATA.md
  - Benchmarks: benchmarks.md
  - Architecture and contributing: architecture.md
  - Changelog: changelog.md
