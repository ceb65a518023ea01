site_name: muddy-sph
site_description: Herschel-Bulkley mud flows three ways (2D SPH, 1D shallow water, exact solutions), cross-verified
docs_dir: docs
site_dir: site
strict: true

theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy
    - search.highlight

nav:
  - Home: index.md
  - User guide: user_guide.md
  - Model guide: model_guide.md
  - Examples:
      - examples/index.md
      - examples/01_herschel_bulkley.md
      - examples/02_exact_profiles.md
      - examples/03_dambreak_sw1d.md
      - examples/04_sph_poiseuille.md
      - examples/05_mud_dambreak.md
      - examples/06_your_own_case.md
  - Verification:
      - verification_report.md
      - verification_report_full.md
  - API reference:
      - api/analytic.md
      - api/sw1d.md
      - api/sph2d.md
      - api/verification.md
      - api/muddy_data.md

hooks:
  - tools/mkdocs_hooks.py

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
  - autorefs
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: ["."]
          options:
            docstring_style: null
            show_submodules: false
            show_if_no_docstring: true
            show_source: true
            members_order: source
            filters: ["!^_", "!^test_"]
            heading_level: 2
            show_root_heading: true
            show_root_full_path: true
            show_object_full_path: false
            show_symbol_type_heading: true
            show_signature_annotations: false
            extensions:
              - tools/griffe_roles.py:SphinxRoles
