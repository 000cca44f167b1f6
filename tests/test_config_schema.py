"""The config schema accepts the shipped configs and rejects bad ones with a message naming the key.

Error messages come from snakemake.utils.validate, which wraps jsonschema's ValidationError in a
WorkflowError whose text is "Error validating config file.\\nValidationError: <message> ...
Failed validating '<keyword>' in schema[...]: <subschema dump> ... On instance[<path>]: <value>".
The subschema dump can name keys that have nothing to do with the failure, so a bare "key name
is somewhere in the message" check is weak; each case below also asserts the jsonschema message
and the exact instance path (or, for an unknown key, the "'<key>' was unexpected" phrase, as an
additionalProperties error sits on the parent object's path, not the unknown key's).
"""

from __future__ import annotations

import copy
import math
from pathlib import Path

import pytest
import yaml

from pushinertia.signals import savgol_samples

ROOT = Path(__file__).resolve().parents[1]
SCHEMA = ROOT / "workflow" / "schemas" / "config.schema.yaml"
CONFIGS = [ROOT / "config" / "config.yaml", ROOT / "config" / "test.yaml"]
#: overlays a user adds with a second --configfile: Snakemake merges them over config.yaml
OVERLAYS = [
    ROOT / "config" / name
    for name in ("mcube_real.yaml", "noise_draws.yaml", "ft_study.yaml", "ft200.yaml", "ft400.yaml")
]


def load(path: Path) -> dict:
    with open(path) as fh:
        return yaml.safe_load(fh)


def validate(config: dict) -> None:
    from snakemake.utils import validate as snakemake_validate

    snakemake_validate(config, str(SCHEMA))


def with_value(config: dict, path: tuple[str, ...], value) -> dict:
    bad = copy.deepcopy(config)
    node = bad
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value
    return bad


def without_key(config: dict, path: tuple[str, ...]) -> dict:
    bad = copy.deepcopy(config)
    node = bad
    for key in path[:-1]:
        node = node[key]
    del node[path[-1]]
    return bad


@pytest.fixture(scope="module")
def default_config() -> dict:
    return load(CONFIGS[0])


def test_schema_is_valid_draft_2020_12():
    import jsonschema

    schema = load(SCHEMA)
    assert schema["$schema"] == jsonschema.Draft202012Validator.META_SCHEMA["$schema"]
    jsonschema.Draft202012Validator.check_schema(schema)


def test_schema_enums_name_the_package_registries():
    # workflow/rules/common.smk reads the protocols and the baseline learner from these enums
    from pushinertia import registry
    from pushinertia.feature_sets import FEATURE_SETS
    from pushinertia.model import LEARNERS
    from pushinertia.protocols import CALIBRATION_GROUPS, PROTOCOLS

    text = SCHEMA.read_text()
    assert registry.write_schema_enums(text) == text, "run python -m pushinertia.registry"
    defs = load(SCHEMA)["$defs"]
    assert set(defs["learner"]["enum"]) | set(defs["baseline_learner"]["enum"]) == set(LEARNERS)
    assert defs["feature_set"]["enum"] == list(FEATURE_SETS)
    assert defs["protocol"]["enum"] == list(PROTOCOLS)
    assert defs["calibration_group"]["enum"] == [*CALIBRATION_GROUPS, None]
    assert load(SCHEMA)["properties"]["compare"]["properties"]["protocols"]["default"] == [
        name for name, p in PROTOCOLS.items() if p.by_default
    ]
    # the shipped learners' parameter blocks are required; a new learner's is optional
    assert set(load(SCHEMA)["properties"]["model"]["properties"]["learners"]["required"]) <= set(LEARNERS)


def test_a_new_registry_entry_is_written_into_the_schema(monkeypatch):
    from pushinertia import model, registry

    monkeypatch.setitem(model.LEARNERS, "toy", model.Learner(lambda *args: None, model.TOGETHER))
    written = yaml.safe_load(registry.write_schema_enums(SCHEMA.read_text()))
    assert written["$defs"]["learner"]["enum"][-1] == "toy"
    assert registry.main(["--check", str(SCHEMA)]) == 1


@pytest.mark.parametrize("path", CONFIGS, ids=lambda p: p.name)
def test_shipped_configs_validate(path):
    config = load(path)
    checked = copy.deepcopy(config)
    validate(checked)
    # Every key is given, so validation must not have filled anything in.
    assert checked == config


@pytest.mark.parametrize("path", OVERLAYS, ids=lambda p: p.name)
def test_shipped_overlays_merge_over_the_default_and_validate(default_config, path):
    from snakemake.utils import update_config

    merged = copy.deepcopy(default_config)
    update_config(merged, load(path))
    validate(merged)
    # the overlay's keys only: every other section is the default's
    changed = {k for k in merged if merged[k] != default_config[k]}
    assert changed == set(load(path))


def _resolve(root: dict, sub: dict) -> dict:
    """A subschema with its local $ref ("#/$defs/<name>") followed."""
    while "$ref" in sub:
        node = root
        for key in sub["$ref"].removeprefix("#/").split("/"):
            node = node[key]
        # the keys beside a $ref (its description, default) apply with the referenced ones
        sub = node | {k: v for k, v in sub.items() if k != "$ref"}
    return sub


def _leaves(schema: dict, prefix: tuple[str, ...] = (), root: dict | None = None):
    """(path, subschema) for every non-object property below schema."""
    root = schema if root is None else root
    for key, sub in schema.get("properties", {}).items():
        path = prefix + (key,)
        sub = _resolve(root, sub)
        if sub.get("type") == "object" and "properties" in sub:
            yield from _leaves(sub, path, root)
        elif sub.get("type") != "object":
            yield path, sub


def _get(config: dict, path: tuple[str, ...]):
    for key in path:
        config = config[key]
    return config


def test_schema_documents_every_key_with_config_default(default_config):
    schema = load(SCHEMA)
    leaves = dict(_leaves(schema))
    assert len(leaves) > 40
    for path, sub in leaves.items():
        where = ".".join(path)
        assert "Unit" in sub.get("description", ""), where
        assert "default" in sub, where
        assert sub["default"] == _get(default_config, path), where


def _shape(node):
    if isinstance(node, dict):
        return {k: _shape(v) for k, v in node.items()}
    return None


def test_test_config_has_the_same_keys(default_config):
    assert _shape(load(CONFIGS[1])) == _shape(default_config)


def test_test_config_is_tiny():
    config = load(CONFIGS[1])
    cubes = math.prod(spec["n"] for spec in config["cube_grid"].values())
    profiles = math.prod(
        len(config["push_profiles"][k]) for k in ("start_fraction", "end_fraction", "speed_mps")
    )
    assert (cubes, profiles) == (16, 2)  # 8 masses × 2 μ: heldout_friction needs two levels
    assert config["simulate"]["shards"] <= cubes * profiles


@pytest.mark.parametrize("path", CONFIGS, ids=lambda p: p.name)
def test_relations_the_schema_cannot_express(path):
    config = load(path)
    for spec in config["cube_grid"].values():
        assert spec["min"] <= spec["max"]
        assert spec["n"] > 1 or spec["min"] == spec["max"]
    signals = config["signals"]
    rates = [config["simulate"]["sample_rate_hz"], config["mcube"]["rate_hz"]]
    for rate in rates:  # the window holds more samples than the polynomial order at every rate
        assert savgol_samples(signals["savgol_window_s"], 1.0 / rate) > signals["savgol_polyorder"]
    profiles = config["push_profiles"]
    fractions = [abs(e - s) for s in profiles["start_fraction"] for e in profiles["end_fraction"]]
    assert max(fractions) * config["cube_grid"]["edge_m"]["max"] / 2 < profiles["length_m"]


# (id, config mutation, key name, jsonschema message fragment, locating fragment)
BAD = [
    (
        "mcube-unknown-source",
        lambda c: with_value(c, ("mcube", "source"), "download"),
        "source",
        "'download' is not one of ['synthetic', 'path']",
        "On instance['mcube']['source']",
    ),
    (
        "mcube-unknown-key",
        lambda c: with_value(c, ("mcube", "bogus"), 1),
        "bogus",
        "Additional properties are not allowed",
        "('bogus' was unexpected)",
    ),
    (
        "shards-wrong-type",
        lambda c: with_value(c, ("simulate", "shards"), "four"),
        "shards",
        "'four' is not of type 'integer'",
        "On instance['simulate']['shards']",
    ),
    (
        "friction-min-negative",
        lambda c: with_value(c, ("cube_grid", "friction", "min"), -0.1),
        "friction",
        "-0.1 is less than or equal to the minimum of 0",
        "On instance['cube_grid']['friction']['min']",
    ),
    (
        "speed-empty",
        lambda c: with_value(c, ("push_profiles", "speed_mps"), []),
        "speed_mps",
        "[] should be non-empty",
        "On instance['push_profiles']['speed_mps']",
    ),
    (
        "unknown-top-level-key",
        lambda c: with_value(c, ("bogus",), 1),
        "bogus",
        "Additional properties are not allowed",
        "('bogus' was unexpected)",
    ),
    (
        "unknown-simulate-key",
        lambda c: with_value(c, ("simulate", "bogus"), 1),
        "bogus",
        "Additional properties are not allowed ('bogus' was unexpected)",
        "On instance['simulate']:",
    ),
    (
        "noise-level-1.0",
        lambda c: with_value(c, ("noise", "levels"), [1.0]),
        "levels",
        "1.0 is greater than or equal to the maximum of 1",
        "On instance['noise']['levels'][0]",
    ),
    (
        "noise-level-1.5",
        lambda c: with_value(c, ("noise", "levels"), [0.05, 1.5]),
        "levels",
        "1.5 is greater than or equal to the maximum of 1",
        "On instance['noise']['levels'][1]",
    ),
    (
        "shards-zero",
        lambda c: with_value(c, ("simulate", "shards"), 0),
        "shards",
        "0 is less than the minimum of 1",
        "On instance['simulate']['shards']",
    ),
    (
        "folds-one",
        lambda c: with_value(c, ("split", "folds"), 1),
        "folds",
        "1 is less than the minimum of 2",
        "On instance['split']['folds']",
    ),
    (
        "unknown-statistic",
        lambda c: with_value(c, ("features", "statistics"), ["mean", "median"]),
        "statistics",
        "'median' is not one of ['mean', 'std', 'rms', 'min', 'max']",
        "On instance['features']['statistics'][1]",
    ),
    # an unknown dataset: not a row of config/datasets.tsv (common.smk; tests/test_extending.py)
    (
        "duplicate-statistic",
        lambda c: with_value(c, ("features", "statistics"), ["mean", "mean"]),
        "statistics",
        "has non-unique elements",
        "On instance['features']['statistics']",
    ),
    (
        "start-fraction-beyond-corner",
        lambda c: with_value(c, ("push_profiles", "start_fraction"), [0.0, 0.95]),
        "start_fraction",
        "0.95 is greater than the maximum of 0.9",
        "On instance['push_profiles']['start_fraction'][1]",
    ),
    (
        "friction-max-above-2",
        lambda c: with_value(c, ("cube_grid", "friction", "max"), 2.5),
        "friction",
        "2.5 is greater than the maximum of 2",
        "On instance['cube_grid']['friction']['max']",
    ),
    (
        "grid-n-float",
        lambda c: with_value(c, ("cube_grid", "mass_kg", "n"), 2.5),
        "mass_kg",
        "2.5 is not of type 'integer'",
        "On instance['cube_grid']['mass_kg']['n']",
    ),
    (
        "max-depth-zero",
        lambda c: with_value(c, ("model", "learners", "random_forest", "max_depth"), 0),
        "max_depth",
        "0 is less than the minimum of 1",
        "On instance['model']['learners']['random_forest']['max_depth']",
    ),
    (
        "max-features-above-1",
        lambda c: with_value(c, ("model", "learners", "random_forest", "max_features"), 1.5),
        "max_features",
        "1.5 is greater than the maximum of 1",
        "On instance['model']['learners']['random_forest']['max_features']",
    ),
    (
        "unknown-learner",
        lambda c: with_value(c, ("model", "learner"), "svm"),
        "learner",
        "'svm' is not one of",
        "On instance['model']['learner']",
    ),
    (
        "unknown-protocol",
        lambda c: with_value(c, ("compare", "protocols"), ["paper", "loo"]),
        "protocols",
        "'loo' is not one of",
        "On instance['compare']['protocols']",
    ),
    (
        # `required` precedes `properties` in the schema, so a missing key is an error rather
        # than being silently filled with its default by snakemake's default-setting validator.
        "missing-leaf-key",
        lambda c: without_key(c, ("simulate", "timestep_s")),
        "timestep_s",
        "'timestep_s' is a required property",
        "On instance['simulate']:",
    ),
    (
        "per-output-unknown-output",
        lambda c: with_value(c, ("model", "learners", "lightgbm", "outputs"), {"mas": {"n_estimators": 5}}),
        "mas",
        "'mas' is not one of ['mass', 'inertia', 'com_x', 'com_y', 'friction']",
        "On instance['model']['learners']['lightgbm']['outputs']",
    ),
    (
        "per-output-not-a-block",
        lambda c: with_value(c, ("model", "learners", "lightgbm", "outputs"), {"mass": 5}),
        "mass",
        "5 is not of type 'object'",
        "On instance['model']['learners']['lightgbm']['outputs']['mass']",
    ),
    (
        "linear-base-not-positive",
        lambda c: with_value(c, ("model", "learners", "lightgbm", "linear_base_alpha"), 0),
        "linear_base_alpha",
        "0 is less than or equal to the minimum of 0",
        "On instance['model']['learners']['lightgbm']['linear_base_alpha']",
    ),
    (
        "noise-draws-zero",
        lambda c: with_value(c, ("compare", "best", "noise_draws"), 0),
        "noise_draws",
        "0 is less than the minimum of 1",
        "On instance['compare']['best']['noise_draws']",
    ),
    (
        "compare-no-noise-level",
        lambda c: with_value(c, ("compare", "noise_levels"), []),
        "noise_levels",
        "[] should be non-empty",
        "On instance['compare']['noise_levels']",
    ),
    (
        "compare-no-protocol",
        lambda c: with_value(c, ("compare", "protocols"), []),
        "protocols",
        "[] should be non-empty",
        "On instance['compare']['protocols']",
    ),
    (
        "missing-section",
        lambda c: without_key(c, ("model",)),
        "model",
        "'model' is a required property",
        "Failed validating 'required' in schema:",
    ),
]


@pytest.mark.parametrize(
    ("mutate", "key", "message", "locator"),
    [case[1:] for case in BAD],
    ids=[case[0] for case in BAD],
)
def test_bad_config_is_rejected_naming_the_key(default_config, mutate, key, message, locator):
    from snakemake.exceptions import WorkflowError

    with pytest.raises(WorkflowError) as excinfo:
        validate(mutate(default_config))
    text = str(excinfo.value)
    assert "Error validating config file." in text
    assert key in text
    assert message in text
    assert locator in text


@pytest.mark.parametrize(
    ("path", "value"),
    [
        (("model", "learners", "random_forest", "max_depth"), 12),
        (("mcube", "source"), "path"),
        (("mcube", "root"), "/data/mcube"),
        (("datasets",), ["sim"]),
        (("noise", "levels"), [0.0]),
        (("model", "learners", "hist_gradient_boosting", "outputs"), {"com_x": {"max_iter": 100}}),
        (("model", "learners", "lightgbm", "linear_base_alpha"), 10.0),
    ],
    ids=["max-depth-int", "mcube-path", "mcube-root", "sim-only", "zero-noise", "per-output", "linear-base"],
)
def test_good_variants_are_accepted(default_config, path, value):
    validate(with_value(default_config, path, value))
