#!/usr/bin/python3
"""The Python module's costs: `import ffraster`, and an HD frame from Python against the tool.

    /usr/bin/python3 bench/python_speed.py [--rounds 5] [--frames 20]

import: `import ffraster` timed inside a fresh /usr/bin/python3 (perf_counter around the
import statement), minimum over the rounds; and the whole process (`python3 -c "import
ffraster"` minus `python3 -c pass`).
frame: Renderer.render() of bench/hd_262k.json (the mesh built once, a framebuffer reused:
clear + draw, what `ffraster bench` times), median over --frames, against `ffraster bench
--frames N` in the same round; the rounds alternate the two and the minima are compared,
because the machine is shared. Prints one JSON line.
"""

import argparse
import json
import os
import pathlib
import statistics
import subprocess
import sys
import time

REPO = pathlib.Path(__file__).resolve().parents[1]
PYTHONPATH = str(REPO / "build" / "python")


def wall_ms(command, env):
    start = time.perf_counter()
    subprocess.run(command, check=True, env=env, stdout=subprocess.DEVNULL)
    return (time.perf_counter() - start) * 1e3


def import_ms(rounds):
    env = dict(os.environ, PYTHONPATH=PYTHONPATH)
    timed = "import time; t = time.perf_counter(); import ffraster; print((time.perf_counter() - t) * 1e3)"
    inside = min(float(subprocess.run([sys.executable, "-c", timed], env=env, check=True, capture_output=True,
                                      text=True).stdout) for _ in range(rounds))
    bare = min(wall_ms([sys.executable, "-c", "pass"], env) for _ in range(rounds))
    full = min(wall_ms([sys.executable, "-c", "import ffraster"], env) for _ in range(rounds))
    return inside, full - bare


def python_frame_ms(scene_path, frames, threads):
    program = f"""
import statistics, time, ffraster
renderer = ffraster.Renderer(ffraster.Scene.from_file({str(scene_path)!r}), threads={threads})
renderer.render()
times = []
for _ in range({frames}):
    start = time.perf_counter()
    renderer.render()
    times.append((time.perf_counter() - start) * 1e3)
print(statistics.median(times))
"""
    env = dict(os.environ, PYTHONPATH=PYTHONPATH)
    out = subprocess.run([sys.executable, "-c", program], check=True, env=env, capture_output=True, text=True)
    return float(out.stdout)


def tool_frame_ms(tool, scene_path, frames, threads):
    out = subprocess.run([tool, "bench", str(scene_path), "--frames", str(frames), "--threads", str(threads)],
                         check=True, capture_output=True, text=True)
    return json.loads(out.stdout)["median_frame_ms"]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--frames", type=int, default=20)
    parser.add_argument("--threads", type=int, default=os.cpu_count())
    parser.add_argument("--scene", default=str(REPO / "bench" / "hd_262k.json"))
    parser.add_argument("--tool", default=str(REPO / "build" / "ffraster"))
    args = parser.parse_args()
    imported, process = import_ms(args.rounds)
    python_ms, tool_ms = [], []
    for _ in range(args.rounds):
        python_ms.append(python_frame_ms(args.scene, args.frames, args.threads))
        tool_ms.append(tool_frame_ms(args.tool, args.scene, args.frames, args.threads))
    print(json.dumps({
        "import_ms": round(imported, 1), "import_process_ms": round(process, 1),
        "scene": os.path.relpath(args.scene, REPO), "threads": args.threads,
        "python_frame_ms_min": round(min(python_ms), 3), "tool_frame_ms_min": round(min(tool_ms), 3),
        "python_over_tool": round(min(python_ms) / min(tool_ms), 4),
        "python_frame_ms_rounds": [round(x, 2) for x in python_ms],
        "tool_frame_ms_rounds": [round(x, 2) for x in tool_ms],
    }))


if __name__ == "__main__":
    main()
