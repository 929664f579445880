"""Real winds aloft: the NWS FB winds and temperatures aloft bulletin (issue 17).

``read_fb(text)`` decodes a bulletin into a :class:`Bulletin`; ``Bulletin.profile(lat, lon)``
gives the forecast at a point from the stations near it; ``stations()`` is the shipped table of
FB station positions and elevations (``fuelplan/data/weather/fb_stations.csv``).

The decoding rules and their sources are in ``docs/weather.md`` (the FIDELITY F-40..F-44
entries) and in the reference pack ``../shared/reference/weather/README.md``:

- ``DDSS`` wind only; ``DDSS+TT`` / ``DDSS-TT`` wind and a signed temperature (to 24,000 ft);
  ``DDSSTT`` above 24,000 ft, the temperature negative with its sign omitted;
- ``DD`` the direction the wind blows from in tens of degrees true, ``SS`` knots, ``TT`` whole C;
- ``9900`` light and variable (under 5 kt): returned as direction 0, speed 0,
  ``light_and_variable=True``;
- 100-199 kt: ``DD`` + 50 and ``SS`` - 100, so ``DD`` 51-86 means 100 kt or more;
- ``DD``+50 with ``SS`` = 99 (``7799``: 270 deg) means 199 kt **or more**: returned as 199 kt with
  ``speed_at_least=True``;
- a blank level is "not forecast" (within 1,500 ft of the station for winds, 2,500 ft for
  temperatures, never a temperature at 3,000 ft).

Pure parsing, so it lives in Python; no number here is a flight computation.
"""

from __future__ import annotations

import csv
import math
import re
from dataclasses import dataclass, replace
from datetime import date, datetime, timedelta, timezone
from functools import lru_cache
from pathlib import Path

from ._data import data_path
from .errors import FlightInputError

__all__ = ["WindLevel", "StationForecast", "Bulletin", "Station", "read_fb", "load_fb",
           "stations", "fill_temperatures", "distance_nmi", "LAYOUTS"]

#: Mean Earth radius in nautical miles (6,371.0088 km, IUGG mean radius R1 / 1.852 km).
EARTH_RADIUS_NMI = 6371.0088 / 1.852

#: Default radius of :meth:`Bulletin.profile` (FIDELITY F-44).
DEFAULT_MAX_DISTANCE_NMI = 200.0
#: How many of the nearest stations :meth:`Bulletin.profile` weights (FIDELITY F-44).
DEFAULT_STATION_COUNT = 3


# --------------------------------------------------------------------------------------------
# The data

@dataclass(frozen=True)
class WindLevel:
    """The forecast at one FB level.

    altitude_ft: the FB level as printed (3000, 6000, ..., 39000 ft). FIDELITY F-40: levels
        through 12,000 ft are altitudes above mean sea level (true altitude, ft MSL); levels of
        18,000 ft and above are pressure altitudes (flight levels: 18000 = FL180). Source: AWC
        "About Forecast Winds and Temperatures Aloft" (2008), reference pack [1]. The property
        ``is_pressure_altitude`` says which.
    direction_deg: the true direction the wind blows FROM, degrees (10-360 as coded); 0 with
        speed 0 for light and variable.
    speed_kt: knots; 0 for light and variable; 199 with ``speed_at_least`` for "199 kt or more".
    temperature_c: whole degrees C as coded, or None where the bulletin forecasts none (3,000 ft,
        within 2,500 ft of the station) or, from :func:`fill_temperatures`, an estimate flagged by
        ``temperature_estimated``.
    light_and_variable: the group was 9900 (speed under 5 kt, direction not forecast).
    speed_at_least: the speed is a lower bound (DD+50 with SS = 99, e.g. 7799: 199 kt or more).
    temperature_estimated: the temperature is not the bulletin's (see :func:`fill_temperatures`).
    """

    altitude_ft: float
    direction_deg: float
    speed_kt: float
    temperature_c: float | None
    light_and_variable: bool = False
    speed_at_least: bool = False
    temperature_estimated: bool = False

    @property
    def is_pressure_altitude(self) -> bool:
        """True for 18,000 ft and above (pressure altitude), False below (ft MSL); F-40."""
        return self.altitude_ft >= 18000.0

    @property
    def wind_components(self) -> tuple[float, float]:
        """(east, north) components of the air's motion, kt (the wind blows towards
        direction + 180 deg)."""
        a = math.radians(self.direction_deg)
        return (-self.speed_kt * math.sin(a), -self.speed_kt * math.cos(a))


@dataclass(frozen=True)
class StationForecast:
    """One station's row: the levels with data, lowest first (blank levels are absent).

    line: the row's line number in the bulletin text (1-based), for messages.
    """

    station: str
    levels: tuple[WindLevel, ...]
    line: int = 0

    def level(self, altitude_ft: float) -> WindLevel | None:
        """The level at ``altitude_ft``, or None where the bulletin left it blank."""
        for lv in self.levels:
            if lv.altitude_ft == altitude_ft:
                return lv
        return None


@dataclass(frozen=True)
class Station:
    """An FB station of the shipped table (fuelplan/data/weather/fb_stations.csv).

    lat, lon: degrees (north, east positive), from the degree-and-minute list of apps4av/avare
    (good to about 1 nmi). elevation_ft: ft MSL from OurAirports, or None where the table has
    none (over-water points and ten unmatched ids). name: the table carries no names, so it is
    the id. source: the row's provenance text.
    """

    id: str
    name: str
    lat: float
    lon: float
    elevation_ft: float | None
    source: str = ""


@dataclass(frozen=True, eq=False)
class Bulletin:
    """A decoded FB bulletin. Times are timezone-aware UTC (FIDELITY F-41 for how the header's
    day-hour-minute groups get their month and year).

    issued: the WMO heading's ddhhmm. data_time: DATA BASED ON. valid: VALID ddhhmmZ.
    use_from, use_to: the FOR USE hhmm-hhmmZ window, which contains ``valid``.
    stations: the station rows by id, in bulletin order. levels_ft: the levels of the FT line.
    temps_negative_above_ft: from "TEMPS NEG ABV nnnnn" (24000 where the header omits it).
    """

    issued: datetime
    valid: datetime
    use_from: datetime
    use_to: datetime
    stations: dict[str, StationForecast]
    source: str
    data_time: datetime | None = None
    heading: str = ""
    product: str = ""
    levels_ft: tuple[float, ...] = ()
    temps_negative_above_ft: float = 24000.0

    def check_time(self, when: datetime) -> None:
        """FlightInputError if ``when`` (UTC; a naive datetime is read as UTC) lies outside the
        FOR USE window."""
        w = _utc(when)
        if not (self.use_from <= w <= self.use_to):
            raise FlightInputError(
                f"{self.source}: time {w:%Y-%m-%d %H:%MZ} is outside the bulletin's FOR USE window "
                f"{self.use_from:%Y-%m-%d %H:%MZ} to {self.use_to:%Y-%m-%d %H:%MZ} "
                f"(valid {self.valid:%d%H%MZ}); use the bulletin whose window holds it")

    def nearest(self, lat: float, lon: float, count: int = DEFAULT_STATION_COUNT,
                max_distance_nmi: float = math.inf) -> list[tuple[str, float]]:
        """The ``count`` stations of this bulletin nearest to (lat, lon) within
        ``max_distance_nmi``, as (id, distance in nmi), nearest first."""
        table = stations()
        found = sorted((distance_nmi(lat, lon, table[s].lat, table[s].lon), s)
                       for s in self.stations)
        return [(s, d) for d, s in found if d <= max_distance_nmi][:count]

    def profile(self, lat: float, lon: float, *,
                max_distance_nmi: float = DEFAULT_MAX_DISTANCE_NMI,
                when: datetime | None = None,
                count: int = DEFAULT_STATION_COUNT) -> tuple[WindLevel, ...]:
        """The forecast at (lat, lon) (degrees, north and east positive). FIDELITY F-44:

        - the ``count`` (3) stations nearest to the point within ``max_distance_nmi`` (200 nmi,
          great-circle distance on a sphere of radius 3440.07 nmi); none -> FlightInputError
          naming the point and the nearest station;
        - a point within 1 nmi of a station takes that station's forecast alone;
        - otherwise inverse-distance weights w_i = 1/d_i^2; at each level only the stations
          with data at that level take part (weights renormalised over them); a level that none
          of them has is left out, never invented;
        - winds are averaged as vectors (east and north components), then turned back into a
          direction (true, from; rounded to 0.1 deg) and a speed; a light and variable station
          contributes a zero vector; the result is light and variable only if every
          contributor is;
        - the temperature is the weighted mean over the contributing stations that forecast
          one at that level, with their weights renormalised; None where none of them does
          (see :func:`fill_temperatures`);
        - ``when`` (UTC) outside the FOR USE window -> FlightInputError naming the window.
        """
        if when is not None:
            self.check_time(when)
        if not (-90.0 <= lat <= 90.0) or not (-180.0 <= lon <= 360.0):
            raise FlightInputError(f"point ({lat}, {lon}): latitude or longitude out of range")
        near = self.nearest(lat, lon, count, max_distance_nmi)
        if not near:
            nearest = self.nearest(lat, lon, 1)
            what = (f"the nearest, {nearest[0][0]}, is {nearest[0][1]:.0f} nmi away" if nearest
                    else "the bulletin has no stations")
            raise FlightInputError(
                f"point ({lat:.4f}, {lon:.4f}): no station of {self.source} within "
                f"{max_distance_nmi:.0f} nmi ({what})")
        if near[0][1] <= 1.0:
            return self.stations[near[0][0]].levels
        weights = [(self.stations[s], 1.0 / (d * d)) for s, d in near]
        levels = sorted({lv.altitude_ft for st, _ in weights for lv in st.levels})
        out = []
        for alt in levels:
            parts = [(st.level(alt), w) for st, w in weights if st.level(alt) is not None]
            wsum = sum(w for _, w in parts)
            east = sum(w * lv.wind_components[0] for lv, w in parts) / wsum
            north = sum(w * lv.wind_components[1] for lv, w in parts) / wsum
            speed = math.hypot(east, north)
            direction = round(math.degrees(math.atan2(-east, -north)) % 360.0, 1) if speed > 0 else 0.0
            if direction == 0.0 and speed > 0:
                direction = 360.0
            temps = [(lv.temperature_c, w) for lv, w in parts if lv.temperature_c is not None]
            temp = (sum(t * w for t, w in temps) / sum(w for _, w in temps)) if temps else None
            out.append(WindLevel(
                altitude_ft=alt, direction_deg=direction, speed_kt=speed, temperature_c=temp,
                light_and_variable=all(lv.light_and_variable for lv, _ in parts),
                speed_at_least=any(lv.speed_at_least for lv, _ in parts)))
        return tuple(out)

    def rows(self, station: str | None = None) -> list[dict]:
        """One dict per station and level with data: the keys of ``fuelplan winds --json``."""
        if station is not None and station.upper() not in self.stations:
            raise FlightInputError(f"{self.source}: station {station!r} is not in the bulletin")
        ids = [station.upper()] if station is not None else list(self.stations)
        return [{"station": s, "altitude_ft": lv.altitude_ft, "direction_deg": lv.direction_deg,
                 "speed_kt": lv.speed_kt, "temperature_c": lv.temperature_c}
                for s in ids for lv in self.stations[s].levels]


def fill_temperatures(levels: tuple[WindLevel, ...]) -> tuple[WindLevel, ...]:
    """The levels with each missing temperature estimated, flagged ``temperature_estimated``.

    FIDELITY F-44: a missing temperature (blank near the station, always at 3,000 ft) is
    interpolated linearly in altitude between the nearest levels above and below with a
    temperature, or, below the lowest such level, extrapolated with the lapse rate of the two
    lowest levels that have one (above the highest, the two highest). With fewer than two
    levels carrying a temperature, FlightInputError (nothing to take a lapse rate from).
    """
    known = [(lv.altitude_ft, lv.temperature_c) for lv in levels if lv.temperature_c is not None]
    if all(lv.temperature_c is not None for lv in levels):
        return tuple(levels)
    if len(known) < 2:
        raise FlightInputError("temperature: fewer than two levels carry one, so no lapse rate "
                               "to estimate the missing ones from")
    out = []
    for lv in levels:
        if lv.temperature_c is not None:
            out.append(lv)
            continue
        h = lv.altitude_ft
        below = [k for k in known if k[0] < h]
        above = [k for k in known if k[0] > h]
        if below and above:
            (h0, t0), (h1, t1) = below[-1], above[0]
        elif above:
            (h0, t0), (h1, t1) = above[0], above[1]
        else:
            (h0, t0), (h1, t1) = below[-2], below[-1]
        out.append(replace(lv, temperature_c=t0 + (t1 - t0) * (h - h0) / (h1 - h0),
                           temperature_estimated=True))
    return tuple(out)


def distance_nmi(lat1: float, lon1: float, lat2: float, lon2: float) -> float:
    """Great-circle distance (haversine) on a sphere of radius EARTH_RADIUS_NMI, nmi. Used only
    to pick and weight stations (F-44); a leg's distance comes from the WGS-84 geodesic."""
    p1, p2 = math.radians(lat1), math.radians(lat2)
    dp, dl = p2 - p1, math.radians(lon2 - lon1)
    a = math.sin(dp / 2) ** 2 + math.cos(p1) * math.cos(p2) * math.sin(dl / 2) ** 2
    return 2.0 * EARTH_RADIUS_NMI * math.asin(min(1.0, math.sqrt(a)))


# --------------------------------------------------------------------------------------------
# The station table

@lru_cache(maxsize=1)
def _station_table() -> tuple[Station, ...]:
    path = data_path("weather", "fb_stations.csv")
    out = []
    with open(path, newline="", encoding="utf-8") as f:
        for row in csv.DictReader(f):
            elev = row["elevation_ft"].strip()
            out.append(Station(id=row["id"], name=row["id"], lat=float(row["lat"]),
                               lon=float(row["lon"]),
                               elevation_ft=float(elev) if elev else None,
                               source=row["source"]))
    return tuple(out)


def stations() -> dict[str, Station]:
    """The shipped FB station table (233 ids: CONUS, Alaska, Hawaii, Pacific), by id."""
    return {s.id: s for s in _station_table()}


# --------------------------------------------------------------------------------------------
# The layouts: (level ft, first column, end column), 0-based, end exclusive; the station id is
# columns 0-3. Reference pack "Fixed columns" (source [7], apps4av/avare wa.pl).

#: CONUS and Alaska low-level products (FBUS31/33/35, FBAK...), and Hawaii/Pacific (FBHW/FBOC).
LAYOUTS: dict[str, tuple[tuple[float, int, int], ...]] = {
    "conus": ((3000, 4, 8), (6000, 9, 16), (9000, 17, 24), (12000, 25, 32), (18000, 33, 40),
              (24000, 41, 48), (30000, 49, 55), (34000, 56, 62), (39000, 63, 69)),
    "pacific": ((1000, 4, 8), (1500, 9, 13), (2000, 14, 18), (3000, 19, 23), (6000, 24, 31),
                (9000, 32, 39), (12000, 40, 47), (15000, 48, 55), (18000, 56, 63),
                (24000, 64, 71)),
}
_LEVELS = {name: tuple(int(a) for a, _, _ in cols) for name, cols in LAYOUTS.items()}
_BY_LEVELS = {levels: name for name, levels in _LEVELS.items()}
_ROW_LIKE = re.compile(r"^[A-Z0-9]{3}( +[0-9]{4}([+-]?[0-9]{2})?)+$")

_HEADING = re.compile(r"^(FB[A-Z]{2}\d{2})\s+([A-Z]{4})\s+(\d{6})(\s+[A-Z]{3})?\s*$")
_BASED = re.compile(r"^DATA BASED ON\s+(\d{6})Z\s*$")
_VALID = re.compile(r"^VALID\s+(\d{6})Z\s+FOR USE\s+(\d{4})-(\d{4})Z\b(.*)$")
_NEG = re.compile(r"TEMPS NEG ABV\s+(\d+)")
_FT = re.compile(r"^FT\s+\d")
_STATION = re.compile(r"^[A-Z0-9]{3}$")
_G4 = re.compile(r"^(\d\d)(\d\d)$")
_G_SIGNED = re.compile(r"^(\d\d)(\d\d)([+-])(\d\d)$")
_G6 = re.compile(r"^(\d\d)(\d\d)(\d\d)$")


def _utc(t: datetime) -> datetime:
    return t.replace(tzinfo=timezone.utc) if t.tzinfo is None else t.astimezone(timezone.utc)


def _resolve_day(ddhhmm: str, near: datetime, where: str) -> datetime:
    """FIDELITY F-41: the UTC time with day, hour and minute ``ddhhmm`` closest to ``near``
    (trying near's month and the months either side)."""
    dd, hh, mm = int(ddhhmm[:2]), int(ddhhmm[2:4]), int(ddhhmm[4:])
    if not (1 <= dd <= 31 and hh <= 23 and mm <= 59):
        raise FlightInputError(f"{where}: {ddhhmm!r} is not a day-hour-minute group (ddhhmm)")
    best = None
    for dm in (-1, 0, 1):
        y, m = near.year, near.month + dm
        if m == 0:
            y, m = y - 1, 12
        elif m == 13:
            y, m = y + 1, 1
        try:
            t = datetime(y, m, dd, hh, mm, tzinfo=timezone.utc)
        except ValueError:  # e.g. day 31 in a 30-day month
            continue
        if best is None or abs(t - near) < abs(best - near):
            best = t
    return best


def _reference_from_name(source: str) -> datetime | None:
    m = re.search(r"(\d{4})-(\d\d)-(\d\d)", Path(source).name)
    if not m:
        return None
    try:
        return datetime(int(m[1]), int(m[2]), int(m[3]), 12, tzinfo=timezone.utc)
    except ValueError:
        return None


def _decode_group(group: str, alt: float, neg_above: float, where: str) -> WindLevel:
    """One level's group (blanks stripped). FIDELITY F-42."""
    m = _G4.match(group)
    sign = None
    tt = None
    if m:
        dd, ss = int(m[1]), int(m[2])
    elif (m := _G_SIGNED.match(group)):
        dd, ss, sign, tt = int(m[1]), int(m[2]), m[3], int(m[4])
        if alt > neg_above:
            raise FlightInputError(f"{where}: {group!r} carries a sign above {neg_above:.0f} ft, "
                                   f"where the bulletin prints temperatures as DDSSTT")
    elif (m := _G6.match(group)):
        dd, ss, tt = int(m[1]), int(m[2]), int(m[3])
        if alt <= neg_above:
            raise FlightInputError(f"{where}: {group!r} has no temperature sign, which only levels "
                                   f"above {neg_above:.0f} ft omit (TEMPS NEG ABV)")
        sign = "-"
    else:
        raise FlightInputError(f"{where}: {group!r} is not a wind group (DDSS, DDSS+TT, DDSS-TT "
                               f"or, above {neg_above:.0f} ft, DDSSTT)")
    temp = None if tt is None else float(-tt if sign == "-" else tt)
    if dd == 99:
        if ss != 0:
            raise FlightInputError(f"{where}: {group!r}: direction code 99 is only 9900 "
                                   f"(light and variable)")
        return WindLevel(alt, 0.0, 0.0, temp, light_and_variable=True)
    if 1 <= dd <= 36:
        return WindLevel(alt, 10.0 * dd, float(ss), temp)
    if 51 <= dd <= 86:  # 100 kt or more: DD + 50, SS - 100
        return WindLevel(alt, 10.0 * (dd - 50), 100.0 + ss, temp, speed_at_least=(ss == 99))
    raise FlightInputError(f"{where}: {group!r}: direction code {dd:02d} is none of 01-36, "
                           f"51-86 (100 kt or more) or 99 (9900)")


def read_fb(text: str, source: str = "<bulletin>", *,
            reference: datetime | date | None = None) -> Bulletin:
    """Decode an NWS FB winds and temperatures aloft bulletin (see the module docstring).

    reference: the UTC date or time near which the header's day-of-month groups are resolved
    (F-41); default: a YYYY-MM-DD in ``source``'s file name, else the current UTC time.
    Raises FlightInputError naming the line (1-based) and, for a station row, the station and
    the level column, for a missing or bad header, an unknown FT line, a garbled group, a short
    or long row, a blank level above a level with data, a repeated station, or a station that
    is not in the shipped table.
    """
    if isinstance(reference, datetime):
        near = _utc(reference)
    elif isinstance(reference, date):
        near = datetime(reference.year, reference.month, reference.day, 12, tzinfo=timezone.utc)
    else:
        near = _reference_from_name(source) or datetime.now(timezone.utc)
    lines = text.splitlines()
    table = stations()

    heading = None
    for i, line in enumerate(lines, 1):
        if (m := _HEADING.match(line.strip())):
            heading = (i, m)
            break
    if heading is None:
        raise FlightInputError(f"{source}: no WMO heading line 'FBxxnn KWNO ddhhmm' (not an FB "
                               f"winds aloft bulletin, or its header is missing)")
    hline, hm = heading
    issued = _resolve_day(hm[3], near, f"{source} line {hline} (heading)")

    data_time = valid_line = None
    product = ""
    layout = None
    rows: dict[str, StationForecast] = {}
    neg_above = 24000.0
    for i, raw in enumerate(lines[hline:], hline + 1):
        line = raw.rstrip()
        where = f"{source} line {i}"
        if not line.strip():
            continue
        if layout is None:
            if (n := _NEG.search(line)):  # TEMPS NEG ABV 24000, on the VALID line or its own
                neg_above = float(n[1])
            if (m := _BASED.match(line)):
                data_time = _resolve_day(m[1], issued, where + " (DATA BASED ON)")
            elif (m := _VALID.match(line)):
                valid_line = (i, m)
            elif _FT.match(line):
                layout = _layout(line, where)
                if valid_line is None:
                    raise FlightInputError(f"{where}: the FT line comes before any "
                                           f"'VALID ddhhmmZ FOR USE hhmm-hhmmZ' line")
            elif re.match(r"^FD\w+$", line.strip()):
                product = line.strip()
            elif _ROW_LIKE.match(line):
                raise FlightInputError(f"{where} ({line[:3]}): a station row before the FT "
                                       f"line that names the levels")
            continue
        if line.strip() == "$$" or line.startswith("NNNN"):
            break
        if _FT.match(line):  # a second table: its own levels
            layout = _layout(line, where)
            continue
        if _HEADING.match(line.strip()) or line.strip() == "000":
            raise FlightInputError(f"{where}: a second bulletin starts here; give one bulletin "
                                   f"a file")
        rows_station = line[:3]
        if not _STATION.match(rows_station) or (len(line) > 3 and line[3] != " "):
            raise FlightInputError(f"{where}: {line[:12]!r}... is not a station row "
                                   f"(a 3-character id, then the level columns)")
        where = f"{where} ({rows_station})"
        if rows_station not in table:
            raise FlightInputError(f"{where}: station {rows_station} is not in the FB station "
                                   f"table (fuelplan/data/weather/fb_stations.csv)")
        if rows_station in rows:
            raise FlightInputError(f"{where}: station {rows_station} appears twice (first on "
                                   f"line {rows[rows_station].line})")
        width = layout[-1][2]
        if len(line) != width:
            alt, a, b = next(((alt, a, b) for alt, a, b in layout if len(line) < b), layout[-1])
            what = (f"the {alt:.0f} ft column (columns {a + 1}-{b}) is cut" if len(line) < width
                    else "characters beyond the last column")
            raise FlightInputError(f"{where}: the row is {len(line)} characters, the layout's "
                                   f"{width}: {'short row, ' if len(line) < width else ''}{what}")
        decoded = []
        for (alt, a, b) in layout:
            col = f"{where}, {alt:.0f} ft column (columns {a + 1}-{b})"
            if line[a - 1] != " ":
                raise FlightInputError(f"{col}: no blank before the column ({line[a - 1:b]!r}): "
                                       f"the row is misaligned")
            group = line[a:b].strip()
            if not group:
                if decoded:  # FIDELITY F-43: blanks only at the lowest levels
                    raise FlightInputError(f"{col}: blank above a level with data "
                                           f"({decoded[-1].altitude_ft:.0f} ft); the bulletin "
                                           f"omits only the levels nearest the station")
                continue
            if " " in group:
                raise FlightInputError(f"{col}: {group!r} is not a wind group (a blank inside)")
            decoded.append(_decode_group(group, float(alt), neg_above, col))
        if not decoded:
            raise FlightInputError(f"{where}: no level has data")
        rows[rows_station] = StationForecast(rows_station, tuple(decoded), i)

    if valid_line is None:
        raise FlightInputError(f"{source}: no 'VALID ddhhmmZ FOR USE hhmm-hhmmZ' line")
    if layout is None:
        raise FlightInputError(f"{source}: no FT line naming the levels")
    if not rows:
        raise FlightInputError(f"{source}: no station rows")
    vline, vm = valid_line
    where = f"{source} line {vline} (VALID)"
    valid = _resolve_day(vm[1], data_time or issued, where)
    use_from, use_to = _window(vm[2], vm[3], valid, where)
    return Bulletin(issued=issued, valid=valid, use_from=use_from, use_to=use_to, stations=rows,
                    source=source, data_time=data_time, heading=hm[0], product=product,
                    levels_ft=tuple(float(a) for a, _, _ in layout),
                    temps_negative_above_ft=neg_above)


def _layout(line: str, where: str) -> tuple[tuple[float, int, int], ...]:
    """The columns of the FT line's levels (LAYOUTS)."""
    words = line.split()[1:]
    levels = tuple(int(x) for x in words if x.isdigit())
    if levels not in _BY_LEVELS or len(levels) != len(words):
        raise FlightInputError(f"{where}: the FT line's levels {words} match no known FB "
                               f"layout (CONUS/Alaska {list(_LEVELS['conus'])}, Hawaii/Pacific "
                               f"{list(_LEVELS['pacific'])})")
    return LAYOUTS[_BY_LEVELS[levels]]


def _window(start: str, end: str, valid: datetime, where: str) -> tuple[datetime, datetime]:
    """FIDELITY F-41: FOR USE hhmm-hhmmZ is the window that holds the valid time: use_from is
    the latest hhmm at or before ``valid``, use_to the first hhmm after use_from."""
    def hm(s):
        h, m = int(s[:2]), int(s[2:])
        if h > 24 or m > 59 or (h == 24 and m):
            raise FlightInputError(f"{where}: FOR USE {start}-{end}Z: {s!r} is not a time hhmm")
        return timedelta(hours=h, minutes=m)

    day = valid.replace(hour=0, minute=0, second=0, microsecond=0)
    t0 = day + hm(start)
    if t0 > valid:
        t0 -= timedelta(days=1)
    t1 = t0.replace(hour=0, minute=0) + hm(end)
    if t1 <= t0:
        t1 += timedelta(days=1)
    if not (t0 <= valid <= t1):
        raise FlightInputError(f"{where}: the FOR USE window {start}-{end}Z does not hold the "
                               f"valid time {valid:%d%H%MZ}")
    return t0, t1


def load_fb(path, *, reference: datetime | date | None = None) -> Bulletin:
    """Read and decode an FB bulletin file (see :func:`read_fb`; the file name is the source)."""
    p = Path(path)
    try:
        text = p.read_text(encoding="ascii", errors="replace")
    except OSError as exc:
        raise FlightInputError(f"weather: cannot read FB bulletin {str(p)!r}: {exc.strerror}") from None
    return read_fb(text, str(p), reference=reference)
