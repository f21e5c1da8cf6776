#!/usr/bin/python3
"""Each interpolation layout's draw against the plain draw, and depth + normals against
Intel Embree, as two markdown tables for docs/performance.md.

    bench/layout_table.py [--tool build/ffraster] [--embree build/bench/ffraster_embree_bench]
                          [--rounds 5] [--frames 15] [--write docs/performance.md]

Layouts: `ffraster bench SCENE --layout L` for the plain draw (the scene as written) and
each layout (flat, two_sided, separate_specular, aovs), the layouts alternating round by
round so that all see the same machine; the table gives each layout's median frame over
the rounds (each round's figure is itself a median of --frames frames) and its ratio to
the plain draw of the same rounds. Embree: ffraster_embree_bench's JSON line per scene (it
alternates the two renderers frame by frame itself). --write replaces the text between the
layout-table and embree-table markers of the file.
"""

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
from datetime import date
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
LAYOUTS = ["scene", "flat", "two_sided", "separate_specular", "aovs"]
SCENES = ["bench/hd_262k.json", "bench/4k_262k.json"]


def bench_once(tool, scene, layout, frames):
    out = subprocess.run([tool, "bench", str(REPO / scene), "--frames", str(frames), "--layout", layout],
                         check=True, capture_output=True, text=True).stdout
    return json.loads(out)["median_frame_ms"]


def layout_rows(tool, rounds, frames):
    rows = []
    for scene in SCENES:
        samples = {layout: [] for layout in LAYOUTS}
        for _ in range(rounds):
            for layout in LAYOUTS:
                samples[layout].append(bench_once(tool, scene, layout, frames))
        plain = statistics.median(samples["scene"])
        for layout in LAYOUTS:
            ms = statistics.median(samples[layout])
            rows.append((Path(scene).stem, layout, ms, ms / plain))
    return rows


def cpu_name():
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def machine_line(what):
    return (f"Measured {date.today().isoformat()} on {cpu_name()}, {os.cpu_count()} hardware threads, "
            f"ffraster with all of them; {what}. Regenerate: `bench/layout_table.py --write docs/performance.md`.")


def layout_table(rows, rounds, frames):
    names = {"scene": "plain (as the scene file says)", "flat": "flat shading", "two_sided": "two-sided lighting",
             "separate_specular": "separate specular colour", "aovs": "every AOV plane"}
    lines = [machine_line(f"median over {rounds} rounds, each the median of {frames} frames, layouts alternating"), "",
             "| scene | layout | frame ms | × the plain draw |", "|---|---|---:|---:|"]
    for scene, layout, ms, ratio in rows:
        lines.append(f"| {scene} | {names[layout]} | {ms:.2f} | {ratio:.2f} |")
    return "\n".join(lines) + "\n"


def embree_table(embree, frames):
    out = subprocess.run([embree, "--frames", str(frames)] + [str(REPO / s) for s in SCENES],
                         check=True, capture_output=True, text=True).stdout
    lines = [machine_line(f"`ffraster_embree_bench --frames {frames}`, medians, the two alternating frame by frame"),
             "", "| scene | ffraster ms (draw with AOVs + eye depth) | Embree ms (primary rays) | × Embree |"
             " pixels both cover | depths agree |", "|---|---:|---:|---:|---:|---:|"]
    for line in out.splitlines():
        r = json.loads(line)
        lines.append(f"| {Path(r['scene']).stem} | {r['ffraster_ms']:.1f} | {r['embree_ms']:.1f} | {r['ratio']:.2f} "
                     f"| {100 * r['pixels_both_cover']:.3f} % | {100 * r['depth_agrees']:.3f} % |")
    return "\n".join(lines) + "\n"


def replace_between(text, name, table):
    begin, end = f"<!-- {name}:begin -->", f"<!-- {name}:end -->"
    if text.count(begin) != 1 or text.count(end) != 1:
        sys.exit(f"layout_table: expected one {begin} ... {end} pair")
    head, rest = text.split(begin)
    _, tail = rest.split(end)
    return head + begin + "\n" + table + end + tail


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--tool", default=str(REPO / "build" / "ffraster"))
    parser.add_argument("--embree", default=str(REPO / "build" / "bench" / "ffraster_embree_bench"))
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--frames", type=int, default=15)
    parser.add_argument("--write")
    args = parser.parse_args()
    layouts = layout_table(layout_rows(args.tool, args.rounds, args.frames), args.rounds, args.frames)
    print(layouts)
    embree = embree_table(args.embree, args.frames) if Path(args.embree).exists() else None
    if embree:
        print(embree)
    if args.write:
        text = Path(args.write).read_text()
        text = replace_between(text, "layout-table", layouts)
        if embree:
            text = replace_between(text, "embree-table", embree)
        Path(args.write).write_text(text)


if __name__ == "__main__":
    main()
