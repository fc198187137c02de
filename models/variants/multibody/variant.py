"""The ``multibody`` model variant (:class:`~bogiesim.models.variants.base.ModelVariant`)."""

from __future__ import annotations

from bogiesim.models.variants.base import RunResult, Table, check_track, check_traction
from bogiesim.models.variants.multibody.common import multibody_options
from bogiesim.models.variants.multibody.vehicle import (
    MultibodyVehicle,
    multibody_linear_system,
    simulate_multibody_speed,
)

__all__ = ["MultibodyVariant"]


class MultibodyVariant:
    """Wheelsets on a primary suspension, a moving car body, the full vehicle: what is free comes
    from the scenario's ``multibody:`` block (none: the paper's case (a))."""

    name = "multibody"
    summary = (
        "wheelsets on a primary suspension, a moving car body, the full vehicle (the "
        "scenario's multibody: block)"
    )

    def check(self, scenario, pset):
        options = multibody_options(scenario)
        problem = options.validate() or options.check_suspension(scenario.suspension)
        if problem:
            return (f"multibody.{problem[0]}", problem[1])
        if options.wheelsets == "flexible" and pset.primary_suspension is None:
            return (
                "multibody.wheelsets",
                "flexible wheelsets need a 'primary suspension' "
                f"section in the parameter set {pset.name!r}",
            )
        if options.wheelsets == "flexible" and getattr(scenario, "wheel_rail", None) is not None:
            return (
                "wheel rail",
                "flexible wheelsets run on the parameter set's cones only "
                "(bogiesim.models.physics.multibody_contact); use 'wheelsets: rigid' for "
                "profiles, or remove the block",
            )
        if options.wheelsets == "rigid" and options.normal_contact_damping is not None:
            return (
                "multibody.normal contact damping [N s/m]",
                "applies to flexible wheelsets only (rigid wheelsets take their normal "
                "forces from the paper's static split); remove it or use 'wheelsets: "
                "flexible'",
            )
        problem = check_traction(scenario, 2 * options.bogies)
        if problem:
            return problem
        problem = check_track(scenario, _wheelset_positions(scenario, pset))
        if problem:
            return problem
        integ, out = scenario.integrator, scenario.outputs
        if out.sample_period < integ.step_size * (1 - 1e-9):
            return (
                "outputs.sample period [s]",
                f"{out.sample_period:g} s is below the integrator's step "
                f"{integ.step_size:g} s: samples would only repeat steps",
            )
        return None

    def run(self, scenario, pset, speed: float, end_time: float):
        traj, main, (header, rows), extra = simulate_multibody_speed(
            scenario, pset, speed, end_time
        )
        table = extra.pop("track_table", None)
        track = Table(tuple(table[0]), table[1]) if table is not None and traj.t.size else None
        return RunResult(traj, main, Table(tuple(header), rows), extra, track)

    def linear_system(self, pset, speed: float, suspension: str, creep_law: str, scenario=None):
        """Exudyn's linearization in the constraints' null space, front frame's y and yaw first
        (:meth:`MultibodyVehicle.linear_system`)."""
        return multibody_linear_system(
            pset, speed, suspension, multibody_options(scenario), creep_law
        )

    def critical_mode_details(
        self, pset, speed: float, suspension: str, creep_law: str, scenario=None
    ):
        """Every body's share in the least-damped mode (``critical_mode.bodies``)."""
        vehicle = MultibodyVehicle(pset, speed, suspension, creep_law, multibody_options(scenario))
        return {"bodies": vehicle.mode_participation()["bodies"]}


def _wheelset_positions(scenario, pset) -> list[float]:
    """The wheelsets' positions ahead of the front bogie centre [m] of the scenario's vehicle
    (the rear bogie mirrored about the car body's mass centre)."""
    xs = [float(x) for x in pset.bogie.wheelset_x]
    options = multibody_options(scenario)
    x_rear = 2.0 * float(pset.car_body.mass_centre[0])
    if options.bogies == 2:
        xs += [x_rear - x for x in pset.bogie.wheelset_x]
    if options.car_body != "fixed":
        xs.append(x_rear)  # the car body's rear end on its support
    return xs
