"""Measurement: what every stage records, in one place.

- :mod:`~gt_plugin.measure.trace`: the file formats (trace rows, result and summary columns);
- :mod:`~gt_plugin.measure.metrics`: the Table I / II metrics of a two-vehicle run;
- :mod:`~gt_plugin.measure.listener`: the per-step hook both loops call (a step listener);
- :mod:`~gt_plugin.measure.recorder`: the pair recorder every stage feeds;
- :mod:`~gt_plugin.measure.fleet`: per-game-vehicle summaries and traces of a whole run;
- :mod:`~gt_plugin.measure.states`: what a game vehicle is doing, in one word, from its decisions.

Submodules are imported where used, so reading a column list stays light.
"""
