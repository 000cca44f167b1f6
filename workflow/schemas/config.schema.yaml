$schema: "https://json-schema.org/draft/2020-12/schema"
title: pushinertia workflow configuration
description: >-
  Configuration of the pushinertia workflow (config/config.yaml, config/test.yaml).
  Every key is documented, with its reason, in config/README.md.
  Note on keyword order: in every object `required` is listed BEFORE `properties`.
  snakemake.utils.validate fills in `default` values while it evaluates `properties`,
  and jsonschema evaluates keywords in the order they appear, so putting `required`
  first makes a missing key an error instead of being silently filled with the
  paper-scale default. The `default` values below document config/config.yaml.
  Relations between keys (grid min <= max, savgol_polyorder below the window's samples,
  length_m > lateral travel) cannot be expressed here and are
  checked by the code that uses them.
$defs:
  # The registries' names (python -m pushinertia.registry writes these enums from the package's
  # registries; tests/test_config_schema.py checks they agree).
  learner:
    description: >-
      A registered learner a configuration may name (pushinertia.model.LEARNERS, less the
      baseline). Unit: none (name).
    type: string
    enum: [random_forest, extra_trees, hist_gradient_boosting, lightgbm]
  baseline_learner:
    description: >-
      The baseline learner (the training mean) the workflow fits beside every configuration
      as variant baseline (pushinertia.model.LEARNERS, baseline=True). Unit: none (name).
    type: string
    enum: [constant]
  plate_support:
    description: >-
      How a stand-in's plates rest on the table (pushinertia.mcube.standin.SynthParams.support):
      hull, the outline's hull, which both engines carry on a few rim vertices; footprint, feet
      over the footprint that share the weight as a flat plate does; drawn, either, push by push
      (docs/engines.md, "How a plate rests on the table"). Optional. Unit: none (name).
    type: string
    enum: [hull, footprint, drawn]
    default: hull
  feature_set:
    description: "A named feature set (pushinertia.feature_sets.FEATURE_SETS). Unit: none (name)."
    type: string
    enum: [paper72, physics, physics_start, physics_wrench_means, physics_wrench_means_no_onset, physics_wrench_means_centre, physics_wrench_means_no_onset_centre, forces, kinematics, no_window1]
  protocol:
    description: "An evaluation protocol (pushinertia.protocols.PROTOCOLS). Unit: none (name)."
    type: string
    enum: [paper, heldout_objects, heldout_friction, heldout_mass, heldout_engine]
  calibration_group:
    description: >-
      What the folds whose residuals set a configuration's intervals hold out whole
      (pushinertia.protocols.CALIBRATION_GROUPS): surface, friction (contiguous bins of the μ
      levels), object or engine; engine+surface holds out one combination a fold, whose fit
      leaves out every push of that engine or that surface; null keeps the paper protocol's
      random folds. Unit: none (name).
    type: [string, "null"]
    enum: [surface, friction, object, engine, engine+surface, null]
  per_output:
    description: >-
      Per-output overrides of a one-model-per-output learner's block (output name ->
      parameters), e.g. fewer trees for an output that needs fewer. Unit: none (mapping).
    type: object
    propertyNames:
      enum: [mass, inertia, com_x, com_y, friction]
    additionalProperties:
      type: object

type: object
additionalProperties: false
required: [datasets, seed, cube_grid, cube_insert, sim_plates, sim_plates_dr, push_profiles, simulate, signals, noise, features, split, model, compare, mcube, mcube_real_sample, predict, predict_model]
properties:
  predict:
    description: >-
      New pushes to estimate with rule predict: name -> a file or directory of pushes (push
      stores, M-Cube raw files, raw-channel CSVs); `snakemake results/predict/<name>.csv`
      writes the estimates. Empty in the shipped configs (nothing to predict); set it with
      --config. Unit: none (names and paths).
    type: object
    additionalProperties:
      type: string
    default: {}

  predict_model:
    description: >-
      The model bundle rule predict applies (a .skops with its .json card beside it); the
      default is the estimator that transfers best to real pushes (rule transfer_model: of
      every simulated training set's configured model and best configuration, the one with the
      lowest mean |APD| of M, Izz and CoM x on the real test set), whose card states that
      measured real accuracy. Unit: none (a path).
    type: string
    default: results/models/transfer/best.skops

  datasets:
    description: >-
      Data sets to run the pipeline on, each a row of config/datasets.tsv (its columns:
      workflow/schemas/datasets.schema.yaml): "sim" (the cube grid simulated with
      simulate.engine), "mcube" (M-Cube pushes: its stand-in, or a real copy with
      mcube.source path), "mcube_real_sample" (real M-Cube recordings only tested on, see
      mcube_real_sample), "sim_mujoco" (the same grid simulated with MuJoCo, for the engine
      transfer), "sim_insert" (the grid's cubes with a dense insert, see cube_insert) and
      "sim_plates" (the M-Cube plates simulated with the dataset's protocol, see
      sim_plates) and "sim_plates_dr" (those plates with domain randomisation, see
      sim_plates_dr). Unit: none (names).
    type: array
    minItems: 1
    uniqueItems: true
    items:
      type: string
    default: [sim, mcube, mcube_real_sample, sim_plates_dr]

  seed:
    description: >-
      Root seed of every random draw (noise, split, forest); per-push seeds derive from it
      and the push id. Unit: none (integer).
    type: integer
    minimum: 0
    maximum: 4294967295
    default: 20190701

  cube_insert:
    description: >-
      Cubes of dataset sim_insert: each cube of cube_grid holds a dense cubic insert, so its
      CoM lies off the centroid; the CoM is drawn per cube (seed and cube id) uniformly within
      max_com_fraction of the edge in x and y, and the insert sits where it puts it.
    type: object
    additionalProperties: false
    required: [mass_fraction, edge_fraction, max_com_fraction]
    properties:
      mass_fraction:
        description: "Share of the cube's mass in the insert. Unit: none (fraction)."
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 0.8
      edge_fraction:
        description: "Edge of the cubic insert over the cube's edge. Unit: none (fraction)."
        type: number
        exclusiveMinimum: 0
        exclusiveMaximum: 1
        default: 0.25
      max_com_fraction:
        description: >-
          Largest CoM offset from the centroid, per axis, over the cube's edge; with the
          insert inside the cube, max_com_fraction / mass_fraction + edge_fraction / 2 <= 0.5.
          Unit: none (fraction of a).
        type: number
        minimum: 0
        maximum: 0.5
        default: 0.25

  cube_grid:
    description: >-
      Full-factorial grid of simulated cubes: every mass x friction x edge combination.
      Each factor is n evenly spaced levels from min to max (n = 1 gives min).
    type: object
    additionalProperties: false
    required: [mass_kg, friction, edge_m]
    properties:
      mass_kg:
        description: "Cube mass levels. Unit of min/max: kg."
        type: object
        additionalProperties: false
        required: [min, max, n]
        properties:
          min:
            description: "Lightest cube mass. Unit: kg."
            type: number
            exclusiveMinimum: 0
            maximum: 100
            default: 0.5
          max:
            description: "Heaviest cube mass. Unit: kg."
            type: number
            exclusiveMinimum: 0
            maximum: 100
            default: 5.0
          n:
            description: "Number of mass levels. Unit: none (count)."
            type: integer
            minimum: 1
            maximum: 1000
            default: 20
      friction:
        description: >-
          Cube-table Coulomb friction coefficient levels (the table's lateral friction is
          1.0, so Bullet's product rule makes the contact friction equal to this value).
          Unit: none (coefficient).
        type: object
        additionalProperties: false
        required: [min, max, n]
        properties:
          min:
            description: "Lowest cube-table friction coefficient. Unit: none."
            type: number
            exclusiveMinimum: 0
            maximum: 2
            default: 0.2
          max:
            description: "Highest cube-table friction coefficient. Unit: none."
            type: number
            exclusiveMinimum: 0
            maximum: 2
            default: 0.6
          n:
            description: "Number of friction levels. Unit: none (count)."
            type: integer
            minimum: 1
            maximum: 1000
            default: 6
      edge_m:
        description: "Cube edge length levels. Unit of min/max: m."
        type: object
        additionalProperties: false
        required: [min, max, n]
        properties:
          min:
            description: "Smallest cube edge length a. Unit: m."
            type: number
            exclusiveMinimum: 0
            maximum: 0.5
            default: 0.1
          max:
            description: "Largest cube edge length a. Unit: m."
            type: number
            exclusiveMinimum: 0
            maximum: 0.5
            default: 0.2
          n:
            description: "Number of edge-length levels. Unit: none (count)."
            type: integer
            minimum: 1
            maximum: 1000
            default: 3

  push_profiles:
    description: >-
      Full-factorial grid of straight constant-speed pushes: every start x end x speed
      combination, each of length length_m.
    type: object
    additionalProperties: false
    required: [start_fraction, end_fraction, speed_mps, length_m]
    properties:
      start_fraction:
        description: >-
          Lateral contact offset of the pusher at the start of the push, along the pushed
          face, as a fraction of the half-edge a/2 (0 = face centre, +-0.5 = half way to
          the corners). Unit: none (fraction of a/2).
        type: array
        minItems: 1
        uniqueItems: true
        items:
          type: number
          minimum: -0.9
          maximum: 0.9
        default: [-0.5, -0.25, 0.0, 0.25, 0.5]
      end_fraction:
        description: >-
          Lateral offset of the pusher at the end of the push, same convention as
          start_fraction. Unit: none (fraction of a/2).
        type: array
        minItems: 1
        uniqueItems: true
        items:
          type: number
          minimum: -0.9
          maximum: 0.9
        default: [-0.5, -0.25, 0.0, 0.25, 0.5]
      speed_mps:
        description: "Constant pusher speed along its path. Unit: m/s."
        type: array
        minItems: 1
        uniqueItems: true
        items:
          type: number
          exclusiveMinimum: 0
          maximum: 1.0
        default: [0.01, 0.02, 0.04, 0.06]
      length_m:
        description: >-
          Length of every push path (must exceed the lateral travel |end - start| * a/2).
          Unit: m.
        type: number
        exclusiveMinimum: 0
        maximum: 1.0
        default: 0.15

  simulate:
    description: "Quasi-static push simulation settings, read by every engine (pushinertia.engines)."
    type: object
    additionalProperties: false
    required:
      - engine
      - shards
      - timestep_s
      - solver_iterations
      - sample_rate_hz
      - pusher_radius_m
      - pusher_friction
      - pusher_height_fraction
      - pusher_max_force_n
      - approach_gap_m
      - table_half_extent_m
      - max_tilt_rad
      - max_contact_loss_fraction
      - mujoco_timestep_s
      - mujoco_support_grid
    properties:
      engine:
        description: >-
          Physics engine of the push: pybullet (the method's) or mujoco (elliptic friction
          cones, distributed support; see src/pushinertia/engines/mujoco.py). The names are
          pushinertia.engines.ENGINES (a test checks). Unit: none (name).
        type: string
        enum: [pybullet, mujoco]
        default: pybullet
        # not a JSON Schema keyword (validators ignore it): each engine's time-step key, which
        # workflow/rules/common.smk reads to check the steps per sample before any job starts
        # (the workflow is parsed without the package); tests/test_engines.py checks it
        # against the engines' step_key
        x-step-keys: {pybullet: timestep_s, mujoco: mujoco_timestep_s}
      shards:
        description: >-
          Number of simulation jobs the push plan is split into (contiguous blocks of
          push ids). Unit: none (count).
        type: integer
        minimum: 1
        default: 24
      timestep_s:
        description: "Physics time step of the Bullet engine. Unit: s."
        type: number
        exclusiveMinimum: 0
        maximum: 0.1
        default: 0.01
      solver_iterations:
        description: "Bullet constraint-solver iterations per time step. Unit: none (count)."
        type: integer
        minimum: 1
        default: 20
      sample_rate_hz:
        description: >-
          Rate at which pusher pose, F/T and cube pose are recorded. Unit: Hz.
        type: number
        exclusiveMinimum: 0
        maximum: 10000
        default: 100
      pusher_radius_m:
        description: "Radius of the spherical pusher tip. Unit: m."
        type: number
        exclusiveMinimum: 0
        maximum: 0.05
        default: 0.005
      pusher_friction:
        description: "Lateral friction coefficient of the pusher tip. Unit: none (coefficient)."
        type: number
        minimum: 0
        maximum: 2
        default: 0.5
      pusher_height_fraction:
        description: >-
          Height of the pusher tip above the table as a fraction of the cube edge a.
          Unit: none (fraction of a).
        type: number
        exclusiveMinimum: 0
        exclusiveMaximum: 1
        default: 0.25
      pusher_max_force_n:
        description: >-
          Maximum force of the stiff fixed constraint that moves the pusher. Unit: N.
        type: number
        exclusiveMinimum: 0
        default: 500.0
      approach_gap_m:
        description: >-
          Distance between pusher tip surface and the pushed face at the start of the
          push. Unit: m.
        type: number
        minimum: 0
        maximum: 0.05
        default: 0.002
      table_half_extent_m:
        description: "Half the side length of the square table. Unit: m."
        type: number
        exclusiveMinimum: 0
        default: 1.0
      max_tilt_rad:
        description: >-
          Cube tilt (roll/pitch) above which a push is flagged and excluded. Unit: rad.
        type: number
        exclusiveMinimum: 0
        maximum: 1.5707963267948966
        default: 0.2
      max_contact_loss_fraction:
        description: >-
          Largest fraction of samples after first contact that may have no pusher-cube
          contact before the push is flagged and excluded. Unit: none (fraction).
        type: number
        minimum: 0
        maximum: 1
        default: 0.05
      mujoco_timestep_s:
        description: >-
          Physics time step of the MuJoCo engine (used when engine is mujoco); the sample
          period must be a whole number of steps. Unit: s.
        type: number
        exclusiveMinimum: 0
        maximum: 0.02
        default: 0.005
      mujoco_support_grid:
        description: >-
          MuJoCo only: the cube rests on an n x n grid of small spheres spread to the uniform
          square's friction moment; 0 rests it on the box's own corner contacts, as Bullet
          does. Unit: none (points per side).
        type: integer
        minimum: 0
        maximum: 10
        default: 3

  signals:
    description: "Signal processing of the recorded pushes."
    type: object
    additionalProperties: false
    required: [savgol_window_s, savgol_polyorder, contact_force_n]
    properties:
      savgol_window_s:
        description: >-
          Span of the Savitzky-Golay window of the velocity differentiator, the same at every
          sample rate: the odd number of samples n nearest to (n - 1) / rate = savgol_window_s
          (0.1 s: 11 samples at 100 Hz, 41 at 400 Hz); n must exceed savgol_polyorder at
          every dataset's rate (checked when the workflow is parsed). Unit: s.
        type: number
        exclusiveMinimum: 0
        default: 0.1
      savgol_polyorder:
        description: >-
          Savitzky-Golay polynomial order; must be below the window's samples. Unit: none (order).
        type: integer
        minimum: 1
        default: 2
      contact_force_n:
        description: >-
          F/T force magnitude threshold that marks the first contact sample. Unit: N.
        type: number
        exclusiveMinimum: 0
        default: 0.05

  noise:
    description: "Multiplicative measurement noise added to the clean signals."
    type: object
    additionalProperties: false
    required: [levels]
    properties:
      levels:
        description: >-
          Noise levels; sigma = (level / 3) * |sample|, so +-level is the 3-sigma spread.
          One data set per level. Unit: none (fraction of the sample).
        type: array
        minItems: 1
        uniqueItems: true
        items:
          type: number
          minimum: 0
          exclusiveMaximum: 1
        default: [0.05, 0.08, 0.12]

  features:
    description: "Feature extraction from the processed signals."
    type: object
    additionalProperties: false
    required: [set, windows, statistics, physics]
    properties:
      set:
        description: >-
          Feature set of the configured model (model.learner): paper72 is exactly the method's
          72 window statistics; physics adds the physics features (pushinertia.feature_sets).
          Unit: none (name).
        $ref: "#/$defs/feature_set"
        default: paper72
      physics:
        description: "Windows of the physics features, in seconds of the recording's clock."
        type: object
        additionalProperties: false
        required: [start_windows, start_s, impulse_s]
        properties:
          start_windows:
            description: "Equal windows over the first start_s seconds (physics_start). Unit: none (count)."
            type: integer
            minimum: 1
            default: 4
          start_s:
            description: "Length of the start phase cut into start_windows. Unit: s."
            type: number
            exclusiveMinimum: 0
            default: 0.4
          impulse_s:
            description: "Length of the start impulse window. Unit: s."
            type: number
            exclusiveMinimum: 0
            default: 0.05
      windows:
        description: >-
          Number of equal time windows the post-contact push is cut into; statistics
          are computed per window. Unit: none (count).
        type: integer
        minimum: 1
        default: 3
      statistics:
        description: "Per-window statistics of each signal. Unit: none (names)."
        type: array
        minItems: 1
        uniqueItems: true
        items:
          type: string
          enum: [mean, std, rms, min, max]
        default: [mean, std, rms]

  split:
    description: "Held-out test set and cross-validation folds."
    type: object
    additionalProperties: false
    required: [test_fraction, extreme_levels, extreme_fraction_per_level, folds]
    properties:
      test_fraction:
        description: "Fraction of the pushes held out for testing. Unit: none (fraction)."
        type: number
        exclusiveMinimum: 0
        exclusiveMaximum: 1
        default: 0.10
      extreme_levels:
        description: >-
          Number of lightest and of heaviest mass levels that each contribute
          extreme_fraction_per_level of the pushes to the test set. Unit: none (count).
        type: integer
        minimum: 1
        default: 3
      extreme_fraction_per_level:
        description: >-
          Fraction of all pushes taken for testing from each extreme mass level.
          Unit: none (fraction).
        type: number
        exclusiveMinimum: 0
        exclusiveMaximum: 1
        default: 0.01
      folds:
        description: "Number of cross-validation folds on the training set. Unit: none (count)."
        type: integer
        minimum: 2
        default: 10

  model:
    description: "The configured estimator (Tables I and II): a registered learner and its targets."
    type: object
    additionalProperties: false
    required: [learner, log_targets, friction_output, interval_coverage, calibration_folds, learners]
    properties:
      learner:
        description: >-
          Registered learner (pushinertia.model.LEARNERS; the baseline, constant, is fitted
          beside every configuration and is not one). Unit: none (name).
        $ref: "#/$defs/learner"
        default: random_forest
      log_targets:
        description: "Fit log M, log Izz (and log μ) instead of the raw values. Unit: none (flag)."
        type: boolean
        default: false
      friction_output:
        description: "Estimate the friction coefficient μ as a fifth output. Unit: none (flag)."
        type: boolean
        default: true
      interval_coverage:
        description: "Nominal coverage of the split-conformal prediction intervals. Unit: none (fraction)."
        type: number
        exclusiveMinimum: 0
        exclusiveMaximum: 1
        default: 0.9
      interval_groups:
        description: >-
          Groups of the pusher's measured speed (feature phys_speed_mps, equal-count bins) the
          intervals' widths are set per: a slow push is read worse than a fast one, so one
          width covers slow pushes too rarely and fast ones too often. Fewer groups are made
          when a group would hold under 50 calibration pushes; 1: one width per output.
          Unit: none (count).
        type: integer
        minimum: 1
        default: 4
      calibration_folds:
        description: >-
          Cross-validation folds run before the final fit (their out-of-fold residuals set the
          intervals); null runs all split.folds, as the method. Unit: none (count).
        type: [integer, "null"]
        minimum: 1
        default: null
      calibration_groups:
        description: >-
          What the cross-validation folds whose out-of-fold residuals set the configured
          model's (and the baseline's) intervals hold out whole: friction holds out contiguous
          bins of the μ levels, so each residual is of a push whose μ the fold's model never
          saw, as a user's surface is one it never trained on (shift-aware split-conformal);
          null keeps the paper protocol's random folds, whose residuals are of seen surfaces.
          The held-out protocols' intervals are unaffected (their folds hold out already).
          Unit: none (name).
        $ref: "#/$defs/calibration_group"
        default: friction
      min_calibration_pushes:
        description: >-
          The fewest out-of-fold residuals a configuration's intervals are set from: where its
          calibration_folds hold fewer (M-Cube's two folds: about 200 pushes, 50 per speed
          group, whose 90% quantile scatters by about ±4 points of coverage), the next folds
          are cross-validated too, up to every fold. Unit: none (count of pushes).
        type: integer
        minimum: 0
        default: 1000
      noise_draws:
        description: >-
          Sensor-noise draws of each training push: every fit learns from this many noisy
          copies of each of its pushes (draw 0 its own, the rest from rule feature_draws);
          validation and test pushes keep their one draw. 1 as the method. Unit: none (count).
        type: integer
        minimum: 1
        default: 1
      learners:
        description: >-
          One parameter block per learner, passed to its scikit-learn or LightGBM class (the
          shipped learners' blocks are required; a new learner's is optional: none passes
          the class's defaults).
        type: object
        required: [random_forest, extra_trees, hist_gradient_boosting, lightgbm, constant]
        propertyNames:
          anyOf: [{$ref: "#/$defs/learner"}, {$ref: "#/$defs/baseline_learner"}]
        additionalProperties:
          type: object
        properties:
          random_forest:
            description: "The method's MORRF (scikit-learn RandomForestRegressor)."
            type: object
            additionalProperties: false
            required: [n_estimators, max_features, min_samples_leaf, max_depth]
            properties:
              n_estimators:
                description: "Number of trees. Unit: none (count)."
                type: integer
                minimum: 1
                default: 10
              max_features:
                description: "Fraction of the features considered at each split. Unit: none (fraction)."
                type: number
                exclusiveMinimum: 0
                maximum: 1
                default: 0.33
              min_samples_leaf:
                description: "Minimum number of samples in a leaf. Unit: none (count)."
                type: integer
                minimum: 1
                default: 1
              max_depth:
                description: "Maximum tree depth; null grows trees until leaves are pure. Unit: none (levels)."
                type: [integer, "null"]
                minimum: 1
                default: null
          hist_gradient_boosting:
            description: "scikit-learn HistGradientBoostingRegressor, one per output."
            type: object
            properties:
              outputs: {$ref: "#/$defs/per_output"}
          lightgbm:
            description: "LightGBM LGBMRegressor, one per output."
            type: object
            properties:
              linear_base_alpha:
                description: >-
                  Ridge penalty of a linear regression fitted first, the trees then fitting what it
                  leaves (so a prediction can extrapolate); null fits the trees alone. Unit: none
                  (penalty on standardised features).
                type: [number, "null"]
                exclusiveMinimum: 0
                default: null
              outputs: {$ref: "#/$defs/per_output"}

  compare:
    description: "The comparisons the report shows beside Tables I and II."
    type: object
    additionalProperties: false
    required: [noise_levels, protocols, heldout_folds, best, learners, ablation]
    properties:
      noise_levels:
        description: >-
          Noise levels of the protocol, learner and ablation comparisons (each one of
          noise.levels; at least one, as the report's headline table reads the protocols).
          Unit: none (fraction).
        type: array
        minItems: 1
        items: {type: number}
        default: [0.05]
      protocols:
        description: >-
          Evaluation protocols (pushinertia.protocols); at least one, as the report's headline
          table reads them. Unit: none (names).
        type: array
        minItems: 1
        uniqueItems: true
        items: {$ref: "#/$defs/protocol"}
        default: [paper, heldout_objects, heldout_friction, heldout_mass]
      heldout_folds:
        description: "Folds of heldout_objects and heldout_mass. Unit: none (count)."
        type: integer
        minimum: 2
        default: 5
      best:
        description: "The best configuration, shown beside the configured model everywhere."
        type: object
        additionalProperties: false
        required: [learner, features, log_targets, calibration_folds]
        properties:
          learner:
            description: "Its registered learner (its parameters: model.learners). Unit: none (name)."
            $ref: "#/$defs/learner"
            default: lightgbm
          features:
            description: >-
              Its feature set (as features.set) on datasets whose pushes start with an impact
              (the cubes' protocol: a gap closed at the push speed). Unit: none (name).
            $ref: "#/$defs/feature_set"
            default: physics_wrench_means_centre
          from_rest:
            description: >-
              What it changes on datasets whose pushes start in contact at rest (the M-Cube
              protocol: the datasets the M-Cube reader reads, simulated or real, whose models
              serve real pushes); the cubes start with an impact (a gap closed at the push speed)
              and keep the keys above. Unit: none (mapping).
            type: object
            additionalProperties: false
            default: {features: physics_wrench_means_no_onset_centre, calibration_groups: engine+surface}
            required: [features, calibration_groups]
            properties:
              features:
                description: >-
                  Its feature set there: their start is the robot's acceleration and the
                  contact's onset, not an impact. Unit: none (name).
                $ref: "#/$defs/feature_set"
                default: physics_wrench_means_no_onset_centre
              calibration_groups:
                description: >-
                  What its calibration folds hold out whole there (as model.calibration_groups):
                  a real push is on a contact model and a surface the simulation never saw, at
                  once; a set of one engine is grouped by surface. Unit: none (name).
                $ref: "#/$defs/calibration_group"
                default: engine+surface
          log_targets:
            description: "Fit log M, log Izz and log μ. Unit: none (flag)."
            type: boolean
            default: true
          calibration_folds:
            description: >-
              Cross-validation folds run for its intervals before the final fit (null: all
              split.folds). Unit: none (count).
            type: [integer, "null"]
            minimum: 1
            default: 2
          calibration_groups:
            description: >-
              What its calibration folds hold out whole (as model.calibration_groups).
              Unit: none (name).
            $ref: "#/$defs/calibration_group"
            default: null
          noise_draws:
            description: >-
              Sensor-noise draws of each training push (as model.noise_draws); the learner and
              ablation comparisons inherit it. Unit: none (count).
            type: integer
            minimum: 1
            default: 1
      learners:
        description: >-
          Learners compared on the best configuration's features and split ([]: no learners
          table). Unit: none (names).
        type: array
        uniqueItems: true
        items: {$ref: "#/$defs/learner"}
        default: [random_forest, extra_trees, hist_gradient_boosting, lightgbm]
      ablation:
        description: >-
          Feature sets compared with the best configuration's learner ([]: no ablation
          table). Unit: none (names).
        type: array
        uniqueItems: true
        items: {$ref: "#/$defs/feature_set"}
        default: [forces, kinematics, no_window1, paper72, physics, physics_start, physics_wrench_means, physics_wrench_means_no_onset, physics_wrench_means_centre, physics_wrench_means_no_onset_centre]

  sim_plates:
    description: >-
      Dataset sim_plates: the 11 M-Cube plates on the 4 surfaces, simulated with the
      dataset's protocol by the stand-in's simulator (seed + 1, so other pushes than the
      stand-in's) and written in the M-Cube format, then read by the M-Cube reader.
    type: object
    additionalProperties: false
    required: [n_pushes]
    properties:
      n_pushes:
        description: "Pushes simulated; at least 11 (one per object). Unit: none (count)."
        type: integer
        minimum: 11
        default: 3000
      engine:
        description: >-
          Physics engine that pushes the plates (the names of simulate.engine,
          pushinertia.engines.ENGINES): pybullet, as the M-Cube stand-in, or mujoco. Optional.
          Unit: none (name).
        type: string
        enum: [pybullet, mujoco]
        default: pybullet
      support: {$ref: "#/$defs/plate_support"}

  sim_plates_dr:
    description: >-
      Dataset sim_plates_dr (on by default): the M-Cube plates simulated as sim_plates, with
      domain randomisation: each push's engine drawn evenly from pybullet and MuJoCo and its
      rod-plate friction from 0.15-0.35 (mcube.standin.ROD_FRICTION_RANGE), so that protocol
      heldout_engine (added to compare.protocols for it) holds out one engine's pushes.
    type: object
    additionalProperties: false
    required: [n_pushes, randomise]
    properties:
      n_pushes:
        description: "Pushes simulated, both engines together; at least 11. Unit: none (count)."
        type: integer
        minimum: 11
        default: 2000
      randomise:
        description: "Draw each push's engine and rod friction (domain randomisation). Unit: none (flag)."
        type: boolean
        default: true
      support: {$ref: "#/$defs/plate_support"}

  mcube_real_sample:
    description: >-
      Dataset mcube_real_sample: real M-Cube recordings that no model trains on, which every
      estimator trained on a simulated dataset predicts (the sim → real table). Read by the
      M-Cube reader with the mcube section's reading settings (rate_hz, the contact checks).
    type: object
    additionalProperties: false
    required: [source, root, shards, calibration_object]
    properties:
      calibration_object:
        description: >-
          The object of known mass (an M-Cube shape, src/pushinertia/data/mcube_objects.csv)
          whose pushes calibrate each surface's friction coefficient for the known-surface
          estimates of the other objects (rule known_surface). Unit: none (name).
        type: string
        minLength: 1
        default: rect1
      source:
        description: "Always \"path\": these are real files, never a stand-in. Unit: none (choice)."
        type: string
        enum: [path]
        default: path
      root:
        description: >-
          Root of the copy (<root>/<surface>/<shape>/...): the 58-file sample shipped in
          resources/mcube_real_sample, or any other real copy in the dataset's layout (a
          held-back set, to check that nothing is tuned to the sample). Unit: none (directory path).
        type: string
        minLength: 1
        default: resources/mcube_real_sample
      shards:
        description: >-
          Ingest jobs (the 44 surface × shape groups cut into this many contiguous blocks, as
          mcube.shards): 1 reads the sample's 58 files in one job. Unit: none (count).
        type: integer
        minimum: 1
        maximum: 44
        default: 1

  mcube:
    description: "The M-Cube real pushing dataset: where it comes from and how it is read."
    type: object
    additionalProperties: false
    required:
      - source
      - root
      - shards
      - n_pushes
      - rate_hz
      - constant_speed_only
      - max_contact_loss_fraction
      - contact_level_n
      - contact_noise_factor
      - stop_speed_share
      - max_contact_gap_m
      - ft_offset_min_rest_s
      - rod_friction
      - max_ft_repeat_fraction
      - tool_mass_kg
    properties:
      source:
        description: >-
          "synthetic": simulate a stand-in in the dataset's exact format (this machine has no
          copy); "path": read a real copy at mcube.root. Unit: none (choice).
        type: string
        enum: [synthetic, path]
        default: synthetic
      engine:
        description: >-
          Physics engine that pushes the stand-in's plates when mcube.source is synthetic (the
          names of simulate.engine, pushinertia.engines.ENGINES): pybullet, the stand-in's
          engine, or mujoco. Optional. Unit: none (name).
        type: string
        enum: [pybullet, mujoco]
        default: pybullet
      support: {$ref: "#/$defs/plate_support"}
      root:
        description: >-
          Root of a real M-Cube copy (<root>/<surface>/<shape>/...), used when source is
          "path"; null otherwise. Unit: none (directory path).
        type: [string, "null"]
        default: null
      shards:
        description: >-
          Ingest jobs. The 44 surface × shape groups are cut into this many contiguous blocks;
          44 (the default) is one job per surface × shape, as the full dataset (a million pushes)
          needs to stay within 2 GB per job. A push's id and data never depend on it. Unit: none (count).
        type: integer
        minimum: 1
        maximum: 44
        default: 44
      n_pushes:
        description: "Pushes the synthetic stand-in writes (source synthetic). Unit: none (count)."
        type: integer
        minimum: 11
        default: 3000
      rate_hz:
        description: "Common sample rate the three unsynchronised streams are resampled to. Unit: Hz."
        type: number
        exclusiveMinimum: 0
        maximum: 1000
        default: 100
      constant_speed_only:
        description: "Use only constant-speed pushes (a=0); accelerating ones are skipped and counted. Unit: none (flag)."
        type: boolean
        default: true
      max_contact_loss_fraction:
        description: >-
          A push whose F/T force stays at or below its contact level (mcube.contact_level_n, or
          mcube.contact_noise_factor × its rest's F/T noise if higher) in more than this share of
          its push proper (the rod's motion before its stop, mcube.stop_speed_share) is flagged
          "lost_contact". Unit: fraction.
        type: number
        minimum: 0
        maximum: 1
        default: 0.05
      contact_level_n:
        description: >-
          The F/T force at or below which a sample of the push proper counts as no contact (the
          lowest contact level): the reading of the rig's F/T with the arm moving and no contact,
          which the arm's motion, not the sensor's rest noise, sets (0.12-0.24 N median in the
          real sample's pushes where the rod slid off the face, against 0.014-0.02 N of noise at
          rest). A push whose mean force over its push proper stays at its level is "no_contact".
          Unit: N.
        type: number
        exclusiveMinimum: 0
        maximum: 5
        default: 0.15
      contact_noise_factor:
        description: >-
          A push whose rest holds a noisier F/T (sample-to-sample noise sigma, fx and fy) is
          judged at this many sigma where that exceeds mcube.contact_level_n: a zero force reads
          below 3 sigma in 99 % of its samples. Unit: none (factor of the rest's noise std).
        type: number
        minimum: 0
        maximum: 20
        default: 3
      stop_speed_share:
        description: >-
          The rod's stop begins at the last sample at which its speed is at least this share of
          its plateau speed; the push proper, in which contact is judged, ends before it. In the
          stop the robot can brake harder than friction decelerates the object, which slides on
          off the rod: no lost contact. Unit: fraction of the plateau speed.
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 0.9
      max_contact_gap_m:
        description: >-
          Self-check: a push whose rod starts farther than this from the contact its file name
          and the outline give is flagged "contact_gap", and a surface × shape whose median gap
          exceeds it stops the ingest (a reading convention is wrong). Unit: m.
        type: number
        exclusiveMinimum: 0
        maximum: 0.1
        default: 0.005
      ft_offset_min_rest_s:
        description: >-
          Shortest rest before the rod moves (F/T time, from the first live F/T sample) in which
          the F/T offset is measured; a push with a shorter rest is flagged "no_rest" (its offset
          is unknown). 0 accepts any rest; a push with no F/T sample before the rod moves is then
          read with nothing removed. Unit: s.
        type: number
        minimum: 0
        maximum: 0.5
        default: 0.01
      rod_friction:
        description: >-
          Rod–face friction coefficient: a force at rest within atan(rod_friction) of the face's
          inward normal can be the rod pressing on the face (a preload, kept as a real force);
          any other rest reading is the sensor's offset and is removed. Unit: none (coefficient).
        type: number
        minimum: 0
        maximum: 2
        default: 0.25
      max_ft_repeat_fraction:
        description: >-
          A push whose F/T samples repeat their predecessor's reading exactly in more than this
          share is flagged "ft_frozen": the sensor stream is frozen on a held reading. Unit: fraction.
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 0.5
      tool_mass_kg:
        description: >-
          Mass of the tool hanging below the F/T sensor (the rod and its mount): its inertial
          force, this mass times the rod's acceleration from tip_pose, is removed from the F/T's
          in-plane force before the push is read (pushinertia.mcube.tool), and the stand-in's
          simulated F/T reads it. bench/tool_inertia.py measures 0.34 on the real sample. 0
          removes nothing. Unit: kg.
        type: number
        minimum: 0
        maximum: 5
        default: 0.0
