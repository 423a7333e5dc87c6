#!/usr/bin/python3
"""Back-to-back runs of the #10 commands against llvmpipe, and their distribution.

The machine's speed moves from minute to minute, and it does not move our frame and llvmpipe's
alike, so a ratio read from one run, or from three, says little about the next
(docs/performance.md, "Hidden-surface methods against llvmpipe", "Fifteen minutes of
back-to-back runs"). This runs that section's two commands (zbuffer --shading gouraud, 1280x720,
2 threads, by default --aov rgba,z: the planes llvmpipe writes), the bunny and the 1M soup in
turn, for a given time or number of rounds, one JSON line per run, and summarises them:

    bench/llvmpipe_series.py --seconds 900 --out series.jsonl   # run, then summarise
    bench/llvmpipe_series.py --summarise series.jsonl           # summarise earlier runs

The summary gives, per scene, the ratio's minimum, 10th percentile, median and maximum, the
runs below the target (5x bunny, 10x soup), our frame's and llvmpipe's median, and per stage
of our frame the mean over the fastest quarter of its runs against the slowest tenth.
"""
import argparse
import contextlib
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
COMMON = ["--methods", "zbuffer", "--shading", "gouraud", "--sizes", "1280x720", "--threads",
          "2", "--static", "--vs-llvmpipe"]
SCENES = {
    # scene argument, frames, warm-up frames, target ratio
    "bunny": ("scenes/bunny.json", 15, 2, 5.0),
    "soup": ("gen:triangles:1000000", 5, 1, 10.0),
}


# The fields of one run's line.
RUN_FIELDS = ("scene", "time", "ours_ms", "llvmpipe_ms", "ratio", "stages_ms")


def run_once(binary, scene, aov, json_path):
    """One bench run of `scene`; its first result's figures, or None where the run failed."""
    arg, frames, warmup, _ = SCENES[scene]
    command = [binary, "bench", arg, *COMMON, "--frames", str(frames), "--warmup", str(warmup),
               "--json", json_path]
    if aov:
        command += ["--aov", aov]
    done = subprocess.run(command, cwd=ROOT, stdout=subprocess.DEVNULL,
                          stderr=subprocess.PIPE, text=True)
    if done.returncode != 0:
        print(f"{scene}: {binary} exited with {done.returncode}: {done.stderr.strip()}",
              file=sys.stderr)
        return None
    with open(json_path, encoding="utf-8") as f:
        result = json.load(f)["results"][0]
    return {"scene": scene, "time": time.strftime("%H:%M:%S", time.gmtime()),
            "ours_ms": result["median_ms"], "llvmpipe_ms": result["llvmpipe_median_ms"],
            "ratio": result["vs_llvmpipe"], "stages_ms": result["stages_ms"]}


def percentile(sorted_values, p):
    """The p-th percentile (0..100) by linear interpolation between the sorted values."""
    at = (len(sorted_values) - 1) * p / 100.0
    low = int(at)
    high = min(low + 1, len(sorted_values) - 1)
    return sorted_values[low] + (sorted_values[high] - sorted_values[low]) * (at - low)


def summarise(runs, out=sys.stdout):
    for scene, (_, _, _, target) in SCENES.items():
        mine = [r for r in runs if r["scene"] == scene]
        if not mine:
            continue
        ratios = sorted(r["ratio"] for r in mine)
        below = sum(1 for v in ratios if v < target)
        print(f"{scene}: {len(mine)} runs, {mine[0]['time']}-{mine[-1]['time']} UTC; "
              f"vs llvmpipe min {ratios[0]:.2f}, p10 {percentile(ratios, 10):.2f}, "
              f"median {statistics.median(ratios):.2f}, max {ratios[-1]:.2f}; "
              f"{below} below {target:g}x", file=out)
        ours = sorted(r["ours_ms"] for r in mine)
        print(f"  our frame median {statistics.median(ours):.2f} ms (min {ours[0]:.2f}, "
              f"max {ours[-1]:.2f}); llvmpipe median "
              f"{statistics.median(r['llvmpipe_ms'] for r in mine):.1f} ms", file=out)
        if len(mine) < 10:
            continue
        # Stages of the fastest quarter of our frames against the slowest tenth.
        by_frame = sorted(mine, key=lambda r: r["ours_ms"])
        fast = by_frame[: max(1, len(by_frame) // 4)]
        slow = by_frame[-max(1, len(by_frame) // 10):]
        parts = []
        # The stages every run timed (one binary times the same ones).
        stages = [k for k in mine[0]["stages_ms"] if all(k in r["stages_ms"] for r in mine)]
        for stage in stages:
            f = statistics.mean(r["stages_ms"][stage] for r in fast)
            s = statistics.mean(r["stages_ms"][stage] for r in slow)
            parts.append(f"{stage} {f:.2f} -> {s:.2f}")
        frame_fast = statistics.mean(r["ours_ms"] for r in fast)
        frame_slow = statistics.mean(r["ours_ms"] for r in slow)
        lp_fast = statistics.mean(r["llvmpipe_ms"] for r in fast)
        lp_slow = statistics.mean(r["llvmpipe_ms"] for r in slow)
        print(f"  fastest quarter -> slowest tenth of our frames: frame {frame_fast:.2f} -> "
              f"{frame_slow:.2f} ms, llvmpipe in the same runs {lp_fast:.1f} -> {lp_slow:.1f} "
              f"ms; stages {', '.join(parts)}", file=out)


def summarise_file(path):
    """summarise() of a file this script wrote; a bad file gets one line naming the file, the
    line and the problem, and exit status 2."""
    runs = []
    try:
        with open(path, encoding="utf-8") as f:
            for number, line in enumerate(f, 1):
                if not line.strip():
                    continue
                problem = None
                try:
                    run = json.loads(line)
                except json.JSONDecodeError as e:
                    problem = f"not JSON ({e})"
                else:
                    if not isinstance(run, dict):
                        problem = "not a JSON object"
                    else:
                        missing = [k for k in RUN_FIELDS if k not in run]
                        problem = f"no {', '.join(missing)}" if missing else None
                if problem:
                    print(f"{path}:{number}: {problem}", file=sys.stderr)
                    return 2
                runs.append(run)
    except OSError as e:
        print(f"{path}: {e.strerror}", file=sys.stderr)
        return 2
    summarise(runs)
    return 0


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--binary", default=os.path.join(ROOT, "build/cli/sightline"))
    parser.add_argument("--seconds", type=float, default=0,
                        help="run rounds (bunny, then soup) until this much time has passed")
    parser.add_argument("--rounds", type=int, default=0, help="or this many rounds")
    parser.add_argument("--aov", default="rgba,z",
                        help="the planes written (rgba,z: those llvmpipe writes; '' for every "
                        "plane, the bench's default)")
    parser.add_argument("--out", help="append each run's JSON line here")
    parser.add_argument("--summarise", metavar="JSONL", help="only summarise this file")
    args = parser.parse_args()
    if args.summarise:
        return summarise_file(args.summarise)
    if args.seconds <= 0 and args.rounds <= 0:
        parser.error("give --seconds or --rounds (or --summarise)")
    runs = []
    end = time.monotonic() + args.seconds

    def more(rounds):
        return rounds < args.rounds if args.rounds > 0 else time.monotonic() < end

    with tempfile.TemporaryDirectory() as tmp, (
            open(args.out, "a", encoding="utf-8") if args.out else contextlib.nullcontext()) as out:
        json_path = os.path.join(tmp, "run.json")
        rounds = 0
        while more(rounds):
            for scene in SCENES:
                r = run_once(args.binary, scene, args.aov, json_path)
                if r is None:
                    return 1
                runs.append(r)
                if out:
                    out.write(json.dumps(r) + "\n")
                    out.flush()
            rounds += 1
    summarise(runs)
    return 0


if __name__ == "__main__":
    sys.exit(main())
