"""The browser workbench, ``fuzzyarm ui``: simulate and play back runs, inspect and edit fuzzy
controllers, teleoperate (optional dependency group ``ui``: viser).

Logic without a browser lives in :mod:`~fuzzyarm.ui.simulate`, :mod:`~fuzzyarm.ui.flc` and
:mod:`~fuzzyarm.ui.files`; the page's panels in :mod:`~fuzzyarm.ui.simulate_page`,
:mod:`~fuzzyarm.ui.flc_page` and :mod:`~fuzzyarm.ui.teleop`; the server in
:mod:`~fuzzyarm.ui.app`. Only the panel and server modules import viser.
"""
