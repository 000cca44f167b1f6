"""The names of every registry, as the workflow's config schema lists them.

A learner (model.LEARNERS), a feature set (feature_sets.FEATURE_SETS) and a protocol
(protocols.PROTOCOLS) are each declared once, in the package. The workflow is parsed without
the package (with --sdm conda only the jobs' environment has it), so its config schema holds
their names as enums under $defs, which the schema's keys and workflow/rules/common.smk read;
this module writes them from the registries, and tests/test_config_schema.py fails when they
differ. Datasets are the rows of config/datasets.tsv, which the workflow reads itself.

    python -m pushinertia.registry [--check] [workflow/schemas/config.schema.yaml]
"""

from __future__ import annotations

import re
import sys
from pathlib import Path


def schema_enums() -> dict[str, list[str]]:
    """$defs name -> the names its enum lists: learner (the learners a config may name, the
    baseline left out), baseline_learner, feature_set, protocol, calibration_group (and null,
    the random folds)."""
    from .feature_sets import FEATURE_SETS
    from .model import LEARNERS
    from .protocols import CALIBRATION_GROUPS, PROTOCOLS

    return {
        "learner": [name for name, learner in LEARNERS.items() if not learner.baseline],
        "baseline_learner": [name for name, learner in LEARNERS.items() if learner.baseline],
        "feature_set": list(FEATURE_SETS),
        "protocol": list(PROTOCOLS),
        "calibration_group": [*CALIBRATION_GROUPS, "null"],
    }


def _enum_line(definition: str) -> re.Pattern:
    # the `enum: [...]` line of `$defs: <definition>:` (two-space indents, enum on one line)
    return re.compile(rf"(^  {definition}:\n(?:    .*\n)*?    enum: )\[[^\]\n]*\]", re.MULTILINE)


def write_schema_enums(text: str) -> str:
    """The config schema's text with each $defs enum set to its registry's names."""
    for definition, names in schema_enums().items():
        text, found = _enum_line(definition).subn(lambda m, n=names: m.group(1) + f"[{', '.join(n)}]", text)
        if found != 1:
            raise ValueError(f"the config schema has no one-line enum under $defs/{definition}")
    return text


def main(argv: list[str] | None = None) -> int:
    """Write the registries' names into the config schema; with --check only say whether they differ."""
    args = list(sys.argv[1:] if argv is None else argv)
    check = "--check" in args
    paths = [a for a in args if a != "--check"] or ["workflow/schemas/config.schema.yaml"]
    path = Path(paths[0])
    text = path.read_text()
    updated = write_schema_enums(text)
    if updated == text:
        return 0
    if check:
        print(f"{path}: its $defs enums differ from the registries; run python -m pushinertia.registry")
        return 1
    path.write_text(updated)
    print(f"{path}: $defs enums written from the registries")
    return 0


if __name__ == "__main__":
    sys.exit(main())
