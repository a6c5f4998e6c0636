"""A user's system for the continuation command: a *factory* ``PKG.MODULE:FUNCTION`` called
with a dict of named float parameters, returning ``(dynamics, initial_state)`` that implement
:class:`analysis.dynamics.protocols.Dynamics` and :class:`~analysis.dynamics.protocols.State`
(a flow whose ``advance`` takes any duration, or a map whose ``advance`` takes a whole number
of iterations).

:func:`load_factory` imports one; :func:`build_system` calls it and checks what it returns;
:func:`check_parameters` is the check a factory makes of its parameter names. The reference
systems are registered as factories under the same contract (:data:`BUILT_IN`): ``vdp``
(:class:`~analysis.dynamics.bifurcation_models.VanDerPolType`, parameter ``p``), ``rossler``
(``a``, ``b``, ``c``), ``logistic`` (``r``), ``bautin`` (``mu``, ``omega``, ``x0``), ``delayed-logistic``
(``r``); the coupled wing's factory lives with the wing (``analysis.wing.orbits:wing_system``).
"""

from __future__ import annotations

import importlib
from typing import Any, Callable, Mapping

from .bifurcation_models import RosslerFlow, VanDerPolType
from .models import LogisticMap, VectorState
from .normal_forms import BautinFlow, DelayedLogisticMap
from .protocols import State

__all__ = ["BUILT_IN", "load_factory", "build_system", "check_parameters", "van_der_pol", "rossler", "logistic",
           "bautin", "delayed_logistic"]

Factory = Callable[[dict[str, float]], tuple[Any, State]]


def check_parameters(params: Mapping[str, float], defaults: Mapping[str, float], system: str) -> dict[str, float]:
    """``defaults`` updated with ``params``; an unknown name is a ``ValueError`` naming the valid ones."""
    unknown = sorted(set(params) - set(defaults))
    if unknown:
        raise ValueError(f"unknown parameter {unknown[0]!r} of the {system} system; valid: {', '.join(sorted(defaults))}")
    return {**defaults, **{k: float(v) for k, v in params.items()}}


def van_der_pol(params: Mapping[str, float]) -> tuple[VanDerPolType, VectorState]:
    """``x'' - (p - x^2) x' + x = 0`` (default ``p = 0.2``), from ``(0.5, 0)``."""
    values = check_parameters(params, {"p": 0.2}, "vdp")
    return VanDerPolType(values["p"]), VectorState(0.0, [0.5, 0.0])


def rossler(params: Mapping[str, float]) -> tuple[RosslerFlow, VectorState]:
    """The Rossler flow (defaults ``a = b = 0.2``, ``c = 2.5``), from ``(1, 1, 0)``."""
    values = check_parameters(params, {"a": 0.2, "b": 0.2, "c": 2.5}, "rossler")
    return RosslerFlow(values["c"], a=values["a"], b=values["b"]), VectorState(0.0, [1.0, 1.0, 0.0])


def logistic(params: Mapping[str, float]) -> tuple[LogisticMap, VectorState]:
    """The logistic map (default ``r = 2.5``), from ``x = 0.3``."""
    values = check_parameters(params, {"r": 2.5}, "logistic")
    return LogisticMap(values["r"]), VectorState(0.0, [0.3])


def bautin(params: Mapping[str, float]) -> tuple[BautinFlow, VectorState]:
    """The Bautin normal form (defaults ``mu = -0.5``, ``omega = 1``), from ``(x0, 0)``
    (default ``x0 = 1.3``, outside both cycles)."""
    values = check_parameters(params, {"mu": -0.5, "omega": 1.0, "x0": 1.3}, "bautin")
    return BautinFlow(values["mu"], values["omega"]), VectorState(0.0, [values["x0"], 0.0])


def delayed_logistic(params: Mapping[str, float]) -> tuple[DelayedLogisticMap, VectorState]:
    """The delayed logistic map (default ``r = 1.5``), from ``(0.3, 0.3)``."""
    values = check_parameters(params, {"r": 1.5}, "delayed-logistic")
    return DelayedLogisticMap(values["r"]), VectorState(0.0, [0.3, 0.3])


#: The built-in systems' factories, by the name ``--system`` takes.
BUILT_IN = {
    "vdp": "analysis.dynamics.systems:van_der_pol",
    "rossler": "analysis.dynamics.systems:rossler",
    "logistic": "analysis.dynamics.systems:logistic",
    "bautin": "analysis.dynamics.systems:bautin",
    "delayed-logistic": "analysis.dynamics.systems:delayed_logistic",
    "wing": "analysis.wing.orbits:wing_system",
}


def load_factory(spec: str) -> Factory:
    """The factory named ``PKG.MODULE:FUNCTION`` (or a :data:`BUILT_IN` name); a ``ValueError``
    that says what is wrong when it cannot be imported or is not callable."""
    spec = BUILT_IN.get(spec, spec)
    module_name, sep, attribute = spec.partition(":")
    if not sep or not module_name or not attribute:
        raise ValueError(f"--system must be PKG.MODULE:FACTORY or one of {', '.join(sorted(BUILT_IN))}; got {spec!r}")
    try:
        module = importlib.import_module(module_name)
    except Exception as exc:  # ImportError, or any error raised while the module runs
        raise ValueError(f"--system: cannot import module {module_name!r}: {type(exc).__name__}: {exc}") from None
    factory = getattr(module, attribute, None)
    if not callable(factory):
        raise ValueError(f"--system: module {module_name!r} has no callable {attribute!r}")
    return factory


def build_system(factory: Factory, params: Mapping[str, float], spec: str = "the factory") -> tuple[Any, State]:
    """``factory(dict(params))``, checked: it must return ``(dynamics, initial_state)`` with an
    ``advance`` method and a :class:`State`. A ``ValueError`` or ``TypeError`` from the factory
    (an unknown parameter, a value out of range) and a wrong return become a ``ValueError``
    naming ``spec``."""
    try:
        built = factory(dict(params))
    except (ValueError, TypeError, KeyError) as exc:
        raise ValueError(f"{spec} refused the parameters {dict(params)}: {exc}") from None
    if not (isinstance(built, tuple) and len(built) == 2):
        raise ValueError(f"{spec} must return (dynamics, initial_state); got {type(built).__name__}")
    dynamics, state = built
    if not callable(getattr(dynamics, "advance", None)):
        raise ValueError(f"{spec} returned dynamics without an advance(state, duration) method "
                         f"({type(dynamics).__name__})")
    if not isinstance(state, State):
        raise ValueError(f"{spec} returned an initial state without time, copy(), vector() and with_vector() "
                         f"({type(state).__name__})")
    return dynamics, state
