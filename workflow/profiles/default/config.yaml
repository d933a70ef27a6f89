# Laptop / workstation profile:
#   snakemake --workflow-profile workflow/profiles/default --configfile config/config.yaml
# (Snakemake only auto-loads profiles/default next to the Snakefile or the working directory;
# this one lives under workflow/, so it is named explicitly.) Command-line flags override it.
cores: 2
# Re-run a job when its inputs are newer, its params (e.g. the resolved config) or its code
# changed, or its conda env changed; the full set, written out so it is a visible decision.
rerun-triggers: [mtime, params, input, code, software-env]
# An interrupted run leaves marked-incomplete outputs; redo them instead of stopping.
rerun-incomplete: true
# Stop at the first failing job: a failing participant usually means a config or sheet error
# that every other participant shares.
keep-going: false
printshellcmds: true
# Print the log of a failed job, so the error is on screen and not only under results/logs.
show-failed-logs: true
# Local file system: outputs appear at once, a short wait is only a guard.
latency-wait: 5
# Same defaults as the SLURM profile, so resource-aware scheduling (--resources mem_mb=...)
# behaves alike; locally they only matter when a --resources limit is given.
default-resources:
  mem_mb: 1000
  runtime: 30
