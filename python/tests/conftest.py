"""Shared fixtures: the `ala` program the module is compared with, the source tree's scenes and
models, and a runner of the program that fails the test on a non-zero exit."""

import json
import os
import pathlib
import subprocess

import pytest

SOURCE = pathlib.Path(os.environ.get("ALA_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
PROGRAM = os.environ.get("ALA_PROGRAM", str(SOURCE / "build" / "ala"))


@pytest.fixture
def source():
    return SOURCE


@pytest.fixture
def cornell(source):
    return str(source / "scenes" / "cornell-box.json")


def run_ala(*args, check=True):
    """Runs the `ala` program; returns its CompletedProcess (stdout and stderr as text)."""
    done = subprocess.run([PROGRAM, *map(str, args)], capture_output=True, text=True)
    if check and done.returncode != 0:
        raise AssertionError(f"ala {' '.join(map(str, args))} exited {done.returncode}: {done.stderr}")
    return done


def run_ala_json(*args):
    return json.loads(run_ala(*args).stdout)
