"""``python -m solver simulate``: one run of the coupled wing to a netCDF run file.

Example::

    python -m solver simulate --config config/config.yaml --set U=24 --set k_alpha2=500 \\
        --set gust.amplitude=0.1 --t-end 20 --out results/runs/NAME.nc
    python -m solver simulate --manifest results/configs/strip/batch~ID.yaml --run NAME --out NAME.nc

The workflow hands each run over as data: a full run configuration (``--config``, the
solver's own dump, :meth:`RunConfig.dump`) or one row of a run manifest (``--manifest``,
:func:`solver.parameters.dump_manifest`; ``simulate-batch`` runs every row).

Exit codes: 0 run finished (status ok); 1 the run failed (e.g. the corrector diverged):
the file is written with ``status = "failed: ... at t=... s"`` and the samples up to the
failure; 2 bad input (one line on stderr, nothing written).
"""

from __future__ import annotations

import argparse
import shlex
import sys
from pathlib import Path

from ..coupled import checkpoint_run, simulate, write_run
from ..parameters import RunConfig, check_value, load_manifest
from .main import output_path


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "simulate",
        help="run the coupled wing (structure + aerodynamics, Hamming predictor-corrector) to a netCDF file",
        description=(
            "Run the strongly coupled wing from t = 0 (impulsive start) to --t-end and write the "
            "time history (h m, h_dot m/s, alpha rad, alpha_dot rad/s, lift N, moment N m, CL, CM, "
            "corrector_iterations) with every parameter as attributes. Units SI. "
            "Exit code 0: ok; 1: the run failed (file written, status attribute says why); "
            "2: bad input (nothing written)."
        ),
    )
    parser.add_argument("--config", metavar="PATH", type=Path, default=None,
                        help="YAML config (keys, units and ranges: solver/config.schema.yaml); "
                             "default: the schema defaults, i.e. config/config.yaml")
    parser.add_argument("--set", metavar="KEY=VALUE", action="append", default=[], dest="overrides",
                        help="override a config key, dotted for sections, e.g. U=24 (m/s), "
                             "k_alpha2=500 (N m/rad^3), gust.amplitude=0.1 (fraction of U), "
                             "numerics.dt_factor=0.5; repeatable")
    parser.add_argument("--manifest", metavar="PATH", type=Path, default=None,
                        help="run manifest (YAML, name -> full run configuration; what the workflow writes for "
                             "a batch): run its row --run; --config and --set are refused with it")
    parser.add_argument("--run", metavar="NAME", default=None, help="the row of --manifest to run")
    parser.add_argument("--t-end", metavar="SECONDS", type=float, default=None,
                        help="end time in s (default: the config's t_end)")
    parser.add_argument("--out", metavar="PATH", type=output_path, required=True,
                        help="output netCDF file, written atomically (temporary file, then rename)")
    parser.add_argument("--aero", choices=("strip", "uvlm", "none"), default=None,
                        help="aerodynamic model (default: the config's aero, uvlm)")
    parser.add_argument("--quiet", action="store_true",
                        help="no progress on stderr (default: simulated time, percent and ETA about once a second)")
    parser.add_argument("--checkpoint", metavar="PATH", type=output_path, default=None,
                        help="write a checkpoint (.npz: solver state, samples so far, config) every "
                             "--checkpoint-every seconds of wall time and at the end")
    parser.add_argument("--checkpoint-every", metavar="SECONDS", type=float, default=60.0,
                        help="wall-clock seconds between checkpoints (default 60)")
    parser.add_argument("--resume", metavar="PATH", type=Path, default=None,
                        help="continue the run saved in this checkpoint; its config is used, so "
                             "--config and --set are refused; --t-end may extend the run")
    parser.add_argument("--threads", metavar="N", type=int, default=1,
                        help="numba threads for the Biot-Savart kernels (default 1: a sweep runs one job "
                             "per core, and oversubscribed parallel kernels are many times slower)")
    parser.set_defaults(func=run)


def run_settings(config: RunConfig) -> dict:
    """Keyword arguments of :func:`solver.simulate` for one run configuration."""
    params = config.parameters
    return {"params": params, "U": config.U, "t_end": config.t_end, "aero": config.aero,
            "initial_state": config.initial_state, "gust": config.gust.build(params.chord, config.U)}


def _manifest_row(path: Path, name: str | None) -> RunConfig:
    runs = load_manifest(path)
    if name not in runs:
        raise ValueError(f"--run {name!r} is not a run of the manifest {str(path)!r}; valid: one of "
                         + ", ".join(runs))
    return runs[name]


def _run_settings(args: argparse.Namespace) -> dict:
    """Keyword arguments of :func:`solver.simulate` from the command line (validated)."""
    if args.manifest is not None and (args.config is not None or args.overrides or args.resume is not None):
        raise ValueError("--manifest holds the whole configuration of each run; drop --config, --set and --resume")
    if (args.run is None) != (args.manifest is None):
        raise ValueError("--manifest and --run go together: the manifest file and the name of its run")
    if args.resume is None:
        config = (_manifest_row(args.manifest, args.run) if args.manifest is not None
                  else RunConfig.load(args.config, args.overrides))
        if args.t_end is not None or args.aero is not None:
            changes = {"t_end": args.t_end, "aero": args.aero}
            config = RunConfig.from_mapping(
                {**config.to_mapping(), **{k: v for k, v in changes.items() if v is not None}})
        return run_settings(config)
    if args.config is not None or args.overrides:
        raise ValueError("--resume takes the configuration from the checkpoint; drop --config and --set")
    settings = checkpoint_run(args.resume)
    if args.aero is not None and args.aero != settings["aero"]:
        raise ValueError(f"--aero {args.aero}: the checkpoint was written with aero = {settings['aero']}")
    if args.t_end is not None:
        settings["t_end"] = check_value("t_end", args.t_end)
    return settings


def simulate_to_file(settings: dict, out: str | Path, *, command: str | None, quiet: bool,
                     checkpoint=None, checkpoint_every: float = 60.0, resume=None) -> int:
    """One run to its netCDF file; the exit code: 0 ok, 1 the run failed (file written,
    marked failed). What `simulate` and each run of `simulate-batch` do."""
    ds = simulate(
        **settings,
        checkpoint=checkpoint,
        checkpoint_every=checkpoint_every,
        resume=resume,
        progress=not quiet,
        command=command,
    )
    write_run(ds, out)
    status = ds.attrs["status"]
    if status != "ok":
        print(f"simulate: run {status}; wrote {out} marked failed", file=sys.stderr)
        return 1
    if not quiet:
        print(f"simulate: wrote {out}", file=sys.stderr)
    return 0


def run(args: argparse.Namespace) -> int:
    settings = _run_settings(args)  # every ValueError here: exit 2, nothing written
    if not args.checkpoint_every > 0:
        raise ValueError(f"--checkpoint-every must be > 0 s; got {args.checkpoint_every}")
    command = "python -m solver " + shlex.join(sys.argv[1:]) if sys.argv[1:] else None
    return simulate_to_file(settings, args.out, command=command, quiet=args.quiet, checkpoint=args.checkpoint,
                            checkpoint_every=args.checkpoint_every, resume=args.resume)
