#!/usr/bin/python3
"""The Python module's costs: `import ffraster`, and an HD frame from Python against the tool.

    /usr/bin/python3 bench/python_speed.py [--rounds 7] [--frames 20] [--json]

import: `import ffraster` timed inside a fresh /usr/bin/python3 (perf_counter around the
import statement), minimum over the rounds; the whole process (`python3 -c "import ffraster"`
minus `python3 -c pass`, minima); and which of OpenImageIO, OpenEXR and Assimp that process
has mapped after the import (read from its /proc/self/maps; the target is none).
frame: Renderer.render() of bench/hd_262k.json (the mesh built once, the framebuffer reused:
clear + draw, what `ffraster bench` times, plus wrapping the result), median over --frames
after one warm-up, against `ffraster bench --frames N` (its median frame). Each round runs
both, in alternating order, and the minima of the rounds' medians are compared, because the
machine is shared. The load average before and after is printed with the figures.

Prints a Markdown table for docs/python.md (with --json, one JSON line instead); with
--update docs/python.md, also puts it between that file's python-speed markers.
"""

import argparse
import json
import os
import pathlib
import platform
import subprocess
import sys
import time

REPO = pathlib.Path(__file__).resolve().parents[1]
PYTHONPATH = str(REPO / "build" / "python")
IMPORT_TARGET_MS = 100.0
FRAME_TARGET_RATIO = 1.05
HEAVY_LIBRARIES = {"OpenImageIO": "libOpenImageIO", "OpenEXR": "libOpenEXR", "Assimp": "libassimp"}


def cpu_model():
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.machine()


def environment():
    return dict(os.environ, PYTHONPATH=PYTHONPATH)


def wall_ms(command):
    start = time.perf_counter()
    subprocess.run(command, check=True, env=environment(), stdout=subprocess.DEVNULL)
    return (time.perf_counter() - start) * 1e3


def timed_import():
    """(ms inside the interpreter, the heavy libraries mapped after the import) of one fresh process."""
    program = ("import time; t = time.perf_counter(); import ffraster; ms = (time.perf_counter() - t) * 1e3\n"
               "print(ms); print(open('/proc/self/maps').read())")
    out = subprocess.run([sys.executable, "-c", program], env=environment(), check=True, capture_output=True,
                         text=True).stdout
    ms, maps = out.split("\n", 1)
    return float(ms), sorted(name for name, library in HEAVY_LIBRARIES.items() if library in maps)


def python_frame_ms(scene_path, frames, threads):
    """(median frame, median frame with a camera edit before it) from Python, in ms."""
    program = f"""
import statistics, time, ffraster
renderer = ffraster.Renderer(ffraster.Scene.from_file({str(scene_path)!r}), threads={threads})
renderer.render()
eye = list(renderer.camera.eye)
def median_ms(edit):
    times = []
    for _ in range({frames}):
        start = time.perf_counter()
        if edit:
            renderer.camera.eye = eye  # the same camera: the edit's cost, the same pixels
        renderer.render()
        times.append((time.perf_counter() - start) * 1e3)
    return statistics.median(times)
print(median_ms(False), median_ms(True))
"""
    out = subprocess.run([sys.executable, "-c", program], check=True, env=environment(), capture_output=True,
                         text=True)
    plain, edited = out.stdout.split()
    return float(plain), float(edited)


def tool_frame_ms(tool, scene_path, frames, threads):
    out = subprocess.run([tool, "bench", str(scene_path), "--frames", str(frames), "--threads", str(threads)],
                         check=True, capture_output=True, text=True)
    return json.loads(out.stdout)["median_frame_ms"]


def measure(args):
    load_before = os.getloadavg()
    imports, mapped = [], set()
    bare, whole = [], []
    python_ms, edited_ms, tool_ms = [], [], []
    for k in range(args.rounds):
        ms, heavy = timed_import()
        imports.append(ms)
        mapped.update(heavy)
        bare.append(wall_ms([sys.executable, "-c", "pass"]))
        whole.append(wall_ms([sys.executable, "-c", "import ffraster"]))
        def python_run():
            plain, edited = python_frame_ms(args.scene, args.frames, args.threads)
            python_ms.append(plain)
            edited_ms.append(edited)

        frame_runs = [python_run,
                      lambda: tool_ms.append(tool_frame_ms(args.tool, args.scene, args.frames, args.threads))]
        for run in frame_runs if k % 2 == 0 else reversed(frame_runs):  # alternate who goes first
            run()
    return {
        "commit": subprocess.run(["git", "-C", str(REPO), "rev-parse", "--short", "HEAD"], capture_output=True,
                                 text=True).stdout.strip(),
        "cpus": os.cpu_count(), "cpu": cpu_model(),
        "load_before": [round(x, 1) for x in load_before], "load_after": [round(x, 1) for x in os.getloadavg()],
        "rounds": args.rounds, "frames": args.frames, "threads": args.threads,
        "scene": os.path.relpath(args.scene, REPO),
        "import_ms_min": round(min(imports), 1), "import_ms_rounds": [round(x, 1) for x in imports],
        "import_process_ms": round(min(whole) - min(bare), 1),
        "mapped_after_import": sorted(mapped),
        "python_frame_ms_min": round(min(python_ms), 2), "tool_frame_ms_min": round(min(tool_ms), 2),
        "python_over_tool": round(min(python_ms) / min(tool_ms), 4),
        "python_camera_edit_frame_ms_min": round(min(edited_ms), 2),
        "python_frame_ms_rounds": [round(x, 2) for x in python_ms],
        "tool_frame_ms_rounds": [round(x, 2) for x in tool_ms],
    }


def verdict(met):
    return "met" if met else "**not met**"


def table(r):
    ratio = r["python_over_tool"]
    mapped = ", ".join(r["mapped_after_import"]) or "none"
    lines = [
        "| measure | target | measured |",
        "|---|---|---|",
        f"| `import ffraster` (in a fresh `/usr/bin/python3`, min of {r['rounds']}) | ≤ {IMPORT_TARGET_MS:.0f} ms "
        f"| {r['import_ms_min']} ms ({verdict(r['import_ms_min'] <= IMPORT_TARGET_MS)}) |",
        f"| whole process: `python3 -c \"import ffraster\"` − `python3 -c pass` | — | {r['import_process_ms']} ms |",
        f"| OpenImageIO, OpenEXR, Assimp mapped after the import | none | {mapped} "
        f"({verdict(not r['mapped_after_import'])}) |",
        f"| {r['scene']} frame, `Renderer.render()` from Python (min of {r['rounds']} round medians) "
        f"| ≤ tool + {(FRAME_TARGET_RATIO - 1) * 100:.0f} % | {r['python_frame_ms_min']} ms |",
        f"| the same frame, `ffraster bench --frames {r['frames']}` | — | {r['tool_frame_ms_min']} ms |",
        f"| Python / tool | ≤ {FRAME_TARGET_RATIO} | {ratio:.3f} ({verdict(ratio <= FRAME_TARGET_RATIO)}) |",
        f"| the Python frame with a camera edit before it (`renderer.camera.eye = ...`) | — "
        f"| {r['python_camera_edit_frame_ms_min']} ms |",
        "",
        f"`bench/python_speed.py` at {r['commit']}: {r['rounds']} rounds alternating Python and the tool, "
        f"{r['frames']} frames each after a warm-up, {r['threads']} threads, {r['cpus']} CPUs ({r['cpu']}); "
        f"load average {r['load_before'][0]} before, {r['load_after'][0]} after. "
        f"Round medians, Python: {', '.join(map(str, r['python_frame_ms_rounds']))} ms; "
        f"tool: {', '.join(map(str, r['tool_frame_ms_rounds']))} ms.",
    ]
    return "\n".join(lines)


BEGIN, END = "<!-- python-speed:begin -->", "<!-- python-speed:end -->"


def check_markers(text, path):
    if text.count(BEGIN) != 1 or text.count(END) != 1 or text.index(BEGIN) > text.index(END):
        sys.exit(f"python_speed: {path}: expected one {BEGIN} ... {END} pair")


def update_document(path, new_table):
    text = path.read_text()
    check_markers(text, path)
    before, rest = text.split(BEGIN)
    after = rest.split(END)[1]
    temporary = path.with_name(path.name + ".tmp")
    temporary.write_text(f"{before}{BEGIN}\n{new_table}\n{END}{after}")
    temporary.replace(path)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--rounds", type=int, default=7)
    parser.add_argument("--frames", type=int, default=20)
    parser.add_argument("--threads", type=int, default=os.cpu_count())
    parser.add_argument("--scene", default=str(REPO / "bench" / "hd_262k.json"))
    parser.add_argument("--tool", default=str(REPO / "build" / "ffraster"))
    parser.add_argument("--json", action="store_true", help="one JSON line instead of the table")
    parser.add_argument("--update", type=pathlib.Path, help="replace the table between the python-speed markers")
    args = parser.parse_args()
    if args.update:
        check_markers(args.update.read_text(), args.update)  # before measuring, not after
    result = measure(args)
    print(json.dumps(result) if args.json else table(result))
    if args.update:
        update_document(args.update, table(result))


if __name__ == "__main__":
    main()
