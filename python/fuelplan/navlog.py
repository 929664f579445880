"""The navigation log of a route plan (issue 17, FIDELITY F-50): one row a segment of the optimum path
(between two distance nodes), as a pilot's log prints it, with top of climb and top of
descent and totals that are the sums of the rows.

Every number comes from the core: the path, burns and times from the dynamic program; the
temperature, density, head- and crosswind from ``physical_route_weather`` at the segment's two
ends (the plan's weather samples, one at each distance node, F-100) on its leg's true course (the segment's value is the mean of its two ends, as the burn
uses them, FIDELITY F-46); CAS and Mach from ``airspeeds`` at the segment's mean pressure
altitude, temperature and TAS. The ground speed is the segment's slant distance over its time.

Units: distance nmi; courses deg (true; magnetic = true + variation, variation west-positive);
pressure altitude ft; TAS, CAS, ground speed, winds kt (headwind positive against, crosswind
positive from the right); temperature and ISA deviation deg C; fuel flow lb/h; time min; fuel lb.
"""

from __future__ import annotations

import datetime as _dt
import math
from dataclasses import dataclass

import numpy as np

from . import _wrapped
from ._extras import require
from .errors import check_status

__all__ = ["NavLog", "LEG_KEYS"]

_api = _wrapped.Fuelplan_Api

#: The keys of each ``legs`` entry of ``--json`` (and the CSV columns), in order.
LEG_KEYS = ("from", "to", "phase", "event", "distance_nmi", "true_course", "magnetic_course",
            "pressure_altitude_start_ft", "pressure_altitude_ft", "tas_kt", "cas_kt", "mach",
            "ground_speed_kt", "headwind_kt", "crosswind_kt", "temperature_c", "isa_deviation_c",
            "fuel_flow_lb_h", "time_min", "eta", "fuel_lb", "fuel_remaining_lb")

_FT_PER_NMI = 6076.1155
_FPS_PER_KT = _FT_PER_NMI / 3600.0


def _isa_c(hp):
    """The ISA temperature (deg C) at pressure altitudes hp (ft), from the core."""
    hp = np.atleast_1d(np.asarray(hp, dtype=np.float64)).copy()
    out = np.zeros_like(hp)
    status, message = _api.isa_temperature(hp, out)
    check_status(status, message)
    return out


@dataclass(frozen=True)
class NavLog:
    """The navigation log: ``legs`` (a tuple of dicts with :data:`LEG_KEYS`) and the totals,
    each the sum of the legs; ``route_plan`` the plan it logs. Text: ``report.navlog_report``;
    JSON and CSV: ``export.navlog_json``, ``export.navlog_csv``."""

    title: str
    legs: tuple
    route_plan: object

    @classmethod
    def from_route_plan(cls, rp) -> "NavLog":
        plan = rp.plan
        d = np.asarray(plan.distance_nodes, dtype=np.float64)
        hp = np.asarray(plan.pressure_altitude, dtype=np.float64)
        tas = np.asarray(plan.tas, dtype=np.float64)
        burn, time_s = plan.segment_burn, plan.segment_time
        nseg = len(d) - 1

        wp = rp.waypoint_distance
        leg_of = np.clip(np.searchsorted(wp, d[:-1], side="right") - 1, 0, len(rp.legs) - 1)
        course = np.array([rp.legs[i].true_course for i in leg_of])
        var = np.array([rp.legs[i].variation for i in leg_of])
        # Weather at both ends of each segment on the segment's course, from the core, with the
        # samples the plan used (one at each distance node, FIDELITY F-100).
        weather = rp.samples.levels
        levels = [lv for lvs in weather for lv in lvs]
        args = (np.asarray(rp.samples.distance, dtype=np.float64).copy(),
                np.array([len(x) for x in weather], dtype=np.int32),
                np.array([lv.altitude_ft for lv in levels]), np.array([lv.direction_deg for lv in levels]),
                np.array([lv.speed_kt for lv in levels]), np.array([lv.temperature_c for lv in levels]))
        ends = {}
        for name, dd, hh in (("a", d[:-1], hp[:-1]), ("b", d[1:], hp[1:])):
            out = [np.zeros(nseg) for _ in range(4)]
            status, message = _api.physical_route_weather(*args, dd.copy(), hh.copy(), course.copy(), *out)
            check_status(status, message)
            ends[name] = out
        temp = 0.5 * (ends["a"][0] + ends["b"][0])
        head = 0.5 * (ends["a"][2] + ends["b"][2])
        cross = 0.5 * (ends["a"][3] + ends["b"][3])
        hmean = 0.5 * (hp[:-1] + hp[1:])
        vmean = 0.5 * (tas[:-1] + tas[1:])
        isa = _isa_c(hmean)
        cas, mach = np.zeros(nseg), np.zeros(nseg)
        status, message = _api.airspeeds(hmean.copy(), temp.copy(), vmean.copy(), cas, mach)
        check_status(status, message)
        slant_nmi = np.sqrt(((d[1:] - d[:-1]) * _FT_PER_NMI) ** 2 + (hp[1:] - hp[:-1]) ** 2) / _FT_PER_NMI
        gs = slant_nmi / (time_s / 3600.0)
        # Top of climb: the end of the climb from the departure; top of descent: the start of
        # the descent into the arrival.
        dh = np.diff(hp)
        toc = 0
        while toc < nseg and dh[toc] > 0:
            toc += 1
        tod = nseg
        while tod > 0 and dh[tod - 1] < 0:
            tod -= 1
        names = cls._node_names(rp, d)
        fuel = rp.fuel
        remaining = fuel.fuel_on_board - fuel.taxi
        clock = rp.route.departure_time
        legs = []
        for k in range(nseg):
            remaining -= float(burn[k])
            phase = "climb" if dh[k] > 0 else "descent" if dh[k] < 0 else "cruise"
            event = ("TOC" if k == toc - 1 else "") + ("TOD" if k == tod and tod < nseg else "")
            eta = None
            if clock is not None:
                eta = (clock + _dt.timedelta(seconds=float(np.sum(time_s[:k + 1])))).strftime("%H%MZ")
            legs.append({
                "from": names[k], "to": names[k + 1], "phase": phase, "event": event,
                "distance_nmi": float(d[k + 1] - d[k]), "true_course": float(course[k]),
                "magnetic_course": float((course[k] + var[k]) % 360.0),
                "pressure_altitude_start_ft": float(hp[k]), "pressure_altitude_ft": float(hp[k + 1]),
                "tas_kt": float(vmean[k]), "cas_kt": float(cas[k]), "mach": float(mach[k]),
                "ground_speed_kt": float(gs[k]), "headwind_kt": float(head[k]), "crosswind_kt": float(cross[k]),
                "temperature_c": float(temp[k]), "isa_deviation_c": float(temp[k] - isa[k]),
                "fuel_flow_lb_h": float(burn[k] / time_s[k] * 3600.0), "time_min": float(time_s[k] / 60.0),
                "eta": eta, "fuel_lb": float(burn[k]), "fuel_remaining_lb": remaining,
            })
        return cls(rp.route.title, tuple(legs), rp)

    @staticmethod
    def _node_names(rp, d):
        names = []
        wp = rp.waypoint_distance
        for x in d:
            hit = np.nonzero(np.isclose(wp, x, rtol=0.0, atol=1e-6))[0]
            if hit.size:
                names.append(rp.route.points[int(hit[0])].name)
            else:
                i = int(np.searchsorted(wp, x, side="right") - 1)
                names.append(f"{rp.route.points[i].name}+{x - wp[i]:.0f}")
        return names

    # Totals: the sums of the rows.
    @property
    def total_distance_nmi(self) -> float:
        return math.fsum(leg["distance_nmi"] for leg in self.legs)

    @property
    def trip_time_min(self) -> float:
        return math.fsum(leg["time_min"] for leg in self.legs)

    @property
    def trip_fuel_lb(self) -> float:
        return math.fsum(leg["fuel_lb"] for leg in self.legs)

    def to_dataframe(self):
        """The legs as a pandas DataFrame (the ``dataframe`` extra)."""
        pd = require("pandas", "dataframe", "NavLog.to_dataframe")
        return pd.DataFrame(list(self.legs), columns=list(LEG_KEYS))

