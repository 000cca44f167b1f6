"""The MIT M-Cube planar pushing dataset (Yu, Bauza, Fazeli, Rodriguez, IROS 2016): its files,
read the way its authors recorded them, into the push store.

Modules, in the data's order: `protocol` (how the pushes were run and named, the shards),
`geometry` (the plates' outlines and where a push touches them), `files` (finding and reading
the raw files), `streams` (sign conventions, cleaning, tracker flips, resampling, push phase),
`ingest` (one shard or a whole copy -> a push store, with its self-check), `evidence` (each
rejected file's reason corroborated by another measured quantity) and `standin` (a simulated
copy in the dataset's format, for a machine without the real one).
"""

from .files import PushFile, deduplicate, find_push_files, read_push_file
from .ingest import (
    DATASET,
    ConventionError,
    IngestResult,
    IngestSettings,
    build_group,
    build_shard,
    build_store,
    load_surfaces,
    targets,
)
from .protocol import (
    GROUPS,
    ROD_RADIUS_M,
    MCubeFormatError,
    is_accelerating,
    parse_name,
    push_name,
    shard_groups,
)

__all__ = [
    "DATASET",
    "ROD_RADIUS_M",
    "GROUPS",
    "ConventionError",
    "IngestResult",
    "IngestSettings",
    "MCubeFormatError",
    "PushFile",
    "build_group",
    "build_shard",
    "build_store",
    "deduplicate",
    "find_push_files",
    "is_accelerating",
    "load_surfaces",
    "parse_name",
    "push_name",
    "read_push_file",
    "shard_groups",
    "targets",
]
