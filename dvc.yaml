# The expensive products, cached with DVC so a fresh clone can `dvc pull` them instead of
# simulating again (docs/dvc.md). Each stage runs its Snakemake target;
# Snakemake stays the one way to build, DVC only versions, caches and ships the results.
#
# outs: the push store plus every file Snakemake would otherwise rebuild it for. The report
# needs the benchmarks of the upstream rules, so a missing benchmark makes Snakemake rerun
# that rule; they are outs too. The upstream intermediates (results/sim/cubes.csv,
# profiles.csv, the temp() shards, results/<mset>/synthetic/) are deliberately NOT outs: when
# they are absent Snakemake 9 leaves the store alone, whereas pulled copies carry arbitrary
# mtimes and one newer than the store would make Snakemake simulate again.
#
# params: only the config keys the store depends on (config/config.yaml, the default config).
# The stages assume the default config: mcube.source synthetic (with a real copy, mcube.source
# path, the stand-in's benchmark is not written and mcube_store fails; ingest is cheap then).
# The real sample (mcube_real_sample) has no stage: its store is read from files in git in
# seconds.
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
      - config/datasets.tsv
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
          - signals.savgol_polyorder
          - signals.contact_force_n
          - features.windows
          - features.physics.start_windows
    deps:
      - Snakefile
      - config/datasets.tsv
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

  # the domain-randomised plates: the stand-in's simulator (both engines) under the sheet row's
  # seed_offset and its own section, read by the M-Cube reader with the mcube section's
  # reading settings; not the mcube stand-in's own keys (source, root, engine, n_pushes)
  sim_plates_dr_store:
    cmd: snakemake --cores 2 results/sim_plates_dr/pushes.h5
    params:
      - config/config.yaml:
          - seed
          - sim_plates_dr
          - mcube.shards
          - mcube.tool_mass_kg
          - mcube.rate_hz
          - mcube.constant_speed_only
          - mcube.max_contact_loss_fraction
          - mcube.contact_level_n
          - mcube.contact_noise_factor
          - mcube.stop_speed_share
          - mcube.max_contact_gap_m
          - mcube.ft_offset_min_rest_s
          - mcube.rod_friction
          - mcube.max_ft_repeat_fraction
          - signals.savgol_window_s
          - signals.savgol_polyorder
          - signals.contact_force_n
          - features.windows
          - features.physics.start_windows
    deps:
      - Snakefile
      - config/datasets.tsv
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
      - results/sim_plates_dr/pushes.h5
      - results/sim_plates_dr/checks.csv
      - results/sim_plates_dr/skipped.csv
      - results/sim_plates_dr/skipped_counts.csv
      - results/sim_plates_dr/self_check.csv
      - results/benchmarks/mcube_synthesize/sim_plates_dr.tsv
      - results/benchmarks/mcube_ingest/sim_plates_dr
      - results/benchmarks/mcube_merge/sim_plates_dr.tsv
