#!/usr/bin/python3
"""Charts of `sightline bench --json` results (docs/cli.md, docs/bench-harness.md).

    /usr/bin/python3 bench/plot.py RESULTS.json [MORE.json ...] --out DIR

Writes into DIR (created if needed), as PNG:
  frame_times.png  frame time of every timed frame per configuration, with the 30 Hz (33.3 ms)
                   and 25 Hz (40 ms) budget lines (sweep results are left out: see sweep.png)
  medians.png      median frame time per configuration as bars, with whiskers to p95 (thick)
                   and p99 (thin)
  sweep.png        only when a file holds "sweeps" over objects: median frame time against N
                   on log-log axes, one series per generator and method, with the fitted
                   t = c*N^k where the fit is trusted (r2 >= 0.9, >= 3 points); a flagged fit
                   shows its points only
  sweep_pixels.png, sweep_depth.png, sweep_coherence.png
                   the same for the sweeps over image pixels, depth complexity and pixels per
                   triangle
  crossovers.png   only when a file holds "crossovers": per pair of methods the x where one
                   overtakes the other (filled: the fitted lines meet; open: between measured
                   points), on a log x axis
  stages.png       only when a result reports stages: stacked bars of stages_ms per result
  memory.png       only when a result reports peak_bytes > 0: peak bytes per result (MiB)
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


AXIS = {"objects": "N (objects)", "pixels": "M (pixels)", "depth": "depth complexity",
        "coherence": "pixels per triangle"}


def trusted(s):
    if "fit_trusted" in s:
        return s["fit_trusted"]
    return s["fit_points"] >= 3 and s["fit_r2"] >= 0.9


def plot_sweep(sweeps, variable, out):
    fig, ax = plt.subplots(figsize=(8, 6))
    for s in sweeps:
        name = "%s %s%s %s" % (s["generator"], s["method"],
                               "" if s.get("rt_path") in (None, "fast") else "/" + s["rt_path"],
                               s["size"] if variable != "pixels" else "")
        xs = s.get("values", s["objects"])
        if trusted(s):
            text = "%s: k = %.2f" % (name, s["exponent_k"])
            if "exponent_ci95" in s:
                text += " [%.2f, %.2f]" % tuple(s["exponent_ci95"])
        else:
            text = "%s: fit flagged (%s)" % (name, s.get("fit_flag", "r2 < 0.9"))
        line, = ax.loglog(xs, s["median_ms"], marker="o", linestyle="none", label=text)
        if trusted(s):
            lo, hi = min(xs), max(xs)
            ns = [lo * (hi / lo) ** (i / 50.0) for i in range(51)]
            ax.loglog(ns, [s["coefficient_ms"] * n ** s["exponent_k"] for n in ns],
                      color=line.get_color(), linewidth=1)
    budget_lines(ax)
    ax.set_xlabel(AXIS.get(variable, variable))
    ax.set_ylabel("median frame time (ms)")
    ax.set_title("Cost against %s, t = c x^k (least squares on log t, log x)"
                 % AXIS.get(variable, variable))
    ax.legend(fontsize="small")
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    name = "sweep.png" if variable == "objects" else "sweep_%s.png" % variable
    fig.savefig(os.path.join(out, name), dpi=120)
    plt.close(fig)
    return name


def plot_crossovers(crossovers, out):
    fig, ax = plt.subplots(figsize=(8, max(3, 0.45 * len(crossovers) + 1.5)))
    labels = []
    for y, c in enumerate(crossovers):
        labels.append("%s vs %s (%s %s %s)" % (c["methods"][0], c["methods"][1], c["variable"],
                                               c["generator"], c["size"]))
        if "fitted_x" in c:
            ax.semilogx([c["fitted_x"]], [y], marker="o", color="tab:blue", linestyle="none",
                        label="fitted lines meet" if y == 0 else None)
        if c["measured_x"]:
            ax.semilogx(c["measured_x"], [y] * len(c["measured_x"]), marker="o",
                        markerfacecolor="none", color="tab:red", linestyle="none",
                        label="between measured points" if y == 0 else None)
    ax.set_yticks(list(range(len(crossovers))))
    ax.set_yticklabels(labels, fontsize="small")
    ax.set_xlabel("x where one method overtakes the other")
    ax.set_title("Crossovers")
    ax.legend(fontsize="small")
    ax.grid(True, which="both", axis="x", alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "crossovers.png"), dpi=120)
    plt.close(fig)


def plot_stages(results, out):
    stages = []
    for r in results:
        for name in r.get("stages_ms", {}):
            if name not in stages:
                stages.append(name)
    fig, ax = plt.subplots(figsize=(max(6, 0.8 * len(results) + 3), 5))
    xs = range(len(results))
    bottom = [0.0] * len(results)
    for name in stages:
        values = [r.get("stages_ms", {}).get(name, 0.0) for r in results]
        ax.bar(xs, values, bottom=bottom, label=name)
        bottom = [b + v for b, v in zip(bottom, values)]
    ax.plot(list(xs), [r["median_ms"] for r in results], marker="_", markersize=20,
            linestyle="none", color="black", label="median frame")
    ax.set_xticks(list(xs))
    ax.set_xticklabels([label(r) for r in results], rotation=30, ha="right", fontsize="small")
    ax.set_ylabel("ms (median per stage)")
    ax.set_title("Stages per result (stacked medians; the bar need not reach the frame)")
    ax.legend(fontsize="small")
    ax.grid(True, axis="y", alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "stages.png"), dpi=120)
    plt.close(fig)


def plot_memory(results, out):
    fig, ax = plt.subplots(figsize=(max(6, 0.8 * len(results) + 3), 4.5))
    xs = range(len(results))
    ax.bar(xs, [r["peak_bytes"] / 2.0 ** 20 for r in results], color="tab:purple")
    ax.set_xticks(list(xs))
    ax.set_xticklabels([label(r) for r in results], rotation=30, ha="right", fontsize="small")
    ax.set_ylabel("peak bytes (MiB)")
    ax.set_title("Memory per result (the method's peak bytes over the timed frames)")
    ax.grid(True, axis="y", alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "memory.png"), dpi=120)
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
    results, sweeps, crossovers = [], [], []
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
            crossovers += list(doc.get("crossovers", []))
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
    variables = []
    for s in sweeps:
        if s.get("variable", "objects") not in variables:
            variables.append(s.get("variable", "objects"))
    for variable in variables:
        written.append(plot_sweep([s for s in sweeps if s.get("variable", "objects") == variable],
                                  variable, args.out))
    if crossovers:
        plot_crossovers(crossovers, args.out)
        written.append("crossovers.png")
    staged = [r for r in results if r.get("stages_ms")]
    if staged:
        plot_stages(staged, args.out)
        written.append("stages.png")
    measured = [r for r in results if r.get("peak_bytes", 0) > 0]
    if measured:
        plot_memory(measured, args.out)
        written.append("memory.png")
    versus = [r for r in results if "povray_ratio" in r]
    if versus:
        plot_povray(versus, args.out)
        written.append("povray.png")
    for name in written:
        print(os.path.join(args.out, name))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
