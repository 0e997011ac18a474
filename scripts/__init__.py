"""Parameter sweeps behind the documented defaults; run each as ``python -m scripts.NAME``."""
