site_name: gearmesh
site_description: Time-varying mesh stiffness, load sharing and loaded transmission error of gear pairs
docs_dir: docs
strict: true
exclude_docs: |
  gen_commands.py
theme:
  name: material
  features:
    - navigation.sections
    - content.code.copy
nav:
  - Home: index.md
  - Tutorial: tutorial.md
  - Notebooks and examples: examples.md
  - Figures: figures.md
  - Spectra and exports for dynamic models: spectra.md
  - Commands: commands.md
  - Inputs: inputs.md
  - Limits and memory: limits.md
  - The model: model.md
  - Helical gears: helical.md
  - Finite element tier: fe.md
  - Monte Carlo tolerance studies: montecarlo.md
  - Dynamics: dynamics.md
  - API reference:
      - api/index.md
      - Geometry: api/geometry.md
      - Stiffness: api/stiffness.md
      - Deviations: api/deviations.md
      - Mesh: api/mesh.md
      - Studies: api/studies.md
      - Dynamics: api/dynamics.md
      - Input and export: api/io.md
      - Figures: api/plot.md
plugins:
  - search
  - gen-files:
      scripts:
        - docs/gen_commands.py
  - mkdocstrings:
      handlers:
        python:
          paths: [src]
          options:
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            members_order: source
            heading_level: 2
            filters: ["!^_"]
            show_signature_annotations: true
            separate_signature: true
markdown_extensions:
  - admonition
  - tables
  - attr_list
  - toc:
      permalink: true
  - pymdownx.arithmatex:
      generic: true
  - pymdownx.highlight
  - pymdownx.superfences
  - pymdownx.snippets:
      base_path: ["."]
      check_paths: true
extra_javascript:
  - javascripts/mathjax.js
  - https://cdn.jsdelivr.net/npm/mathjax@3/es5/tex-mml-chtml.js
