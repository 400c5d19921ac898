"""Shared fixtures of the Python module's tests: the build tree's module, the C++ reference
program (glint_py_reference) and the CLI, and a real normal map."""
import os
import pathlib
import subprocess

import numpy as np
import pytest

import glint

SOURCE_DIR = pathlib.Path(__file__).resolve().parents[2]
COPPER = SOURCE_DIR / "tests/data/normalmaps/copper_brushed_normal.png"


def pytest_configure(config):
    # The module under test is the build tree's, not an installed copy.
    expected = os.environ.get("GLINT_PYTHON_DIR")
    if expected:
        assert pathlib.Path(glint.__file__).parent.resolve() == pathlib.Path(expected).resolve(), glint.__file__


def tool(name):
    path = os.environ.get(name)
    if not path:
        pytest.fail(f"{name} is not set (run the tests through ctest)")
    return path


class Reference:
    """The C++ API's results for the same inputs (tests/python/reference.cpp)."""

    def __init__(self, tmp):
        self.exe = tool("GLINT_PY_REFERENCE")
        self.tmp = tmp

    def run(self, args, inputs, columns):
        src, dst = self.tmp / "in.bin", self.tmp / "out.bin"
        np.ascontiguousarray(inputs, dtype=np.float64).tofile(src)
        subprocess.run([self.exe, *map(str, args), src, dst], check=True)
        out = np.fromfile(dst, dtype=np.float64)
        return out.reshape(-1, columns) if columns > 1 else out


@pytest.fixture
def reference(tmp_path):
    return Reference(tmp_path)


@pytest.fixture(scope="session")
def cli():
    return tool("GLINT_CLI")


@pytest.fixture(scope="session")
def copper():
    return glint.NormalMap.load(str(COPPER))


@pytest.fixture(scope="session")
def copper_tree(copper):
    return glint.SlopeTree(copper)


def same_bits(a, b):
    """Equal bit for bit (NaN included)."""
    a, b = np.asarray(a), np.asarray(b)
    return a.shape == b.shape and a.dtype == b.dtype and a.tobytes() == b.tobytes()
