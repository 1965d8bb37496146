# The docs site: `mkdocs build --strict` (the `docs` extra); CI builds it (.ci/run) and so does
# tests/test_docs.py.  The pages are docs/*.md; results/*.md join them through docs/hooks.py.
site_name: penaltyzoo
site_description: Penalty shoot-outs between learning goalkeepers and kickers, on PettingZoo
docs_dir: docs
exclude_docs: |
  *.py
  *.json
hooks:
  - docs/hooks.py
theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy
    - search.highlight
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [., agents]
          options:
            docstring_style: sphinx
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            heading_level: 3
            members_order: source
            filters: ["!^_"]
markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
  - pymdownx.highlight
  - pymdownx.superfences
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Environments:
      - Penalty-v0: envs/penalty-v0.md
      - Keeper-v0 and Kicker-v0: envs/keeper-v0.md
      - "Scenario: contested": envs/scenario-contested.md
      - "Scenario: watching": envs/scenario-watching.md
      - Physics: physics.md
      - Rendering: rendering.md
  - Scenarios and their games:
      - The league scenarios: scenarios.md
      - Watching: watching.md
      - Watching, both: watching-both.md
      - Exact values and equilibria: exact-values.md
  - Guides:
      - Training: guides/training.md
      - Leagues and self-play: guides/leagues.md
      - Leagues on a cluster: cluster.md
      - Side bias: guides/side-bias.md
      - Plug-ins: plugins.md
      - Use it with your library: guides/libraries.md
  - Reference:
      - Command line: cli.md
      - API: api.md
      - Architecture: architecture.md
      - Conventions: conventions.md
      - Reliability: reliability.md
  - Results:
      - Overview: results.md
      - Thesis reproduction: results/thesis-reproduction.md
      - Side bias: results/side-bias.md
      - Future work: results/future-work.md
      - League self-play: results/league.md
      - "Note: P-DQN's collapse": notes/pdqn-collapse.md
