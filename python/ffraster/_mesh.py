"""Meshes from numpy arrays, checked once, copied once into the renderer's own arrays.

Conversions: lossless ones are made once, explicitly documented: a non-contiguous float32
array is copied contiguous; indices of any integer dtype are converted to uint32 after the
range check. Lossy ones are refused: float64 (or any non-float32) positions and normals
would be rounded to float32, so ffraster asks for `a.astype(np.float32)` instead of
drawing floats the caller did not give.
"""

import os

from . import _core


def _numpy():
    import numpy
    return numpy


def _vectors(name, array, count=None, widths=(3,)):
    np = _numpy()
    array = np.asarray(array)
    if array.ndim != 2 or array.shape[1] not in widths:
        shapes = " or ".join(f"(N, {w})" for w in widths)
        raise ValueError(f"{name}: expected shape {shapes}, got {array.shape}")
    if count is not None and array.shape[0] != count:
        raise ValueError(f"{name}: {array.shape[0]} rows, but positions has {count}")
    if array.dtype != np.float32:
        raise ValueError(f"{name}: dtype {array.dtype}, expected float32 (ffraster draws the floats it is "
                         f"given; convert with {name}.astype(np.float32), which rounds)")
    if not np.all(np.isfinite(array)):
        row = int(np.argwhere(~np.isfinite(array))[0][0])
        raise ValueError(f"{name}[{row}]: {array[row].tolist()} is not finite")
    return np.ascontiguousarray(array)  # the one copy, only if not contiguous already


def _triangles(indices, vertex_count):
    np = _numpy()
    indices = np.asarray(indices)
    if indices.ndim != 2 or indices.shape[1] != 3:
        raise ValueError(f"indices: expected shape (M, 3), got {indices.shape}")
    if indices.dtype.kind not in "iu":
        raise ValueError(f"indices: dtype {indices.dtype}, expected an integer type (uint32 best)")
    if indices.size and (indices.min() < 0 or indices.max() >= vertex_count):
        bad = int(np.argwhere((indices < 0) | (indices >= vertex_count))[0][0])
        raise ValueError(f"indices[{bad}]: {indices[bad].tolist()} is not in [0, {vertex_count}) "
                         f"(there are {vertex_count} vertices)")
    return np.ascontiguousarray(indices, dtype=np.uint32)


def area_weighted_normals(positions, indices):
    """Unit vertex normals: the sum of the adjacent faces' cross products (area-weighted),
    normalised; what the scene format's "normals": "mesh" means."""
    np = _numpy()
    p = positions.astype(np.float64)
    a, b, c = p[indices[:, 0]], p[indices[:, 1]], p[indices[:, 2]]
    face = np.cross(b - a, c - a)
    normals = np.zeros_like(p)
    for k in range(3):
        np.add.at(normals, indices[:, k], face)
    length = np.linalg.norm(normals, axis=1, keepdims=True)
    return np.divide(normals, length, out=np.zeros_like(normals), where=length > 0).astype(np.float32)


class Mesh:
    """A triangle mesh: positions (N, 3) float32, indices (M, 3) integers (counter-clockwise
    seen from the front), normals (N, 3) float32 or None for area-weighted ones.
    colors (N, 3) or (N, 4) float32 (RGB gets alpha 1) are vertex colours: drawn unlit as
    they are, lit through colour material (GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE unless
    the scene's state.color_material says otherwise), as a model file's are. uvs (N, 2)
    float32 are texture coordinates (s, t), kept with the mesh and written by write_ply (a
    scene object's "texture" reads them; Python itself reads no texture files yet).

    Put it in a scene with scene.add_mesh(mesh, name=..., transform=..., material=...).
    """

    def __init__(self, positions, indices, normals=None, colors=None, uvs=None):
        np = _numpy()
        self.positions = _vectors("positions", positions)
        count = self.positions.shape[0]
        self.indices = _triangles(indices, count)
        if normals is None:
            self.normals = area_weighted_normals(self.positions, self.indices)
        else:
            self.normals = _vectors("normals", normals, count)
        self.colors = None if colors is None else _vectors("colors", colors, count, widths=(3, 4))
        if self.colors is not None and self.colors.shape[1] == 3:
            self.colors = np.concatenate([self.colors, np.ones((count, 1), np.float32)], axis=1)
        self.uvs = None if uvs is None else _vectors("uvs", uvs, count, widths=(2,))
        self._native = _core.NativeMesh(self.positions, self.normals, self.indices, self.colors, self.uvs)

    @classmethod
    def from_file(cls, path, normals="auto"):
        """A model file (.ply, .obj, .gltf, .glb, .stl) read as the tool reads a scene's
        {"shape": "mesh", "file": path} object (Assimp, the file's own floats, io/mesh_file.h):
        the same positions, indices and normals bit for bit. normals as the scene format's
        field: "auto" (the file's when it has them, else area-weighted), "file" or "mesh"
        (area-weighted). A missing or bad file raises SceneError, .path the file."""
        from . import _io  # the tool's readers (Assimp): loaded on the first file read
        positions, file_normals, indices = _io.read_mesh_file(os.fspath(path), normals)
        return cls(positions, indices, file_normals)

    def write_ply(self, path):
        """Writes the mesh as the tool's binary PLY (`--export-mesh`: x y z nx ny nz u v, u and
        v 0; triangles in order), which a scene names as {"shape": "mesh", "file": path} and
        Mesh.from_file reads back to the same arrays. Raises ImageFileError naming the file."""
        from . import _io
        _io.write_ply(os.fspath(path), self._native)

    @property
    def vertex_count(self):
        return self.positions.shape[0]

    @property
    def triangle_count(self):
        return self.indices.shape[0]

    def __repr__(self):
        return f"ffraster.Mesh({self.vertex_count} vertices, {self.triangle_count} triangles)"
