# The frame-time harness and the Google Benchmark micro-benchmarks land with the bench/ issue.
