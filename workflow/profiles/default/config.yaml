# Default workflow profile: a bare `snakemake --cores 2` in the repository root picks it up.
# Snakemake looks for profiles/default/ beside the top-level Snakefile (or in the working
# directory), not for workflow/profiles/default/, so the repository root has a symlink
# profiles -> workflow/profiles.
cores: 2
rerun-incomplete: true        # a job killed mid-way is run again, not trusted
keep-going: true              # one failed run does not stop the others
printshellcmds: false         # command lines are in each rule's log and in each run file
show-failed-logs: true
# Snakemake's job-rate limiter (default 100/1s) re-runs the job selection one `timespan` after
# every selection, and every finished job starts another such chain of timers: after n
# jobs, about n/timespan selections a second, each stat-ing every ready job's inputs. With
# the default the Snakemake process itself used 42 % of a core after 90 jobs of the full
# default, and more as jobs finish (docs/studies/levers.md, "Snakemake's own CPU"). A
# job still starts the moment another ends. The last timer also holds Snakemake's exit back
# by up to one timespan (its threads are not daemons): 10 s is the compromise.
max-jobs-per-timespan: "1000/10s"
# A `run:` block (the rules that write a run's configuration, a batch manifest, the effective
# config, the docs copy) runs as a thread of Snakemake, not as a new Snakemake process: by
# default each such job starts a whole Snakemake and parses the workflow again, 6 s of a job
# slot to write a few-kB YAML, 123 jobs and 673 s of the full default's job time
# (docs/studies/levers.md, "`run:` blocks as threads"). Every `run:` block only writes small files,
# atomically; what computes is a shell command in its own process.
force-use-threads: true
