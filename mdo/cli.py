"""The `mdo` command. Bad input ends with one line on stderr and exit status 2."""

import argparse
import json
import os
import sys

import numpy as np

from components.atmosphere import atmosphere
from components.propellants import PROPELLANTS
from components.propulsion import CYCLE_ISP_FACTOR, engine_performance
from mdo.case_commands import register as register_case_commands
from mdo.sweep_commands import register as register_sweep_commands


class _Parser(argparse.ArgumentParser):
    """argparse that reports usage errors in one line with status 2."""

    def error(self, message):
        self.exit(2, f"mdo: error: {message}\n")


def _engine(args):
    perf = engine_performance(args.propellant, args.chamber_pressure * 1e6, args.mixture_ratio,
                              args.expansion_ratio, cycle=args.cycle, ideal=args.ideal)
    result = {"propellant": args.propellant, "chamber_pressure_pa": args.chamber_pressure * 1e6,
              "mixture_ratio": args.mixture_ratio, "expansion_ratio": args.expansion_ratio,
              "cycle": args.cycle, "ideal": args.ideal,
              "isp_vac_s": float(perf.isp_vac), "isp_sl_s": float(perf.isp_sl),
              "c_star_mps": float(perf.c_star), "thrust_coefficient": float(perf.thrust_coefficient),
              "exit_pressure_pa": float(perf.exit_pressure),
              "chamber_temperature_k": float(perf.chamber_temperature)}
    if args.json:
        print(json.dumps(result))
        return
    print(f"{args.propellant}  Pc {args.chamber_pressure:g} MPa  O/F {args.mixture_ratio:g}  "
          f"eps {args.expansion_ratio:g}  ({'ideal CEA' if args.ideal else args.cycle})")
    print(f"  Isp vacuum     {result['isp_vac_s']:9.1f} s")
    print(f"  Isp sea level  {result['isp_sl_s']:9.1f} s")
    print(f"  c*             {result['c_star_mps']:9.1f} m/s")
    print(f"  CF vacuum      {result['thrust_coefficient']:9.4f}")
    print(f"  exit pressure  {result['exit_pressure_pa']:9.0f} Pa")
    print(f"  chamber T      {result['chamber_temperature_k']:9.0f} K")


def _atmosphere(args):
    altitudes = np.array(args.altitude_km) * 1e3
    state = atmosphere(altitudes)
    rows = [{"altitude_m": float(z), "temperature_k": float(t), "pressure_pa": float(p),
             "density_kgm3": float(r), "speed_of_sound_mps": float(a)}
            for z, t, p, r, a in zip(altitudes, *state)]
    if args.json:
        print(json.dumps(rows))
        return
    print(f"{'h (km)':>9} {'T (K)':>9} {'p (Pa)':>12} {'rho (kg/m3)':>12} {'a (m/s)':>9}")
    for row in rows:
        print(f"{row['altitude_m'] / 1e3:9.2f} {row['temperature_k']:9.2f} "
              f"{row['pressure_pa']:12.5g} {row['density_kgm3']:12.5g} "
              f"{row['speed_of_sound_mps']:9.2f}")


def _fly(args):
    from mdo.fly import fly, result_to_json, summary
    from mdo.plots import plot_ascent
    from mdo.vehicle_file import load_vehicle

    name, vehicle, mission, plan = load_vehicle(args.vehicle)
    result = fly(vehicle, mission, plan, seed=args.seed)
    paths = plot_ascent(result.history, args.plot, title=name) if (
        args.plot and result.history) else []
    if args.json:
        print(json.dumps(result_to_json(result)))
        return
    print(summary(name, result))
    for path in paths:
        print(f"  figure: {path}")


def _optimize(args):
    from mdo.report import design_report
    from mdo.study import load_study, run_study

    study = load_study(args.study)
    result = run_study(study, args.out, progress=None if args.quiet else sys.stderr)
    print(f"{study.name}: lift-off mass minimised in {result.wall_time:.1f} s, "
          f"{result.trajectory_solves} trajectory solves "
          f"({result.swarm_searches} needed the particle swarm)")
    print(design_report(result.problem, len(study.stages), result.success, result.message,
                        result.optimality, result.runs))
    if result.recording:
        print(f"\ncases recorded in {result.recording}")


def build_parser():
    """The argument parser of `mdo` and its subcommands."""
    parser = _Parser(prog="mdo", description="Launch-vehicle multidisciplinary design tools.")
    commands = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    engine = commands.add_parser("engine", help="performance of a liquid rocket engine")
    engine.add_argument("propellant", help=f"one of {', '.join(PROPELLANTS)}")
    engine.add_argument("--chamber-pressure", type=float, required=True, help="MPa")
    engine.add_argument("--mixture-ratio", type=float, required=True, help="O/F by mass")
    engine.add_argument("--expansion-ratio", type=float, required=True, help="Ae/At")
    engine.add_argument("--cycle", default="staged_combustion", choices=tuple(CYCLE_ISP_FACTOR))
    engine.add_argument("--ideal", action="store_true", help="ideal CEA values, no losses")
    engine.add_argument("--json", action="store_true", help="one JSON object on stdout")
    engine.set_defaults(run=_engine)

    atm = commands.add_parser("atmosphere", help="US Standard Atmosphere 1976")
    atm.add_argument("altitude_km", type=float, nargs="+", help="geometric altitudes, km")
    atm.add_argument("--json", action="store_true", help="one JSON array on stdout")
    atm.set_defaults(run=_atmosphere)

    fly = commands.add_parser("fly", help="optimal ascent of a fixed vehicle (TOML file)")
    fly.add_argument("vehicle", help="vehicle file, see examples/*.toml")
    fly.add_argument("--json", action="store_true", help="one JSON object on stdout")
    fly.add_argument("--seed", type=int, default=0, help="particle swarm seed (default 0)")
    fly.add_argument("--plot", metavar="DIR", help="write PNG figures of the ascent into DIR")
    fly.set_defaults(run=_fly)

    optimize = commands.add_parser("optimize", help="minimise the lift-off mass of a study")
    optimize.add_argument("study", help="study file, see studies/small_launcher.toml")
    optimize.add_argument("--out", metavar="FILE.h5",
                          help="record the cases here (default: the study's recording.file)")
    optimize.add_argument("--quiet", action="store_true",
                          help="no line per driver iteration on stderr")
    optimize.set_defaults(run=_optimize)

    register_case_commands(commands)
    register_sweep_commands(commands)
    return parser


def main(argv=None):
    """Entry point of the `mdo` console script."""
    args = build_parser().parse_args(argv)
    try:
        args.run(args)
    except ValueError as error:
        print(f"mdo {args.command}: error: {error}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # the reader of our output left (mdo cases ... | head)
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    return 0


if __name__ == "__main__":
    sys.exit(main())
