"""The ID planes: object_id and primitive_id name the object and the triangle under each pixel."""

import numpy as np

import ffraster
from conftest import REPO

BACKGROUND_Z = 2**24 - 1


def uv_sphere(center, radius, rings=12, sectors=24):
    theta = np.linspace(0, np.pi, rings + 1)[:, None]
    phi = np.linspace(0, 2 * np.pi, sectors + 1)[None, :]
    unit = np.stack([np.sin(theta) * np.cos(phi), np.sin(theta) * np.sin(phi),
                     np.cos(theta) * np.ones_like(phi)], axis=-1).reshape(-1, 3)
    i, j = np.meshgrid(np.arange(rings), np.arange(sectors), indexing="ij")
    a, b = i * (sectors + 1) + j, (i + 1) * (sectors + 1) + j
    indices = np.concatenate([np.stack([a, b, b + 1], -1), np.stack([a, b + 1, a + 1], -1)]).reshape(-1, 3)
    return (np.asarray(center) + radius * unit).astype(np.float32), indices.astype(np.uint32)


def floor_grid(z, half, cells):
    s = np.linspace(-half, half, cells + 1)
    x, y = np.meshgrid(s, s, indexing="ij")
    positions = np.stack([x, y, np.full_like(x, z)], -1).reshape(-1, 3).astype(np.float32)
    i, j = np.meshgrid(np.arange(cells), np.arange(cells), indexing="ij")
    a, b = i * (cells + 1) + j, (i + 1) * (cells + 1) + j
    indices = np.concatenate([np.stack([a, b, b + 1], -1), np.stack([a, b + 1, a + 1], -1)], axis=-1)
    return positions, indices.reshape(-1, 3).astype(np.uint32)


def test_ids_are_zero_copy_views_with_a_zero_background(small_scene):
    r = ffraster.render(small_scene, aovs=True)
    for plane in ("object_id", "primitive_id"):
        array = getattr(r, plane)
        assert array.shape == (120, 160) and array.dtype == np.uint32, plane
        assert array.base is r and not array.flags.writeable, plane
        assert array.__array_interface__["data"][0] == r._address(plane), plane
    assert np.array_equal(r.object_id != 0, r.coverage)  # one object: id 1 where drawn
    assert set(np.unique(r.object_id)) == {0, 1}
    assert np.all(r.primitive_id[~r.coverage] == 0)


def test_ids_name_the_object_and_the_triangle_under_each_pixel():
    """Three numpy meshes hiding one another: at every covered pixel, the eye-space position
    lies in the triangle primitive_id of object object_id - 1 (whose vertices the test knows)."""
    meshes = [uv_sphere([0, 0, 0], 1.0), uv_sphere([0.7, -1.3, 0.2], 0.45), floor_grid(-1.0, 3.0, 9)]

    def scene_of(chosen):
        scene = ffraster.Scene()
        for k, (positions, indices) in enumerate(chosen):
            scene.add_mesh(ffraster.Mesh(positions, indices), name=f"mesh{k}", replace=(k == 0))
        scene.image.update(width=160, height=120)
        scene.camera.update(eye=[0.5, -5, 2], center=[0, 0, -0.2], up=[0, 0, 1])
        return scene

    scene = scene_of(meshes)
    r = ffraster.render(scene, aovs=True)
    big_sphere_alone = ffraster.render(scene_of(meshes[:1]), aovs=True)
    assert np.count_nonzero((big_sphere_alone.object_id == 1) & (r.object_id == 2)) > 100  # really hidden

    covered = r.object_id != 0
    assert np.array_equal(covered, r.coverage)
    assert np.all(r.primitive_id[~covered] == 0) and np.all(r.zbuffer[~covered] == BACKGROUND_Z)
    view = scene.camera.view_matrix
    for k, (positions, indices) in enumerate(meshes):
        mine = r.object_id == k + 1
        assert mine.sum() > 200, k  # every object is seen, and the spheres cover the floor
        triangles = r.primitive_id[mine]
        assert triangles.max() < len(indices)
        eye = (np.c_[positions.astype(np.float64), np.ones(len(positions))] @ view.T)[:, :3]
        a, b, c = (eye[indices[triangles, corner]] for corner in range(3))
        p = r.position[mine].astype(np.float64)
        normal = np.cross(b - a, c - a)
        area2 = np.einsum("ij,ij->i", normal, normal)
        # Barycentric coordinates of p in its triangle, and its distance from the plane.
        weights = [np.einsum("ij,ij->i", np.cross(w - v, p - v), normal) / area2 for v, w in ((b, c), (c, a), (a, b))]
        distance = np.abs(np.einsum("ij,ij->i", p - a, normal)) / np.sqrt(area2)
        assert distance.max() < 1e-4, k
        assert min(w.min() for w in weights) > -1e-3, k


def test_ids_of_reference_scene_12_match_each_object_drawn_alone():
    """Torus, plane and a glTF model: where object_id is k + 1, the full render has exactly the
    colour, depth and triangle of object k drawn alone, and object k is the nearest there."""
    scene = ffraster.Scene.from_file(REPO / "reference" / "12_three_objects.json")
    full = ffraster.render(scene, aovs=True)
    document = scene.to_dict()
    alone = [ffraster.render(ffraster.Scene.from_dict({**document, "objects": [entry]}), aovs=True)
             for entry in document["objects"]]
    assert np.array_equal(full.object_id == 0, np.all([a.zbuffer == BACKGROUND_Z for a in alone], axis=0))
    for k, drawn in enumerate(alone):
        mine = full.object_id == k + 1
        assert mine.sum() > 500, k
        assert np.all(drawn.object_id[mine] == 1)
        for plane in ("color", "zbuffer", "primitive_id", "normal"):
            assert np.array_equal(getattr(full, plane)[mine], getattr(drawn, plane)[mine]), (k, plane)
        for j, other in enumerate(alone):
            # GL_LESS: an earlier object wins ties, so a later one is strictly nearer.
            if j < k:
                assert np.all(full.zbuffer[mine] < other.zbuffer[mine]), (k, j)
            elif j > k:
                assert np.all(full.zbuffer[mine] <= other.zbuffer[mine]), (k, j)
