"""Run every benchmark and print its figures (about fifteen minutes on two cores)."""

from benchmarks import (atmosphere_speed, study_figures, sweep_curves, sweep_speed,
                        trajectory_derivatives, trajectory_speed, validation)

if __name__ == "__main__":
    validation.main()
    atmosphere_speed.main()
    trajectory_speed.main()
    trajectory_derivatives.main()
    study_figures.main()
    sweep_speed.main()
    sweep_curves.main()
