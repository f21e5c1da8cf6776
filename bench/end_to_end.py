#!/usr/bin/python3
"""End to end: what a user of the `ffraster` tool waits for, process start to file on disk.

Contract: runs each command of the table below with the tool under test (and, with
--baseline, with an older build of the tool in the same run, command by command so both
see the same machine load), --runs times in a row with each tool, and reports the median
wall time, the median CPU time (user + system, wait4's rusage: less sensitive than wall time to
other work on the machine) and the peak resident memory (ru_maxrss). The load average
before and after is stated with the table. Every run writes
into a fresh scratch directory, so no run reads a file an earlier one cached in the
process, and starts after a sync(), so none waits for the write-back of an earlier run's
files. The outputs of the two tools are compared pixel for pixel with `ffraster diff`
(the pixels must not change). Runs in a row, not alternating run by run: that is what a
user rendering one scene after another waits for ("median of 5 runs"). On this
class of VM, memory another process has just freed costs a host-side fault at its next
first touch, so a run right after the other tool's (which frees 200-400 MB) is slower; the
first run of each block is that case, and one slow run does not move a median of 5.
With --write FILE the table replaces the text between `<!-- e2e-table:begin -->` and
`<!-- e2e-table:end -->` in FILE.

    bench/end_to_end.py --tool build/ffraster [--baseline OLD/ffraster] [--runs 5]
                        [--write docs/performance.md]

--baseline-commit SHA builds that commit of this repository once into
build-baseline-SHA/ (a git worktree) and uses its tool as the baseline.
"""

import argparse
import os
import pathlib
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

REPO = pathlib.Path(__file__).resolve().parent.parent
HD = str(REPO / "bench" / "hd_262k.json")

# The AOV channels the tool wrote before id and Cryptomatte existed: the first tool measured
# is given them, the baseline (which has no --aov-channels) writes them by default, and the
# two files must then hold the same pixels.
AOVS_BEFORE = ["--aov-channels", "R,G,B,A,N,Z,depth.window,P,uv"]

# (label, target, arguments after the tool; {d} is the run's scratch directory[, arguments
# for the first tool only, after which its EXR outputs are compared too])
COMMANDS = [
    ("`ffraster --help`", "≤ 20 ms", ["--help"]),
    ("`ffraster render -o torus.png` (default scene, 800×600)", "≤ 100 ms",
     ["render", "-o", "{d}/torus.png", "-q"]),
    ("`ffraster render bench/hd_262k.json -o hd.png`", "≤ 150 ms",
     ["render", HD, "-o", "{d}/hd.png", "-q"]),
    ("the same with `--aovs hd.exr`, 14 float channels (R G B A N Z depth.window P uv; ZIP)",
     "≤ 500 ms", ["render", HD, "-o", "{d}/hd.png", "--aovs", "{d}/hd.exr", "-q"], AOVS_BEFORE),
    ("the same, every AOV (20 channels: + id, CryptoObject)", "",
     ["render", HD, "-o", "{d}/hd.png", "--aovs", "{d}/hd.exr", "-q"]),
    ("a 24-frame HD turntable to PNG", "≤ 3 s",
     ["render", HD, "-o", "{d}/turn.####.png", "--frames", "1-24", "--orbit", "360", "-q"]),
    ("the same, 48 frames (peak memory must not grow)", "same RSS",
     ["render", HD, "-o", "{d}/turn.####.png", "--frames", "1-48", "--orbit", "360", "-q"]),
    ("`ffraster diff a.png b.png` of two HD PNGs", "≤ 100 ms",
     ["diff", "{fixtures}/a.png", "{fixtures}/b.png"]),
]


def run_once(tool, arguments, scratch, fixtures):
    """Seconds from start to exit, peak RSS (KiB), CPU seconds."""
    argv = [tool] + [a.format(d=scratch, fixtures=fixtures) for a in arguments]
    # No run pays for the write-back of an earlier run's files (a tool that does not fsync
    # leaves hundreds of megabytes dirty, which the kernel then writes during the next run).
    os.sync()
    start = time.perf_counter()
    process = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(process.pid, 0)
    elapsed = time.perf_counter() - start
    stderr = process.stderr.read().decode(errors="replace")
    process.stderr.close()
    code = os.waitstatus_to_exitcode(status)
    # `diff` of two different images exits 1 (warn) or 2 (fail) as idiff does.
    if code != 0 and not (arguments[0] == "diff" and code in (1, 2)):
        sys.exit(f"end_to_end: {' '.join(argv)} exited {code}: {stderr.strip()}")
    return elapsed, usage.ru_maxrss, usage.ru_utime + usage.ru_stime  # seconds, KiB, seconds


def make_fixtures(tool, directory):
    """Two different HD PNGs for `diff`: frames 1 and 2 of a turntable."""
    subprocess.run([tool, "render", HD, "-o", f"{directory}/f.####.png", "--frames", "1-2",
                    "--orbit", "10", "-q"], check=True)
    shutil.move(f"{directory}/f.0001.png", f"{directory}/a.png")
    shutil.move(f"{directory}/f.0002.png", f"{directory}/b.png")


def outputs_of(arguments, scratch):
    return [a.format(d=scratch, fixtures="") for a in arguments if a.startswith("{d}/")]


def same_pixels(tool, new_dir, old_dir, arguments, compare_exr):
    """Every output file of the command (every frame of a pattern) has the same pixels; EXR
    files only when both tools wrote the same channels."""
    for path in outputs_of(arguments, new_dir):
        pattern = pathlib.Path(path)
        names = sorted(p.name for p in pattern.parent.glob(pattern.name.replace("####", "*")))
        for name in names:
            old = pathlib.Path(old_dir) / name
            new = pattern.parent / name
            if new.suffix == ".exr" and not compare_exr:
                continue  # different channel sets; the channels are tested by aov_file_test
            result = subprocess.run([tool, "diff", str(new), str(old)], capture_output=True)
            if result.returncode != 0:
                return False
    return True


def measure(tools, runs):
    rows = []
    with tempfile.TemporaryDirectory(prefix="ffraster-e2e-") as root:
        fixtures = pathlib.Path(root) / "fixtures"
        fixtures.mkdir()
        make_fixtures(tools[0], fixtures)
        for label, target, arguments, *first_only in COMMANDS:
            first_only = first_only[0] if first_only else []
            samples = {tool: [] for tool in tools}
            last_dirs = {}
            for index, tool in enumerate(tools):
                for run in range(runs):
                    scratch = pathlib.Path(root) / f"run-{len(rows)}-{run}-{index}"
                    scratch.mkdir()
                    own = arguments + (first_only if index == 0 else [])
                    samples[tool].append(run_once(tool, own, scratch, fixtures))
                    if tool in last_dirs:
                        shutil.rmtree(last_dirs[tool])
                    last_dirs[tool] = scratch
            identical = None
            if len(tools) == 2 and outputs_of(arguments, "x"):
                identical = same_pixels(tools[0], last_dirs[tools[0]], last_dirs[tools[1]], arguments,
                                        compare_exr=bool(first_only))
            rows.append((label, target, {t: summarize(s) for t, s in samples.items()}, identical))
    return rows


def summarize(samples):
    return (statistics.median(s[0] for s in samples), max(s[1] for s in samples),
            statistics.median(s[2] for s in samples))


def format_table(rows, tools, runs, loads):
    cpu = platform.machine()
    for line in pathlib.Path("/proc/cpuinfo").read_text().splitlines():
        if line.startswith("model name"):
            cpu = line.split(":", 1)[1].strip()
            break
    lines = [f"Measured {time.strftime('%Y-%m-%d')} on {cpu}, {os.cpu_count()} hardware threads, "
             f"median of {runs} runs in a row per tool, process start to file on disk; peak RSS is the largest "
             "of the runs; CPU is the median user + system time. Load average (1 min) "
             f"{loads[0]:.2f} before, {loads[1]:.2f} after. Regenerate: `bench/end_to_end.py "
             "--write docs/performance.md` (`--baseline OLD/ffraster` adds a column for another build).", ""]
    if len(tools) == 2:
        lines += ["| what the user runs | target | before | now | × faster | CPU before → now | RSS before → now | same pixels |",
                  "|---|---|---:|---:|---:|---:|---:|:-:|"]
    else:
        lines += ["| what the user runs | target | now | CPU | RSS |", "|---|---|---:|---:|---:|"]
    for label, target, results, identical in rows:
        new_ms, new_rss, new_cpu = results[tools[0]]
        if len(tools) == 2:
            old_ms, old_rss, old_cpu = results[tools[1]]
            same = "–" if identical is None else ("yes" if identical else "**NO**")
            lines.append(f"| {label} | {target} | {ms(old_ms)} | {ms(new_ms)} | {old_ms / new_ms:.1f} | "
                         f"{ms(old_cpu)} → {ms(new_cpu)} | {old_rss // 1024} → {new_rss // 1024} MiB | {same} |")
        else:
            lines.append(f"| {label} | {target} | {ms(new_ms)} | {ms(new_cpu)} | {new_rss // 1024} MiB |")
    return "\n".join(lines)


def ms(seconds):
    return f"{seconds:.2f} s" if seconds >= 1 else f"{seconds * 1000:.0f} ms"


def build_baseline(commit):
    directory = REPO / f"build-baseline-{commit[:12]}"
    tool = directory / "build" / "ffraster"
    if tool.exists():
        return str(tool)
    if not directory.exists():
        subprocess.run(["git", "-C", str(REPO), "worktree", "add", "--detach", str(directory), commit], check=True)
    subprocess.run(["cmake", "-S", str(directory), "-B", str(directory / "build"), "-DCMAKE_BUILD_TYPE=Release",
                    "-DFFRASTER_BUILD_TESTS=OFF"], check=True, stdout=subprocess.DEVNULL)
    subprocess.run(["cmake", "--build", str(directory / "build"), "-j", str(os.cpu_count()), "--target", "ffraster"],
                   check=True, stdout=subprocess.DEVNULL)
    return str(tool)


def write_table(path, table):
    text = pathlib.Path(path).read_text()
    begin, end = "<!-- e2e-table:begin -->", "<!-- e2e-table:end -->"
    if begin not in text or end not in text:
        sys.exit(f"end_to_end: {path} has no {begin} ... {end} markers")
    head, rest = text.split(begin, 1)
    _, tail = rest.split(end, 1)
    pathlib.Path(path).write_text(f"{head}{begin}\n{table}\n{end}{tail}")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--tool", default=str(REPO / "build" / "ffraster"))
    parser.add_argument("--baseline", help="an older ffraster binary to compare with")
    parser.add_argument("--baseline-commit", help="build this commit's tool and compare with it")
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--write", help="markdown file whose e2e-table markers get the table")
    args = parser.parse_args()
    tools = [os.path.abspath(args.tool)]
    baseline = args.baseline or (build_baseline(args.baseline_commit) if args.baseline_commit else None)
    if baseline:
        tools.append(os.path.abspath(baseline))
    load_before = os.getloadavg()[0]
    rows = measure(tools, args.runs)
    table = format_table(rows, tools, args.runs, (load_before, os.getloadavg()[0]))
    print(table)
    if args.write:
        write_table(args.write, table)


if __name__ == "__main__":
    main()
