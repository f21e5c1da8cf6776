"""Scenes from Python: the tool's strict errors with their JSON path, edits, canonical dicts."""

import json

import pytest

import ffraster
from conftest import REPO


def test_three_ways_to_read_a_scene_agree():
    path = REPO / "reference" / "06_torus_tbn.json"
    text = path.read_text()
    a = ffraster.Scene.from_file(path)
    b = ffraster.Scene.from_json(text)
    c = ffraster.Scene.from_dict(json.loads(text))
    assert a.to_json() == b.to_json() == c.to_json()
    assert a == c


def test_errors_are_the_tools_and_carry_the_json_path():
    with pytest.raises(ffraster.SceneError) as error:
        ffraster.Scene.from_dict({"lights": [{}, {}, {"spot_cutoff": 95}]})
    assert str(error.value) == "lights[2].spot_cutoff: 95 is not in [0, 90] and not 180"
    assert error.value.path == "lights[2].spot_cutoff"
    assert isinstance(error.value, ValueError)
    with pytest.raises(ffraster.SceneError) as error:
        ffraster.Scene.from_json('{"camera": {"fov": 40}}')
    assert error.value.path == "camera.fov"
    with pytest.raises(ffraster.SceneError) as error:
        ffraster.Scene.from_json("{")
    assert error.value.path == "scene"
    with pytest.raises(ffraster.SceneError, match="no such file"):
        ffraster.Scene.from_file(REPO / "no" / "such.json")


def test_to_dict_is_canonical_and_reads_back():
    scene = ffraster.Scene.from_file(REPO / "reference" / "default_scene.json")
    document = scene.to_dict()
    assert list(document) == ["version", "image", "camera", "material", "back_material", "objects",
                              "lights", "light_model", "state"]
    assert ffraster.Scene.from_dict(document).to_json() == scene.to_json()


def test_camera_lights_and_state_are_editable_and_checked(default_scene):
    scene = default_scene
    scene.camera.eye = (0.0, -5.0, 1.0)
    assert scene.camera.eye == [0.0, -5.0, 1.0]
    scene.lights[0].diffuse = [0.5, 0.25, 1, 1]
    assert scene.to_dict()["lights"][0]["diffuse"] == [0.5, 0.25, 1.0, 1.0]
    scene.lights.append(position=[0, 0, 5, 1], space="eye")
    assert len(scene.lights) == 2 and scene.lights[1].space == "eye"
    del scene.lights[1]
    assert len(scene.lights) == 1
    scene.state.cull_face = "front"
    scene.objects[0].transform = [{"rotate": [30, 0, 0, 1]}]
    assert scene.objects[0].transform == [{"rotate": [30.0, 0.0, 0.0, 1.0]}]
    before = scene.to_json()
    with pytest.raises(ffraster.SceneError) as error:
        scene.camera.fovy = 200
    assert error.value.path == "camera.fovy"
    with pytest.raises(ffraster.SceneError, match="camera.far"):
        scene.camera.near = 30  # beyond far: refused as a file would be
    scene.camera.update(near=30, far=40)  # both at once is fine
    scene.camera.update(near=0.5, far=20)
    assert scene.to_json() == before  # refused edits changed nothing
    with pytest.raises(AttributeError):
        scene.camera.no_such_field  # noqa: B018


def test_numpy_values_are_accepted(default_scene):
    np = pytest.importorskip("numpy")
    default_scene.camera.eye = np.array([1, -4, 2], dtype=np.float32)
    default_scene.material.shininess = np.float32(12.5)
    assert default_scene.camera.eye == [1.0, -4.0, 2.0]
    assert default_scene.material.shininess == 12.5


def test_frustum_and_fovy_exclude_each_other(default_scene):
    camera = default_scene.camera
    assert camera.frustum is None
    camera.frustum = [-0.2, 0.3, -0.15, 0.2]
    assert "fovy" not in default_scene.to_dict()["camera"]
    assert camera.frustum == [-0.2, 0.3, -0.15, 0.2]
    with pytest.raises(ffraster.SceneError) as error:
        ffraster.Scene.from_dict({"camera": {"fovy": 30, "frustum": [-1, 1, -1, 1]}})
    assert error.value.path == "camera.fovy"
    with pytest.raises(ffraster.SceneError) as error:
        camera.projection = "ortho"
    assert error.value.path == "camera.frustum"
    # fovy on a frustum camera would drop the intrinsics: refused, unless the edit drops them.
    with pytest.raises(ffraster.SceneError) as error:
        camera.fovy = 30
    assert error.value.path == "camera.fovy" and "frustum=None" in str(error.value)
    assert camera.frustum == [-0.2, 0.3, -0.15, 0.2]  # the refused edit changed nothing
    assert camera.fovy is None  # a frustum camera has no fovy
    camera.update(fovy=30, frustum=None)
    assert camera.frustum is None and camera.fovy == 30


def test_empty_scene_takes_meshes_from_object_0():
    import numpy as np
    scene = ffraster.Scene.empty()
    assert len(scene.objects) == 0 and scene.to_dict()["objects"] == []
    defaults = ffraster.Scene().to_dict()
    assert dict(scene.to_dict(), objects=defaults["objects"]) == defaults  # the format's defaults otherwise
    with pytest.raises(ffraster.SceneError, match="empty") as error:
        ffraster.render(scene)
    assert error.value.path == "objects"
    with pytest.raises(ffraster.SceneError, match="empty"):
        ffraster.Renderer(scene)
    with pytest.raises(ffraster.SceneError, match="nothing to frame"):
        scene.camera.fit = True
    scene.image.update(width=32, height=24)  # edits of an empty scene are checked as usual
    positions = np.array([[-1, -1, 0], [1, -1, 0], [0, 1, 0]], np.float32)
    scene.add_mesh(ffraster.Mesh(positions, np.array([[0, 1, 2]])), name="tri")
    assert [o.name for o in scene.objects] == ["tri"]
    result = ffraster.render(scene, aovs=True)
    assert set(np.unique(result.object_id)) == {0, 1}  # the mesh is object 0: id 1
    # Scene() keeps the default torus as object 0.
    assert ffraster.Scene().to_dict()["objects"][0]["shape"] == "torus"
    del scene.objects[0]
    assert len(scene.objects) == 0
    assert scene.copy().to_dict()["objects"] == []


def test_to_json_names_what_the_format_cannot_hold(tmp_path):
    import numpy as np
    with pytest.raises(ffraster.SceneError, match="at least one object"):
        ffraster.Scene.empty().to_json()
    scene = ffraster.Scene()
    mesh = ffraster.Mesh(np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], np.float32), np.array([[0, 1, 2]]))
    scene.add_mesh(mesh)
    with pytest.raises(ffraster.SceneError) as error:
        scene.to_json()
    assert error.value.path == "objects[1]"
    assert "numpy mesh" in str(error.value) and "not representable in the scene format" in str(error.value)
    assert "write_ply" in str(error.value)
    # The way around it, as the message says.
    mesh.write_ply(tmp_path / "mesh.ply")
    scene.objects[1] = {"shape": "mesh", "file": str(tmp_path / "mesh.ply")}
    assert json.loads(scene.to_json())["objects"][1]["file"] == str(tmp_path / "mesh.ply")
    assert repr(scene).startswith("ffraster.Scene(")  # repr and == never raise
    assert scene == scene.copy()


def test_missing_files_raise_scene_error_with_the_path(tmp_path):
    missing = str(tmp_path / "missing.json")
    with pytest.raises(ffraster.SceneError) as error:
        ffraster.Scene.from_file(missing)
    assert error.value.path == missing
    model = str(tmp_path / "missing.ply")
    scene = ffraster.Scene.from_dict({"image": {"width": 16, "height": 16},
                                      "objects": [{"shape": "mesh", "file": model}]})
    for attempt in (lambda: ffraster.render(scene), lambda: ffraster.Renderer(scene),
                    lambda: ffraster.Mesh.from_file(model)):
        with pytest.raises(ffraster.SceneError) as error:
            attempt()
        assert error.value.path == model
        assert "no such mesh file" in str(error.value)


def test_bounds_are_the_world_box_of_every_objects_vertices():
    scene = ffraster.Scene.from_dict({"objects": [
        {"shape": "plane", "segments": [1, 1], "transform": [{"translate": [2, 3, 4]}, {"scale": [5, 6, 1]}]},
        {"shape": "plane", "segments": [1, 1], "transform": [{"translate": [-1, 0, -2]}]}]})
    lo, hi = scene.bounds()
    assert lo.shape == hi.shape == (3,) and lo.dtype == hi.dtype == "float64"
    assert lo.tolist() == [-1.0, 0.0, -2.0]
    assert hi.tolist() == [7.0, 9.0, 4.0]


def test_bounds_of_a_model_file_and_of_a_fitted_scene():
    engine = REPO / "reference" / "13_engine_fit.json"
    lo, hi = ffraster.Scene.from_file(engine).bounds()
    assert (hi - lo > 100).all()  # the engine is hundreds of units across
    # camera.fit frames the sphere about the box's centre.
    result = ffraster.render(ffraster.Scene.from_file(engine))
    fitted = json.loads(result.scene_json)["camera"]
    assert "fit" not in fitted
    assert fitted["center"] == pytest.approx(((lo + hi) / 2).tolist(), abs=1e-3)


def test_a_renderer_draws_a_fitted_camera_as_render_does():
    scene = ffraster.Scene.from_dict({"image": {"width": 32, "height": 24}, "camera": {"fit": True},
                                      "object": {"segments": [8, 16], "transform": [{"translate": [20, 0, 0]}]}})
    once = ffraster.render(scene)
    renderer = ffraster.Renderer(scene)
    kept = renderer.render()
    assert kept.scene_json == once.scene_json
    assert "fit" not in json.loads(kept.scene_json)["camera"]
    assert (kept.color == once.color).all()
    assert once.color[..., 3].any()  # the moved torus is in view
