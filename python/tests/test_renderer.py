"""The Renderer: geometry built once, the camera changed, the framebuffers reused."""

import numpy as np
import pytest

import ffraster
from conftest import REPO


def orbit(renderer, k):
    angle = np.radians(3.6 * k)
    renderer.camera.eye = [4 * np.sin(angle), -4 * np.cos(angle), 2]


def torus_and_numpy_mesh():
    """Reference scene 6 (a built-in torus) plus a numpy mesh (a tetrahedron), 200 x 150."""
    scene = ffraster.Scene.from_file(REPO / "reference" / "06_torus_tbn.json")
    scene.image.update(width=200, height=150)
    positions = np.array([[0, 0, 1.2], [0.5, 0, 0.6], [-0.25, 0.43, 0.6], [-0.25, -0.43, 0.6]], np.float32)
    indices = np.array([[0, 1, 2], [0, 2, 3], [0, 3, 1], [1, 3, 2]], np.uint32)
    scene.add_mesh(ffraster.Mesh(positions, indices), name="tetrahedron")
    return scene


def test_a_camera_loop_prepares_the_meshes_once():
    renderer = ffraster.Renderer(torus_and_numpy_mesh(), aovs=True)
    assert renderer.mesh_reads == 1  # the numpy mesh, read once at construction
    geometry = renderer._native._geometry_addresses()
    assert len(geometry) == 2
    for k in range(100):
        orbit(renderer, k)
        result = renderer.render()
        if k in (0, 37, 99):  # the same bytes as a fresh render of that scene
            fresh = ffraster.render(renderer.scene, aovs=True)
            for plane in ("color", "depth", "object_id", "primitive_id"):
                assert np.array_equal(getattr(result, plane), getattr(fresh, plane)), (k, plane)
    assert renderer.mesh_reads == 1
    assert renderer._native._geometry_addresses() == geometry


def test_a_kept_renderer_draws_into_the_same_framebuffer():
    """A loop that drops each result before the next render: one framebuffer, always the same
    memory; a loop that keeps the previous result while rendering the next: two, alternating."""
    renderer = ffraster.Renderer(torus_and_numpy_mesh(), aovs=True)
    addresses = set()
    for k in range(100):
        orbit(renderer, k)
        result = renderer.render()
        addresses.add((result._address("color"), result._address("zbuffer"), result._address("normal"),
                       result._address("object_id")))
        del result
    assert len(addresses) == 1
    assert renderer.framebuffers_allocated == 1
    previous = None
    for k in range(100):
        orbit(renderer, k)
        result = renderer.render()  # `previous` still holds the last frame
        assert previous is None or result._address("color") != previous._address("color")
        addresses.add((result._address("color"), result._address("zbuffer"), result._address("normal"),
                       result._address("object_id")))
        previous = result
    assert len(addresses) == 2
    assert renderer.framebuffers_allocated == 2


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
