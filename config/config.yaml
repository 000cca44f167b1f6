# Paper-scale default: 20 x 6 x 3 = 360 cubes, 5 x 5 x 4 = 100 profiles, 36,000 pushes.
# Every key is documented in config/README.md and typed in workflow/schemas/config.schema.yaml.
datasets: [sim, mcube]
seed: 20190701

cube_grid:
  mass_kg: {min: 0.5, max: 5.0, n: 20}
  friction: {min: 0.2, max: 0.6, n: 6}
  edge_m: {min: 0.1, max: 0.2, n: 3}

push_profiles:
  start_fraction: [-0.5, -0.25, 0.0, 0.25, 0.5]
  end_fraction: [-0.5, -0.25, 0.0, 0.25, 0.5]
  speed_mps: [0.01, 0.02, 0.04, 0.06]
  length_m: 0.15

simulate:
  shards: 24
  timestep_s: 0.01
  solver_iterations: 20
  sample_rate_hz: 100
  pusher_radius_m: 0.005
  pusher_friction: 0.5
  pusher_height_fraction: 0.25
  pusher_max_force_n: 500.0
  approach_gap_m: 0.002
  table_half_extent_m: 1.0
  max_tilt_rad: 0.2
  max_contact_loss_fraction: 0.05

signals:
  savgol_window: 11
  savgol_polyorder: 2
  contact_force_n: 0.05

noise:
  levels: [0.05, 0.08, 0.12]

features:
  windows: 3
  statistics: [mean, std, rms]

split:
  test_fraction: 0.10
  extreme_levels: 3
  extreme_fraction_per_level: 0.01
  folds: 10

model:
  n_estimators: 50
  max_features: 0.33
  min_samples_leaf: 1
  max_depth: null

mcube:
  source: synthetic
  root: null
  shards: 44
  n_pushes: 3000
  rate_hz: 100
  constant_speed_only: true
  max_contact_loss_fraction: 0.05
  max_contact_gap_m: 0.005
