#!/usr/bin/python3
"""Depth and normals of a numpy mesh, without a GPU: saves depth.npy, normal.npy, depth.png
and normal.png in the current directory.

    PYTHONPATH=build/python /usr/bin/python3 python/examples/depth_normals.py
"""

import numpy as np

import ffraster

# A mesh from numpy: a UV sphere of radius 1 (float32 positions, uint32 triangles).
rings, sectors = 48, 96
theta = np.linspace(0, np.pi, rings + 1)[:, None]
phi = np.linspace(0, 2 * np.pi, sectors + 1)[None, :]
positions = np.stack([np.sin(theta) * np.cos(phi), np.sin(theta) * np.sin(phi),
                      np.cos(theta) * np.ones_like(phi)], axis=-1).reshape(-1, 3).astype(np.float32)
i, j = np.meshgrid(np.arange(rings), np.arange(sectors), indexing="ij")
a, b = i * (sectors + 1) + j, (i + 1) * (sectors + 1) + j
indices = np.concatenate([np.stack([a, b, b + 1], -1), np.stack([a, b + 1, a + 1], -1)]).reshape(-1, 3)
mesh = ffraster.Mesh(positions, indices.astype(np.uint32), normals=positions)  # unit sphere: n = p

# A camera as computer vision gives it: intrinsics and a camera-to-world pose (OpenCV axes).
scene = ffraster.Scene()
scene.add_mesh(mesh, name="sphere", replace=True)
scene.camera.set_intrinsics(fx=500, fy=500, cx=319.5, cy=239.5, width=640, height=480, near=0.1, far=20)
pose = np.array([[1, 0, 0, 0], [0, 0, 1, -4], [0, -1, 0, 0], [0, 0, 0, 1]], float)  # 4 in front, looking +y
scene.camera.set_pose(pose)

result = ffraster.render(scene, aovs=True)
depth = result.depth    # (480, 640) float32: eye depth in scene units, +inf on the background
normal = result.normal  # (480, 640, 3) float32: unit normals, GL eye space
print(f"depth from {depth[result.coverage].min():.3f} to {depth[result.coverage].max():.3f}")

np.save("depth.npy", depth)
np.save("normal.npy", normal)
near, far = depth[result.coverage].min(), depth[result.coverage].max()
gray = np.where(result.coverage, (far - depth) / (far - near) * 255, 0).round().astype(np.uint8)
ffraster.write_png("depth.png", np.repeat(gray[..., None], 3, axis=2))
ffraster.write_png("normal.png", ((normal * 0.5 + 0.5) * 255).round().astype(np.uint8))
