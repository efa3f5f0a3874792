"""The `mdo sweep` subcommand (mdo.cli calls register(commands) with its subparsers).

STUDY.toml is a study file, or a sweep description: a file with only a [sweep] table
naming the study (relative to the description), its `vary` list of "KEY=VALUES" and
optionally `lhs` and `seed`; options given on the command line add to or override it.
"""

import tomllib
from pathlib import Path


def _description(args):
    """(study path, vary, lhs, seed) from the arguments and a sweep description, if any."""
    try:
        data = tomllib.loads(Path(args.study).read_text(encoding="utf-8"))
    except (OSError, tomllib.TOMLDecodeError):
        data = {}  # run_sweep reports an unreadable study file
    if set(data) != {"sweep"}:
        return args.study, args.vary or [], args.lhs, args.seed or 0
    table = data["sweep"]
    unknown = set(table) - {"study", "vary", "lhs", "seed"}
    if unknown or "study" not in table:
        raise ValueError(f"{args.study}: a [sweep] table needs study and takes vary, lhs, "
                         f"seed (unknown: {', '.join(sorted(unknown)) or 'none'})")
    study = Path(args.study).parent / table["study"]
    return (study, list(table.get("vary", [])) + (args.vary or []),
            args.lhs if args.lhs is not None else table.get("lhs"),
            args.seed if args.seed is not None else table.get("seed", 0))


def _sweep(args):
    from mdo.sweep import run_sweep, summary_table

    study, vary, lhs, seed = _description(args)
    result = run_sweep(study, vary, lhs=lhs, seed=seed,
                       workers=args.workers, scheduler=args.scheduler, out=args.out,
                       resume=args.resume, mode="analysis" if args.analysis else "optimize",
                       continuation=not args.no_continuation, progress=not args.quiet)
    print(summary_table(result))


def register(commands):
    """Add `sweep` to the subparsers of the `mdo` parser."""
    sweep = commands.add_parser("sweep", help="repeat a study over parameter values "
                                              "(grid or Latin hypercube) into one HDF5 file")
    sweep.add_argument("study", help="study file (studies/small_launcher.toml) or sweep "
                                     "description (studies/payload_sweep.toml)")
    sweep.add_argument("--vary", action="append", metavar="KEY=VALUES",
                       help="dotted key of the study file (mission.payload_mass, "
                            "stage.1.chamber_pressure, ...) and a list a,b,c or a range "
                            "first:last:count; several make a full grid")
    sweep.add_argument("--lhs", type=int, metavar="N",
                       help="N Latin-hypercube points of the ranges instead of the grid")
    sweep.add_argument("--seed", type=int,
                       help="sweep seed: of the hypercube and of each point's driver seed "
                            "(default 0)")
    engine = sweep.add_mutually_exclusive_group()
    engine.add_argument("--workers", type=int, default=1,
                        help="local worker processes (default 1: in this process)")
    engine.add_argument("--scheduler", metavar="ADDRESS",
                        help="Dask distributed scheduler, e.g. tcp://host:8786")
    sweep.add_argument("--out", required=True, metavar="SWEEP.h5", help="the sweep file")
    sweep.add_argument("--resume", action="store_true",
                       help="run only what --out lacks, in whichever pass it stopped")
    sweep.add_argument("--analysis", action="store_true",
                       help="run each point's model once instead of optimising")
    sweep.add_argument("--no-continuation", action="store_true",
                       help="optimise each point from the study's start only, not also "
                            "from its neighbours' optima")
    sweep.add_argument("--quiet", action="store_true", help="no progress bar")
    sweep.set_defaults(run=_sweep)
