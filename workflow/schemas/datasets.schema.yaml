$schema: "https://json-schema.org/draft/2020-12/schema"
title: a row of config/datasets.tsv
description: >-
  One dataset, or one cross-test (a model trained on one dataset predicting another's pushes),
  of the workflow. A new dataset is a new row; the rules read what they need of it from here,
  and no rule names a dataset. Every cell is text (an empty cell: not applicable).
  workflow/rules/common.smk validates each row against this schema.
type: object
additionalProperties: false
allOf:
  # a trained dataset in the M-Cube format can be simulated here (always, or by its
  # source_config): it needs the section of its stand-in's n_pushes and its seed offset
  - if: {properties: {reader: {const: mcube}, trains_on: {minLength: 1}}}
    then: {properties: {standin_config: {minLength: 1}, seed_offset: {minLength: 1}}}
  # a test-only dataset (no trains_on: real recordings no model trains on, which cross-tests
  # predict) is always a copy of real files: read by a reader from its source_config's root
  - if: {properties: {trains_on: {const: ""}}}
    then: {properties: {reader: {minLength: 1}, source_config: {minLength: 1}, table: {const: ""}}}
    else: {properties: {table: {minLength: 1}}}
required: [dataset, trains_on, tests_on, table, title, figure, group_column, group_label,
           friction_group, object_group, engine, cubes, reader, standin_config, seed_offset,
           source_config]
properties:
  dataset:
    description: "The dataset's name: the {dataset} of its paths and the name config key datasets lists."
    type: string
    pattern: "^[a-z][a-z0-9_]*$"
  trains_on:
    description: >-
      The dataset whose model it uses: itself for a dataset, another for a cross-test; empty for
      a test-only dataset (real recordings that only cross-tests predict: no model trains on them).
    type: string
    pattern: "^([a-z][a-z0-9_]*)?$"
  tests_on:
    description: "The dataset whose pushes it predicts: itself, or another for a cross-test."
    type: string
    pattern: "^[a-z][a-z0-9_]*$"
  table:
    description: >-
      Key of its results table (results/tables/<table>.csv): table1 is the method's Table I;
      empty for a test-only dataset (its cross-tests have the tables).
    type: string
    pattern: "^([A-Za-z0-9_]+)?$"
  title:
    description: "The table's title in the report."
    type: string
    minLength: 1
  figure:
    description: "Key of its figures (results/figures/<figure>a/b_noise<level>.png); empty for a cross-test."
    type: string
    pattern: "^([A-Za-z0-9_]+)?$"
  group_column:
    description: "The prediction column its Fig. a groups the errors by (e.g. surface)."
    type: string
  group_label:
    description: "That column's label on the figure."
    type: string
  friction_group:
    description: "The push store column heldout_friction leaves out one value at a time (friction, surface)."
    type: string
  object_group:
    description: "The push store column heldout_objects groups its folds by (object)."
    type: string
  engine:
    description: >-
      For a dataset simulated from the cube grid, its physics engine ("config": simulate.engine;
      or an engine's name); empty for one read from files.
    type: string
  cubes:
    description: >-
      The cube grid's cubes it pushes: "uniform" (uniform density) or "insert" (a dense insert,
      config key cube_insert); empty for one not from the grid.
    type: string
    enum: ["", uniform, insert]
  reader:
    description: >-
      The reader that turns its files into the push store: "mcube" (the M-Cube format, rules
      mcube_*); empty for a simulated dataset.
    type: string
    enum: ["", mcube]
  standin_config:
    description: >-
      For a dataset in the M-Cube format that is simulated here (a stand-in), the config section
      whose n_pushes sets its pushes (mcube, sim_plates); empty otherwise.
    type: string
    pattern: "^([a-z_]+)?$"
  seed_offset:
    description: >-
      Added to config key seed for its stand-in's draws, so two stand-ins of the same objects
      push differently (an integer; empty where standin_config is).
    type: string
    pattern: "^([0-9]+)?$"
  source_config:
    description: >-
      The config section whose `source` (synthetic | path) and `root` say whether its files are
      the stand-in or a real copy (mcube); empty: always the stand-in.
    type: string
    pattern: "^([a-z_]+)?$"
