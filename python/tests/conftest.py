"""Shared paths for the Python module's tests (run by CTest: see python/CMakeLists.txt)."""

import os
import pathlib

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
BUILD = pathlib.Path(os.environ.get("FFRASTER_BUILD_DIR", REPO / "build"))
TOOL = pathlib.Path(os.environ.get("FFRASTER_TOOL", BUILD / "ffraster"))
REFERENCE_SCENES = sorted((REPO / "reference").glob("*.json"))


@pytest.fixture
def default_scene():
    import ffraster
    return ffraster.Scene.from_file(REPO / "reference" / "default_scene.json")


@pytest.fixture
def small_scene():
    """The default scene at 160 x 120: quick to render."""
    import ffraster
    scene = ffraster.Scene.from_file(REPO / "reference" / "default_scene.json")
    scene.image.update(width=160, height=120)
    return scene
