"""The Snakemake workflow's Python side (the Snakefile and workflow/rules/*.smk import it).

Modules
-------
sweeps
    Config validation, the runs of every sweep, their file names, batching and each run's
    full run configuration (runs as data), tested without Snakemake.
"""
