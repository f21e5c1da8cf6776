"""The module gives the tool's bytes on every reference scene (and so the goldens')."""

import subprocess

import numpy as np
import pytest

import ffraster
from conftest import REFERENCE_SCENES, TOOL


@pytest.mark.parametrize("path", REFERENCE_SCENES, ids=lambda p: p.stem)
def test_same_bytes_as_the_tool_and_the_golden(path, tmp_path):
    out = tmp_path / "tool.png"
    subprocess.run([str(TOOL), "render", str(path), "-o", str(out), "-q"], check=True)
    color = ffraster.render(ffraster.Scene.from_file(path)).color
    assert np.array_equal(color, ffraster.read_image(out))
    golden = path.with_suffix(".png")
    assert np.array_equal(color, ffraster.read_image(golden))
