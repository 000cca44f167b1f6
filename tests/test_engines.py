"""The engines package: one registry that the config schema and the workflow agree with, an
import graph without a circle, and the M-Cube plates pushed through the world interface in every
engine with the physics of a quasi-static push."""

from __future__ import annotations

import ast
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from pushinertia import engines
from pushinertia.mcube import geometry, ingest, protocol, standin

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "src" / "pushinertia"
SCHEMA = ROOT / "workflow" / "schemas" / "config.schema.yaml"
G = engines.SimParams().gravity_mps2


def _schema_engine(section: str = "simulate") -> dict:
    schema = yaml.safe_load(SCHEMA.read_text())
    return schema["properties"][section]["properties"]


# ----------------------------------------------------------------------------- one registry


@pytest.mark.parametrize("section", ["simulate", "sim_plates", "mcube"])
def test_schema_engine_enums_are_the_registry(section):
    assert _schema_engine(section)["engine"]["enum"] == list(engines.ENGINES)


def test_schema_step_keys_are_the_engines_own_and_config_keys():
    properties = _schema_engine()
    assert properties["engine"]["x-step-keys"] == engines.step_keys()
    for key in engines.step_keys().values():
        assert key in properties and key in engines.SimParams.__dataclass_fields__


@pytest.mark.parametrize("name", list(engines.ENGINES))
def test_every_registered_engine_is_a_world_stepping_at_its_key(name):
    world = engines.ENGINES[name]
    assert issubclass(world, engines.World)
    params = engines.SimParams(engine=name)
    assert params.step_s == getattr(params, world.step_key)
    with engines.open_world(params) as opened:
        assert type(opened) is world


# ----------------------------------------------------------------------------- no import circle


def _module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _is_type_checking(node: ast.If) -> bool:
    test = node.test
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING"
    )


def _imports(path: Path, modules: set[str]) -> set[str]:
    """The package modules a module imports when it runs, function-local imports included
    (they run too), annotation-only imports (under TYPE_CHECKING) not. Its own ancestor
    packages are left out: Python runs every ancestor's __init__ before the module, so a name
    taken from one (card's `from . import __version__`) adds no edge the package does not have."""
    name = _module_name(path)
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = set()

    def visit(node):
        if isinstance(node, ast.If) and _is_type_checking(node):
            for child in node.orelse:
                visit(child)
            return
        if isinstance(node, ast.Import):
            found.update(a.name for a in node.names if a.name in modules)
        elif isinstance(node, ast.ImportFrom):
            base = package
            for _ in range(node.level - 1):
                base = base.rpartition(".")[0]
            target = f"{base}.{node.module}" if node.level and node.module else (node.module or base)
            if not node.level:
                target = node.module
            for alias in node.names:
                sub = f"{target}.{alias.name}"
                if sub in modules:
                    found.add(sub)
                elif target in modules:
                    found.add(target)
        for child in ast.iter_child_nodes(node):
            visit(child)

    visit(ast.parse(path.read_text()))
    ancestors = {name.rsplit(".", k)[0] for k in range(name.count(".") + 1)}
    return found - ancestors


def test_no_package_module_imports_one_that_imports_it_back():
    paths = sorted(PACKAGE.rglob("*.py"))
    modules = {_module_name(p) for p in paths}
    graph = {_module_name(p): _imports(p, modules) for p in paths}
    assert graph["pushinertia.simulate"] >= {"pushinertia.engines"}  # the walker sees imports
    assert graph["pushinertia.mcube.standin"] >= {"pushinertia.engines"}

    state: dict[str, int] = {}  # 1 on the path being walked, 2 done

    def walk(module: str, path: list[str]) -> None:
        state[module] = 1
        for target in sorted(graph[module]):
            if state.get(target) == 1:
                cycle = path[path.index(target) :] + [target]
                pytest.fail("import circle: " + " -> ".join(cycle))
            if target not in state:
                walk(target, path + [target])
        state[module] = 2

    for module in sorted(graph):
        if module not in state:
            walk(module, [module])


# ----------------------------------------------------------------------------- plates in every engine

OBJECTS = geometry.load_objects()
PLATE = {"shape": "rect1", "surface": "plywood", "friction": 0.26, "side": 0, "angle_rad": 0.0}
PLATE |= {"speed_mmps": 50, "acc_mmps2": 0, "x0_m": 0.3, "y0_m": 0.0, "yaw0_rad": 0.4}
PLATE |= {"rep": None, "reptype": "", "defect": "none"}


def _plate_push(engine: str, s: float) -> np.ndarray:
    push = pd.Series(PLATE | {"s": s})
    return standin.simulate_plate_push(push, OBJECTS[push["shape"]], standin.SynthParams(engine=engine))


@pytest.fixture(scope="module", params=list(engines.ENGINES))
def centre_push(request):
    return request.param, _plate_push(request.param, 0.5)


def test_a_plate_pushed_at_a_side_centre_needs_mu_m_g_in_every_engine(centre_push):
    engine, rows = centre_push
    spec = OBJECTS["rect1"]
    t = rows[:, 0] - standin.push_figures(pd.Series(PLATE), standin.SynthParams())["rest_s"]
    steady = (t > 0.3) & (t < protocol.PUSH_LENGTH_M / 0.05 - 0.05)  # sliding, before the rest
    force = np.hypot(rows[steady, 7], rows[steady, 8]).mean()
    assert force == pytest.approx(PLATE["friction"] * spec.mass_kg * G, rel=0.05), engine


def test_a_plate_pushed_at_a_side_centre_moves_with_the_rod(centre_push):
    engine, rows = centre_push
    rod, plate = rows[-1, 1:3] - rows[0, 1:3], rows[-1, 4:6] - rows[0, 4:6]
    assert np.hypot(*rod) == pytest.approx(protocol.PUSH_LENGTH_M, abs=2e-4), engine
    assert np.hypot(*(plate - rod)) < 3e-3, (
        engine
    )  # the plate's tracked frame follows the rod (Bullet drifts)
    assert abs(rows[-1, 6] - rows[0, 6]) < 0.05, engine  # and hardly turns


@pytest.mark.parametrize("engine", list(engines.ENGINES))
@pytest.mark.parametrize("s", [0.2, 0.8])
def test_an_off_centre_push_turns_the_plate_the_way_its_moment_about_the_com_does(engine, s):
    spec = OBJECTS["rect1"]
    contact, normal_out = geometry.contact_and_normal(spec, 0, s)
    arm = contact - np.array([spec.com_x_m, spec.com_y_m])
    moment_sign = np.sign(arm[1] * normal_out[0] - arm[0] * normal_out[1])  # arm × (−normal_out)
    rows = _plate_push(engine, s)
    turn = rows[-1, 6] - rows[0, 6]
    assert np.sign(turn) == moment_sign and abs(turn) > 0.1, f"{engine}: Δψ {turn:+.3f} rad"


@pytest.mark.parametrize("engine", list(engines.ENGINES))
def test_a_plate_push_alone_and_after_another_records_the_same_rows(engine):
    # every push starts from an empty world: what a world keeps (meshes) changes no sample
    spec, params = OBJECTS["butter"], standin.SynthParams(engine=engine)
    push = pd.Series(PLATE | {"shape": "butter", "s": 0.3, "speed_mmps": 300})
    alone = standin.simulate_plate_push(push, spec, params)
    with engines.open_world(standin.world_params(params)) as world:
        standin.plate_push(world, pd.Series(PLATE | {"s": 0.7}), OBJECTS["rect1"], params)
        standin.plate_push(world, push, spec, params)
        after = standin.plate_push(world, push, spec, params)
    assert alone.tobytes() == after.tobytes()


def test_a_mujoco_stand_in_is_read_back_by_the_mcube_reader(tmp_path):
    # the M-Cube format does not depend on the engine: the reader takes MuJoCo's plates as pybullet's
    # without F/T offsets: until the reader removes them, one may turn a one-file group's sign
    params = standin.SynthParams(engine="mujoco", ft_offsets=False)
    plan = standin.synthesize(tmp_path, 6, seed=2, params=params)
    # the recorded F/T noise (up to 0.26 N std) lies above the reader's 0.15 N contact level: the
    # reader judges contact at 3 σ of each push's own rest noise there (ingest.contact_level)
    settings = ingest.IngestSettings(rate_hz=100.0)
    pushes, result = ingest.build_store(tmp_path, settings)
    assert len(pushes.pushes) == len(plan) and result.skipped.empty  # every file read
    assert (result.checks["gap_m"] < 1e-3).all()  # the rod starts at the contact the name gives
    assert (pushes.pushes["status"] == "ok").any()
