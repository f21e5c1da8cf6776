"""Files through the tool's writers, and what importing the module loads."""

import glob
import os
import shutil
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import ffraster


def test_write_png_reads_back(small_scene, tmp_path):
    r = ffraster.render(small_scene)
    path = tmp_path / "out.png"
    r.write_png(path)
    assert np.array_equal(ffraster.read_image(path), r.color)
    assert [p.name for p in tmp_path.iterdir()] == ["out.png"]  # no temporary left


def test_write_errors(small_scene, tmp_path):
    r = ffraster.render(small_scene)
    with pytest.raises(ValueError, match=r"\.png"):
        r.write_png(tmp_path / "out.jpg")
    with pytest.raises(ffraster.ImageFileError, match="does not exist"):
        r.write_png(tmp_path / "missing" / "out.png")
    with pytest.raises(ValueError, match="aovs=True"):
        r.write_aovs(tmp_path / "aovs.exr")
    with_aovs = ffraster.render(small_scene, aovs=True)
    with pytest.raises(ValueError, match="normal_space"):
        with_aovs.write_aovs(tmp_path / "aovs.exr", normal_space="object")
    with pytest.raises(ffraster.ImageFileError, match=r"\.exr"):
        with_aovs.write_aovs(tmp_path / "aovs.png")
    assert list(tmp_path.iterdir()) == []


def test_write_aovs_matches_the_tool(small_scene, tmp_path):
    import shutil
    if shutil.which("exrheader") is None:
        pytest.skip("exrheader (openexr) not installed")
    r = ffraster.render(small_scene, aovs=True)
    path = tmp_path / "aovs.exr"
    r.write_aovs(path, compression="piz")
    header = subprocess.run(["exrheader", str(path)], capture_output=True, text=True, check=True).stdout
    for channel in ("N.X,", "Z,", "depth.window,", "P.Z,", "uv.V,"):
        assert f"    {channel} 32-bit floating-point" in header, channel
    assert "piz" in header
    assert '"width":160' in header  # the scene as drawn


def test_write_png_takes_grey_and_floats(tmp_path):
    grey = np.arange(12, dtype=np.uint8).reshape(3, 4) * 20
    ffraster.write_png(tmp_path / "grey.png", grey)
    back = ffraster.read_image(tmp_path / "grey.png")
    assert np.array_equal(back[..., 0], grey) and np.array_equal(back[..., 2], grey)
    assert (back[..., 3] == 255).all()
    # floor(clip(x, 0, 1) * 255 + 0.5): half up, clamped.
    values = np.array([[-0.5, 0.0, 0.5 / 255, 1.5 / 255, 0.5, 1.0, 7.0]])
    expected = np.array([[0, 0, 1, 2, 128, 255, 255]], np.uint8)
    for dtype in (np.float64, np.float32):
        ffraster.write_png(tmp_path / "f.png", values.astype(dtype))
        assert np.array_equal(ffraster.read_image(tmp_path / "f.png")[..., 1], expected), dtype
    rgba = np.zeros((2, 2, 4), np.float32)
    rgba[..., 3] = 0.25
    ffraster.write_png(tmp_path / "rgba.png", rgba)
    assert (ffraster.read_image(tmp_path / "rgba.png")[..., 3] == 64).all()
    with pytest.raises(ValueError, match=r"pixel \(1, 0\) is NaN"):
        ffraster.write_png(tmp_path / "nan.png", np.array([[0.0, np.nan]]))
    with pytest.raises(ValueError, match="dtype int64"):
        ffraster.write_png(tmp_path / "int.png", np.zeros((2, 2), np.int64))
    with pytest.raises(ValueError, match="shape"):
        ffraster.write_png(tmp_path / "two.png", np.zeros((2, 2, 2), np.uint8))
    assert not (tmp_path / "nan.png").exists()


def test_pngs_say_srgb_and_exr_beauty_is_linear(small_scene, tmp_path):
    r = ffraster.render(small_scene, aovs=True)
    r.write_png(tmp_path / "out.png")
    data = (tmp_path / "out.png").read_bytes()
    assert data[33:46] == b"\0\0\0\x01sRGB\0\xae\xce\x1c\xe9"  # right after IHDR, perceptual
    if shutil.which("exrheader") is None:
        pytest.skip("exrheader (openexr) not installed")
    for beauty, space in (("linear", "lin_rec709"), ("display", "sRGB")):
        path = tmp_path / f"{beauty}.exr"
        r.write_aovs(path, beauty=beauty)
        header = subprocess.run(["exrheader", str(path)], capture_output=True, text=True, check=True).stdout
        assert f'oiio:ColorSpace (type string): "{space}"' in header
        assert ("chromaticities (type chromaticities)" in header) == (beauty == "linear")
    with pytest.raises(ValueError, match="beauty"):
        r.write_aovs(tmp_path / "x.exr", beauty="srgb")


def loaded_libraries(code):
    """The shared objects mapped after running `code` in a fresh interpreter."""
    program = textwrap.dedent(code) + "\nprint(open('/proc/self/maps').read())"
    env = dict(os.environ)
    result = subprocess.run([sys.executable, "-c", program], capture_output=True, text=True, env=env, check=True)
    return result.stdout


HEAVY_LIBRARIES = ("libOpenImageIO", "libOpenEXR", "libassimp")


def test_import_maps_no_image_or_model_library():
    maps = loaded_libraries("import ffraster")
    assert "_core" in maps
    for library in HEAVY_LIBRARIES + ("_io.",):
        assert library not in maps, library


def test_import_and_render_load_no_image_library(tmp_path):
    scene = os.path.join(os.path.dirname(__file__), "..", "..", "reference", "04_torus_smooth.json")
    maps = loaded_libraries(f"""
        import ffraster
        r = ffraster.render(ffraster.Scene.from_file({scene!r}), aovs=True)
        r.depth, r.normal, r.object_id
    """)
    assert "_core" in maps
    for library in HEAVY_LIBRARIES + ("_io.",):
        assert library not in maps, library
    # The check can fail: writing a file loads the writers.
    maps = loaded_libraries(f"""
        import ffraster
        ffraster.render(ffraster.Scene.from_file({scene!r})).write_png({str(tmp_path / 'a.png')!r})
    """)
    assert "_io." in maps and "libOpenEXR" in maps  # _io links OpenEXR
    assert "libassimp" not in maps  # opened by io/mesh_file.cpp only when a model file is read
    # OpenImageIO is loaded later still (only for formats other than PNG and EXR): its name at
    # least is the one installed.
    assert glob.glob("/usr/lib/*/libOpenImageIO.so*")
