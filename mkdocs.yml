# The documentation site of flexmech: `make docs` builds it into build/site/ (mkdocs build
# --strict: a broken link, reference or docstring warning fails the build). The figures,
# the CLI reference, the API pages and the Examples page are generated at build time:
# docs/gen/build_assets.py runs the workflow and the examples into build/docs-assets/, and
# the hook docs/gen/hooks.py writes the generated pages and adds the figures to the site.
site_name: flexmech
site_description: Dynamics of planar mechanisms with elastic links (Çömen 2011)
docs_dir: docs
site_dir: build/site
use_directory_urls: false  # pages are plain files: any static server shows them
strict: true

exclude_docs: |
  gen/

nav:
  - Home: index.md
  - The model: model.md
  - The elastic rocker: elastic_rocker.md
  - Conventions and errata: conventions.md
  - Architecture: architecture.md
  - The workflow and its config keys: workflow.md
  - Sweeps and cluster runs: sweeps.md
  - Validation: validation.md
  - Stability and steady state: stability.md
  - Examples: examples.md
  - CLI reference: cli.md
  - API reference:
      - Public API (flexmech): api/index.md
      - flexmech.core: api/core.md
      - flexmech.model: api/model.md
      - flexmech.solve: api/solve.md
      - flexmech.io: api/io.md
      - flexmech.studies: api/studies.md
      - flexmech.verification: api/verification.md
      - flexmech.plots: api/plots.md
      - flexmech.cli, rules, errors: api/faces.md

theme:
  name: material
  font: false  # no Google fonts: the site needs no network when viewed
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy
    - search.highlight

extra_css:
  - stylesheets/math.css  # the display equations' numbers (the MathML is made by the hook)

extra:
  generator: false  # no "Made with Material" link: the site links nowhere outside itself

hooks:
  - docs/gen/hooks.py

plugins:
  - search
  - autorefs
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [src]
          options:
            docstring_style: numpy
            docstring_section_style: table
            show_root_heading: true
            show_root_full_path: true
            show_source: false
            show_signature_annotations: true
            separate_signature: true
            signature_crossrefs: true
            members_order: source
            merge_init_into_class: true
            show_if_no_docstring: false
            filters: ["!^_"]
            heading_level: 2

markdown_extensions:
  - toc:
      permalink: true
  - tables
  - admonition
  - attr_list
  - md_in_html
  - pymdownx.details
  - pymdownx.superfences
  - pymdownx.highlight:
      use_pygments: true
  - pymdownx.inlinehilite
  # $...$ and $$...$$ (with \tag{2.69}): TeX, turned into MathML by docs/gen/hooks.py at
  # build time, so the site draws its equations without JavaScript or network.
  - pymdownx.arithmatex:
      generic: true
  - pymdownx.snippets:
      base_path: ["."]
      check_paths: true  # a missing included file fails the build

validation:  # every broken link, anchor or file left out of the nav fails --strict
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
