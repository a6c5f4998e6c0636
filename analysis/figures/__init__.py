"""Figures of the workflow (results/figures/), drawn from datasets with typed options.

Each figure is a function that takes datasets (``xarray``; the readers named in its
docstring) and an options object (a frozen dataclass, :class:`style.FigureOptions` or one
of its subclasses, checked when built) and returns a matplotlib figure;
:func:`style.save_figure` writes it as a PNG and a PDF beside it, atomically. Conventions
of the paper: ``h`` positive down (m), ``alpha`` positive nose up (rad), time in s, speeds
in m/s, frequencies in Hz, spectra in dB. The numbers drawn come from :mod:`analysis`
(summaries, :func:`analysis.response.response.analyse_run`, :mod:`analysis.paper.reproduction`); nothing
here changes them.

Modules:

- ``style``: the Agg pyplot, the house style, axis labels, ``FigureOptions``, ``new_figure`` /
  ``subplots`` and ``save_figure`` (also used by :mod:`analysis.paper.sensitivity`);
- ``uvlm``: the UVLM alone: ``wake`` (Fig. 3), ``polar`` (Fig. 4), ``heave`` (Fig. 5);
- ``histories``: time histories: ``time_histories`` (Fig. 6), ``decay`` (Fig. 11),
  ``gust_response`` (Figs. 13-16), ``stiffness_histories`` (Fig. 17);
- ``bifurcation``: diagrams over U: ``bifurcation`` (Fig. 7), ``lco_amplitudes`` (Fig. 8),
  ``orbit_diagram``, ``gust_jump_map``, and the speed and chaos marks they share;
- ``chaos``: ``dynamics`` (Fig. 9: history, phase portrait, spectrum, Poincare section),
  ``separation`` (Fig. 10), ``lyapunov`` (the exponent against U);
- ``stiffness``: ``stiffness_means`` (Fig. 18), ``stiffness_amplitudes`` (Fig. 19);
- ``basins``: ``basins`` (one speed's map) and ``basin_fractions``;
- ``lifetimes``: ``survival``, the chaotic transients' survival at one speed;

Their command line (``python -m analysis figure KIND ...``, ``figures --jobs JOBS.json``)
is :mod:`analysis.cli.figures`: it reads the files, builds the options, draws and saves.
"""
