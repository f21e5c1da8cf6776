#!/usr/bin/python3
"""HD depth + normal image of one mesh: ffraster's Python module against PyOpenGL on OSMesa.

What pyrender does headless (PYOPENGL_PLATFORM=osmesa), reduced to the fixed-function calls:
an OSMesa context and buffer, the mesh as client vertex arrays, the normal written as the
colour (lighting off, glColorPointer of 0.5 n + 0.5 in eye space, computed with numpy each
frame), then glReadPixels of GL_RGBA and of GL_DEPTH_COMPONENT (window depth, turned into eye
depth). ffraster renders the same scene with aovs=True (float normals and eye depth). The mesh
is the scene's own torus, exported by `ffraster render --export-mesh`, so both draw the same
triangles under the same matrices.

    /usr/bin/python3 bench/pyopengl_osmesa.py [--scene bench/hd_262k.json] [--frames 10]

Prints one JSON line: median ms per depth + normal frame for each (mesh upload excluded for
both, read-back included for OSMesa), and how far the two depth images agree.
"""

import argparse
import json
import os
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

os.environ.setdefault("PYOPENGL_PLATFORM", "osmesa")  # before OpenGL is imported

import numpy as np  # noqa: E402

REPO = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "build" / "python"))
import ffraster  # noqa: E402


def read_ply(path):
    """The binary PLY that ffraster writes (io/ply_file.h): x y z nx ny nz u v, uint triangles."""
    data = pathlib.Path(path).read_bytes()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode().split("\n")
    vertices = int(next(l for l in header if l.startswith("element vertex")).split()[2])
    faces = int(next(l for l in header if l.startswith("element face")).split()[2])
    vertex = np.frombuffer(data, dtype="<f4", count=vertices * 8, offset=end).reshape(vertices, 8)
    face = np.frombuffer(data, dtype=np.dtype([("n", "u1"), ("i", "<u4", 3)]), count=faces,
                         offset=end + vertices * 32)
    return vertex[:, 0:3].copy(), vertex[:, 3:6].copy(), face["i"].astype(np.uint32).copy()


class OsMesaRenderer:
    def __init__(self, width, height):
        from OpenGL import GL, arrays, osmesa
        self.GL, self.width, self.height = GL, width, height
        self.context = osmesa.OSMesaCreateContextExt(osmesa.OSMESA_RGBA, 24, 0, 0, None)
        self.buffer = arrays.GLubyteArray.zeros((height, width, 4))
        if not osmesa.OSMesaMakeCurrent(self.context, self.buffer, GL.GL_UNSIGNED_BYTE, width, height):
            raise RuntimeError("OSMesaMakeCurrent failed")
        self.renderer_name = GL.glGetString(GL.GL_RENDERER).decode()

    def draw(self, positions, normals, indices, view, projection, near, far):
        GL = self.GL
        GL.glViewport(0, 0, self.width, self.height)
        GL.glClearColor(0, 0, 0, 0)
        GL.glClearDepth(1.0)
        GL.glClear(GL.GL_COLOR_BUFFER_BIT | GL.GL_DEPTH_BUFFER_BIT)
        GL.glEnable(GL.GL_DEPTH_TEST)
        GL.glDisable(GL.GL_LIGHTING)
        GL.glEnable(GL.GL_CULL_FACE)
        GL.glMatrixMode(GL.GL_PROJECTION)
        GL.glLoadMatrixd(projection.T.copy())  # GL is column-major
        GL.glMatrixMode(GL.GL_MODELVIEW)
        GL.glLoadMatrixd(view.T.copy())
        # The eye-space normal as a colour: what a normal map needs without shaders.
        eye_normals = normals @ view[:3, :3].T
        eye_normals /= np.linalg.norm(eye_normals, axis=1, keepdims=True)
        colors = (eye_normals * 0.5 + 0.5).astype(np.float32)
        GL.glEnableClientState(GL.GL_VERTEX_ARRAY)
        GL.glEnableClientState(GL.GL_COLOR_ARRAY)
        GL.glVertexPointer(3, GL.GL_FLOAT, 0, positions)
        GL.glColorPointer(3, GL.GL_FLOAT, 0, colors)
        GL.glDrawElements(GL.GL_TRIANGLES, indices.size, GL.GL_UNSIGNED_INT, indices)
        GL.glFinish()
        color = GL.glReadPixels(0, 0, self.width, self.height, GL.GL_RGBA, GL.GL_UNSIGNED_BYTE)
        window = GL.glReadPixels(0, 0, self.width, self.height, GL.GL_DEPTH_COMPONENT, GL.GL_FLOAT)
        color = np.frombuffer(color, np.uint8).reshape(self.height, self.width, 4)[::-1]
        window = np.asarray(window, np.float32).reshape(self.height, self.width)[::-1]
        normal = color[..., :3].astype(np.float32) / 127.5 - 1.0  # 8 bits a component
        ndc = window.astype(np.float64) * 2 - 1
        depth = np.where(window < 1, 2 * far * near / ((far + near) - ndc * (far - near)), np.inf)
        return normal, depth.astype(np.float32)


def median_ms(function, frames):
    function()  # warm-up
    times = []
    for _ in range(frames):
        start = time.perf_counter()
        function()
        times.append((time.perf_counter() - start) * 1e3)
    return statistics.median(times)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--scene", default=str(REPO / "bench" / "hd_262k.json"))
    parser.add_argument("--frames", type=int, default=10)
    parser.add_argument("--tool", default=str(REPO / "build" / "ffraster"))
    args = parser.parse_args()

    scene = ffraster.Scene.from_file(args.scene)
    with tempfile.TemporaryDirectory() as directory:
        ply = os.path.join(directory, "mesh.ply")
        subprocess.run([args.tool, "render", args.scene, "-o", os.path.join(directory, "x.png"),
                        "--export-mesh", ply, "-q"], check=True)
        positions, normals, indices = read_ply(ply)
    camera = scene.camera
    view, projection = camera.view_matrix, camera.projection_matrix

    renderer = ffraster.Renderer(scene, aovs=True)

    def ffraster_frame():
        result = renderer.render()
        return result.normal, result.depth

    gl = OsMesaRenderer(scene.width, scene.height)

    def osmesa_frame():
        return gl.draw(positions, normals, indices, view, projection, camera.near, camera.far)

    ff_ms = median_ms(ffraster_frame, args.frames)
    gl_ms = median_ms(osmesa_frame, args.frames)
    ff_normal, ff_depth = ffraster_frame()
    gl_normal, gl_depth = osmesa_frame()
    both = np.isfinite(ff_depth) & np.isfinite(gl_depth)
    print(json.dumps({
        "scene": os.path.relpath(args.scene, REPO), "triangles": int(indices.size // 3),
        "pixels": scene.width * scene.height, "frames": args.frames,
        "ffraster_ms": round(ff_ms, 2), "pyopengl_osmesa_ms": round(gl_ms, 2),
        "osmesa_renderer": gl.renderer_name,
        "coverage_mismatch_pixels": int(np.count_nonzero(np.isfinite(ff_depth) != np.isfinite(gl_depth))),
        "max_depth_difference": float(np.max(np.abs(ff_depth[both] - gl_depth[both]))),
        "normal_difference_median": float(np.median(np.linalg.norm(ff_normal[both] - gl_normal[both], axis=1))),
        "normal_difference_p99": float(np.percentile(np.linalg.norm(ff_normal[both] - gl_normal[both], axis=1), 99)),
    }))


if __name__ == "__main__":
    main()
