# The expensive products, cached with DVC so a fresh clone can `dvc pull` them instead of
# simulating again (docs/dvc.md). Each stage runs its Snakemake target;
# Snakemake stays the one way to build, DVC only versions, caches and ships the results.
#
# outs: the push store plus every file Snakemake would otherwise rebuild it for. The report
# needs the benchmarks of the upstream rules, so a missing benchmark makes Snakemake rerun
# that rule; they are outs too. The upstream intermediates (results/sim/cubes.csv,
# profiles.csv, the temp() shards, results/mcube/synthetic/) are deliberately NOT outs: when
# they are absent Snakemake 9 leaves the store alone, whereas pulled copies carry arbitrary
# mtimes and one newer than the store would make Snakemake simulate again.
#
# params: only the config keys the store depends on (config/config.yaml, the default config).
# The stages assume the default config: mcube.source synthetic (with a real copy, mcube.source
# path, the stand-in's benchmark is not written and mcube_store fails; ingest is cheap then).
stages:
  sim_store:
    cmd: snakemake --cores 2 results/sim/pushes.h5
    params:
      - config/config.yaml:
          - seed
          - cube_grid
          - push_profiles
          - simulate
          - signals.contact_force_n
    deps:
      - Snakefile
      - workflow/schemas/config.schema.yaml
      - workflow/rules/common.smk
      - workflow/rules/simulate.smk
      - workflow/scripts/cube_grid.py
      - workflow/scripts/push_profiles.py
      - workflow/scripts/simulate.py
      - workflow/scripts/merge_shards.py
      - src/pushinertia/stages/__init__.py
      - src/pushinertia/stages/simulate.py
      - src/pushinertia/grid.py
      - src/pushinertia/profiles.py
      - src/pushinertia/simulate.py
      - src/pushinertia/engines
      - src/pushinertia/quasi_static.py
      - src/pushinertia/signals.py
      - src/pushinertia/store.py
    outs:
      - results/sim/pushes.h5
      - results/benchmarks/cube_grid/sim.tsv
      - results/benchmarks/push_profiles/profiles.tsv
      - results/benchmarks/simulate/sim
      - results/benchmarks/merge_shards/sim.tsv

  mcube_store:
    cmd: snakemake --cores 2 results/mcube/pushes.h5
    params:
      - config/config.yaml:
          - seed
          - mcube
          - signals.savgol_window_s
          - signals.contact_force_n
          - features.physics.start_windows
    deps:
      - Snakefile
      - workflow/schemas/config.schema.yaml
      - workflow/rules/common.smk
      - workflow/rules/mcube.smk
      - workflow/scripts/mcube_synthesize.py
      - workflow/scripts/mcube_ingest.py
      - workflow/scripts/mcube_merge.py
      - src/pushinertia/stages/__init__.py
      - src/pushinertia/stages/mcube.py
      - src/pushinertia/mcube
      - src/pushinertia/engines
      - src/pushinertia/quasi_static.py
      - src/pushinertia/feature_sets.py
      - src/pushinertia/grid.py
      - src/pushinertia/signals.py
      - src/pushinertia/store.py
      - src/pushinertia/data/mcube_objects.csv
      - src/pushinertia/data/mcube_butter_outline.csv
      - src/pushinertia/data/mcube_surfaces.csv
      - src/pushinertia/data/mcube_protocol.csv
    outs:
      - results/mcube/pushes.h5
      - results/mcube/checks.csv
      - results/mcube/skipped.csv
      - results/mcube/skipped_counts.csv
      - results/mcube/self_check.csv
      - results/benchmarks/mcube_synthesize/mcube.tsv
      - results/benchmarks/mcube_ingest/mcube
      - results/benchmarks/mcube_merge/mcube.tsv
