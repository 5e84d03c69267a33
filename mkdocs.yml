# The documentation site: scripts/build-docs.sh assembles its pages in target/site-src (the
# pages of docs/site/, the documents of docs/ and the generated scenario keys), then runs
# `mkdocs build --strict` into site/.
site_name: orbhls
site_description: Hardware-in-the-loop simulation of orbital robots on facility manipulators
# No repo_url: the theme would query GitHub's API from every reader's browser; the site loads
# nothing from other hosts. The repository is linked from the home page.
docs_dir: target/site-src
site_dir: site
strict: true
# The Rust API (cargo doc, copied in as rust/) ships a font's license as a Markdown file.
not_in_nav: |
  rust/**

extra_css:
  - stylesheets/extra.css

theme:
  name: material
  # System fonts: the site loads nothing from other hosts (it is read offline, in labs).
  font: false
  features:
    - navigation.sections
    - navigation.top
    - search.highlight
    - content.code.copy

markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.highlight
  - pymdownx.superfences
  - pymdownx.snippets:
      base_path: ["."]
      check_paths: true

plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          # python/orbhls as scripts/build-docs.sh copies it (Sphinx roles as code).
          paths: [target/site-python]
          options:
            docstring_style: google
            # The classes document their constructor (`__new__` of the extension's types) in
            # the class docstring, and the stubs give the types in the signatures.
            docstring_options:
              warn_unknown_params: false
              warn_missing_types: false
            show_source: false
            # A list, not a table: the classes document the arguments of `__new__`, whose
            # defaults a table would not show.
            docstring_section_style: list
            show_root_heading: true
            show_signature_annotations: true
            separate_signature: true
            members_order: source
            merge_init_into_class: true
            filters: ["!^_[^_]"]

validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn

nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Guides:
      - Modalities and baselines: guides/modalities.md
      - Scenarios: guides/scenarios.md
      - Scenario keys: guides/scenario-keys.md
      - The facility and its faults: guides/facility.md
      - Safety: guides/safety.md
      - Campaigns: guides/campaigns.md
      - The links to the facility and the OBSW: guides/links.md
      - Logs and Foxglove: guides/logs.md
  - The method:
      - Method: method.md
      - Architecture: architecture.md
      - Loop analysis: loop-analysis.md
      - URDF conventions: urdf.md
      - Wire protocol: protocol.md
  - Validation:
      - Validation report: validation.md
      - Campaign report: campaigns/report.md
  - API:
      - Python API: api/python.md
      - Rust API: api/rust.md
