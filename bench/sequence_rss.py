#!/usr/bin/python3
"""The resident set of a long `ffraster render` sequence, sampled while it runs.

    /usr/bin/python3 bench/sequence_rss.py --frames 1000 [--tool build/ffraster] [--scene bench/hd_262k.json]

Renders an HD turntable with AOVs (`--frames 1-N --orbit 360 --aovs out.####.exr -o
out.####.png`) into a temporary folder, reads the process's VmRSS from /proc/PID/status
every `--interval` seconds together with the number of frames finished so far (files
renamed into place), and deletes finished frames as it goes (the disk holds a few at a
time; the folder is removed at the end). Prints the samples at each tenth of the run and
the RSS once 100 frames and once all but the last were finished; passes when those two are
within 5 % (--json FILE: every sample).
"""

import argparse
import json
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile
import time

REPO = pathlib.Path(__file__).resolve().parents[1]


def rss_kib(pid):
    try:
        with open(f"/proc/{pid}/status") as status:
            for line in status:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1])
    except FileNotFoundError:
        pass
    return None


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--tool", default=str(REPO / "build" / "ffraster"))
    parser.add_argument("--scene", default=str(REPO / "bench" / "hd_262k.json"))
    parser.add_argument("--frames", type=int, default=1000)
    parser.add_argument("--interval", type=float, default=1.0)
    parser.add_argument("--dir", help="parent of the temporary output folder (default: the system's)")
    parser.add_argument("--json", help="write every sample to this file")
    args = parser.parse_args()

    out = pathlib.Path(tempfile.mkdtemp(prefix="ffraster-sequence-", dir=args.dir))
    command = [args.tool, "render", args.scene, "--frames", f"1-{args.frames}", "--orbit", "360",
               "--aovs", str(out / "out.####.exr"), "-o", str(out / "out.####.png"), "-q"]
    samples = []  # (seconds, frames finished, VmRSS KiB)
    finished = 0
    started = time.monotonic()
    try:
        process = subprocess.Popen(command)
        while process.poll() is None:
            time.sleep(args.interval)
            rss = rss_kib(process.pid)
            for png in out.glob("out.*.png"):  # a frame is finished when its PNG is in place
                exr = png.with_suffix(".exr")
                if exr.exists():
                    finished += 1
                    png.unlink()
                    exr.unlink()
            if rss is not None:
                samples.append((time.monotonic() - started, finished, rss))
        status = process.wait()
    finally:
        shutil.rmtree(out, ignore_errors=True)
    if status != 0:
        print(f"sequence_rss: {' '.join(command)} exited with {status}", file=sys.stderr)
        return 1

    def at_frame(frame):  # the first sample once `frame` frames were finished
        return next((s for s in samples if s[1] >= frame), samples[-1])

    for i in range(1, 11):
        s = samples[min(len(samples) - 1, i * len(samples) // 10 - 1)]
        print(f"  {s[0]:6.0f} s  frame {s[1]:5d}  VmRSS {s[2] / 1024:7.1f} MiB")
    # The last frame's sample is taken while it renders: the process's teardown frees its buffers.
    first, last = min(100, args.frames - 1), args.frames - 1
    early, late = at_frame(first), at_frame(last)
    change = (late[2] - early[2]) / early[2]
    after = [s[2] for s in samples if first <= s[1] <= last]
    print(f"sequence_rss: {args.frames} frames in {samples[-1][0]:.0f} s; VmRSS at frame {early[1]}: "
          f"{early[2] / 1024:.1f} MiB, at frame {late[1]}: {late[2] / 1024:.1f} MiB ({100 * change:+.1f} %); "
          f"from frame 100 on: {min(after) / 1024:.1f}-{max(after) / 1024:.1f} MiB")
    if args.json:
        pathlib.Path(args.json).write_text(json.dumps({"command": command, "samples": samples}) + "\n")
    return 0 if abs(change) <= 0.05 else 1


if __name__ == "__main__":
    sys.exit(main())
