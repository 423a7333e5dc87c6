#!/usr/bin/python3
"""bench/llvmpipe_series.py's summary on synthetic runs whose answers are known in closed form
(run by ctest as llvmpipe_series_summary; or /usr/bin/python3 tests/test_llvmpipe_series.py).

The soup's 101 runs have ratios 5.0, 5.1, ..., 15.0 (so the p-th percentile is 5 + p/10 and 50
of them are below 10x) and our frame 200 / ratio ms against llvmpipe's 200 ms; the fastest
quarter of our frames are then the 25 highest ratios, the slowest tenth the 10 lowest. A file
with a bad line gets one message naming the file and the line, exit status 2, and no summary.
"""
import contextlib
import io
import json
import os
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "bench"))
import llvmpipe_series  # noqa: E402


def soup_runs():
    runs = []
    for i in range(101):
        ratio = 5.0 + i / 10.0
        ours = 200.0 / ratio
        runs.append({"scene": "soup", "time": f"10:{i // 60:02d}:{i % 60:02d}", "ours_ms": ours,
                     "llvmpipe_ms": 200.0, "ratio": ratio,
                     "stages_ms": {"visibility": ours / 2, "shading": 1.0}})
    return runs


class Summary(unittest.TestCase):
    def test_percentiles_interpolate_between_sorted_values(self):
        values = [float(v) for v in range(101)]
        for p in (0, 10, 37.5, 50, 99, 100):
            self.assertAlmostEqual(llvmpipe_series.percentile(values, p), p)
        self.assertAlmostEqual(llvmpipe_series.percentile([1.0, 3.0], 25), 1.5)

    def test_summary_states_the_distribution_and_the_runs_below_target(self):
        out = io.StringIO()
        llvmpipe_series.summarise(soup_runs(), out)
        text = out.getvalue()
        self.assertIn("soup: 101 runs, 10:00:00-10:01:40 UTC", text)
        self.assertIn("min 5.00, p10 6.00, median 10.00, max 15.00; 50 below 10x", text)
        self.assertNotIn("bunny", text)  # no bunny runs: no bunny line
        # Fastest quarter: ratios 12.6..15.0; slowest tenth: 5.0..5.9 (means of 200 / ratio).
        fast = sum(200.0 / (5.0 + i / 10.0) for i in range(76, 101)) / 25
        slow = sum(200.0 / (5.0 + i / 10.0) for i in range(10)) / 10
        self.assertIn(f"frame {fast:.2f} -> {slow:.2f} ms", text)
        self.assertIn(f"visibility {fast / 2:.2f} -> {slow / 2:.2f}", text)
        self.assertIn("shading 1.00 -> 1.00", text)

    def test_a_stage_some_runs_lack_is_left_out_of_the_stage_means(self):
        runs = soup_runs()
        runs[0]["stages_ms"]["binning"] = 2.0  # timed in one run only
        out = io.StringIO()
        llvmpipe_series.summarise(runs, out)
        self.assertNotIn("binning", out.getvalue())
        self.assertIn("shading 1.00 -> 1.00", out.getvalue())

    def test_a_bad_line_is_named_and_nothing_is_summarised(self):
        good = json.dumps(soup_runs()[0])
        cases = [('{"scene": "soup", "time": "10:00:00"}', "2: no ours_ms, llvmpipe_ms, ratio, "
                  "stages_ms"), ("[1, 2]", "2: not a JSON object"), ("{", "2: not JSON")]
        for bad, message in cases:
            with tempfile.TemporaryDirectory() as tmp:
                path = os.path.join(tmp, "runs.jsonl")
                with open(path, "w", encoding="utf-8") as f:
                    f.write(good + "\n" + bad + "\n")
                out, err = io.StringIO(), io.StringIO()
                with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
                    status = llvmpipe_series.summarise_file(path)
                self.assertEqual(status, 2)
                self.assertEqual(out.getvalue(), "")
                self.assertTrue(err.getvalue().startswith(f"{path}:{message}"), err.getvalue())
                self.assertEqual(err.getvalue().count("\n"), 1)


if __name__ == "__main__":
    unittest.main()
