"""Stages of workflow/rules/mcube.smk."""

from __future__ import annotations

import dataclasses

import pandas as pd

from .. import store
from ..mcube import ingest as mcube_ingest
from ..mcube import standin
from . import log, read_csv


def mcube_synthesize(
    out_dir: str,
    n_pushes: int,
    seed: int,
    objects_csv: str,
    surfaces_csv: str,
    engine: str = "pybullet",
    protocol_csv: str | None = None,
    randomise: bool = False,
    tool_mass_kg: float = 0.0,
    support: str = "hull",
) -> None:
    """The M-Cube stand-in, in the real dataset's layout under out_dir, pushed in `engine`
    (engines.ENGINES; pybullet unless the rule passes another), drawing the recorded protocol of
    protocol_csv (mcube.recorded; the packaged measurement unless the rule passes another);
    randomise: each push's engine and rod friction drawn (standin.SynthParams.randomise);
    tool_mass_kg: the tool below the F/T whose inertia its F/T reads (SynthParams.tool_mass_kg);
    support: how its plates rest on the table (SynthParams.support)."""
    params = standin.SynthParams(
        engine=engine, randomise=bool(randomise), tool_mass_kg=float(tool_mass_kg), support=str(support)
    )
    if protocol_csv:
        params = dataclasses.replace(params, protocol_csv=str(protocol_csv))
    plan = standin.synthesize(out_dir, n_pushes, seed, objects_csv, surfaces_csv, params)
    engines = ", ".join(f"{e} {n}" for e, n in plan["engine"].value_counts().sort_index().items())
    log.info("wrote %d stand-in push files under %s (%s)", len(plan), out_dir, engines)


def mcube_ingest_shard(
    root: str,
    shard: int,
    n_shards: int,
    out_h5: str,
    out_checks_csv: str,
    out_skipped_csv: str,
    out_groups_csv: str,
    objects_csv: str,
    surfaces_csv: str,
    settings: dict,
    dataset: str = mcube_ingest.DATASET,
) -> None:
    """Read one shard of an M-Cube root (real or stand-in; one surface × shape at the default 44
    shards) into a shard store, with its per-file checks, skipped files and self-check figures.

    dataset : the store's dataset name (mcube; sim_plates for the simulated plates).
    """
    shard_store, result = mcube_ingest.build_shard(
        root,
        shard,
        n_shards,
        mcube_ingest.IngestSettings(**settings),
        objects_csv,
        surfaces_csv,
        dataset=dataset,
    )
    store.write_store(out_h5, shard_store)
    result.checks.to_csv(out_checks_csv, index=False)
    result.skipped.to_csv(out_skipped_csv, index=False)
    result.groups.to_csv(out_groups_csv, index=False)
    for g in result.groups.itertuples():
        log.info(
            "%s/%s: %d file(s) in the store (%d ok), %d skipped; first-contact gap median %.2f mm, "
            "max %.2f mm; %d failing the force sign; %d tracker flip(s) corrected in %d file(s)",
            g.surface,
            g.shape,
            g.n_files,
            g.n_ok,
            g.n_skipped,
            g.median_gap_mm,
            g.max_gap_mm,
            g.n_force_sign,
            g.n_flips,
            g.n_files_flipped,
        )


def mcube_evidence(
    root: str,
    checks_csv: str,
    skipped_csv: str,
    objects_csv: str,
    surfaces_csv: str,
    settings: dict,
    out_csv: str,
) -> None:
    """The evidence for each file of an M-Cube copy the ingest rejected (mcube.evidence), read
    again from the raw files at root; settings: the ingest's (IngestSettings keys)."""
    from ..mcube import evidence

    out = evidence.corroborate_files(
        root,
        read_csv(checks_csv, "M-Cube checks"),
        read_csv(skipped_csv, "M-Cube skipped files"),
        mcube_ingest.IngestSettings(**settings),
        objects_csv,
        surfaces_csv,
    )
    out.to_csv(out_csv, index=False)
    for status, group in out.groupby("status"):
        log.info("%s: %d of %d rejection(s) justified", status, int(group["justified"].sum()), len(group))


def mcube_merge(
    root: str,
    shards: dict[str, list[str]],
    out_h5: str,
    out_checks_csv: str,
    out_skipped_csv: str,
    out_skipped_counts_csv: str,
    out_groups_csv: str,
    dataset: str = mcube_ingest.DATASET,
) -> None:
    """Merge the ingest shards into the M-Cube push store, and their checks, skipped files and
    self-check figures into one table each. Fails naming the root if no push is usable.

    shards : "stores", "checks", "skipped", "groups" -> the shards' files.
    """
    checks, skipped, groups = (
        pd.concat([read_csv(p, f"M-Cube {what}") for p in shards[what]], ignore_index=True)
        for what in ("checks", "skipped", "groups")
    )
    n_found = int(groups["n_files"].sum() + groups["n_skipped"].sum())
    result = mcube_ingest.IngestResult(n_found, checks, skipped, groups)
    mcube_ingest.require_usable(result, root)
    n = store.merge_store_files(shards["stores"], out_h5)
    checks.to_csv(out_checks_csv, index=False)
    skipped.to_csv(out_skipped_csv, index=False)
    counts = result.skipped_counts()
    counts.insert(0, "dataset", dataset)
    counts.to_csv(out_skipped_counts_csv, index=False)
    groups[groups["n_files"] + groups["n_skipped"] > 0].to_csv(out_groups_csv, index=False)
    log.info(
        "merged %d shards: %d pushes in the store, %d files skipped", len(shards["stores"]), n, len(skipped)
    )
