"""Cameras from intrinsics and poses (OpenCV convention), and the matrices as numpy."""

import math

import numpy as np
import pytest

import ffraster


def project_like_opencv(point_world, camera_to_world, fx, fy, cx, cy):
    world_to_camera = np.linalg.inv(camera_to_world)
    x, y, z, _ = world_to_camera @ np.append(point_world, 1.0)
    return np.array([fx * x / z + cx, fy * y / z + cy])


def project_like_ffraster(point_world, scene):
    clip = scene.camera.projection_matrix @ scene.camera.view_matrix @ np.append(point_world, 1.0)
    ndc = clip[:3] / clip[3]
    # Window coordinates (docs: row 0 on top), then OpenCV's pixel-centre convention (-0.5).
    x_win = (ndc[0] + 1) * scene.width / 2
    y_down = (1 - ndc[1]) * scene.height / 2
    return np.array([x_win - 0.5, y_down - 0.5])


def look_at_pose(eye, target, down_hint):
    z = np.asarray(target, float) - eye
    z /= np.linalg.norm(z)
    x = np.cross(down_hint, z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    pose = np.eye(4)
    pose[:3, 0], pose[:3, 1], pose[:3, 2], pose[:3, 3] = x, y, z, eye
    return pose


def test_intrinsics_and_pose_project_points_where_opencv_does(small_scene):
    fx, fy, cx, cy, width, height = 300.0, 280.0, 101.3, 47.9, 200, 150  # off-centre
    pose = look_at_pose(np.array([0.5, -4.0, 2.0]), [0.1, 0.2, 0.0], [0, 0, -1])
    small_scene.camera.set_intrinsics(fx, fy, cx, cy, width, height, near=0.1, far=50)
    small_scene.camera.set_pose(pose)
    assert (small_scene.width, small_scene.height) == (width, height)
    for point in ([0, 0, 0], [1, 0.3, 0.2], [-0.7, 0.9, -0.3]):
        expected = project_like_opencv(np.array(point, float), pose, fx, fy, cx, cy)
        got = project_like_ffraster(np.array(point, float), small_scene)
        assert np.allclose(got, expected, atol=2e-3), (point, got, expected)  # float32 scene values


def test_pose_reads_back(small_scene):
    pose = look_at_pose(np.array([2.0, -3.0, 1.5]), [0, 0, 0.2], [0, 0, -1])
    small_scene.camera.set_pose(pose)
    assert np.allclose(small_scene.camera.pose, pose, atol=1e-5)


def test_bad_poses_are_refused(small_scene):
    with pytest.raises(ValueError, match="4 x 4"):
        small_scene.camera.set_pose(np.eye(3))
    mirrored = np.diag([1.0, 1.0, -1.0, 1.0])
    with pytest.raises(ValueError, match="not a rotation"):
        small_scene.camera.set_pose(mirrored)
    with pytest.raises(ValueError, match="finite"):
        small_scene.camera.set_pose(np.full((4, 4), np.nan))


def test_centred_intrinsics_equal_gluperspective(small_scene):
    width, height = 160, 120
    fy = (height / 2) / math.tan(math.radians(40 / 2))
    reference = small_scene.copy()  # fovy 40, 4:3
    small_scene.camera.set_intrinsics(fy, fy, (width - 1) / 2, (height - 1) / 2, width, height)
    assert np.allclose(small_scene.camera.projection_matrix, reference.camera.projection_matrix, atol=1e-6)
    a = ffraster.render(reference).color
    b = ffraster.render(small_scene).color
    assert np.count_nonzero(np.any(a != b, axis=2)) <= a.shape[0] * a.shape[1] * 0.01


def test_matrices_are_numpy_and_consistent(small_scene):
    camera = small_scene.camera
    view, projection, world_to_camera = camera.view_matrix, camera.projection_matrix, camera.world_to_camera
    for m in (view, projection, world_to_camera):
        assert isinstance(m, np.ndarray) and m.shape == (4, 4) and m.dtype == np.float64
    assert np.allclose(world_to_camera, np.diag([1, 1, -1, 1]) @ view)
    eye = np.append(camera.eye, 1.0)
    assert np.allclose(view @ eye, [0, 0, 0, 1], atol=1e-6)
    # An eye-space point on the axis at distance 5 is at depth 5 in front of the camera.
    assert np.allclose((world_to_camera @ np.linalg.inv(view) @ [0, 0, -5, 1])[2], 5)


def test_frustum_from_intrinsics_checks_its_input():
    with pytest.raises(ValueError, match="fx"):
        ffraster.frustum_from_intrinsics(0, 1, 0, 0, 10, 10, 0.1)
    left, right, bottom, top = ffraster.frustum_from_intrinsics(100, 100, 4.5, 4.5, 10, 10, 1.0)
    assert (left, right, bottom, top) == (-0.05, 0.05, -0.05, 0.05)


def test_look_at_sets_eye_center_and_up_in_one_checked_edit(small_scene):
    camera = small_scene.camera
    camera.look_at([3, -3, 1], [0, 0, 0.5], up=[0, 0, 1])
    assert (camera.eye, camera.center, camera.up) == ([3.0, -3.0, 1.0], [0.0, 0.0, 0.5], [0.0, 0.0, 1.0])
    camera.look_at((0, -5, 0), (0, 0, 0))  # up kept
    assert camera.up == [0.0, 0.0, 1.0] and camera.eye == [0.0, -5.0, 0.0]
    expected = small_scene.copy()
    expected.camera.update(eye=[0, -5, 0], center=[0, 0, 0])
    assert np.array_equal(camera.view_matrix, expected.camera.view_matrix)
    with pytest.raises(ffraster.SceneError) as error:
        camera.look_at([0, 0, 0], [0, 0, 0])  # eye on center: the parser's check
    assert error.value.path.startswith("camera")
    assert camera.eye == [0.0, -5.0, 0.0]  # refused: unchanged


def test_fovy_reads_back_and_is_none_for_an_intrinsics_camera(small_scene):
    camera = small_scene.camera
    assert camera.fovy == 40.0
    camera.set_intrinsics(fx=200, fy=200, cx=79.5, cy=59.5, width=160, height=120)
    assert camera.fovy is None and len(camera.frustum) == 4
    frustum = camera.frustum
    with pytest.raises(ffraster.SceneError, match="has a frustum") as error:
        camera.fovy = 50
    assert error.value.path == "camera.fovy"
    assert camera.frustum == frustum  # the intrinsics are kept
