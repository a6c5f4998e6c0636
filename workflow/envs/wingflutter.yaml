# The software of every job of the workflow: the project itself (pyproject.toml pins its
# dependencies), installed from the repository. Used with `snakemake --sdm conda`; the
# default is the environment Snakemake runs in (README, "Set-up on a fresh machine").
channels:
  - conda-forge
dependencies:
  - python=3.11
  - pip
  - pip:
      - -e ../..
