"""Cameras as computer-vision code describes them: intrinsics and a camera-to-world pose.

Conventions (OpenCV's): the camera frame has x right, y down, z forward (into the picture);
pixel (u, v) = (fx X / Z + cx, fy Y / Z + cy) with the centre of the top-left pixel at (0, 0),
so a centred principal point is ((width - 1) / 2, (height - 1) / 2). ffraster itself is
OpenGL: eye space looks down -z with y up; view_matrix and projection_matrix are GL's, and
world_to_camera is OpenEXR's (the AOV file's attribute: +z forward, y up).
"""

import math

from ._scene import Section, _scene_error


def frustum_from_intrinsics(fx, fy, cx, cy, width, height, near):
    """[left, right, bottom, top] at the near plane (glFrustum) for a pinhole camera."""
    for name, value in (("fx", fx), ("fy", fy), ("near", near)):
        if not (math.isfinite(value) and value > 0):
            raise ValueError(f"{name}: {value} is not a positive finite number")
    for name, value in (("cx", cx), ("cy", cy)):
        if not math.isfinite(value):
            raise ValueError(f"{name}: {value} is not finite")
    # Window x of pixel u's centre is u + 0.5; x_win = width (x_near - left) / (right - left).
    left = -(cx + 0.5) * near / fx
    right = (width - cx - 0.5) * near / fx
    top = (cy + 0.5) * near / fy  # rows go down, GL's y goes up
    bottom = -(height - cy - 0.5) * near / fy
    return [left, right, bottom, top]


def _numpy():
    import numpy  # only when a pose or a matrix is asked for: keeps `import ffraster` fast
    return numpy


class Camera(Section):
    """scene.camera: eye, center, up, projection, fovy, ortho, frustum, near, far (the scene
    format's fields), plus intrinsics, poses and the matrices."""

    # A perspective camera has either fovy or frustum: reading the other gives None.
    _optional = ("frustum", "fovy")

    def _apply(self, section, fields):
        # frustum and fovy exclude each other. Setting a frustum replaces fovy (that is what
        # set_intrinsics does); setting fovy on a frustum camera is refused unless the same
        # update removes the frustum, since it would silently throw the intrinsics away.
        if fields.get("frustum") is not None and "fovy" not in fields:
            section.pop("fovy", None)
        if fields.get("fovy") is not None and "frustum" in section and "frustum" not in fields:
            raise _scene_error("camera.fovy", "this camera has a frustum (from set_intrinsics or camera.frustum), "
                               "which fixes its field of view; to use fovy instead, drop the frustum in the "
                               "same edit: camera.update(fovy=..., frustum=None)")
        Section._apply(self, section, fields)

    def look_at(self, eye, center, up=None):
        """Points the camera: eye, center and (when given) up in one checked edit, as gluLookAt
        takes them (world coordinates; up need not be perpendicular to the view). The
        projection (fovy, frustum or ortho) stays as it is."""
        fields = {"eye": eye, "center": center}
        if up is not None:
            fields["up"] = up
        self.update(**fields)

    def set_intrinsics(self, fx, fy, cx, cy, width, height, near=None, far=None):
        """A perspective camera with this pinhole model (pixels; see the module's conventions).
        Sets the image size too; near and far, when given, the clip planes (scene units)."""
        def change(document):
            camera = document["camera"]
            image = document["image"]
            if getattr(self, "_fixed_size", False) and (image["width"], image["height"]) != (width, height):
                raise ValueError(f"the renderer draws {image['width']} x {image['height']} images, "
                                 f"not {width} x {height}")
            image["width"], image["height"] = width, height
            if near is not None:
                camera["near"] = near
            if far is not None:
                camera["far"] = far
            camera["projection"] = "perspective"
            camera.pop("fovy", None)
            camera["frustum"] = frustum_from_intrinsics(fx, fy, cx, cy, width, height, camera["near"])
        self._scene.edit(change)

    def set_pose(self, camera_to_world):
        """Places the camera by a 4 x 4 camera-to-world matrix in OpenCV's convention (columns:
        x right, y down, z forward, then the camera centre), rigid and right-handed."""
        np = _numpy()
        pose = np.asarray(camera_to_world, dtype=np.float64)
        if pose.shape != (4, 4):
            raise ValueError(f"camera_to_world: expected a 4 x 4 matrix, got shape {pose.shape}")
        if not np.all(np.isfinite(pose)):
            raise ValueError("camera_to_world: not every entry is finite")
        if not np.allclose(pose[3], [0, 0, 0, 1]):
            raise ValueError(f"camera_to_world: the last row is {pose[3].tolist()}, not [0, 0, 0, 1]")
        rotation = pose[:3, :3]
        if not np.allclose(rotation.T @ rotation, np.eye(3), atol=1e-5) or np.linalg.det(rotation) < 0:
            raise ValueError("camera_to_world: the 3 x 3 part is not a rotation (orthonormal, determinant +1)")
        eye = pose[:3, 3]
        forward, down = rotation[:, 2], rotation[:, 1]
        self.update(eye=eye, center=eye + forward, up=-down)

    @property
    def pose(self):
        """The 4 x 4 camera-to-world matrix (OpenCV convention) of the current view."""
        np = _numpy()
        cv_from_gl = np.diag([1.0, -1.0, -1.0, 1.0])
        return np.linalg.inv(self.view_matrix) @ cv_from_gl

    @property
    def view_matrix(self):
        """4 x 4 float64, world to GL eye space (gluLookAt), as built before rounding to float."""
        return self._scene._native.view_matrix()

    @property
    def projection_matrix(self):
        """4 x 4 float64, GL eye space to clip space (gluPerspective, glFrustum or glOrtho)."""
        return self._scene._native.projection_matrix()

    @property
    def world_to_camera(self):
        """4 x 4 float64, OpenEXR's worldToCamera (+z forward), as the AOV file stores it."""
        return self._scene._native.world_to_camera()
