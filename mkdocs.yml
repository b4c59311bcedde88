# The documentation site: `make docs` builds it into out/site; `make test` builds it with
# `--strict`, so a broken link, a missing reference or any warning fails the tests.
site_name: multigoal
site_description: Shortest collision-free multi-goal tours on 2D occupancy grids, for one robot or a fleet.
repo_url: https://github.com/multigoal/multigoal
docs_dir: docs
site_dir: out/site
strict: true
exclude_docs: |
  hooks/
  make_images.py
  images/results.csv
# The theme that ships with MkDocs: no dependency beyond MkDocs itself.
theme:
  name: readthedocs
  navigation_depth: 3
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.highlight
  - pymdownx.superfences
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [python]
          options:
            docstring_style: sphinx
            show_source: false
            show_root_heading: true
            members_order: source
            separate_signature: true
            show_signature_annotations: true
            filters: ["!^_"]
hooks:
  - docs/hooks/generate.py
nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Concepts:
      - Coordinates and the collision model: concepts/coordinates.md
      - Maps and goals: concepts/maps-and-goals.md
      - Metric frames: frames.md
      - The plan file: concepts/plan-file.md
  - The pipeline:
      - Overview: pipeline/index.md
      - Goal ordering: pipeline/ordering.md
      - Boundary Node Method: pipeline/bnm.md
      - Path enhancement: pipeline/enhancement.md
      - Reference planners: pipeline/planners.md
      - Quality report: pipeline/quality.md
  - Fleets: fleets.md
  - Execution and ROS 2:
      - Executing plans: execution.md
      - "Walkthrough: an e-puck": walkthrough.md
      - Export for ROS 2, Nav2, Foxglove: export.md
  - Pictures and the viewer:
      - Pictures: pictures.md
      - Browser viewer: viewer.md
  - Benchmarks and sweeps:
      - Benchmarks: bench.md
      - Latest results: results.md
      - Sweeps on a cluster: sweep.md
      - Performance: performance.md
  - Robustness:
      - Errors: errors.md
      - Limits, fuzzing, stress: limits.md
  - Reference:
      - Python API: reference/api.md
      - Core binding (_core): reference/core.md
      - "Command line: conventions": cli.md
      - "Command line: every command": reference/cli.md
  - Architecture: architecture.md
  - Changelog: changelog.md
