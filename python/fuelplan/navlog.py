"""The navigation log of a route plan (issue 17, FIDELITY F-50): one row a segment of the optimum path
(between two distance nodes), as a pilot's log prints it, with top of climb and top of
descent and totals that are the sums of the rows.

Every number comes from the core: the path, burns and times from the dynamic program; the
temperature, density, head- and crosswind from ``physical_route_weather`` at the segment's two
ends on its leg's true course (the segment's value is the mean of its two ends, as the burn
uses them, FIDELITY F-46); CAS and Mach from ``airspeeds`` at the segment's mean pressure
altitude, temperature and TAS. The ground speed is the segment's slant distance over its time.

Units: distance nmi; courses deg (true; magnetic = true + variation, variation west-positive);
pressure altitude ft; TAS, CAS, ground speed, winds kt (headwind positive against, crosswind
positive from the right); temperature and ISA deviation deg C; fuel flow lb/h; time min; fuel lb.
"""

from __future__ import annotations

import csv
import datetime as _dt
import io
import math
from dataclasses import dataclass

import numpy as np

from . import _wrapped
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
    return 15.0 - 0.0065 * np.minimum(np.asarray(hp) * 0.3048, 11000.0)


@dataclass
class NavLog:
    """The navigation log: ``legs`` (a list of dicts with :data:`LEG_KEYS`), the totals, the
    fuel plan and the notes."""

    title: str
    legs: list[dict]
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
        # Weather at both ends of each segment on the segment's course, from the core.
        weather = rp.weather
        levels = [lv for lvs in weather for lv in lvs]
        args = (np.asarray(wp, dtype=np.float64), np.array([len(x) for x in weather], dtype=np.int32),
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
                "temperature_c": float(temp[k]), "isa_deviation_c": float(temp[k] - _isa_c(hmean[k])),
                "fuel_flow_lb_h": float(burn[k] / time_s[k] * 3600.0), "time_min": float(time_s[k] / 60.0),
                "eta": eta, "fuel_lb": float(burn[k]), "fuel_remaining_lb": remaining,
            })
        return cls(rp.route.title, legs, rp)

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

    def to_json(self) -> dict:
        rp = self.route_plan
        return {
            "title": self.title, "mode": "physical", "aircraft": rp.route.aircraft.name,
            "weather": str(rp.route.weather.name),
            "departure_time": rp.route.departure_time.isoformat() if rp.route.departure_time else None,
            "units": {"distance": "nmi", "course": "deg (true; magnetic = true + variation, variation west-positive)",
                      "altitude": "ft pressure altitude", "speed": "kt", "temperature": "C",
                      "fuel": "lb", "fuel_flow": "lb/h", "time": "min"},
            "legs": self.legs,
            "total_distance_nmi": self.total_distance_nmi,
            "trip_fuel_lb": self.trip_fuel_lb, "trip_time_min": self.trip_time_min,
            "fuel": rp.fuel.as_dict(),
            "route": [{"name": leg.start.name, "to": leg.end.name, "distance_nmi": leg.distance_nmi,
                       "true_course": leg.true_course, "variation": leg.variation,
                       "magnetic_course": leg.magnetic_course} for leg in rp.legs],
            "notes": list(rp.notes),
        }

    def to_csv(self) -> str:
        buf = io.StringIO()
        writer = csv.DictWriter(buf, fieldnames=list(LEG_KEYS), lineterminator="\n")
        writer.writeheader()
        for leg in self.legs:
            writer.writerow(leg)
        return buf.getvalue()

    def to_dataframe(self):
        """The legs as a pandas DataFrame (pandas must be installed)."""
        import pandas as pd

        return pd.DataFrame(self.legs, columns=list(LEG_KEYS))

    def format(self) -> str:
        """The printed log. Each printed total is the sum of the printed rows above it."""
        rp = self.route_plan
        r = rp.route
        lines = [f"NAVIGATION LOG  {r.title}", f"aircraft {r.aircraft.name}; weather {r.weather.name} "
                 f"(valid {rp.bulletin.valid:%d %H%MZ}, for use {rp.bulletin.use_from:%H%M}-{rp.bulletin.use_to:%H%MZ})"
                 + (f"; departure {r.departure_time:%Y-%m-%d %H%MZ}" if r.departure_time else ""),
                 "units: nmi; deg (TC true, MC magnetic = TC + variation, west-positive); ft pressure altitude; "
                 "kt; C; lb; lb/h; min", ""]
        lines.append("route legs (WGS-84 geodesic):")
        for leg in rp.legs:
            lines.append(f"  {leg.start.name:>6} - {leg.end.name:<6} {leg.distance_nmi:7.1f} nmi  TC {leg.true_course:5.1f}"
                         f"  VAR {leg.variation:+5.1f}  MC {leg.magnetic_course:5.1f}")
        lines.append("")
        head = (f"{'FROM':>9} {'TO':>9} {'DIST':>6} {'TC':>5} {'MC':>5} {'ALT':>11} {'TAS':>4} {'CAS':>4} {'MACH':>5} "
                f"{'GS':>4} {'HW':>5} {'XW':>5} {'TEMP':>5} {'ISA':>4} {'FF':>5} {'TIME':>5} {'ETA':>5} {'FUEL':>6} "
                f"{'REM':>7}")
        lines.append(head)
        sums = {"distance_nmi": 0.0, "time_min": 0.0, "fuel_lb": 0.0}
        fmt = {"distance_nmi": 1, "time_min": 1, "fuel_lb": 1}
        for leg in self.legs:
            for key in sums:
                sums[key] += round(leg[key], fmt[key])
            a0, a1 = leg["pressure_altitude_start_ft"], leg["pressure_altitude_ft"]
            alt = _alt(a1) if a0 == a1 else f"{_alt(a0)}>{_alt(a1)}"
            lines.append(
                f"{leg['from']:>9} {leg['to']:>9} {leg['distance_nmi']:6.1f} {leg['true_course']:5.1f} "
                f"{leg['magnetic_course']:5.1f} {alt:>11} {leg['tas_kt']:4.0f} {leg['cas_kt']:4.0f} {leg['mach']:5.3f} "
                f"{leg['ground_speed_kt']:4.0f} {leg['headwind_kt']:+5.0f} {leg['crosswind_kt']:+5.0f} "
                f"{leg['temperature_c']:+5.0f} {leg['isa_deviation_c']:+4.0f} {leg['fuel_flow_lb_h']:5.0f} "
                f"{leg['time_min']:5.1f} {leg['eta'] or '':>5} {leg['fuel_lb']:6.1f} {leg['fuel_remaining_lb']:7.1f}"
                + (f"  {leg['event']}" if leg["event"] else ""))
        lines.append(f"{'TOTAL':>19} {sums['distance_nmi']:6.1f}{'':>65}{sums['time_min']:5.1f} {'':>5} "
                     f"{sums['fuel_lb']:6.1f}")
        lines.append("(totals are the sums of the printed rows; ALT: FLnnn at and above 18,000 ft, else ft; "
                     "HW headwind +, XW from the right +)")
        f = rp.fuel
        required = round(round(f.taxi, 1) + sums["fuel_lb"] + round(f.reserve, 1) + round(f.alternate, 1), 1)
        lines += ["", "FUEL (lb)",
                  f"  taxi      {f.taxi:8.1f}",
                  f"  trip      {sums['fuel_lb']:8.1f}   (the sum of the legs)",
                  f"  reserve   {f.reserve:8.1f}   ({f.reserve_rule})",
                  f"  alternate {f.alternate:8.1f}   ({f.alternate_rule})",
                  f"  required  {required:8.1f}"
                  "   (taxi + trip + reserve + alternate)",
                  f"  on board  {f.fuel_on_board:8.1f}" + ("   (as required: the file gives the landing weight)"
                                                         if f.given == "landing_weight" else ""),
                  f"  extra     {round(f.fuel_on_board, 1) - required:8.1f}   (on board - required)",
                  "  usable capacity " + (f"{f.capacity:.1f} lb ({f.capacity_source})" if f.capacity else "not given"),
                  f"WEIGHTS (lb): ramp {f.ramp_weight:.1f}, takeoff {f.takeoff_weight:.1f}, landing {f.landing_weight:.1f}, "
                  f"zero fuel {f.zero_fuel_weight:.1f}, MTOW {f.mtow:.1f}"]
        for w in f.warnings:
            lines.append(f"WARNING: {w}")
        lines += [""] + [f"note: {n}" for n in rp.notes]
        return "\n".join(lines) + "\n"


def _alt(h: float) -> str:
    return f"FL{h / 100:03.0f}" if h >= 18000.0 else f"{h:.0f}"
