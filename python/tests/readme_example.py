"""Runs the README's Python example exactly as the README writes it, and checks what it saved.

CTest runs this as the test python_readme_example (python/CMakeLists.txt):

    readme_example.py --readme README.md --build BUILD_DIR

It takes the ```sh blocks of the README's "## Python" section and runs them with bash, in a
temporary directory that looks like a fresh clone after `bash tools/setup.sh`: every entry of
the source tree linked in, `build` linked to the build directory, and no PYTHONPATH (or other
FFRASTER_ variable) inherited, so the commands work only if they say what they need. The files
the example saves must be there afterwards (depth.npy, normal.npy, depth.png, normal.png) and
decode: the arrays with numpy, the PNGs with ffraster.read_image (the tool's reader).
"""

import argparse
import os
import pathlib
import re
import subprocess
import sys
import tempfile

import numpy as np

EXPECTED_FILES = {"depth.npy", "normal.npy", "depth.png", "normal.png"}


def fail(message):
    print(f"readme_example: {message}", file=sys.stderr)
    sys.exit(1)


SETUP = "bash tools/setup.sh"


def readme_commands(readme):
    """The ```sh blocks of the README's "## Python" section, in order; a leading
    `bash tools/setup.sh &&` is dropped (CTest runs after the set-up, in its build)."""
    section = re.search(r"^## Python\n(.*?)(?=^## |\Z)", readme.read_text(), re.S | re.M)
    if section is None:
        fail(f"{readme}: no '## Python' section")
    blocks = re.findall(r"^```sh\n(.*?)^```", section.group(1), re.S | re.M)
    if not blocks:
        fail(f"{readme}: the '## Python' section has no ```sh block")
    return [re.sub(rf"^{re.escape(SETUP)}( &&|\n)", "", block, flags=re.M) for block in blocks]


def fresh_clone_view(source, build, into):
    """Links every top-level entry of the source tree into `into`, and `build` to the build."""
    for entry in source.iterdir():
        if entry.name not in (".git", "build"):
            (into / entry.name).symlink_to(entry)
    (into / "build").symlink_to(build)


def clean_environment():
    return {name: value for name, value in os.environ.items()
            if name != "PYTHONPATH" and not name.startswith("FFRASTER_")}


def check_outputs(directory, build):
    sys.path.insert(0, str(build / "python"))
    import ffraster  # the build's, only to decode the PNGs

    made = {p.name for p in directory.iterdir() if not p.is_symlink()}
    if not EXPECTED_FILES <= made:
        fail(f"the example did not save {sorted(EXPECTED_FILES - made)} (it saved {sorted(made)})")
    depth = np.load(directory / "depth.npy")
    normal = np.load(directory / "normal.npy")
    if depth.shape != (480, 640) or depth.dtype != np.float32:
        fail(f"depth.npy: {depth.shape} {depth.dtype}, expected (480, 640) float32")
    if normal.shape != (480, 640, 3) or normal.dtype != np.float32:
        fail(f"normal.npy: {normal.shape} {normal.dtype}, expected (480, 640, 3) float32")
    if not np.isfinite(depth).any() or np.isfinite(depth).all():
        fail("depth.npy: expected the sphere (finite depth) on a background (+inf)")
    for name in ("depth.png", "normal.png"):
        image = ffraster.read_image(directory / name)
        if image.shape != (480, 640, 4) or not image[..., :3].any():
            fail(f"{name}: decoded as {image.shape}, {'all black' if not image.any() else ''}")
    print(f"readme_example: saved and decoded {sorted(EXPECTED_FILES)}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--readme", type=pathlib.Path, required=True)
    parser.add_argument("--build", type=pathlib.Path, required=True)
    args = parser.parse_args()
    readme = args.readme.resolve()
    with tempfile.TemporaryDirectory(prefix="ffraster_readme_example_") as temp:
        directory = pathlib.Path(temp)
        fresh_clone_view(readme.parent, args.build.resolve(), directory)
        for block in readme_commands(readme):
            print(f"readme_example: running in {directory}:\n{block}", flush=True)
            run = subprocess.run(["bash", "-euo", "pipefail", "-c", block], cwd=directory,
                                 env=clean_environment(), timeout=600)
            if run.returncode != 0:
                fail(f"the README's commands exited with status {run.returncode}")
        check_outputs(directory, args.build.resolve())


if __name__ == "__main__":
    main()
