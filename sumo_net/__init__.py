"""The shipped SUMO network (data): see README.md here and ``gt_plugin.data``."""
