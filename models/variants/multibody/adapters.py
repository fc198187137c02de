"""The multibody vehicle's Exudyn user functions: wheel-rail forces and their Jacobians
(flexible wheelsets and rigid bogies), the finiteness checks and the flange-clearance post-step
(a mixin of :class:`~bogiesim.models.variants.multibody.vehicle.MultibodyVehicle`)."""

from __future__ import annotations

import math

import numpy as np

from bogiesim.contact_user.geometry import ContactSolverError
from bogiesim.models.io.results import STATUS_CONTACT, STATUS_NONFINITE
from bogiesim.models.variants.exudyn_common import (
    PSI_INDEX,
    Y_INDEX,
    NonFiniteError,
)

_Y, _PSI = Y_INDEX, PSI_INDEX


class UserFunctionAdapters:
    """The force, Jacobian and post-step user functions of a :class:`MultibodyVehicle`."""

    # -- user functions -------------------------------------------------------------------------
    def _check_finite(self, values, what):
        # a finite sum means finite values (one C loop); only otherwise the exact check (the sum
        # of finite values can overflow)
        if math.isfinite(sum(values)):
            return
        if not all(math.isfinite(v) for v in values):
            self._record_failure(STATUS_NONFINITE, f"{what} became NaN or infinite")
            raise NonFiniteError(f"non-finite {what}: {list(values)}")

    def _wheelset_forces(self, i, q, q_t, t=0.0):
        self.force_evaluations += 1
        forces = self._ws_forces[i]
        track = None
        if self.curved:  # the track under the wheelset (docs/track.md eq. M1-M3)
            try:
                track = self.vehicle_track.wheelset_track(t, self.wheelset_x[i])
            except ValueError as exc:
                self._record_failure(STATUS_CONTACT, str(exc))
                raise
        # the compiled kernel (bogiesim.models.physics.fast_multibody_contact): its forces are finite and its state
        # was finite; on any status (or without it) the plain path with the checks below
        torque = None if self.traction is None else self.traction.at(t)[i]
        if torque is None:
            Q = forces.fast_forces(q, q_t) if track is None else forces.fast_forces(q, q_t, track)
        else:
            Q = forces.fast_forces(q, q_t, track, torque)
        if Q is None:
            self._check_finite(list(q) + list(q_t), "state")
            try:
                # the torque only with traction (a replaced force model takes q, q_t, track)
                extra = {} if torque is None else {"torque": torque}
                Q = (
                    forces.generalized_forces_python(q, q_t, **extra)
                    if track is None
                    else forces.generalized_forces_python(q, q_t, track=track, **extra)
                )
            except ContactSolverError as exc:  # or a torque beyond the adhesion limit
                self._record_failure(getattr(exc, "status", STATUS_CONTACT), str(exc))
                raise
            self._check_finite(Q, "wheel-rail forces")
        if self.curved:  # the wheelset's own inertial loads in its frame (eq. T1)
            Fy, Mz = self.vehicle_track.inertial_loads(
                t, self.wheelset_x[i], self._ws_mass, self._ws_yaw_inertia
            )
            Q = list(Q)
            Q[1] += Fy
            Q[5] += Mz
        return Q

    def _wheelset_force_function(self, i):
        def force(mbs, t, itemNumber, q, q_t):
            return self._wheelset_forces(i, q, q_t, t)

        return force

    def _wheelset_jacobian_function(self, i):
        """-fODE2 dQ/dq - fODE2_t dQ/dq_t by central differences in y, z, rx, rz and rates."""
        dq, dv = self.jacobian_steps

        def jacobian(mbs, t, itemNumber, q, q_t, fODE2, fODE2_t):
            J = np.zeros((6, 6))
            q = list(q)
            q_t = list(q_t)
            for which, factor, step in ((0, fODE2, dq), (1, fODE2_t, dv)):
                if factor == 0.0:
                    continue
                for col in (1, 2, 3, 5):
                    xp = [list(q), list(q_t)]
                    xm = [list(q), list(q_t)]
                    xp[which][col] += step
                    xm[which][col] -= step
                    Fp = self._wheelset_forces(i, *xp, t)
                    Fm = self._wheelset_forces(i, *xm, t)
                    for row in range(6):
                        J[row, col] -= factor * (Fp[row] - Fm[row]) / (2.0 * step)
            return J

        return jacobian

    def _rigid_forces(self, i, y, psi, dy, dpsi, t=0.0):
        self.force_evaluations += 1
        self._check_finite((y, psi, dy, dpsi), "state")
        try:
            if self.curved:
                x_b = self.layouts[i].x
                times = () if self.traction is None else (t,)  # the torque table's time
                Qy, Qpsi = self._rigid_wheel_rail[i].generalized_forces(
                    y, psi, dy, dpsi, self.vehicle_track.distance(t, x_b), *times
                )
                # the rigid bogie's inertial loads (frame and wheelsets; with the car body
                # fixed, its share too: docs/track.md eq. T1)
                Fy, Mz = self.vehicle_track.inertial_loads(
                    t, x_b, self._rigid_mass, self._rigid_yaw_inertia
                )
                Qy += Fy
                Qpsi += Mz
            else:
                times = () if self.traction is None else (None, t)
                Qy, Qpsi = self._rigid_wheel_rail[i].generalized_forces(y, psi, dy, dpsi, *times)
        except (ContactSolverError, ValueError) as exc:  # or the adhesion limit (traction.py)
            self._record_failure(getattr(exc, "status", STATUS_CONTACT), str(exc))
            raise
        self._check_finite((Qy, Qpsi), "wheel-rail forces")
        return Qy, Qpsi

    def _rigid_force_function(self, i):
        def force(mbs, t, itemNumber, q, q_t):
            Qy, Qpsi = self._rigid_forces(i, q[_Y], q[_PSI], q_t[_Y], q_t[_PSI], t)
            return [0.0, Qy, 0.0, 0.0, 0.0, Qpsi]

        return force

    def _rigid_jacobian_function(self, i):
        dq, dv = self.jacobian_steps

        def jacobian(mbs, t, itemNumber, q, q_t, fODE2, fODE2_t):
            J = np.zeros((6, 6))
            x = [q[_Y], q[_PSI], q_t[_Y], q_t[_PSI]]
            for k, (col, factor, step) in enumerate(
                ((_Y, fODE2, dq), (_PSI, fODE2, dq), (_Y, fODE2_t, dv), (_PSI, fODE2_t, dv))
            ):
                if factor == 0.0:
                    continue
                xp, xm = list(x), list(x)
                xp[k] += step
                xm[k] -= step
                Fp = self._rigid_forces(i, *xp, t)
                Fm = self._rigid_forces(i, *xm, t)
                J[_Y, col] -= factor * (Fp[0] - Fm[0]) / (2.0 * step)
                J[_PSI, col] -= factor * (Fp[1] - Fm[1]) / (2.0 * step)
            return J

        return jacobian

    # -- flange check ---------------------------------------------------------------------------
    def _wheelset_lateral(self, mbs=None, t=0.0):
        """Lateral track positions of all wheelset centres at the current state [m] (on a
        curved track at time ``t`` [s], relative to the rails under each wheelset)."""
        return [
            float(v)
            for v in self._wheelset_lateral_of((mbs or self.mbs).systemData.GetODE2Coordinates(), t)
        ]

    def _wheelset_lateral_of(self, q, t=0.0):
        """:meth:`_wheelset_lateral` from the system's ODE2 coordinates ``q`` (after Assemble)."""
        if self.flexible:
            if self.curved:  # relative to the rails' alignment (in the wheelset's frame)
                vt = self.vehicle_track
                return [
                    q[i] - vt.wheelset_track(t, x)[1]
                    for i, x in zip(self._ws_y_index, self.wheelset_x)
                ]
            return [q[i] for i in self._ws_y_index]
        out = []
        for k, ((i_y, i_psi), offsets) in enumerate(self._frame_lateral):
            if self.curved:  # the design line's offset and the alignment under each wheelset
                wr = self._rigid_wheel_rail[k]
                out.extend(
                    wr.wheelset_lateral_on_track(
                        float(q[i_y]),
                        float(q[i_psi]),
                        self.vehicle_track.distance(t, self.layouts[k].x),
                    )
                )
                continue
            s = math.sin(q[i_psi])
            out.extend(q[i_y] + a * s for a in offsets)
        return out

    def _post_step(self, mbs, t):
        """After every step: stop on a flange-clearance pass or a non-finite state."""
        if t > self._last_margin[0]:
            self._steps += 1
        # lean: this runs in Python after every step (docs/performance.md); a finite sum of the
        # whole system state means every coordinate is finite
        q = mbs.systemData.GetODE2Coordinates()
        if not math.isfinite(float(q.sum() + mbs.systemData.GetODE2Coordinates_t().sum())):
            self._stop = (STATUS_NONFINITE, "state became NaN or infinite", float(t))
            return False
        try:
            lateral = self._wheelset_lateral_of(q, t)
        except ValueError as exc:  # a wheelset off the track
            self._stop = (STATUS_CONTACT, str(exc), float(t))
            return False
        return self._margin_step(t, self.clearance - max(abs(v) for v in lateral))
