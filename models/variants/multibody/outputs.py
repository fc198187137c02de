# mypy: disable-error-code="attr-defined"
# (a mixin of MultibodyVehicle: its attributes are set in vehicle.py's __init__)
"""Outputs of a multibody run: per-wheel quantities, the per-body table of the second CSV, and
the run adapter of the ``multibody`` variant (a mixin of
:class:`~bogiesim.models.variants.multibody.vehicle.MultibodyVehicle`)."""

from __future__ import annotations

import math

import numpy as np

from bogiesim.contact_user.wheelset_contact import FLANGE_ANGLE
from bogiesim.models.physics import track as tk
from bogiesim.models.physics.multibody_contact import WHEEL_OUTPUTS
from bogiesim.models.physics.wheel_rail import WHEELS
from bogiesim.models.variants.base import track_table_header
from bogiesim.models.variants.exudyn_common import (
    PSI_INDEX,
    Y_INDEX,
)
from bogiesim.models.variants.multibody.common import (
    WHEEL_QUANTITIES_2DOF,
)

_Y, _PSI = Y_INDEX, PSI_INDEX


class OutputTables:
    """Per-sample wheel and body tables of a :class:`MultibodyVehicle`'s last run."""

    # -- outputs --------------------------------------------------------------------------------
    def wheel_states(self, k: int):
        """Per-wheel quantities of all wheelsets at sample ``k`` of the last run.

        Returns a list over the wheelsets (front to rear) of ``(left, right)`` tuples in the
        order of :data:`bogiesim.models.physics.multibody_contact.WHEEL_OUTPUTS`, and the wheelsets' ``(y, z,
        roll, yaw)`` in the contact geometry's convention (z from the nominal height r0).
        """
        wheels, poses = [], []
        t = float(self.sample_times[k])
        if self.flexible:
            for i, name in enumerate(f"ws{j + 1}" for j in range(len(self.wheelset_nodes))):
                q, q_t = self.samples[name]
                track = (
                    self.vehicle_track.wheelset_track(t, self.wheelset_x[i])
                    if self.curved
                    else None
                )
                torque = None if self.traction is None else self.traction.at(t)[i]
                _, lr, (roll, yaw) = self._ws_forces[i].evaluate(q[k], q_t[k], track, torque)
                wheels.append(tuple(lr))
                # on a curved track: lateral and vertical relative to the rails under it
                y, z = float(q[k][1]), float(q[k][2])
                if track is not None:
                    y, z = y - float(track[1]), z - float(track[3])
                poses.append((y, z, roll, yaw))
            return wheels, poses
        for b, wr in enumerate(self._rigid_wheel_rail):
            q, q_t = self.samples[f"frame{b + 1}"]
            s = self.vehicle_track.distance(t, self.layouts[b].x) if self.curved else None
            ev = wr.evaluate(q[k][_Y], q[k][_PSI], q_t[k][_Y], q_t[k][_PSI], s, t)
            per_ws = []
            for i, x_rel in enumerate(wr.wheelset_x):
                pair = tuple(
                    (
                        w.N,
                        0.0,
                        w.Tx,
                        w.Ty,
                        w.Mz,
                        w.gamma1,
                        w.gamma2,
                        w.gamma6,
                        w.contact_angle,
                        w.rolling_radius,
                    )
                    for w in ev.wheels[2 * i : 2 * i + 2]
                )
                yaw = ev.wheelset_yaw[i] if self.curved else float(q[k][_PSI])
                per_ws.append(
                    (
                        x_rel,
                        pair,
                        (ev.wheelset_lateral[i], ev.wheelset_z[i], ev.wheelset_roll[i], yaw),
                    )
                )
            for _, pair, pose in sorted(per_ws, key=lambda e: -e[0]):  # front to rear
                wheels.append(pair)
                poses.append(pose)
        return wheels, poses

    def track_table(self):
        """``(header, rows)`` of the run's track table on a curved track
        (:attr:`bogiesim.models.variants.base.RunResult.track`): the track at the front bogie
        centre (:data:`bogiesim.models.physics.track.TRACK_COLUMNS`) and the front bogie's two
        wheelsets' lateral positions and yaw relative to their rails."""
        t = self.sample_times
        cols = tk.track_columns(self.track, self.s0 + self.speed * t, self.speed, self.g)
        ws = np.empty((t.size, 4))
        for k in range(t.size):
            _, poses = self.wheel_states(k)
            for i in range(2):
                ws[k, 2 * i] = poses[i][0]
                ws[k, 2 * i + 1] = poses[i][3]
        return track_table_header(2), np.column_stack([cols, ws])

    def output_tables(self):
        """``(wheels, body_header, body_rows)`` of the last run.

        ``wheels``: (n, 4 x len(WHEEL_QUANTITIES)) front-bogie wheel quantities in the columns of
        :func:`bogiesim.models.workflows.run.wheel_columns` (ws1/ws2 left/right x gamma1, gamma2, gamma6, Tx, Ty,
        Mz, N). ``body_header``/``body_rows``: per-body states (frames, wheelsets, car body) and
        per-wheel contact quantities of all wheels, for the second CSV.
        """
        n = self.sample_times.size
        n_ws = len(self.wheelset_nodes)
        header = ["t [s]"]
        for k in range(len(self.frame_nodes)):
            header += [
                f"frame{k + 1}_{c}"
                for c in (
                    "y [m]",
                    "z [m]",
                    "roll [rad]",
                    "pitch [rad]",
                    "yaw [rad]",
                    "dy [m/s]",
                    "dyaw [rad/s]",
                )
            ]
        for i in range(n_ws):
            header += [
                f"ws{i + 1}_{c}"
                for c in ("y [m]", "z [m]", "roll [rad]", "yaw [rad]", "dy [m/s]", "dyaw [rad/s]")
            ]
        header += [
            f"car_body_{c}"
            for c in (
                "x [m]",
                "y [m]",
                "z [m]",
                "roll [rad]",
                "pitch [rad]",
                "yaw [rad]",
                "dy [m/s]",
                "dyaw [rad/s]",
            )
        ]
        for i in range(n_ws):
            for side in ("left", "right"):
                header += [f"ws{i + 1}_{side}_{q} {u}" for q, u in WHEEL_OUTPUTS]
        rows = np.empty((n, len(header)))
        main = np.empty((n, 4 * len(WHEEL_QUANTITIES_2DOF)))
        index = {q: j for j, (q, _) in enumerate(WHEEL_OUTPUTS)}

        def main_values(w, side):
            """The main CSV's quantities of one wheel: the outputs, plus Y, Q (track frame,
            EN 14363 signs), the flange patch's normal force from N, Ty and the angle, and the
            adhesion coefficient Tx/N."""
            N, Ty, delta = w[index["N"]], w[index["Ty"]], w[index["contact_angle"]]
            ny, nz = -side * math.sin(delta), math.cos(delta)
            extra = {
                "Y": -(nz * Ty + ny * N),
                "Q": -ny * Ty + nz * N,
                "flange_N": N if delta > FLANGE_ANGLE else 0.0,
                "Tx/N": w[index["Tx"]] / N if N > 0.0 else 0.0,
            }
            return [extra[q] if q in extra else w[index[q]] for q in WHEEL_QUANTITIES_2DOF]

        order = [(i - 1, 0 if side == "left" else 1) for i, side in WHEELS]
        for k in range(n):
            wheels, poses = self.wheel_states(k)
            row = [self.sample_times[k]]
            for b in range(len(self.frame_nodes)):
                q, q_t = self.samples[f"frame{b + 1}"]
                row += [q[k][1], q[k][2], q[k][3], q[k][4], q[k][5], q_t[k][1], q_t[k][5]]
            for i in range(n_ws):
                q, q_t = self.samples[f"ws{i + 1}"]
                y, z, roll, yaw = poses[i]
                row += [y, z, roll, yaw, q_t[k][1], q_t[k][5]]
            q, q_t = self.samples["car_body"]
            row += [q[k][0], q[k][1], q[k][2], q[k][3], q[k][4], q[k][5], q_t[k][1], q_t[k][5]]
            for pair in wheels:
                for w in pair:
                    row += list(w)
            rows[k] = row
            main[k] = [v for i, j in order for v in main_values(wheels[i][j], 1 - 2 * j)]
        return main, header, rows
