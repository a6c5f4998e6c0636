"""``python -m solver calibrate``: the elastic-axis location for a given divergence speed."""

from __future__ import annotations

import json
import math

from .calibration import aerodynamic_centre, calibrate_elastic_axis, divergence_speed
from .parameters import RunConfig


def _calibrate(args) -> int:
    if not (math.isfinite(args.divergence_speed) and 0 < args.divergence_speed <= 100):
        # the config's range of U, named after the option (check_value would name 'U')
        raise ValueError(f"--divergence-speed must be a speed in (0, 100] m/s, got {args.divergence_speed}")
    config = RunConfig.load(args.config, args.set or ())
    params = config.parameters
    x_ea = calibrate_elastic_axis(params, args.divergence_speed)
    calibrated = params.replace(x_ea=x_ea)
    result = {
        "x_ea": round(x_ea, 9),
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
                    "speed, from the steady UVLM on the configured lattice, equals --divergence-speed. Prints "
                    "JSON: x_ea (m), x_ea/c, the aerodynamic centre, and the check.")
    p.add_argument("--divergence-speed", type=float, required=True, help="target divergence speed in m/s (> 0)")
    p.add_argument("--config", default=None, help="config YAML (default: the schema defaults)")
    p.add_argument("--set", action="append", metavar="KEY=VALUE", help="override a config key, e.g. lattice.n_chord=8")
    p.set_defaults(func=_calibrate)
