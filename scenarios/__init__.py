"""The shipped scenario matrices (data, TOML): see README.md here and ``gt_plugin.data``."""
