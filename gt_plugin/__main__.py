"""``python -m gt_plugin TASK``: the console command ``gt-sumo`` (:mod:`gt_plugin.commands`)."""

from gt_plugin.commands import main

if __name__ == "__main__":
    raise SystemExit(main())
