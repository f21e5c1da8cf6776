#!/usr/bin/python3
"""Soak: a long-lived Python process that keeps changing resolution, scene and AOVs, and the
memory it holds.

    PYTHONPATH=build/python /usr/bin/python3 bench/soak.py            # 2,000 renders
    PYTHONPATH=build/python /usr/bin/python3 bench/soak.py --calls 200 # a shorter run

A cycle renders every combination of 5 resolutions (320x240 to 3840x2160), 2 scenes (the
default bumpy torus and glTF2's 2CylinderEngine.glb, 121K triangles) and AOVs off and on,
`--frames` renders each through one `ffraster.Renderer` (the camera turning), the Renderer
dropped before the next one is made: 100 renders a cycle by default. Each cycle's peak RSS
(VmHWM, reset at the cycle's start through /proc/self/clear_refs) and final RSS (VmRSS after
the cycle) are recorded. A single frame's need is the peak RSS of a fresh process doing only
one 4K combination (each is measured; the largest counts). Then the same loop runs from 4
Python threads at once, each thread's renders hashed (every plane of each result), and
compared with one thread's hashes.

Passes when the last cycle's final RSS is within 10 % of the first cycle's, every cycle's
peak is under the largest single frame's need + 64 MiB, and the threads' hashes equal the
single thread's. Prints one line per cycle and a summary (--json FILE: all figures).
"""

import argparse
import hashlib
import json
import math
import os
import pathlib
import platform
import subprocess
import sys
import threading
import time

REPO = pathlib.Path(__file__).resolve().parents[1]
RESOLUTIONS = [(320, 240), (640, 480), (1280, 720), (1920, 1080), (3840, 2160)]
ENGINE_SCENE = REPO / "tests" / "conformance" / "mesh_gltf_engine.json"
PLANES = ("color", "zbuffer", "normal", "position", "uv", "object_id", "primitive_id")
MiB = 1 << 20


def import_ffraster():
    build = pathlib.Path(os.environ.get("FFRASTER_BUILD_DIR", REPO / "build"))
    sys.path.insert(0, str(build / "python"))
    import ffraster
    return ffraster


ffraster = import_ffraster()


def machine():
    with open("/proc/cpuinfo") as cpuinfo:
        model = next((line.split(":", 1)[1].strip() for line in cpuinfo if line.startswith("model name")),
                     platform.machine())
    return f"{model}, {os.cpu_count()} CPUs"


def status_kib(field):
    with open("/proc/self/status") as status:
        for line in status:
            if line.startswith(field + ":"):
                return int(line.split()[1])
    raise RuntimeError(f"no {field} in /proc/self/status")


def reset_peak():
    with open("/proc/self/clear_refs", "w") as clear_refs:
        clear_refs.write("5")  # resets VmHWM to the current RSS


def scenes():
    torus = ffraster.Scene.from_file(REPO / "reference" / "default_scene.json")
    engine = ffraster.Scene.from_file(ENGINE_SCENE)
    return [("torus", torus, 4.0, 2.2), ("engine", engine, 900.0, 380.0)]


def combinations():
    """(scene name, scene, orbit radius, eye height, width, height, aovs) in cycle order."""
    return [(name, scene, radius, height, w, h, aovs)
            for name, scene, radius, height in scenes()
            for aovs in (False, True)
            for w, h in RESOLUTIONS]


def digest(result, aovs):
    h = hashlib.blake2b(digest_size=16)
    for plane in PLANES if aovs else PLANES[:2]:
        h.update(memoryview(getattr(result, plane)).cast("B"))
    return h.hexdigest()


def render_combination(combination, frames, hashes=None):
    name, scene, radius, height, width, image_height, aovs = combination
    scene = scene.copy()
    scene.image.update(width=width, height=image_height)
    renderer = ffraster.Renderer(scene, aovs=aovs)
    for k in range(frames):
        angle = 2 * math.pi * k / frames
        renderer.camera.eye = [radius * math.sin(angle), -radius * math.cos(angle), height] if name == "torus" \
            else [radius * math.sin(angle + 0.6), height, radius * math.cos(angle + 0.6)]
        result = renderer.render()
        if hashes is not None:
            hashes.append(digest(result, aovs))
        del result


def run_cycle(frames, hashes=None):
    for combination in combinations():
        render_combination(combination, frames, hashes)


def single_frame_need(frames):
    """Peak RSS (bytes) of a fresh process rendering each 4K combination alone: the largest."""
    needs = {}
    for index, combination in enumerate(combinations()):
        if combination[4:6] != RESOLUTIONS[-1]:
            continue
        out = subprocess.run([sys.executable, __file__, "--only", str(index), "--frames", str(frames)],
                             check=True, capture_output=True, text=True).stdout
        needs[f"{combination[0]} {combination[4]}x{combination[5]} aovs={combination[6]}"] = int(out) * 1024
    return needs


def thread_check(frames, cycles, threads):
    """Hashes of `cycles` cycles from one thread, then from `threads` threads at once."""
    single = []
    for _ in range(cycles):
        run_cycle(frames, single)
    results = [[] for _ in range(threads)]
    errors = []

    def work(hashes):
        try:
            for _ in range(cycles):
                run_cycle(frames, hashes)
        except Exception as error:  # reported below; a thread's exception is otherwise lost
            errors.append(error)

    workers = [threading.Thread(target=work, args=(hashes,)) for hashes in results]
    for worker in workers:
        worker.start()
    for worker in workers:
        worker.join()
    if errors:
        raise errors[0]
    return single, results


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--calls", type=int, default=2000, help="renders in the memory loop (default 2000)")
    parser.add_argument("--frames", type=int, default=5, help="renders per Renderer (default 5)")
    parser.add_argument("--thread-cycles", type=int, default=1,
                        help="cycles in the 4-thread check (default 1; 0: no thread check)")
    parser.add_argument("--threads", type=int, default=4, help="Python threads in the thread check (default 4)")
    parser.add_argument("--json", help="write every figure to this file")
    parser.add_argument("--only", type=int, help=argparse.SUPPRESS)  # one combination: print VmHWM (KiB)
    args = parser.parse_args()

    if args.only is not None:
        render_combination(combinations()[args.only], args.frames)
        print(status_kib("VmHWM"))
        return 0

    per_cycle = len(combinations()) * args.frames
    cycles = max(1, args.calls // per_cycle)
    print(f"soak: {cycles} cycles of {per_cycle} renders ({len(combinations())} combinations x {args.frames})")
    started = time.monotonic()
    rows = []
    for cycle in range(cycles):
        reset_peak()
        begin = time.monotonic()
        run_cycle(args.frames)
        rows.append({"cycle": cycle + 1, "peak_mib": status_kib("VmHWM") / 1024,
                     "final_mib": status_kib("VmRSS") / 1024, "seconds": time.monotonic() - begin})
        print("cycle {cycle:4d}: peak {peak_mib:7.1f} MiB, final {final_mib:7.1f} MiB, {seconds:5.1f} s".format(**rows[-1]),
              flush=True)
    loop_seconds = time.monotonic() - started

    needs = single_frame_need(args.frames)
    need = max(needs.values())
    begin = time.monotonic()
    single, threaded = thread_check(args.frames, args.thread_cycles, args.threads) if args.thread_cycles > 0 else ([], [])
    thread_seconds = time.monotonic() - begin
    same_bytes = all(hashes == single for hashes in threaded) if args.thread_cycles > 0 else None

    first, last = rows[0]["final_mib"], rows[-1]["final_mib"]
    drift = (last - first) / first
    peak = max(row["peak_mib"] for row in rows)
    checks = {
        "final RSS of the last cycle within 10 % of the first": abs(drift) <= 0.10,
        "every cycle's peak under the largest single frame's need + 64 MiB": peak * MiB < need + 64 * MiB,
    }
    if same_bytes is not None:
        checks[f"{args.threads} threads give the same bytes as one"] = same_bytes
    print(f"soak: {cycles * per_cycle} renders in {loop_seconds:.0f} s")
    print(f"soak: final RSS first cycle {first:.1f} MiB, last {last:.1f} MiB ({100 * drift:+.1f} %)")
    for what, bytes_ in needs.items():
        print(f"soak: a fresh process doing only {what}: peak {bytes_ / MiB:.1f} MiB")
    print(f"soak: peak over all cycles {peak:.1f} MiB, bound {need / MiB + 64:.1f} MiB")
    if same_bytes is not None:
        print(f"soak: thread check: {len(single)} renders from 1 thread, then from {args.threads} at once "
              f"({thread_seconds:.0f} s): {'same' if same_bytes else 'DIFFERENT'} hashes")
    for what, ok in checks.items():
        print(f"soak: {'ok  ' if ok else 'FAIL'} {what}")
    if args.json:
        pathlib.Path(args.json).write_text(json.dumps({
            "machine": machine(),
            "cycles": rows, "single_frame_need_mib": {k: v / MiB for k, v in needs.items()},
            "loop_seconds": loop_seconds, "thread_seconds": thread_seconds, "same_bytes": same_bytes,
            "checks": checks}, indent=1) + "\n")
    return 0 if all(checks.values()) else 1


if __name__ == "__main__":
    sys.exit(main())
