#!/bin/sh
# Installs pushinertia itself into the conda environment of envs/pushinertia.yaml (which holds its
# dependencies). Snakemake (`--sdm conda`) runs this once, right after creating the environment,
# inside it and from the workflow's working directory: the checkout, where pyproject.toml is.
#
# Not a `pip:` section in the env file: Snakemake copies the env file to .snakemake/conda/<hash>.yaml
# before conda reads it, and conda resolves a relative pip path from the copy's folder, so `..` there
# would name .snakemake/, not the checkout.
#
# Editable (-e): the jobs run the checkout's src/. Snakemake's environment hash covers the env file
# and this script, not src/, so a plain install would keep running the code as it was when the
# environment was built. --no-deps: the dependencies come from conda. Extra arguments go to pip
# (tests/test_environment.py passes --dry-run --no-index --no-build-isolation).
set -eu
if ! grep -q '^name = "pushinertia"$' pyproject.toml 2>/dev/null; then
    echo "envs/pushinertia.post-deploy.sh: $(pwd) holds no pushinertia pyproject.toml;" \
        "run Snakemake from the checkout" >&2
    exit 1
fi
python -m pip install --no-deps -e . "$@"
