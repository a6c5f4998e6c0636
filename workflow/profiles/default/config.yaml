# Default workflow profile: a bare `snakemake --cores 2` in the repository root picks it up.
# Snakemake looks for profiles/default/ beside the top-level Snakefile (or in the working
# directory), not for workflow/profiles/default/, so the repository root has a symlink
# profiles -> workflow/profiles.
cores: 2
rerun-incomplete: true        # a job killed mid-way is run again, not trusted
keep-going: true              # one failed run does not stop the others
printshellcmds: false         # command lines are in each rule's log and in each run file
show-failed-logs: true
