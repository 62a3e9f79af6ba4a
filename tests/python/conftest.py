"""Shared fixtures of the Python module's tests: the build's package on the
path (ctest sets PYTHONPATH; this finds build/python from the source tree too)
and one short oedometer run that several tests read."""

import os
import pathlib
import sys

import pytest

SOURCE = pathlib.Path(__file__).resolve().parents[2]
if not any(pathlib.Path(p, "rockcreep", "__init__.py").is_file() for p in sys.path if p):
    sys.path.insert(0, str(SOURCE / "build" / "python"))

import rockcreep  # noqa: E402

# The 35 mm specimen of the engine's tests: a few seconds to the end of creep.
TINY = {"sample.width_m": 0.035, "sample.height_m": 0.035, "output.vtk": False}


def program() -> str:
    return os.environ.get("ROCKCREEP", rockcreep._rockcreep.program)


_small_run = []  # the run and its progress states, made once per pytest process


@pytest.fixture
def small_run(tmp_path_factory):
    if not _small_run:
        out = tmp_path_factory.mktemp("small") / "run"
        states = []
        run = rockcreep.run(rockcreep.scenario("oedometer_small"), out, set=TINY, seed=1,
                            progress=states.append)
        _small_run.extend([run, states])
    return tuple(_small_run)
