"""Speed figures (median, p95, max); run each as ``python -m benchmarks.NAME``."""
