# First version: the expensive product (the simulated push store) as a DVC stage that runs its
# Snakemake target. The M-Cube store, a remote and the pull-then-run path follow in later issues.
stages:
  simulate:
    cmd: snakemake --cores 2 results/sim/pushes.h5
    deps:
      - config/config.yaml
      - workflow/rules/simulate.smk
      - workflow/scripts/simulate.py
      - workflow/scripts/merge_shards.py
      - src/pushinertia/grid.py
      - src/pushinertia/profiles.py
      - src/pushinertia/simulate.py
      - src/pushinertia/store.py
    outs:
      - results/sim/pushes.h5
