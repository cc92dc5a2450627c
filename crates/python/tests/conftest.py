"""Shared fixtures: the `sslplan` CLI the package is compared against."""

import json
import os
import shutil
import subprocess

import pytest


@pytest.fixture(scope="session")
def cli():
    """Runs the sslplan CLI (``$SSLPLAN_CLI`` or ``sslplan`` on PATH); returns stdout."""
    exe = os.environ.get("SSLPLAN_CLI") or shutil.which("sslplan")
    if not exe:
        pytest.skip("the sslplan CLI is not built (set SSLPLAN_CLI)")

    def run(*args, stdin=None):
        done = subprocess.run(
            [exe, *args], input=stdin, capture_output=True, text=True, check=False
        )
        if done.returncode != 0:
            raise AssertionError(f"sslplan {' '.join(args)} failed: {done.stderr}")
        return done.stdout

    return run


@pytest.fixture
def write_json(tmp_path):
    """Writes a value as a JSON file; returns its path."""

    def write(name, value):
        path = tmp_path / name
        path.write_text(json.dumps(value))
        return str(path)

    return write
