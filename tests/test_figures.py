"""Figures are written as valid PNG and PDF files, for surfaces, objects and mass grids."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from pushinertia import figures

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
PDF_MAGIC = b"%PDF-"


def synthetic_predictions(n: int = 240, seed: int = 0, n_masses: int = 5) -> pd.DataFrame:
    """Test pushes on a small grid with multiplicative prediction noise (SI units)."""
    rng = np.random.default_rng(seed)
    friction = rng.choice([0.2, 0.4, 0.6], size=n)
    mass = rng.choice(np.linspace(0.5, 5.0, n_masses), size=n)
    edge = rng.choice([0.1, 0.2], size=n)
    truth = {
        "mass": mass,
        "inertia": mass * edge**2 / 6,
        "com_x": rng.uniform(-0.03, 0.03, n),
        "com_y": rng.uniform(-0.03, 0.03, n),
    }
    frame = pd.DataFrame(
        {
            "push_id": np.arange(n),
            "dataset": "sim",
            "noise_level": 0.05,
            "object": [f"cube{i % 7}" for i in range(n)],
            "surface": [f"μ={f:.2f}" for f in friction],
            "friction": friction,
            "mass_kg": mass,
            "start_m": rng.choice([-0.05, 0.0, 0.05], size=n),
        }
    )
    for name, values in truth.items():
        frame[f"gt_{name}"] = values
        frame[f"pred_{name}"] = values * rng.normal(1.0, 0.15, n)
    return frame


def assert_png_pdf(png, pdf):
    assert png.read_bytes()[:8] == PNG_MAGIC
    assert pdf.read_bytes()[:5] == PDF_MAGIC
    assert png.stat().st_size > 5000 and pdf.stat().st_size > 1000


@pytest.mark.parametrize(
    "group, label", [("surface", "Surface friction coefficient μ"), ("object", "Object")]
)
def test_plot_by_group_writes_png_and_pdf(tmp_path, group, label):
    png, pdf = tmp_path / "sub" / "a.png", tmp_path / "sub" / "a.pdf"
    figures.plot_by_group(synthetic_predictions(), png, pdf, group=group, group_label=label)
    assert_png_pdf(png, pdf)


@pytest.mark.parametrize("n_masses", [5, 200])
def test_plot_by_mass_writes_png_and_pdf(tmp_path, n_masses):
    # 200 distinct masses exercises the binned (continuous-mass) axis.
    preds = synthetic_predictions(n=400, n_masses=n_masses)
    png, pdf = tmp_path / "b.png", tmp_path / "b.pdf"
    figures.plot_by_mass(preds, png, pdf, title="By mass")
    assert_png_pdf(png, pdf)


def test_mass_axis_bins_only_continuous_masses():
    grid = pd.Series(np.repeat([0.5, 1.0, 1.5], 10))
    x, label = figures._mass_axis(grid)
    assert sorted(x.unique()) == [0.5, 1.0, 1.5] and "bins" not in label
    continuous = pd.Series(np.linspace(0.5, 5.0, 500))
    x, label = figures._mass_axis(continuous)
    assert x.nunique() == figures.MASS_BINS and "bins" in label


def test_figures_are_closed(tmp_path):
    import matplotlib.pyplot as plt

    before = len(plt.get_fignums())
    figures.plot_by_mass(synthetic_predictions(), tmp_path / "c.png", tmp_path / "c.pdf")
    assert len(plt.get_fignums()) == before
