"""The Renderer: geometry built once, the camera changed, the framebuffers reused."""

import numpy as np
import pytest

import ffraster
from conftest import REPO


def orbit(renderer, k):
    angle = np.radians(3.6 * k)
    renderer.camera.eye = [4 * np.sin(angle), -4 * np.cos(angle), 2]


def test_a_camera_loop_reuses_mesh_and_framebuffers():
    scene = ffraster.Scene.from_file(REPO / "reference" / "06_torus_tbn.json")
    scene.image.update(width=200, height=150)
    renderer = ffraster.Renderer(scene, aovs=True)
    checked = {0, 37, 99}
    for k in range(100):
        orbit(renderer, k)
        result = renderer.render()
        if k in checked:  # the same bytes as a fresh render of that scene
            fresh = ffraster.render(renderer.scene, aovs=True)
            assert np.array_equal(result.color, fresh.color)
            assert np.array_equal(result.depth, fresh.depth)
    assert renderer.mesh_builds == 1
    assert renderer.framebuffers_allocated <= 2


def test_a_held_result_is_never_overwritten():
    scene = ffraster.Scene.from_file(REPO / "reference" / "04_torus_smooth.json")
    scene.image.update(width=120, height=90)
    renderer = ffraster.Renderer(scene)
    kept = renderer.render()
    kept_color = kept.color
    snapshot = kept_color.copy()
    del kept  # the array alone keeps the framebuffer
    for k in range(1, 5):
        orbit(renderer, 10 * k)
        renderer.render()
    assert np.array_equal(kept_color, snapshot)
    assert renderer.framebuffers_allocated == 2  # one held by kept_color, one reused


def test_vertex_shader_scenes_too():
    scene = ffraster.Scene.from_file(REPO / "reference" / "07_torus_tbn_vertex_shader.json")
    renderer = ffraster.Renderer(scene)
    orbit(renderer, 5)
    assert np.array_equal(renderer.render().color, ffraster.render(renderer.scene).color)


def test_only_the_camera_changes():
    scene = ffraster.Scene.from_file(REPO / "reference" / "04_torus_smooth.json")
    renderer = ffraster.Renderer(scene)
    with pytest.raises(ValueError, match="renderer draws"):
        renderer.camera.set_intrinsics(500, 500, 10, 10, 64, 48)
    with pytest.raises(AttributeError):
        renderer.image  # noqa: B018
