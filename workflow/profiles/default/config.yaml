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
# default, and more as jobs finish (issue 16, docs/performance.md "Snakemake's own CPU"). A
# job still starts the moment another ends. The last timer also holds Snakemake's exit back
# by up to one timespan (its threads are not daemons): 10 s is the compromise.
max-jobs-per-timespan: "1000/10s"
