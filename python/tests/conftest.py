"""Shared fixtures: the CLI binary the comparisons run, and states to assess."""

import os
import pathlib
import shutil
import subprocess

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def cli():
    """The gspm binary: $GSPM_BIN, or the release build of this checkout (built if absent)."""
    path = os.environ.get("GSPM_BIN") or str(ROOT / "target" / "release" / "gspm")
    if not pathlib.Path(path).exists():
        subprocess.run(["cargo", "build", "--release", "--bin", "gspm"], cwd=ROOT, check=True)
    return path


@pytest.fixture(scope="session")
def sph_run(cli, tmp_path_factory):
    """A 400-particle SPH run of the shock tube by the CLI: its folder."""
    out = tmp_path_factory.mktemp("run")
    shutil.rmtree(out)
    subprocess.run([cli, "run", "shock-tube", "--variant", "sph", "--particles", "400",
                    "--snapshots", "0.1", "--out", str(out), "--quiet"], check=True)
    return out


def read_csv(path):
    """A CSV state as a dict of float64 arrays, every value parsed exactly."""
    lines = pathlib.Path(path).read_text().splitlines()
    header = lines[0].split(",")
    rows = [[float(c) for c in line.split(",")] for line in lines[1:] if line.strip()]
    return {name: np.array([r[k] for r in rows]) for k, name in enumerate(header)}
