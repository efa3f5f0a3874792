"""Engine sizing against real engines, identities of rocket performance, and partials."""

import numpy as np
import openmdao.api as om
import pytest

from components.propulsion import (SEA_LEVEL_PRESSURE, STANDARD_GRAVITY, PropulsionComp,
                                   engine_mass, engine_performance)
from components.thermochemistry import ideal_performance
from tests.conftest import assert_partials_ok, number, read_csv

# Sources: the engines' published data as named per row in components/data/validation/real_engines.csv.
ENGINES = [row for row in read_csv("real_engines.csv")
           if all(number(row[k]) for k in ("chamber_pressure_pa", "mixture_ratio",
                                            "expansion_ratio", "isp_vac_s"))]
# Sea-level Isp is checked only for engines whose published sea-level Isp shows a flowing
# nozzle (at least 70 % of vacuum Isp): a vacuum engine at sea level separates its flow,
# which the full-flowing nozzle model does not describe (the J-2's 200 s).
BOOSTER_ENGINES = [row for row in ENGINES if number(row["isp_sl_s"])
                   and float(row["isp_sl_s"]) > 0.7 * float(row["isp_vac_s"])]


def _performance(row):
    return engine_performance(row["propellant"], float(row["chamber_pressure_pa"]),
                              float(row["mixture_ratio"]), float(row["expansion_ratio"]),
                              cycle=row["cycle"])


def test_enough_distinct_real_engines():
    assert len({row["engine"].split(" (")[0] for row in ENGINES}) >= 6


@pytest.mark.parametrize("row", ENGINES, ids=lambda row: row["engine"])
def test_vacuum_isp_of_real_engines_within_5_percent(row):
    assert _performance(row).isp_vac == pytest.approx(float(row["isp_vac_s"]), rel=0.05)


@pytest.mark.parametrize("row", BOOSTER_ENGINES, ids=lambda row: row["engine"])
def test_sea_level_isp_of_booster_engines_within_5_percent(row):
    assert _performance(row).isp_sl == pytest.approx(float(row["isp_sl_s"]), rel=0.05)


def test_engine_mass_relation_against_real_engines():
    # Akin's relation is a regression of past engines; its scatter on single engines is
    # wide (Merlin 1D is far lighter, RS-68 far heavier), so the check is on the median.
    rows = [row for row in read_csv("real_engines.csv")
            if number(row["mass_kg"]) and number(row["expansion_ratio"])]
    errors = np.array([engine_mass(float(row["thrust_vac_n"]), float(row["expansion_ratio"]))
                       / float(row["mass_kg"]) - 1 for row in rows])
    assert len(rows) >= 6
    assert np.median(np.abs(errors)) < 0.35


def test_ideal_option_returns_cea_values():
    ideal = engine_performance("lox_lh2", 7e6, 6.0, 80.0, ideal=True)
    table = ideal_performance("lox_lh2", 7e6, 6.0, 80.0)
    assert ideal.isp_vac == pytest.approx(table.isp_vac, rel=1e-12)
    assert ideal.c_star == pytest.approx(table.c_star, rel=1e-12)


def _engine_problem(**options):
    problem = om.Problem()
    problem.model.add_subsystem("engine", PropulsionComp(**options), promotes=["*"])
    problem.setup(force_alloc_complex=True)
    return problem


def test_component_obeys_the_thrust_equations():
    # Independent identities: F = Pc At CF; mdot = F / (g0 Isp); F_sl = F - p0 Ae.
    problem = _engine_problem(propellant="lox_rp1", num_engines=9, cycle="staged_combustion")
    problem.set_val("chamber_pressure", 9.7e6)
    problem.set_val("mixture_ratio", 2.36)
    problem.set_val("expansion_ratio", 16.0)
    problem.set_val("engine_thrust_vac", 914e3)
    problem.run_model()
    value = {name: problem.get_val(name)[0] for name in
             ("thrust_coefficient", "throat_area", "isp_vac", "isp_sl", "mass_flow", "exit_area",
              "thrust_sl", "thrust_vac", "exit_diameter")}
    assert 9.7e6 * value["throat_area"] * value["thrust_coefficient"] == pytest.approx(914e3)
    assert value["mass_flow"] == pytest.approx(9 * 914e3 / (STANDARD_GRAVITY * value["isp_vac"]))
    assert value["thrust_sl"] == pytest.approx(9 * 914e3 - SEA_LEVEL_PRESSURE * value["exit_area"])
    assert value["isp_sl"] == pytest.approx(value["thrust_sl"] / (value["mass_flow"]
                                                                  * STANDARD_GRAVITY))
    assert value["exit_area"] == pytest.approx(9 * 16.0 * value["throat_area"])
    assert value["exit_diameter"] == pytest.approx(np.sqrt(4 * 16.0 * value["throat_area"]
                                                           / np.pi))


@pytest.mark.parametrize("propellant, cycle, pc, mr, eps", [
    ("lox_rp1", "gas_generator", 9.7e6, 2.36, 16.0),
    ("lox_lh2", "staged_combustion", 20.6e6, 6.03, 69.0),
    ("lox_ch4", "staged_combustion", 25e6, 3.6, 35.0),
    ("n2o4_udmh", "pressure_fed", 1.2e6, 2.0, 150.0),
])
def test_partials(propellant, cycle, pc, mr, eps):
    problem = _engine_problem(propellant=propellant, num_engines=3, cycle=cycle)
    problem.set_val("chamber_pressure", pc)
    problem.set_val("mixture_ratio", mr)
    problem.set_val("expansion_ratio", eps)
    problem.set_val("engine_thrust_vac", 500e3)
    problem.run_model()
    assert_partials_ok(problem, atol=1e-10, rtol=2e-5)


@pytest.mark.parametrize("call, field", [
    (lambda: engine_performance("hydrazine", 1e6, 1.0, 50.0), "propellant"),
    (lambda: engine_performance("lox_rp1", 10e6, 2.5, 20.0, cycle="turbo"), "engine cycle"),
    (lambda: engine_mass(-1.0, 20.0), "thrust"),
    (lambda: engine_mass(1e5, 0.9), "expansion ratio"),
])
def test_bad_input_is_a_clear_error(call, field):
    with pytest.raises(ValueError, match=field):
        call()


def test_component_rejects_zero_thrust():
    problem = _engine_problem()
    problem.set_val("engine_thrust_vac", 0.0)
    with pytest.raises(ValueError, match="thrust"):
        problem.run_model()
