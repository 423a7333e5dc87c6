#!/usr/bin/python3
"""Charts of `sightline bench --json` results (docs/cli.md, docs/bench-harness.md).

    /usr/bin/python3 bench/plot.py RESULTS.json [MORE.json ...] --out DIR

Writes into DIR (created if needed), as PNG:
  frame_times.png  frame time of every timed frame per configuration, with the 30 Hz (33.3 ms)
                   and 25 Hz (40 ms) budget lines (sweep results are left out: see sweep.png)
  medians.png      median frame time per configuration as bars, with whiskers to p95 (thick)
                   and p99 (thin)
  sweep.png        only when a file holds "sweeps": median frame time against N on log-log
                   axes, one series per generator and method, with the fitted t = c*N^k
  povray.png       only with --vs-povray results: POV-Ray's trace time / sightline's median

Needs Debian's python3-matplotlib (hence /usr/bin/python3); draws off-screen (Agg).
"""
import argparse
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

BUDGET_30HZ_MS = 1000.0 / 30.0
BUDGET_25HZ_MS = 1000.0 / 25.0


def label(result):
    scene = os.path.splitext(os.path.basename(result["scene"]))[0]
    method = result["method"]
    if result.get("rt_path") not in (None, "fast"):
        method += "/" + result["rt_path"]
    text = "%s %s %s" % (scene, method, result["size"])
    animation = {"default-orbit": "orbit", "scene": "animated", "static": "static"}
    if result.get("animation") in animation:
        text += " [%s]" % animation[result["animation"]]
    return text


def budget_lines(ax, horizontal=True):
    draw = ax.axhline if horizontal else ax.axvline
    draw(BUDGET_30HZ_MS, color="tab:red", linestyle="--", linewidth=1, label="30 Hz (33.3 ms)")
    draw(BUDGET_25HZ_MS, color="tab:orange", linestyle=":", linewidth=1, label="25 Hz (40 ms)")


def plot_frame_times(results, out):
    fig, ax = plt.subplots(figsize=(9, 5))
    for r in results:
        ax.plot(range(len(r["frame_ms"])), r["frame_ms"], marker=".", linewidth=1,
                label=label(r))
    budget_lines(ax)
    ax.set_xlabel("timed frame")
    ax.xaxis.get_major_locator().set_params(integer=True)
    ax.set_ylabel("frame time (ms)")
    ax.set_ylim(bottom=0)
    ax.set_title("Frame time per frame")
    ax.legend(fontsize="small", loc="best")
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "frame_times.png"), dpi=120)
    plt.close(fig)


def plot_medians(results, out):
    fig, ax = plt.subplots(figsize=(max(6, 0.8 * len(results) + 3), 5))
    xs = range(len(results))
    medians = [r["median_ms"] for r in results]
    ax.bar(xs, medians, color="tab:blue", alpha=0.8, label="median")
    for x, r in zip(xs, results):
        ax.vlines(x, r["median_ms"], r["p95_ms"], color="black", linewidth=3)
        ax.vlines(x, r["p95_ms"], r["p99_ms"], color="black", linewidth=1)
        ax.plot([x - 0.15, x + 0.15], [r["p99_ms"]] * 2, color="black", linewidth=1)
    budget_lines(ax)
    ax.set_xticks(list(xs))
    ax.set_xticklabels([label(r) for r in results], rotation=30, ha="right", fontsize="small")
    ax.set_ylabel("frame time (ms)")
    ax.set_title("Median frame time, whiskers to p95 (thick) and p99 (thin)")
    ax.legend(fontsize="small")
    ax.grid(True, axis="y", alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "medians.png"), dpi=120)
    plt.close(fig)


def plot_sweep(sweeps, out):
    fig, ax = plt.subplots(figsize=(8, 6))
    for s in sweeps:
        name = "%s %s%s %s" % (s["generator"], s["method"],
                               "" if s.get("rt_path") in (None, "fast") else "/" + s["rt_path"],
                               s["size"])
        line, = ax.loglog(s["objects"], s["median_ms"], marker="o", linestyle="none",
                          label="%s: k = %.2f" % (name, s["exponent_k"]))
        if s["fit_points"] >= 2:
            lo, hi = min(s["objects"]), max(s["objects"])
            ns = [lo * (hi / lo) ** (i / 50.0) for i in range(51)]
            ax.loglog(ns, [s["coefficient_ms"] * n ** s["exponent_k"] for n in ns],
                      color=line.get_color(), linewidth=1)
    budget_lines(ax)
    ax.set_xlabel("N (objects)")
    ax.set_ylabel("median frame time (ms)")
    ax.set_title("Cost against scene size, t = c N^k (least squares on log t, log N)")
    ax.legend(fontsize="small")
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "sweep.png"), dpi=120)
    plt.close(fig)


def plot_povray(results, out):
    fig, ax = plt.subplots(figsize=(max(6, 0.8 * len(results) + 3), 4.5))
    xs = range(len(results))
    ax.bar(xs, [r["povray_ratio"] for r in results], color="tab:green")
    ax.axhline(1.0, color="black", linewidth=1)
    ax.set_xticks(list(xs))
    ax.set_xticklabels([label(r) for r in results], rotation=30, ha="right", fontsize="small")
    ax.set_ylabel("POV-Ray trace time / sightline median")
    ax.set_title("Against POV-Ray 3.7 (> 1: sightline is faster)")
    ax.grid(True, axis="y", alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "povray.png"), dpi=120)
    plt.close(fig)


def main(argv):
    parser = argparse.ArgumentParser(description="charts of sightline bench --json results")
    parser.add_argument("results", nargs="+", help="sightline bench --json files")
    parser.add_argument("--out", required=True, help="directory for the PNG files")
    args = parser.parse_args(argv)
    results, sweeps = [], []
    for path in args.results:
        try:
            with open(path) as f:
                doc = json.load(f)
            found = list(doc["results"])
            for r in found:
                for key in ("scene", "method", "size", "frame_ms", "median_ms", "p95_ms",
                            "p99_ms"):
                    r[key]  # a KeyError / TypeError names a file that is not a results file
            results += found
            sweeps += list(doc.get("sweeps", []))
        except (OSError, ValueError, KeyError, TypeError) as e:
            print("plot.py: %s: not a sightline bench results file (%s)" % (path, e),
                  file=sys.stderr)
            return 2
    os.makedirs(args.out, exist_ok=True)
    plain = [r for r in results if "sweep" not in r]
    written = []
    if plain:
        plot_frame_times(plain, args.out)
        plot_medians(plain, args.out)
        written += ["frame_times.png", "medians.png"]
    if sweeps:
        plot_sweep(sweeps, args.out)
        written.append("sweep.png")
    versus = [r for r in results if "povray_ratio" in r]
    if versus:
        plot_povray(versus, args.out)
        written.append("povray.png")
    for name in written:
        print(os.path.join(args.out, name))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
