"""ffraster: OpenGL 2.1 fixed-function rendering on the CPU, bit-exact and deterministic, into
numpy arrays. No GPU, no display, no GL context.

    import ffraster
    scene = ffraster.Scene.from_file("reference/default_scene.json")
    result = ffraster.render(scene, aovs=True)
    result.color   # (H, W, 4) uint8      result.depth   # (H, W) float32, scene units
    result.normal  # (H, W, 3) float32    result.write_png("out.png")

See docs/python.md.
"""

import os

from . import _core
from ._camera import Camera, frustum_from_intrinsics
from ._mesh import Mesh, area_weighted_normals
from ._scene import Lights, Scene, SceneError, Section

RenderResult = _core.RenderResult

__all__ = ["Camera", "ImageFileError", "Lights", "Mesh", "Renderer", "RenderResult", "Scene", "SceneError",
           "Section", "frustum_from_intrinsics", "read_image", "render", "write_png"]


class ImageFileError(OSError):
    """A file could not be written or read (the message names it)."""


def render(scene, threads=0, aovs=False):
    """Renders `scene` (a Scene) and returns a RenderResult.

    threads: worker threads, 0 for all cores; the bytes do not depend on it.
    aovs: also fill the geometric planes (normal, position, uv, and from them depth and
    coverage) and the ID planes (object_id: i + 1 for scene.objects[i], primitive_id: the
    triangle's index in its object; both 0 on the background). color, zbuffer and
    depth_window are always there.

    result.depth is positive eye-space depth in scene units (the distance along the view
    axis, -z in GL eye space), +inf on the background. The GIL is released while drawing.
    """
    native = scene._drawable()
    meshes, file_reader = scene._native_meshes()
    return _core.render(native, threads, aovs, meshes, file_reader)


class Renderer:
    """A scene prepared once (its meshes built) and drawn many times under a changing camera.

        renderer = ffraster.Renderer(scene, aovs=True)
        for pose in poses:
            renderer.camera.set_pose(pose)
            result = renderer.render()

    Only the camera can change (renderer.camera, same fields and methods as scene.camera, but
    the image size is fixed); make a new Renderer for other changes. Results are new objects;
    a framebuffer is reused only once no result (or array of one) refers to it, so a loop
    holding one result at a time alternates between two framebuffers.
    """

    def __init__(self, scene, aovs=False, threads=0):
        scene._drawable()  # refuses an empty scene
        self._scene = scene.copy()
        self.threads = threads
        meshes, file_reader = self._scene._native_meshes()
        self._native = _core.NativeRenderer(self._scene._native, meshes, file_reader, aovs, threads)

    @property
    def camera(self):
        camera = Camera(self._scene, ("camera",))
        object.__setattr__(camera, "_fixed_size", True)
        return camera

    @property
    def scene(self):
        """A copy of the scene as it is drawn now (with the current camera)."""
        return self._scene.copy()

    def render(self, threads=None):
        return self._native.render(self._scene._native, self.threads if threads is None else threads)

    @property
    def mesh_reads(self):
        """How many times a mesh (numpy or model file) was read into the renderer: once per mesh
        object, at construction; renders never read or rebuild geometry."""
        return self._native.mesh_reads

    @property
    def framebuffers_allocated(self):
        """How many framebuffers the renderer has made: 1 when no result outlives the next
        render, 2 for a loop that keeps the previous result while rendering the next."""
        return self._native.framebuffers_allocated


def _io_module():
    from . import _io as io  # links the image libraries: loaded on the first file written
    return io


def _write_png(result, path):
    """Writes the colour image as PNG through the tool's writer (atomically: a temporary file
    renamed into place). Raises ImageFileError naming the file."""
    _io_module().write_png(result, os.fspath(path))


def _write_aovs(result, path, normal_space="eye", depth_background=float("inf"), compression="zip",
                beauty="linear"):
    """Writes every pass as one OpenEXR file, exactly as `ffraster render --aovs` does
    (docs/aovs.md): normal_space "eye" or "world", depth_background for Z where nothing was
    drawn, compression one of none, rle, zips, zip, piz, pxr24, b44, b44a, dwaa, dwab, beauty
    "linear" (R G B scene-linear Rec.709, the sRGB decode of the 8-bit colour) or "display"
    (the 8-bit values / 255, tagged sRGB), as `--exr-beauty`."""
    _io_module().write_aovs(result, os.fspath(path), normal_space, depth_background, compression, beauty)


RenderResult.write_png = _write_png
RenderResult.write_aovs = _write_aovs


def write_png(path, pixels):
    """Writes an image array (row 0 on top) as 8-bit RGBA PNG through the tool's writer:
    (H, W) grey, (H, W, 3) RGB or (H, W, 4) RGBA, either uint8 (written as it is) or
    floating point in [0, 1], converted exactly as

        byte = floor(clip(x, 0, 1) * 255 + 0.5)    (in float64: round half up, clamped)

    so 0.5 is 128 and 1/255 is 1; a NaN is refused. Grey is written as R = G = B, a missing
    alpha as 255. E.g. a normal map: ``ffraster.write_png("n.png", result.normal * 0.5 + 0.5)``."""
    _io_module().write_array_png(os.fspath(path), _rgb_bytes(pixels))


def _rgb_bytes(pixels):
    """write_png's array as (H, W, 3) or (H, W, 4) uint8."""
    import numpy as np
    array = np.asarray(pixels)
    if array.ndim == 2:
        array = array[..., None]
    elif array.ndim != 3 or array.shape[2] not in (3, 4):
        raise ValueError(f"write_png: expected (H, W), (H, W, 3) or (H, W, 4), got shape {array.shape}")
    if array.dtype.kind == "f":
        if np.isnan(array).any():
            row, column = (int(i) for i in np.argwhere(np.isnan(array))[0][:2])
            raise ValueError(f"write_png: pixel ({column}, {row}) is NaN; floats must be in [0, 1]")
        array = np.floor(np.clip(array.astype(np.float64), 0.0, 1.0) * 255.0 + 0.5).astype(np.uint8)
    elif array.dtype != np.uint8:
        raise ValueError(f"write_png: dtype {array.dtype}; expected uint8, or floats in [0, 1]")
    if array.shape[2] == 1:
        array = np.repeat(array, 3, axis=2)
    return array


def read_image(path):
    """An image file (any format the tool reads) as (H, W, 4) uint8 RGBA."""
    return _io_module().read_image(os.fspath(path))
