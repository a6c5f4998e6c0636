"""Physics and numerics of an elastically mounted wing in a flow.

Modules, one concern each:

- :mod:`solver.lattice`   rectangular vortex-ring lattice, camber lines, spacing
- :mod:`solver.kernels`   numba Biot--Savart kernels (regularised vortex segments)
- :mod:`solver.wake`      shed, free-convected wake with a far-wake policy
- :mod:`solver.loads`     Katz & Plotkin pressure-difference loads
- :mod:`solver.uvlm`      public UVLM API: :class:`RectangularWing`, :func:`steady`,
  :func:`prescribed`, and the time stepper :class:`UnsteadyVLM`
- :mod:`solver.io`        netCDF writing with CF attributes and provenance

``solver`` never imports ``analysis`` or snakemake.
"""

__version__ = "0.1.0"

# The coupled wing (issue 3): parameters, structure, integrator, gust, aerodynamic models, runs.
from .aero import (  # noqa: E402
    AerodynamicModel,
    NoAerodynamics,
    StabilityBoundary,
    WagnerStrip,
    strip_eigenvalues,
    strip_stability_boundary,
)
from .coupled import CoupledDynamics, State, simulate  # noqa: E402
from .gust import OneMinusCosineGust  # noqa: E402
from .integrator import (  # noqa: E402
    CorrectorDidNotConverge,
    HammingHistory,
    HammingIntegrator,
    IntegrationFailure,
    NonFiniteState,
)
from .parameters import (  # noqa: E402
    GustSettings,
    InitialCondition,
    LatticeSettings,
    NumericalSettings,
    Parameters,
    RunConfig,
    StripSettings,
    WakeSettings,
)
from .structure import Modes, Structure  # noqa: E402
