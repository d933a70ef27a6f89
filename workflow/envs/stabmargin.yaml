# Environment of every rule (used with --software-deployment-method conda). The versions are the
# pins of pyproject.toml, the one place they are defined: this file installs the package itself.
channels:
  - conda-forge
dependencies:
  - python=3.11
  - pip
  - pip:
      - -e ../..
