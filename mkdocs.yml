site_name: likeme
site_description: Goal-based imitation learning for robots, bootstrapped by self-discovery
docs_dir: docs
site_dir: site
strict: true
use_directory_urls: true

exclude_docs: |
  hooks/
  *.py

theme:
  name: material
  font: false          # system fonts: the site loads nothing from the network
  features:
    - navigation.sections
    - navigation.indexes
    - navigation.top
    - content.code.copy
    - search.suggest
  palette:
    - scheme: default
      primary: teal
      accent: deep orange

hooks:
  - docs/hooks/cli_reference.py
  - docs/hooks/api_reference.py
  - docs/hooks/math.py
  - docs/hooks/layers.py

plugins:
  - search
  - autorefs
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [.]
          options:
            show_source: false
            show_root_heading: true
            show_symbol_type_heading: true
            members_order: source
            filters: public
            show_if_no_docstring: true
            heading_level: 2
            docstring_style: null

markdown_extensions:
  - admonition
  - attr_list
  - md_in_html
  - def_list
  - footnotes
  - tables
  - toc:
      permalink: true
  - pymdownx.details
  - pymdownx.highlight
  - pymdownx.inlinehilite
  - pymdownx.superfences

extra_css:
  - stylesheets/extra.css

validation:
  nav:
    omitted_files: info
    not_found: warn
  links:
    not_found: warn
    anchors: warn
    absolute_links: info
    unrecognized_links: warn

nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Concepts:
      - concepts/index.md
      - The model: concepts/model.md
      - Plans, rules and uncertainty: concepts/extensions.md
  - Tutorials:
      - tutorials/index.md
      - Your own robot: tutorials/own-robot.md
      - Places, not regions: tutorials/continuous.md
      - Other bodies (Panda, Jaco): tutorials/arms.md
      - Your own table and objects: tutorials/own-table.md
      - Plans and costs: tutorials/plans.md
      - Tidying a table: tutorials/tidy.md
      - Knowing what it does not know: tutorials/uncertainty.md
      - Fewer trials: tutorials/fewer-trials.md
      - Other tools' formats: tutorials/interop.md
      - Running on a Ray cluster: tutorials/cluster.md
  - Reference:
      - reference/index.md
      - Command line: reference/cli.md
      - File formats: reference/formats.md
      - Error messages: reference/errors.md
      - Limits: reference/limits.md
      - The domain file: reference/domain-file.md
      - What the loops report: reference/loop-reports.md
      - API reference: reference/api/index.md
  - Results: results.md
  - Development: development.md
