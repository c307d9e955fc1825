"""Shared fixtures; and the compiled kernels' cache keyed by the package's sources.

numba's on-disk cache (``cache=True``) is invalidated by a change to the function's own file only: a kernel that
calls a changed kernel of another module would load its old machine code, and the suite would test code that
is no longer there. So the suite keeps its cache in a folder named by a hash of every source file of the
package under test (unless ``NUMBA_CACHE_DIR`` is set): a changed source compiles afresh, unchanged sources
reuse it.
"""

import hashlib
import importlib.util
import os
import tempfile
from pathlib import Path


def _numba_cache_dir() -> str:
    root = Path(importlib.util.find_spec("vgnav").origin).parent  # (found without importing it, nor numba)
    digest = hashlib.sha256()
    for f in sorted(root.rglob("*.py")):
        digest.update(f.relative_to(root).as_posix().encode())
        digest.update(f.read_bytes())
    return str(Path(tempfile.gettempdir()) / "vgnav-numba-cache" / digest.hexdigest()[:16])


os.environ.setdefault("NUMBA_CACHE_DIR", _numba_cache_dir())

import numpy as np  # noqa: E402
import pytest  # noqa: E402

from vgnav.io import default_robot_config  # noqa: E402


@pytest.fixture(scope="session")
def robot():
    return default_robot_config()


@pytest.fixture(scope="session")
def intrinsics(robot):
    return robot.camera.intrinsics


@pytest.fixture
def rng():
    return np.random.default_rng(20261214)


@pytest.fixture(scope="session")
def home_model(robot):
    """The place model of :data:`place_models.HOME_WITH_FIXES` for the default robot."""
    from place_models import HOME_WITH_FIXES

    from vgnav.floorplan import load_floor_plan
    from vgnav.places.build import build_place_model

    return build_place_model(load_floor_plan(HOME_WITH_FIXES), robot)
