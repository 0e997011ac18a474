"""``python -m hil_bridge.run CONFIG.sumocfg``: the hil stage's command line, kept at this name.

The code is :mod:`gt_plugin.run_hil` (command lines sit on top of every layer); this entry point is
the only module of ``hil_bridge`` that imports ``gt_plugin``.
"""

from gt_plugin.run_hil import main

if __name__ == "__main__":
    raise SystemExit(main())
