"""Physics and numerics of an elastically mounted wing in a flow.

Modules, one concern each (lowest layer first):

- :mod:`solver.parameters`  the run configuration, declared once in ``config.schema.yaml``
  (every setting with type, unit, range, default and reason), overrides, dumps, manifests
- :mod:`solver.io`          netCDF with CF attributes and provenance, the one atomic writer,
  the readers of run files
- :mod:`solver.hermite`     the cubic Hermite interpolant and section crossings (shared with
  :mod:`analysis`)
- :mod:`solver.lattice`     rectangular vortex-ring lattice, camber lines, spacing
- :mod:`solver.kernels`     numba Biot--Savart kernels (regularised vortex segments)
- :mod:`solver.wake`        shed, free-convected wake with a far-wake policy
- :mod:`solver.loads`       Katz & Plotkin pressure-difference loads
- :mod:`solver.uvlm`        public UVLM API: :class:`RectangularWing`, :func:`steady`,
  :func:`prescribed`, and the time stepper :class:`UnsteadyVLM`
- :mod:`solver.gust`        the one-minus-cosine gust convected with the flow
- :mod:`solver.structure`   Eq. 1-4: the plunge-pitch structure with its polynomial springs
- :mod:`solver.integrator`  Hamming's predictor-corrector (knows nothing about wings)
- :mod:`solver.aero`        the aerodynamic-model interface, the Wagner strip model and none
- :mod:`solver.aero_uvlm`   the UVLM behind that interface
- :mod:`solver.coupled`     structure + model as one system: the model registry, runs, states,
  checkpoints
- :mod:`solver.damping`     the slowest modes of a record: rates, frequencies, the limit it
  tends to (matrix pencil + variable projection; shared with :mod:`analysis`)
- :mod:`solver.settling`    the early stop of a settled run (or of a measured exponential approach)
- :mod:`solver.calibration` static divergence and the calibrations of x_ea and the density
- :mod:`solver.theory`, :mod:`solver.verification`  classical results and verification cases of the UVLM
- :mod:`solver.cli`         ``python -m solver`` (``__main__``): polar, prescribed,
  simulate, simulate-batch, mirror, calibrate, one module each

``solver`` never imports ``analysis`` or snakemake (``tests/unit/test_layout.py``).
"""

__version__ = "0.1.0"

# The coupled wing: parameters, structure, integrator, gust, aerodynamic models, runs.
from .aero import (  # noqa: E402
    AerodynamicModel,
    NoAerodynamics,
    StabilityBoundary,
    WagnerStrip,
    strip_eigenvalues,
    strip_stability_boundary,
)
from .coupled import CoupledDynamics, State, simulate  # noqa: E402
from .damping import Mode, ModeFit, fit_modes  # noqa: E402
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
