"""Shared fixtures of the openmla tests: the `mla` tool the results are compared with (MLA_CLI,
set by CTest) and the source tree (MLA_SOURCE_DIR)."""
import json
import os
import subprocess

import pytest


@pytest.fixture(scope="session")
def mla():
    path = os.environ.get("MLA_CLI")
    if not path or not os.path.exists(path):
        pytest.fail("MLA_CLI must name the built `mla` tool (CTest sets it)")

    def run(*args, stdin=None, check=True):
        r = subprocess.run([path, *map(str, args)], input=stdin, capture_output=True, text=True,
                           timeout=300)
        if check and r.returncode != 0:
            raise AssertionError(f"mla {' '.join(map(str, args))} failed ({r.returncode}): "
                                 f"{r.stderr}{r.stdout}")
        return r

    return run


@pytest.fixture(scope="session")
def source_dir():
    return os.environ.get("MLA_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))


def read_json(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f)
