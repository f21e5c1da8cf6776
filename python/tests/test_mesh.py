"""Meshes from numpy: the checks, the conversions, and drawing them."""

import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import ffraster
from conftest import REPO


def quad():
    positions = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], np.float32)
    return positions, np.array([[0, 1, 2], [0, 2, 3]], np.uint32)


def test_checks_name_what_is_wrong():
    positions, indices = quad()
    with pytest.raises(ValueError, match=r"positions: expected shape \(N, 3\)"):
        ffraster.Mesh(positions[:, :2], indices)
    with pytest.raises(ValueError, match="positions: dtype float64.*astype"):
        ffraster.Mesh(positions.astype(np.float64), indices)
    bad = positions.copy()
    bad[2, 1] = np.nan
    with pytest.raises(ValueError, match=r"positions\[2\].*not finite"):
        ffraster.Mesh(bad, indices)
    with pytest.raises(ValueError, match=r"indices\[1\]: \[0, 2, 4\] is not in \[0, 4\)"):
        ffraster.Mesh(positions, np.array([[0, 1, 2], [0, 2, 4]]))
    with pytest.raises(ValueError, match="indices: dtype float32"):
        ffraster.Mesh(positions, indices.astype(np.float32))
    with pytest.raises(ValueError, match="normals: 3 rows, but positions has 4"):
        ffraster.Mesh(positions, indices, normals=positions[:3])


def test_lossless_conversions_are_made_once():
    positions, indices = quad()
    strided = np.zeros((4, 6), np.float32)
    strided[:, ::2] = positions  # a non-contiguous view
    mesh = ffraster.Mesh(strided[:, ::2], indices.astype(np.int64))
    assert mesh.positions.flags.c_contiguous and np.array_equal(mesh.positions, positions)
    assert mesh.indices.dtype == np.uint32
    assert np.allclose(mesh.normals, [0, 0, 1])  # area-weighted when not given


def test_a_mesh_is_drawn_with_its_transform_and_the_exact_floats():
    positions, indices = quad()
    scene = ffraster.Scene.from_dict({"image": {"width": 64, "height": 48},
                                      "camera": {"eye": [0, 0, 5], "up": [0, 1, 0]},
                                      "lights": [{"position": [0, 0, 1, 0]}]})
    scene.add_mesh(ffraster.Mesh(positions, indices), name="quad", transform=[{"translate": [0, 0, 1]}],
                   replace=True)
    assert scene.to_dict()["objects"][0]["name"] == "quad" and len(scene.objects) == 1
    r = ffraster.render(scene, aovs=True)
    assert r.coverage.any() and not r.coverage.all()
    assert np.allclose(r.depth[r.coverage], 4.0, atol=1e-5)  # z = 1 seen from z = 5
    assert np.allclose(r.normal[r.coverage], [0, 0, 1])
    renderer = ffraster.Renderer(scene, aovs=True)
    assert np.array_equal(renderer.render().depth, r.depth)
    # A second object, nearer, hides part of the first; copies keep their meshes.
    scene.add_mesh(ffraster.Mesh(positions * np.float32(0.5), indices), transform=[{"translate": [0, 0, 2]}])
    both = ffraster.render(scene.copy(), aovs=True)
    assert np.isclose(both.depth[24, 32], 3.0) and np.isclose(both.depth[24, 18], 4.0)


def test_model_files_from_python_load_the_readers_only_then():
    model = pathlib.Path("/usr/share/assimp/models/PLY/Wuson.ply")
    if not model.exists():
        pytest.skip("assimp-testmodels not installed")
    scene = ffraster.Scene.from_dict({"image": {"width": 64, "height": 48},
                                      "objects": [{"shape": "mesh", "file": str(model)}]})
    assert ffraster.render(scene).color.shape == (48, 64, 4)


def test_the_example_runs_as_written(tmp_path):
    example = REPO / "python" / "examples" / "depth_normals.py"
    # As docs/python.md says: PYTHONPATH names the build's python/ folder (here, where this
    # ffraster came from, absolute because the example runs in another directory).
    env = dict(os.environ, PYTHONPATH=str(pathlib.Path(ffraster.__file__).resolve().parents[1]))
    subprocess.run([sys.executable, str(example)], cwd=tmp_path, env=env, check=True, capture_output=True)
    depth = np.load(tmp_path / "depth.npy")
    normal = np.load(tmp_path / "normal.npy")
    assert depth.shape == (480, 640) and normal.shape == (480, 640, 3)
    covered = np.isfinite(depth)
    assert abs(depth[covered].min() - 3.0) < 1e-3  # the unit sphere 4 in front of the camera
    assert np.array_equal(ffraster.read_image(tmp_path / "normal.png")[..., :3],
                          ((normal * 0.5 + 0.5) * 255).round().astype(np.uint8))
    assert (tmp_path / "depth.png").stat().st_size > 0


WUSON = pathlib.Path("/usr/share/assimp/models/PLY/Wuson.ply")


def test_from_file_is_the_tools_mesh_bit_for_bit():
    if not WUSON.exists():
        pytest.skip("assimp-testmodels not installed")
    mesh = ffraster.Mesh.from_file(WUSON)
    assert mesh.positions.dtype == np.float32 and mesh.indices.dtype == np.uint32
    assert mesh.triangle_count > 0 and mesh.normals.shape == mesh.positions.shape
    # Drawn from numpy, it is the same image as the scene naming the file.
    document = {"image": {"width": 96, "height": 72},
                "camera": {"eye": [0, -3, 1.5], "center": [0, 0, 0.2], "up": [0, 0, 1], "fovy": 40},
                "objects": [{"shape": "mesh", "file": str(WUSON), "transform": [{"rotate": [90, 1, 0, 0]}]}]}
    from_file = ffraster.render(ffraster.Scene.from_dict(document), aovs=True)
    scene = ffraster.Scene.from_dict(document)
    scene.add_mesh(mesh, transform=[{"rotate": [90, 1, 0, 0]}], replace=True)
    from_numpy = ffraster.render(scene, aovs=True)
    assert np.array_equal(from_numpy.color, from_file.color)
    assert np.array_equal(from_numpy.normal, from_file.normal)
    assert from_file.coverage.any()
    # normals="mesh": area-weighted, as the scene format's field asks.
    recomputed = ffraster.Mesh.from_file(WUSON, normals="mesh")
    assert np.array_equal(recomputed.positions, mesh.positions)
    with pytest.raises(ValueError, match="normals"):
        ffraster.Mesh.from_file(WUSON, normals="smooth")


def test_write_ply_reads_back_to_the_same_arrays(tmp_path):
    positions, indices = quad()
    mesh = ffraster.Mesh(positions, indices)
    path = tmp_path / "quad.ply"
    mesh.write_ply(path)
    again = ffraster.Mesh.from_file(path)
    for name in ("positions", "normals", "indices"):
        assert np.array_equal(getattr(again, name), getattr(mesh, name)), name
    with pytest.raises(ValueError, match=r"\.ply"):
        mesh.write_ply(tmp_path / "quad.obj")
    with pytest.raises(ffraster.SceneError) as error:
        ffraster.Mesh.from_file(tmp_path / "quad.txt")
    assert error.value.path == str(tmp_path / "quad.txt")


def test_vertex_colours_draw_as_a_model_files_do(tmp_path):
    positions, indices = quad()
    colors = np.array([[1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 0]], np.float32)
    mesh = ffraster.Mesh(positions, indices, colors=colors, uvs=positions[:, :2])
    assert mesh.colors.shape == (4, 4) and np.all(mesh.colors[:, 3] == 1)
    document = {"image": {"width": 64, "height": 48}, "camera": {"eye": [0, 0, 5], "up": [0, 1, 0]},
                "lights": [{"position": [0, 0, 1, 0]}], "state": {"lighting": False}}
    scene = ffraster.Scene.from_dict(document)
    scene.add_mesh(mesh, replace=True)
    unlit = ffraster.render(scene).color
    red, blue = unlit[34, 23], unlit[14, 41]  # near the red vertex (-1, -1) and the blue one (1, 1)
    assert red[0] > 150 > red[2] and blue[2] > 150 > blue[0], (red, blue)
    # The same arrays as a PLY file (write_ply keeps colours and texture coordinates) draw
    # the same bytes, lit (through colour material) and unlit.
    mesh.write_ply(tmp_path / "quad.ply")
    for lighting in (False, True):
        document["state"]["lighting"] = lighting
        from_arrays = ffraster.Scene.from_dict(document)
        from_arrays.add_mesh(mesh, replace=True)
        from_file = ffraster.Scene.from_dict(dict(document, objects=[{"shape": "mesh", "file": str(tmp_path / "quad.ply")}]))
        assert np.array_equal(ffraster.render(from_arrays).color, ffraster.render(from_file).color), lighting
    with pytest.raises(ValueError, match=r"colors: expected shape \(N, 3\) or \(N, 4\)"):
        ffraster.Mesh(positions, indices, colors=colors[:, :2])
    with pytest.raises(ValueError, match="uvs: dtype float64"):
        ffraster.Mesh(positions, indices, uvs=positions[:, :2].astype(np.float64))
