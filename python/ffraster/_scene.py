"""Scenes from Python: a thin, editable view over the scene format.

A Scene holds a checked native scene. Reading a field goes through the canonical JSON
(sceneToJson); writing one rebuilds the whole scene through the same strict parser as a scene
file, so an edit from Python is refused exactly as that value in a file would be, with a
SceneError naming the JSON path (``camera.fovy: 200 is not in (0, 180)``), and the scene is
left as it was.
"""

import json
import math
import os

from . import _core

SceneError = _core.SceneError


def _scene_error(path, message):
    """A SceneError as the native parser makes them: the message starts with the JSON path,
    which is also its .path."""
    error = SceneError(f"{path}: {message}")
    error.path = path
    return error


def _jsonable(value):
    """json.dumps' fallback: numpy arrays and scalars as plain lists and numbers."""
    if hasattr(value, "tolist"):
        return value.tolist()
    raise TypeError(f"{type(value).__name__} is not a scene value (numbers, lists, strings, bools)")


def _dumps(document):
    return json.dumps(document, default=_jsonable)


class Scene:
    """A scene, always valid. Build it with from_file, from_json or from_dict (or Scene() for
    the format's defaults, which draw the default torus as object 0; Scene.empty() for no
    objects); edit it through its sections (scene.camera.eye = ..., scene.lights[0]
    .diffuse = ..., scene.image.width = ...); to_dict() gives the canonical form."""

    __slots__ = ("_native", "_meshes", "_empty")

    def __init__(self, _native=None, _empty=False):
        self._native = _native if _native is not None else _core.parse_scene("{}")
        self._meshes = {}  # numpy meshes by the key their object's "file" holds
        # No objects: the scene format needs one, so _native holds a stand-in the empty scene
        # never shows (to_dict has no objects) and never draws (render refuses it).
        self._empty = _empty

    @classmethod
    def empty(cls):
        """A scene with no objects and the format's defaults for everything else (camera,
        lights, materials, image), to add meshes to: its first add_mesh is object 0. It
        cannot be rendered or written as JSON until it has an object."""
        return cls(_core.parse_scene("{}"), _empty=True)

    @classmethod
    def from_file(cls, path):
        return cls(_core.load_scene(os.fspath(path)))

    @classmethod
    def from_json(cls, text):
        return cls(_core.parse_scene(text))

    @classmethod
    def from_dict(cls, document):
        return cls(_core.parse_scene(_dumps(document)))

    def to_json(self):
        """Canonical JSON: every field, fixed key order, shortest floats. Raises SceneError for
        what the scene format cannot hold: no objects, or a numpy mesh (add_mesh), whose
        arrays live only in Python; write such a mesh with mesh.write_ply(path) and name the
        file instead: {"shape": "mesh", "file": path}."""
        if self._empty:
            raise _scene_error("objects", "the scene is empty (Scene.empty()), and the scene format needs at "
                               "least one object; add one with add_mesh or objects.append")
        for i, entry in enumerate(self.to_dict()["objects"]):
            if entry["shape"] == "mesh" and entry["file"] in self._meshes:
                raise _scene_error(f"objects[{i}]", "a numpy mesh (ffraster.Mesh, from add_mesh) is not representable "
                                   "in the scene format, whose mesh objects name model files; write it with "
                                   "mesh.write_ply(\"mesh.ply\") and use {\"shape\": \"mesh\", \"file\": \"mesh.ply\"} "
                                   "(Mesh.from_file reads it back with the same floats)")
        return self._native.to_json()

    def to_dict(self):
        document = json.loads(self._native.to_json())
        if self._empty:
            document["objects"] = []
        return document

    def copy(self):
        twin = Scene(_core.parse_scene(self._native.to_json()), _empty=self._empty)
        twin._meshes = dict(self._meshes)  # meshes are never modified: shared
        return twin

    def add_mesh(self, mesh, name=None, transform=None, material=None, back_material=None, color=None,
                 replace=False):
        """Adds `mesh` (an ffraster.Mesh) as an object: {"shape": "mesh"} whose "file" is the
        mesh's key ("numpy:<n>"; the arrays are not part of to_dict()). transform is the format's
        list of rotate/translate/scale ops, material a material dict, name its ID-pass name.
        replace=True makes it the scene's only object; on Scene.empty() the first mesh added is
        object 0 either way (Scene() starts with the default torus as object 0)."""
        key = f"numpy:{id(mesh):x}"
        entry = {"shape": "mesh", "file": key}
        for field, value in (("name", name), ("transform", transform), ("material", material),
                             ("back_material", back_material), ("color", color)):
            if value is not None:
                entry[field] = value
        if isinstance(entry.get("transform"), tuple):
            entry["transform"] = list(entry["transform"])
        def change(document):
            if replace:
                document["objects"] = [entry]
            else:
                document["objects"].append(entry)
        self.edit(change)
        if replace:
            self._meshes = {}
        self._meshes[key] = mesh
        return self.objects[len(self.objects) - 1]

    def edit(self, change):
        """Applies change(document) to the scene's dict and checks the result as a whole."""
        document = self.to_dict()
        change(document)
        if document.get("objects") == []:
            if "fit" in document["camera"]:
                raise _scene_error("camera.fit", "an empty scene has nothing to frame; add its objects first")
            native = _core.parse_scene(_dumps(dict(document, objects=[{}])))  # the stand-in object
        else:
            native = _core.parse_scene(_dumps(document))
        self._native, self._empty = native, document.get("objects") == []

    def _drawable(self):
        """The native scene to render; SceneError for an empty one."""
        if self._empty:
            raise _scene_error("objects", "the scene is empty (Scene.empty()): add an object (add_mesh) "
                               "before rendering")
        return self._native

    @property
    def objects(self):
        return Objects(self)

    def bounds(self):
        """The world-space axis-aligned box of every object's vertices (each after its
        ``transform``): ``(lo, hi)``, two numpy float64 arrays of shape (3,). The meshes are
        built or read to find it; the box is the one ``camera.fit`` frames (docs/scene-format.md)."""
        meshes, file_reader = self._native_meshes()
        return _core.scene_bounds(self._native, meshes, file_reader)

    def _native_meshes(self):
        """What the renderer needs for the mesh objects: the numpy meshes in use by key, and the
        file readers (model files, textures) when an object names a file or has a texture (they
        load the _io extension)."""
        objects = self.to_dict()["objects"]
        files = [o["file"] for o in objects if o["shape"] == "mesh"]
        meshes = {key: self._meshes[key]._native for key in files if key in self._meshes}
        readers = None
        if any(key not in self._meshes for key in files) or any("texture" in o for o in objects):
            from . import _io
            readers = (_io.mesh_file_reader(), _io.texture_file_reader())
        return meshes, readers

    @property
    def width(self):
        return self._native.width

    @property
    def height(self):
        return self._native.height

    @property
    def image(self):
        return Section(self, ("image",))

    @property
    def camera(self):
        from ._camera import Camera
        return Camera(self, ("camera",))

    @property
    def material(self):
        return Section(self, ("material",))

    @property
    def back_material(self):
        return Section(self, ("back_material",))

    @property
    def light_model(self):
        return Section(self, ("light_model",))

    @property
    def state(self):
        return Section(self, ("state",))


    @property
    def lights(self):
        return Lights(self)

    def __repr__(self):
        return f"ffraster.Scene({_dumps(self.to_dict())})"

    def __eq__(self, other):
        return isinstance(other, Scene) and other.to_dict() == self.to_dict()


def _lookup(document, path):
    for key in path:
        document = document[key]
    return document


class Section:
    """One JSON object of a scene (camera, image, a light, ...): attributes are its keys."""

    _optional = ()  # keys that may be absent: reading one gives None, setting None removes it

    def __init__(self, scene, path):
        object.__setattr__(self, "_scene", scene)
        object.__setattr__(self, "_path", path)

    def to_dict(self):
        return _lookup(self._scene.to_dict(), self._path)

    def __getattr__(self, name):
        if name.startswith("_"):
            raise AttributeError(name)
        values = self.to_dict()
        if name in values:
            return values[name]
        if name in self._optional:
            return None
        raise AttributeError(f"{'.'.join(map(str, self._path))} has no field {name!r}")

    def __setattr__(self, name, value):
        self.update(**{name: value})

    def update(self, **fields):
        """Sets several fields at once (e.g. near and far), checked together."""
        def change(document):
            section = _lookup(document, self._path)
            self._apply(section, fields)
        self._scene.edit(change)

    def _apply(self, section, fields):
        for name, value in fields.items():
            if value is None:
                section.pop(name, None)
            else:
                section[name] = value

    def __dir__(self):
        return sorted(set(self.to_dict()) | set(self._optional) | set(type(self).__dict__))

    def __repr__(self):
        return f"<{'.'.join(map(str, self._path))} {json.dumps(self.to_dict())}>"


class Lights:
    """scene.lights: a list view; lights[i] is an editable Section, append takes a dict."""

    _key = "lights"

    def __init__(self, scene):
        self._scene = scene

    def __len__(self):
        return len(self._scene.to_dict()[self._key])

    def __getitem__(self, index):
        count = len(self)
        if not -count <= index < count:
            raise IndexError(f"{self._key}[{index}]: the scene has {count} {self._key}")
        return Section(self._scene, (self._key, index % count))

    def __iter__(self):
        return (self[i] for i in range(len(self)))

    def __setitem__(self, index, entry):
        self._scene.edit(lambda d: d[self._key].__setitem__(index, dict(entry)))

    def __delitem__(self, index):
        self._scene.edit(lambda d: d[self._key].__delitem__(index))

    def append(self, entry=None, **fields):
        entry = dict(entry or {}, **fields)
        self._scene.edit(lambda d: d[self._key].append(entry))

    def clear(self):
        self._scene.edit(lambda d: d[self._key].clear())

    def __repr__(self):
        return f"<{self._key} {json.dumps(self._scene.to_dict()[self._key])}>"


class Objects(Lights):
    """scene.objects: the objects drawn in order (objects[i] is an editable Section)."""

    _key = "objects"
