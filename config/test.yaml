# Tiny end-to-end test: 8 x 1 x 1 = 8 cubes, 2 x 1 x 1 = 2 profiles, 16 pushes; well under
# 3 minutes on 2 cores. Same keys as config/config.yaml (the schema requires all of them);
# values not mentioned in config/README.md's test notes are the paper-scale defaults.
# Run: snakemake --cores 2 --configfile config/test.yaml
datasets: [sim, mcube, mcube_real_sample]
seed: 20190701

cube_grid:
  mass_kg: {min: 0.5, max: 5.0, n: 8}
  friction: {min: 0.3, max: 0.5, n: 2}
  edge_m: {min: 0.15, max: 0.15, n: 1}

# dataset sim_insert: each cube of the grid with a dense cubic insert that moves its CoM off the
# centroid (drawn per cube, up to max_com_fraction of the edge in x and y)
cube_insert: {mass_fraction: 0.8, edge_fraction: 0.25, max_com_fraction: 0.25}

push_profiles:
  start_fraction: [-0.25, 0.25]
  end_fraction: [0.0]
  speed_mps: [0.06]
  length_m: 0.05

simulate:
  engine: pybullet
  shards: 2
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
  mujoco_timestep_s: 0.005
  mujoco_support_grid: 3

signals:
  savgol_window_s: 0.1
  savgol_polyorder: 2
  contact_force_n: 0.05

noise:
  levels: [0.05, 0.12]

features:
  set: paper72
  windows: 3
  statistics: [mean, std, rms]
  physics:
    start_windows: 4
    start_s: 0.4
    impulse_s: 0.05

split:
  test_fraction: 0.10
  extreme_levels: 3
  extreme_fraction_per_level: 0.01
  folds: 3

model:
  learner: random_forest
  log_targets: false
  friction_output: true
  interval_coverage: 0.9
  interval_groups: 4
  calibration_folds: null
  # the folds whose residuals set the model's intervals hold out whole μ ranges: a user's surface
  # is never one the model trained on (bench/shift_calibration.py; docs/estimator.md)
  calibration_groups: friction
  min_calibration_pushes: 1000
  noise_draws: 1
  learners:
    random_forest: {n_estimators: 5, max_features: 0.33, min_samples_leaf: 1, max_depth: null}
    extra_trees: {n_estimators: 5, max_features: 0.33, min_samples_leaf: 1, max_depth: null}
    hist_gradient_boosting: {max_iter: 20, learning_rate: 0.1, max_leaf_nodes: 31, min_samples_leaf: 20}
    lightgbm:
      {n_estimators: 20, learning_rate: 0.06, num_leaves: 31, colsample_bytree: 0.5, max_bin: 63,
       force_col_wise: true,
       outputs: {mass: {linear_base_alpha: 10, colsample_bytree: 0.25},
                 inertia: {linear_base_alpha: 10, colsample_bytree: 0.25},
                 com_x: {n_estimators: 10}, com_y: {n_estimators: 10},
                 friction: {n_estimators: 10, linear_base_alpha: 10, colsample_bytree: 0.25}},
       linear_base_alpha: null}
    constant: {}

compare:
  noise_levels: [0.05]
  protocols: [paper, heldout_objects]
  heldout_folds: 2
  best: {learner: lightgbm, features: physics_wrench_means_centre, log_targets: true, calibration_folds: 2,
         noise_draws: 1, calibration_groups: null,
         # pushes that start in contact at rest (the M-Cube protocol's): no onset scalars, and
         # intervals from folds that hold out an engine and a surface at once (a one-engine set:
         # whole surfaces; docs/estimator.md, "What transfers")
         from_rest: {features: physics_wrench_means_no_onset_centre, calibration_groups: engine+surface}}
  learners: [random_forest, lightgbm]
  ablation: [paper72, physics]

# dataset sim_plates: the M-Cube plates simulated with the dataset's protocol (the stand-in's
# simulator, its own seed, in the engine sim_plates.engine), read by the M-Cube reader: a
# training set of the objects M-Cube tests
sim_plates: {n_pushes: 66, engine: pybullet, support: hull}

mcube:
  source: synthetic
  # the engine that pushes the stand-in (mcube.source synthetic): pybullet or mujoco
  engine: pybullet
  # how the stand-in's plates rest on the table: hull, footprint or drawn (config/README.md)
  support: hull
  root: null
  shards: 4
  n_pushes: 66
  rate_hz: 100
  constant_speed_only: true
  # lost_contact: the force at or below max(contact_level_n, contact_noise_factor × the rest's
  # F/T noise) in more than max_contact_loss_fraction of the push proper (the rod's motion before
  # its stop, which begins where its speed falls below stop_speed_share of its plateau)
  max_contact_loss_fraction: 0.05
  contact_level_n: 0.15
  contact_noise_factor: 3
  stop_speed_share: 0.9
  max_contact_gap_m: 0.005
  # the F/T offset, measured in the rest before the rod moves and removed (a contact preload stays)
  ft_offset_min_rest_s: 0.01
  rod_friction: 0.25
  max_ft_repeat_fraction: 0.5
  # the tool's mass below the F/T, removed by the reader and read by the stand-in's F/T; 0 = off
  # (bench/tool_inertia.py measures 0.34 kg on the real sample: docs/mcube.md, why it is off)
  tool_mass_kg: 0.0

# dataset sim_plates_dr (not in this tiny run's datasets; the workflow test adds it): the plates
# as sim_plates, each push's engine (pybullet, MuJoCo) and rod friction drawn (domain
# randomisation); protocol heldout_engine, added for it, holds one out
sim_plates_dr: {n_pushes: 132, randomise: true, support: hull}

# dataset mcube_real_sample: real M-Cube recordings no model trains on; every estimator trained on
# a simulated dataset predicts its usable pushes (sim → real). root: the sample shipped here, or
# another real copy in the dataset's layout; calibration_object: the object of known mass each
# surface's μ is calibrated on for the known-surface estimates (rule known_surface)
mcube_real_sample:
  {source: path, root: resources/mcube_real_sample, shards: 1, calibration_object: rect1}

# rule predict: new pushes to estimate (name -> folder; set with --config) and the model it applies
predict: {}
predict_model: results/models/transfer/best.skops
