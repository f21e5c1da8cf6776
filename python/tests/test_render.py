"""Rendering into numpy: shapes, units, zero-copy views, threads and the GIL."""

import threading
import time

import numpy as np
import pytest

import ffraster
from conftest import REPO


def test_arrays_shapes_and_dtypes(small_scene):
    r = ffraster.render(small_scene, aovs=True)
    h, w = 120, 160
    expected = {"color": ((h, w, 4), np.uint8), "zbuffer": ((h, w), np.uint32),
                "depth_window": ((h, w), np.float32), "depth": ((h, w), np.float32),
                "normal": ((h, w, 3), np.float32), "position": ((h, w, 3), np.float32),
                "uv": ((h, w, 2), np.float32), "coverage": ((h, w), np.bool_),
                "object_id": ((h, w), np.uint32), "primitive_id": ((h, w), np.uint32)}
    for name, (shape, dtype) in expected.items():
        array = getattr(r, name)
        assert array.shape == shape and array.dtype == dtype, name
        assert not array.flags.writeable, name


def test_depth_is_positive_eye_depth_in_scene_units(small_scene):
    r = ffraster.render(small_scene, aovs=True)
    covered = r.coverage
    assert 0 < covered.sum() < covered.size
    assert np.all(np.isinf(r.depth[~covered])) and np.all(r.depth[~covered] > 0)
    assert np.array_equal(r.depth[covered], -r.position[covered][:, 2])
    # The camera is |eye| = 4.47 from the torus centre; the torus (R 1, r 0.4) lies within
    # 1.4 of it, so every depth is in [4.47 - 1.4, 4.47 + 1.4].
    distance = np.linalg.norm(small_scene.camera.eye)
    assert distance - 1.4 <= r.depth[covered].min() and r.depth[covered].max() <= distance + 1.4
    lengths = np.linalg.norm(r.normal[covered], axis=1)
    assert np.allclose(lengths, 1, atol=1e-5)
    assert np.all(r.normal[~covered] == 0)
    assert np.all(r.zbuffer[~covered] == 2**24 - 1) and np.all(r.depth_window[~covered] == 1)
    assert np.array_equal(r.depth_window, (r.zbuffer / (2**24 - 1)).astype(np.float32))


def test_views_are_zero_copy_and_keep_the_result_alive(small_scene):
    r = ffraster.render(small_scene, aovs=True)
    color = r.color
    for plane in ("color", "zbuffer", "normal", "position", "uv", "object_id", "primitive_id"):
        array = getattr(r, plane)
        assert array.base is r, plane
        assert array.__array_interface__["data"][0] == r._address(plane), plane  # the framebuffer's plane
    assert np.shares_memory(r.color, r.color)
    assert np.shares_memory(r.depth, r.depth)  # computed once, then the same memory
    assert r.color.__array_interface__["data"][0] == color.__array_interface__["data"][0]
    expected = color.copy()
    del r
    assert np.array_equal(color, expected)  # still alive through the array's base


def test_planes_that_need_aovs_say_so(small_scene):
    r = ffraster.render(small_scene)
    assert r.color.shape == (120, 160, 4) and r.depth_window.shape == (120, 160)
    for plane in ("depth", "normal", "position", "uv", "coverage", "object_id", "primitive_id"):
        with pytest.raises(ValueError, match="aovs=True"):
            getattr(r, plane)


def test_threads_do_not_change_the_bytes(small_scene):
    one = ffraster.render(small_scene, threads=1, aovs=True)
    for threads in (2, 3, 0):
        other = ffraster.render(small_scene, threads=threads, aovs=True)
        for plane in ("color", "zbuffer", "normal", "position", "uv", "object_id", "primitive_id"):
            assert np.array_equal(getattr(one, plane), getattr(other, plane)), (threads, plane)
    with pytest.raises(ValueError, match="threads"):
        ffraster.render(small_scene, threads=-1)


def test_renders_from_several_python_threads_at_once():
    scenes = []
    for k in range(4):
        scene = ffraster.Scene.from_file(REPO / "reference" / "06_torus_tbn.json")
        scene.camera.eye = [0.5 * k, -4, 2]
        scenes.append(scene)
    expected = [ffraster.render(s, aovs=True) for s in scenes]
    results = [None] * 8
    errors = []

    def work(i):
        try:
            results[i] = ffraster.render(scenes[i % 4], threads=2, aovs=True)
        except Exception as e:  # reported below
            errors.append(e)

    workers = [threading.Thread(target=work, args=(i,)) for i in range(8)]
    for t in workers:
        t.start()
    for t in workers:
        t.join()
    assert not errors
    for i, r in enumerate(results):
        assert np.array_equal(r.color, expected[i % 4].color)
        assert np.array_equal(r.depth, expected[i % 4].depth)


def test_drawing_releases_the_gil():
    scene = ffraster.Scene.from_file(REPO / "bench" / "hd_262k.json")
    renderer = ffraster.Renderer(scene, threads=1)
    ticks = 0
    done = threading.Event()

    def draw():
        for _ in range(3):
            renderer.render()
        done.set()

    worker = threading.Thread(target=draw)
    worker.start()
    while not done.is_set():
        ticks += 1
        time.sleep(0.001)
    worker.join()
    # With the GIL held through each draw this loop would barely run; released, it ticks
    # every millisecond or so while three HD frames are drawn.
    assert ticks >= 10
