# The manual: `mkdocs build --strict` (run by .ci/test) writes it to build/site. The CLI reference is
# generated from the click commands (mkdocs-click), the key table from the scenario table and the
# Python API page from the docstrings (mkdocstrings), all at build time (docs/hooks.py).
site_name: predstop
site_description: Predictive angular stopping of small drives
docs_dir: docs
site_dir: build/site
theme:
  name: material
  features:
    - navigation.sections
    - content.code.copy
hooks:
  - docs/hooks.py
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [cli]
          options:
            docstring_style: google
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            members_order: source
            heading_level: 2
            show_signature_annotations: true
            separate_signature: false
markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - mkdocs-click
  - pymdownx.highlight
  - pymdownx.superfences
nav:
  - Home: index.md
  - Getting started: getting-started.md
  - The commands: commands.md
  - CLI reference: cli.md
  - Scenarios and keys: scenarios.md
  - Predictors, modes and metrics: predictors.md
  - Adaptation and identification: adaptation.md
  - The embedded build: embedded.md
  - Reliability: reliability.md
  - Benchmarks and results: benchmarks.md
  - Recorded results: results.md
  - The paper's equations in the code: equations.md
  - Python API: api.md
  - Design: design.md
  - Notes:
      - Tuning history: notes/tuning-history.md
      - The constants of paper: notes/paper-constants.md
