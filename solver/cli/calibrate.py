"""``python -m solver calibrate``: the elastic-axis location for a given divergence speed,
and with ``--static-point`` also the effective air density for a given static point
(:mod:`solver.calibration`)."""

from __future__ import annotations

import json
import math

from ..calibration import (
    aerodynamic_centre,
    calibrate_elastic_axis,
    calibrate_static,
    check_static_point,
    divergence_speed,
    steady_lift,
)
from ..parameters import RunConfig
from ..structure import Structure


def _calibrate(args) -> int:
    if not (math.isfinite(args.divergence_speed) and 0 < args.divergence_speed <= 100):
        # the config's range of U, named after the option (check_value would name 'U')
        raise ValueError(f"--divergence-speed must be a speed in (0, 100] m/s, got {args.divergence_speed}")
    if args.static_point is not None:
        try:
            static_point = check_static_point(args.static_point)
        except ValueError as err:
            raise ValueError(f"--static-point: {err}") from None
    config = RunConfig.load(args.config, args.set or ())
    params = config.parameters
    result = {}
    if args.static_point is None:
        x_ea = calibrate_elastic_axis(params, args.divergence_speed)
        calibrated = params.replace(x_ea=x_ea)
    else:
        rho, x_ea = calibrate_static(params, args.divergence_speed, static_point)
        calibrated = params.replace(rho=rho, x_ea=x_ea)
        U, alpha, h = static_point
        lift = steady_lift(calibrated, U, alpha)
        result = {
            "rho": round(rho, 9),
            "load_factor": rho / params.rho,
            "static_point": {"U": U, "alpha": alpha, "h_magnitude": h},
            "lift_at_static_point": lift,
            # L / (q alpha) with q at the configured density (m^2/rad): the paper's S C_L,alpha
            "lift_per_radian_at_configured_density": lift / (0.5 * params.rho * U**2 * alpha),
            "spring_force_at_static_point": -Structure(params).restoring_force(-h, alpha)[0],
        }
    result = {
        "x_ea": round(x_ea, 9),
        **result,
        "x_ea_over_chord": x_ea / params.chord,
        "aerodynamic_centre": aerodynamic_centre(params),
        "aerodynamic_centre_over_chord": aerodynamic_centre(params) / params.chord,
        "divergence_speed_check": divergence_speed(calibrated),
        "configured_x_ea": params.x_ea,
        "configured_divergence_speed": divergence_speed(params),
        "lattice": params.lattice.to_mapping(),
    }
    print(json.dumps(result, indent=1))
    return 0


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "calibrate", help="elastic-axis location x_ea (m) that gives a divergence speed",
        description="Find the elastic-axis location x_ea (m from the leading edge) whose static divergence "
                    "speed, from the steady UVLM on the configured lattice, equals --divergence-speed; with "
                    "--static-point, first the effective air density rho (kg/m^3) whose steady lift balances the "
                    "plunge spring at that static point, then x_ea with it. Prints JSON: x_ea (m), x_ea/c, rho, the "
                    "aerodynamic centre, and the checks.")
    p.add_argument("--divergence-speed", type=float, required=True, help="target divergence speed in m/s (> 0)")
    p.add_argument("--static-point", type=float, nargs=3, metavar=("U", "ALPHA", "H"), default=None,
                   help="also calibrate the air density (kg/m^3, every aerodynamic load scales with it) so that the "
                        "steady lift at pitch ALPHA (rad) and speed U (m/s) balances the plunge spring at the plunge "
                        "magnitude H (m); e.g. the paper's R8: 32 0.157 0.032")
    p.add_argument("--config", default=None, help="config YAML (default: the schema defaults)")
    p.add_argument("--set", action="append", metavar="KEY=VALUE", help="override a config key, e.g. lattice.n_chord=8")
    p.set_defaults(func=_calibrate)
