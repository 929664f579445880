"""The flights the benchmarks plan: the Appendix D sample and synthetic long routes with
winds and temperatures aloft (King Air 200, the turboprop form)."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from fuelplan.flight import Flight, Waypoint, Weather
from fuelplan.flightfile import load_flight

ROOT = Path(__file__).resolve().parent.parent
APPENDIX_D = ROOT / "fixtures" / "flights" / "appendix_d.toml"

# The standard-atmosphere temperature (deg F) at a few density altitudes, near enough.
_ISA_F = {5000.0: 41.2, 10000.0: 23.3, 15000.0: 5.5, 20000.0: -12.3, 25000.0: -30.2,
          30000.0: -48.0, 35000.0: -65.8}


def appendix_d(mode: str = "1982") -> Flight:
    return dataclasses.replace(load_flight(APPENDIX_D), mode=mode)


def synthetic(m: int, n: int, p: int, *, distance: float = 1600.0, waypoints: int = 8,
              seed: int = 0, mode: str = "report", max_wind: float = 90.0,
              ceiling: float = 33000.0, title: str = "SYNTHETIC") -> Flight:
    """A long route of ``waypoints`` waypoints over ``distance`` nmi, M x N x P nodes spread by
    Section 4.2, each waypoint with winds and temperatures at three to five altitudes (a
    seeded random draw: headings, variations, wind directions and speeds up to ``max_wind``
    kt, temperatures ISA +- 15 F)."""
    rng = np.random.default_rng(seed)
    dists = np.linspace(0.0, distance, waypoints)
    dists[1:-1] += rng.uniform(-0.3, 0.3, waypoints - 2) * distance / (waypoints - 1)
    dists = np.round(dists, 1)
    heading = rng.uniform(0.0, 360.0)
    wps = []
    for w in range(waypoints):
        heading = (heading + rng.uniform(-40.0, 40.0)) % 360.0
        levels = sorted(rng.choice(list(_ISA_F), size=int(rng.integers(3, 6)), replace=False))
        offset = rng.uniform(-15.0, 15.0)
        base_dir = rng.uniform(0.0, 360.0)
        weather = tuple(
            Weather(altitude=float(a),
                    wind_direction=float((base_dir + rng.uniform(-30.0, 30.0)) % 360.0),
                    wind_speed=float(rng.uniform(0.2, 1.0) * max_wind * (0.4 + 0.6 * a / 35000.0)),
                    temperature=float(_ISA_F[a] + offset + rng.uniform(-3.0, 3.0)))
            for a in levels)
        wps.append(Waypoint(distance=float(dists[w]), heading=float(round(heading, 1)),
                            variation=float(round(rng.uniform(-12.0, 12.0), 1)), weather=weather))
    return Flight(title=title, aircraft="king_air_200", service_ceiling=ceiling,
                  departure_altitude=5000.0, departure_velocity=135.0, arrival_altitude=5000.0,
                  arrival_velocity=135.0, landing_weight=11000.0, altitude_nodes=m,
                  velocity_nodes=n, distance_nodes=p, waypoints=tuple(wps), mode=mode)


def jet_stream(mode: str = "report") -> Flight:
    """A 600 nmi flight east into a 240 kt jet stream at 30,000 ft: the headwind reaches the
    true airspeed of the slower nodes aloft, so moves are cut by ground speed."""
    weather = (Weather(10000.0, 90.0, 60.0, 23.0), Weather(20000.0, 90.0, 160.0, -12.0),
               Weather(30000.0, 95.0, 240.0, -48.0))
    wps = tuple(Waypoint(distance=x, heading=90.0, variation=0.0, weather=weather)
                for x in (0.0, 250.0, 600.0))
    return Flight(title="JET STREAM", aircraft="king_air_200", service_ceiling=33000.0,
                  departure_altitude=5000.0, departure_velocity=135.0, arrival_altitude=5000.0,
                  arrival_velocity=135.0, landing_weight=11000.0, altitude_nodes=12,
                  velocity_nodes=10, distance_nodes=20, waypoints=wps, mode=mode)
