"""Real winds aloft (issue 17): the FB bulletin decoder, checked by hand against the raw groups
of the three real bulletins in fixtures/weather/ (rules: docs/weather.md, F-40..F-44, and the
reference pack's README). Each expected value was read off the raw group written beside it:
DD x 10 = direction (deg true, from), SS = kt, TT = C; DD 51-86 -> DD - 50 and SS + 100;
9900 -> light and variable (0 deg, 0 kt); above 24,000 ft the temperature's minus sign is
omitted."""

import json
import math
from datetime import date, datetime, timezone

import pytest

import fuelplan
from fuelplan import FlightInputError
from fuelplan.cli import main
from fuelplan.winds import WindLevel, fill_temperatures, load_fb, read_fb, stations

from conftest import FIXTURES

WEATHER = FIXTURES / "weather"
FB31 = WEATHER / "fbus31_2026-04-15.txt"
FB33 = WEATHER / "fbus33_2026-04-15.txt"
FB35 = WEATHER / "fbus35_2026-04-15.txt"
UTC = timezone.utc


@pytest.fixture(scope="module")
def fb31():
    return load_fb(FB31)


@pytest.fixture(scope="module")
def fb33():
    return load_fb(FB33)


@pytest.fixture(scope="module")
def fb35():
    return load_fb(FB35)


def _at(bulletin, station, alt):
    return bulletin.stations[station].level(alt)


def _wind(lv):
    return (lv.direction_deg, lv.speed_kt, lv.temperature_c)


# --- decoding by hand -------------------------------------------------------------------------

# (bulletin, station, altitude ft, (direction deg, speed kt, temperature C or None))
HAND = [
    # fbus31 line 35: BRL 2223 2427+11 2331+05 2343-01 2561-14 2380-25 238740 239751 741161
    ("31", "BRL", 3000, (220, 23, None)),      # 2223: no temperature at 3000 ft
    ("31", "BRL", 24000, (230, 80, -25)),      # 2380-25: sign printed at 24000 ft
    ("31", "BRL", 30000, (230, 87, -40)),      # 238740: first level above 24000, sign omitted
    ("31", "BRL", 39000, (240, 111, -61)),     # 741161: 74-50=24, 11+100=111
    # fbus31 line 9: ABI      2516+14 2321+09 2225+01 2360-13 2265-24 227740 229350 732456
    ("31", "ABI", 6000, (250, 16, 14)),        # 2516+14
    ("31", "ABI", 30000, (220, 77, -40)),      # 227740
    ("31", "ABI", 39000, (230, 124, -56)),     # 732456: 73-50=23, 24+100=124
    # fbus31 line 10: ABQ              3110+02 3015-06 ... (3000 and 6000 blank)
    ("31", "ABQ", 9000, (310, 10, 2)),         # 3110+02
    ("31", "ABQ", 30000, (260, 36, -46)),      # 263646 (line: ... 3020-31 263646 253852 254356)
    # fbus31 line 16: ALS                      3111-05 ... (3000, 6000, 9000 blank)
    ("31", "ALS", 12000, (310, 11, -5)),       # 3111-05
    ("31", "ALS", 30000, (340, 27, -47)),      # 342747 (line: ... 3114-32 342747 352353 263355)
    # fbus31 line 87: H61 0907 1508+15 1410+13 9900+08 9900-07 0707-19 350935 321944 324954
    ("31", "H61", 24000, (70, 7, -19)),        # 0707-19
    ("31", "H61", 30000, (350, 9, -35)),       # 350935
    # fbus31 line 174: TLH 9900 1109+11 1409+10 1607+06 2506-07 9900-19 271636 282445 294256
    ("31", "TLH", 6000, (110, 9, 11)),         # 1109+11
    ("31", "TLH", 30000, (270, 16, -36)),      # 271636
    # fbus31 line 28: BIH      9900    2107+04 ... (3000 blank; 6000 wind only)
    ("31", "BIH", 9000, (210, 7, 4)),          # 2107+04
    # fbus31 line 39: CAR 9900 2919+07 2825-01 2831-07 2752-17 2769-28 289143 791453 309662
    ("31", "CAR", 30000, (280, 91, -43)),      # 289143: 28 -> 280 deg, 91 kt (DD < 51)
    ("31", "CAR", 34000, (290, 114, -53)),     # 791453: 79-50=29, 14+100=114
    ("31", "CAR", 39000, (300, 96, -62)),      # 309662
    # fbus31 line 45: COU 2131 2343+13 2231+07 2436+00 2456-13 2375-24 229240 730750 731259
    ("31", "COU", 34000, (230, 107, -50)),     # 730750
    ("31", "COU", 39000, (230, 112, -59)),     # 731259
    # fbus31 line 113: MEM 2018 2124+12 2123+11 2224+03 2339-09 2358-22 236738 247147 259157
    ("31", "MEM", 3000, (200, 18, None)),      # 2018
    ("31", "MEM", 12000, (220, 24, 3)),        # 2224+03
    ("31", "MEM", 30000, (230, 67, -38)),      # 236738
    ("31", "MEM", 39000, (250, 91, -57)),      # 259157
    # fbus31 line 65: EYW 0916 1118+17 1016+13 0816+08 0612-07 0516-19 011735 362344 342655
    ("31", "EYW", 3000, (90, 16, None)),       # 0916
    ("31", "EYW", 30000, (10, 17, -35)),       # 011735: DD 01 = 010 deg
    ("31", "EYW", 34000, (360, 23, -44)),      # 362344: DD 36 = 360 deg
    # fbus33 line 45: COU 2030 2335+13 2434+07 2435+00 2460-14 2478-25 730041 730751 740359
    ("33", "COU", 12000, (240, 35, 0)),        # 2435+00
    ("33", "COU", 30000, (230, 100, -41)),     # 730041: exactly 100 kt (SS 00)
    ("33", "COU", 39000, (240, 103, -59)),     # 740359
    # fbus33 line 26: BGR 2507 2718+07 2724+02 2833-03 2853-12 2866-24 288540 289252 780764
    ("33", "BGR", 39000, (280, 107, -64)),     # 780764
    # fbus35 line 51: DAL 2430 2613+16 2718+08 2732+00 2547-15 2463-26 259438 750447 752755
    ("35", "DAL", 30000, (250, 94, -38)),      # 259438
    ("35", "DAL", 34000, (250, 104, -47)),     # 750447
    ("35", "DAL", 39000, (250, 127, -55)),     # 752755
    # fbus35 line 52: DBQ 3006 0108+05 3507+00 9900-05 2417-17 2337-26 239841 239951 245557
    ("35", "DBQ", 6000, (10, 8, 5)),           # 0108+05
    ("35", "DBQ", 34000, (230, 99, -51)),      # 239951: 99 kt, DD < 51 (not 199)
]


@pytest.mark.parametrize("which, station, alt, expected", HAND)
def test_decoded_by_hand(fb31, fb33, fb35, which, station, alt, expected):
    b = {"31": fb31, "33": fb33, "35": fb35}[which]
    lv = _at(b, station, alt)
    assert lv is not None
    assert _wind(lv) == expected
    assert not lv.light_and_variable and not lv.speed_at_least


# (bulletin, station, altitude ft, temperature C or None): 9900 groups
LIGHT_AND_VARIABLE = [
    ("31", "TLH", 3000, None),   # line 174: 9900 at 3000 ft
    ("31", "TLH", 24000, -19),   # line 174: 9900-19
    ("31", "H61", 12000, 8),     # line 87: H61 ... 9900+08
    ("31", "BIH", 6000, None),   # line 28: BIH      9900    2107+04 (wind only, near the station)
    ("31", "CAR", 3000, None),   # line 39: CAR 9900
    ("35", "GRB", 6000, 6),      # line 81: GRB 0307 9900+06
    ("35", "AXN", 9000, 0),      # line 21: AXN 1712 1608+07 9900+00
    ("35", "DBQ", 12000, -5),    # line 52: 9900-05
]


@pytest.mark.parametrize("which, station, alt, temp", LIGHT_AND_VARIABLE)
def test_light_and_variable(fb31, fb35, which, station, alt, temp):
    lv = _at({"31": fb31, "35": fb35}[which], station, alt)
    assert (lv.direction_deg, lv.speed_kt, lv.temperature_c) == (0.0, 0.0, temp)
    assert lv.light_and_variable


# (bulletin, station, levels left blank): the lowest levels, near the station
BLANKS = [
    ("31", "ABI", (3000,)),                 # line 9:  ABI      2516+14
    ("31", "ABQ", (3000, 6000)),            # line 10: ABQ              3110+02
    ("31", "ALS", (3000, 6000, 9000)),      # line 16: ALS                      3111-05
    ("31", "AMA", (3000,)),                 # line 17: AMA      2521    2524+04
    ("31", "BIH", (3000,)),                 # line 28
    ("31", "DEN", (3000, 6000)),            # line 53: DEN              2915+02
]


@pytest.mark.parametrize("which, station, blank", BLANKS)
def test_blank_levels_are_absent(fb31, which, station, blank):
    st = fb31.stations[station]
    for alt in blank:
        assert st.level(alt) is None
    assert len(st.levels) == 9 - len(blank)
    assert [lv.altitude_ft for lv in st.levels] == [a for a in fb31.levels_ft if a not in blank]


def test_wind_only_group_near_the_station(fb31):
    # line 17: AMA      2521    2524+04: 6000 ft wind, no temperature (within 2,500 ft of AMA)
    assert _wind(_at(fb31, "AMA", 6000)) == (250, 21, None)
    # line 28: BIH      9900    2107+04
    assert _at(fb31, "BIH", 6000).temperature_c is None


def test_every_station_row_decodes(fb31, fb33, fb35):
    # README of the pack: 176 station rows, the same stations in the same order
    for b in (fb31, fb33, fb35):
        assert len(b.stations) == 176
        assert list(b.stations)[0] == "ABI" and list(b.stations)[-1] == "4J3"
    assert list(fb31.stations) == list(fb33.stations) == list(fb35.stations)
    assert fb31.stations["MEM"].line == 113


def test_altitude_reference():
    # F-40: through 12,000 ft MSL, from 18,000 ft pressure altitude
    assert not WindLevel(12000.0, 0, 0, None).is_pressure_altitude
    assert WindLevel(18000.0, 0, 0, None).is_pressure_altitude


def test_199_kt_or_more():
    # 7799 = 270 deg at 199 kt or more (reference pack; none occurs in the real bulletins)
    text = FB31.read_text().replace("BRL 2223 2427+11 2331+05 2343-01 2561-14 2380-25 238740 239751 741161",
                                    "BRL 2223 2427+11 2331+05 2343-01 2561-14 2380-25 238740 239751 779961")
    lv = read_fb(text, "x.txt", reference=date(2026, 4, 15)).stations["BRL"].level(39000)
    assert (lv.direction_deg, lv.speed_kt, lv.temperature_c) == (270, 199, -61)
    assert lv.speed_at_least


# --- the header's times -----------------------------------------------------------------------

@pytest.mark.parametrize("path, valid, use_from, use_to", [
    # VALID 151800Z   FOR USE 1400-2100Z
    (FB31, datetime(2026, 4, 15, 18), datetime(2026, 4, 15, 14), datetime(2026, 4, 15, 21)),
    # VALID 160000Z   FOR USE 2100-0600Z: from the 15th 2100 to the 16th 0600
    (FB33, datetime(2026, 4, 16, 0), datetime(2026, 4, 15, 21), datetime(2026, 4, 16, 6)),
    # VALID 161200Z   FOR USE 0600-1800Z
    (FB35, datetime(2026, 4, 16, 12), datetime(2026, 4, 16, 6), datetime(2026, 4, 16, 18)),
])
def test_header_times(path, valid, use_from, use_to):
    b = load_fb(path)
    assert b.issued == datetime(2026, 4, 15, 13, 59, tzinfo=UTC)      # FBUS3x KWNO 151359
    assert b.data_time == datetime(2026, 4, 15, 12, tzinfo=UTC)       # DATA BASED ON 151200Z
    assert b.valid == valid.replace(tzinfo=UTC)
    assert (b.use_from, b.use_to) == (use_from.replace(tzinfo=UTC), use_to.replace(tzinfo=UTC))
    assert b.temps_negative_above_ft == 24000                          # TEMPS NEG ABV 24000


def _header(heading, based, valid, use):
    return (f"\n000\n{heading}\nFD3US3\nDATA BASED ON {based}Z    \n"
            f"VALID {valid}Z   FOR USE {use}Z. TEMPS NEG ABV 24000\n\n"
            "FT  3000    6000    9000   12000   18000   24000  30000  34000  39000\n"
            "MEM 2018 2124+12 2123+11 2224+03 2339-09 2358-22 236738 247147 259157\n")


def test_month_and_year_across_the_new_year():
    # issued the 31st 2359, valid the 1st: resolved near 2027-01-01 (F-41)
    b = read_fb(_header("FBUS33 KWNO 312359", "311800", "010600", "0200-0900"),
                reference=date(2027, 1, 1))
    assert b.issued == datetime(2026, 12, 31, 23, 59, tzinfo=UTC)
    assert b.data_time == datetime(2026, 12, 31, 18, tzinfo=UTC)
    assert b.valid == datetime(2027, 1, 1, 6, tzinfo=UTC)
    assert b.use_from == datetime(2027, 1, 1, 2, tzinfo=UTC)


def test_temps_negative_default_when_the_header_omits_it():
    text = _header("FBUS31 KWNO 151359", "151200", "151800", "1400-2100").replace(". TEMPS NEG ABV 24000", "")
    b = read_fb(text, reference=date(2026, 4, 15))
    assert b.temps_negative_above_ft == 24000
    assert _wind(b.stations["MEM"].level(30000)) == (230, 67, -38)     # 236738


def test_reference_from_the_file_name_or_given():
    text = FB31.read_text()
    assert read_fb(text, "fb.txt", reference=date(2026, 6, 10)).issued.month == 6
    assert read_fb(text, "fbus31_2025-11-14.txt").issued == datetime(2025, 11, 15, 13, 59, tzinfo=UTC)


# --- bad bulletins ----------------------------------------------------------------------------

MEM = "MEM 2018 2124+12 2123+11 2224+03 2339-09 2358-22 236738 247147 259157"


def _bad(old, new, count=1):
    text = FB31.read_text()
    assert text.count(old) >= 1
    return text.replace(old, new, count)


@pytest.mark.parametrize("old, new, words", [
    (MEM, MEM.replace("2358-22", "23X8-22"), ["line 113", "MEM", "24000 ft", "23X8-22"]),  # garbled
    (MEM, MEM.replace("2358-22", "2358 22"), ["line 113", "MEM", "24000 ft"]),             # blank inside
    (MEM, MEM.replace("2358-22", "235822 "), ["line 113", "MEM", "24000 ft", "sign"]),     # sign lost at 24000
    (MEM, MEM.replace("2018", "4018"), ["line 113", "MEM", "3000 ft", "40"]),              # DD 40
    (MEM, MEM.replace("2018", "9905"), ["line 113", "MEM", "3000 ft", "9900"]),            # 99 with a speed
    (MEM, MEM.replace("2018", "8918"), ["line 113", "MEM", "3000 ft", "89"]),              # DD 89
    (MEM, MEM[:62], ["line 113", "MEM", "short row", "39000 ft"]),                           # short row
    (MEM, MEM[:40], ["line 113", "MEM", "short row", "24000 ft"]),
    (MEM, MEM + " 2510", ["line 113", "MEM", "beyond the last column"]),                     # long row
    (MEM, MEM.replace("2224+03", "       "), ["line 113", "MEM", "12000 ft", "blank above"]),
    (MEM, MEM.replace("2124+12 2123", "2124+12-2123"), ["line 113", "MEM", "9000 ft", "misaligned"]),
    (MEM, "ZZZ" + MEM[3:], ["line 113", "ZZZ", "not in the FB station table"]),              # unknown station
    (MEM, "M-M" + MEM[3:], ["line 113", "not a station row"]),
    ("MGM", "MEM", ["line 114", "MEM", "twice", "line 113"]),                                # repeated row
    ("FBUS31 KWNO 151359\n", "", ["no WMO heading"]),                                        # no header
    ("VALID 151800Z   FOR USE 1400-2100Z. TEMPS NEG ABV 24000\n", "", ["VALID"]),
    ("FOR USE 1400-2100Z", "FOR USE 1400-1500Z", ["line 6", "1400-1500Z", "valid time"]),
    ("FT  3000    6000", "FT  2000    6000", ["line 8", "FT line"]),
])
def test_bad_bulletin_names_the_row(old, new, words):
    with pytest.raises(FlightInputError) as err:
        read_fb(_bad(old, new), "fbus31.txt", reference=date(2026, 4, 15))
    for w in words:
        assert w in str(err.value), (w, str(err.value))


def test_not_a_bulletin():
    with pytest.raises(FlightInputError, match="no WMO heading"):
        read_fb("hello\n")
    with pytest.raises(FlightInputError, match="cannot read"):
        load_fb(WEATHER / "missing.txt")


def test_unknown_station_in_the_query(fb31):
    with pytest.raises(FlightInputError, match="XYZ"):
        fb31.rows("XYZ")


# --- the station table ------------------------------------------------------------------------

def test_station_table():
    t = stations()
    assert len(t) == 233
    # fb_stations.csv: MEM,35.0500,-89.9667,360 ; H61 has no elevation; SAT corrected
    assert (t["MEM"].lat, t["MEM"].lon, t["MEM"].elevation_ft) == (35.05, -89.9667, 360.0)
    assert t["H61"].elevation_ft is None
    assert (t["SAT"].lat, t["SAT"].lon) == (29.644, -98.4613)
    assert fuelplan.stations is stations and fuelplan.read_fb is read_fb


# --- the forecast at a point (F-44) -----------------------------------------------------------

def _cosine_law_nmi(lat1, lon1, lat2, lon2):
    # an independent great-circle formula (spherical law of cosines), radius 6371.0088 km
    p1, p2, dl = math.radians(lat1), math.radians(lat2), math.radians(lon2 - lon1)
    c = math.sin(p1) * math.sin(p2) + math.cos(p1) * math.cos(p2) * math.cos(dl)
    return 6371.0088 / 1.852 * math.acos(min(1.0, c))


def test_profile_between_two_stations_on_one_meridian(fb31):
    # JAN (32.5000, -90.1667) and MSY (30.0167, -90.1667) share a meridian: the point a third of
    # the way from JAN is d from JAN and 2d from MSY, so the weights 1/d^2 are 4:1 (0.8, 0.2).
    lat = 32.5 - (32.5 - 30.0167) / 3
    assert [s for s, _ in fb31.nearest(lat, -90.1667, 2)] == ["JAN", "MSY"]
    prof = {lv.altitude_ft: lv for lv in fb31.profile(lat, -90.1667, count=2)}
    # 6000 ft: JAN 2117+13 (210 deg, 17 kt), MSY 2012+11 (200 deg, 12 kt); air moving towards
    # east = -s sin(dir), north = -s cos(dir):
    #   JAN: east 8.5, north 14.722432; MSY: east 4.104242, north 11.276311
    #   mean: east 0.8*8.5 + 0.2*4.104242 = 7.620848, north 0.8*14.722432 + 0.2*11.276311 = 14.033208
    #   speed sqrt(7.620848^2 + 14.033208^2) = 15.968978 kt; from 180 + atan(7.620848/14.033208)
    #   = 180 + 28.505 = 208.5 deg; temperature 0.8*13 + 0.2*11 = 12.6 C
    lv = prof[6000]
    assert lv.speed_kt == pytest.approx(15.968978, abs=1e-5)
    assert lv.direction_deg == pytest.approx(208.5, abs=0.05)
    assert lv.temperature_c == pytest.approx(12.6, abs=1e-9)
    # 3000 ft: JAN 2012 and MSY 1613, no temperatures -> None, not invented
    assert prof[3000].temperature_c is None
    # 39000 ft: JAN 268357 (260, 83, -57), MSY 277356 (270, 73, -56): -56.8 C
    #   JAN: east -83 sin 260 = 81.7391, north -83 cos 260 = 14.4128; MSY: east 73, north 0
    #   mean: east 0.8*81.7391 + 0.2*73 = 79.9913, north 0.8*14.4128 = 11.5302
    #   speed 80.818 kt; from 270 - atan(11.5302/79.9913) = 270 - 8.202 = 261.8 deg
    lv = prof[39000]
    assert lv.speed_kt == pytest.approx(80.818, abs=1e-3)
    assert lv.direction_deg == pytest.approx(261.8, abs=0.05)
    assert lv.temperature_c == pytest.approx(-56.8)


def test_profile_with_a_level_missing_at_one_station(fb31):
    # AMA (35.2833, -101.6333) and LBB (33.7000, -101.9000); the point (34.5, -101.75).
    # 3000 ft: both blank (AMA      2521 ..., LBB      2710+14 ...) -> no 3000 ft level.
    # 6000 ft: AMA 2521 (250, 21, no temperature), LBB 2710+14 (270, 10, +14): the wind from both,
    # the temperature from LBB alone (+14).
    lat, lon = 34.5, -101.75
    assert [s for s, _ in fb31.nearest(lat, lon, 2)] == ["AMA", "LBB"]
    d_ama = _cosine_law_nmi(lat, lon, 35.2833, -101.6333)
    d_lbb = _cosine_law_nmi(lat, lon, 33.7, -101.9)
    w_ama, w_lbb = 1 / d_ama**2, 1 / d_lbb**2
    east = (w_ama * -21 * math.sin(math.radians(250)) + w_lbb * -10 * math.sin(math.radians(270))) / (w_ama + w_lbb)
    north = (w_ama * -21 * math.cos(math.radians(250)) + w_lbb * -10 * math.cos(math.radians(270))) / (w_ama + w_lbb)
    prof = {lv.altitude_ft: lv for lv in fb31.profile(lat, lon, count=2)}
    assert 3000 not in prof
    assert prof[6000].speed_kt == pytest.approx(math.hypot(east, north), rel=1e-9)
    assert prof[6000].direction_deg == pytest.approx(math.degrees(math.atan2(-east, -north)) % 360, abs=0.05)
    assert prof[6000].temperature_c == 14.0
    # 9000 ft: AMA 2524+04, LBB 2518+05 -> the weighted temperature
    assert prof[9000].temperature_c == pytest.approx((4 * w_ama + 5 * w_lbb) / (w_ama + w_lbb))


def test_profile_at_a_station_is_its_row(fb31):
    assert fb31.profile(35.05, -89.9667) == fb31.stations["MEM"].levels


def test_profile_far_from_every_station(fb31):
    with pytest.raises(FlightInputError, match=r"point \(0\.0000, -140\.0000\).*nearest"):
        fb31.profile(0.0, -140.0)
    # 75 nmi from MEM: outside a 50 nmi radius
    with pytest.raises(FlightInputError, match="within 50 nmi"):
        fb31.profile(34.27, -88.77, max_distance_nmi=50.0)


def test_profile_outside_the_for_use_window(fb31):
    fb31.profile(35.05, -89.9667, when=datetime(2026, 4, 15, 21, 0, tzinfo=UTC))
    with pytest.raises(FlightInputError, match="FOR USE window 2026-04-15 14:00Z to 2026-04-15 21:00Z"):
        fb31.profile(35.05, -89.9667, when=datetime(2026, 4, 15, 21, 1, tzinfo=UTC))
    with pytest.raises(FlightInputError, match="outside"):
        fb31.profile(35.05, -89.9667, when=datetime(2026, 4, 15, 13, 0))  # naive = UTC


def test_fill_temperatures(fb31):
    # MEM 3000 2018 (none), 6000 +12, 9000 +11: below the lowest, the lapse rate of 6000-9000 ft,
    # 12 + (11 - 12) * (3000 - 6000) / (9000 - 6000) = 13 C
    filled = fill_temperatures(fb31.stations["MEM"].levels)
    assert filled[0].temperature_c == pytest.approx(13.0) and filled[0].temperature_estimated
    assert not filled[1].temperature_estimated
    with pytest.raises(FlightInputError, match="fewer than two"):
        fill_temperatures((WindLevel(3000, 200, 10, None), WindLevel(6000, 200, 10, 5)))


# --- the command ------------------------------------------------------------------------------

def test_cli_json(capsys):
    assert main(["winds", str(FB31), "--station", "TLH", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert rows[0] == {"station": "TLH", "altitude_ft": 3000.0, "direction_deg": 0.0,
                       "speed_kt": 0.0, "temperature_c": None}             # 9900
    assert rows[-1] == {"station": "TLH", "altitude_ft": 39000.0, "direction_deg": 290.0,
                        "speed_kt": 42.0, "temperature_c": -56.0}          # 294256
    assert len(rows) == 9


def test_cli_all_stations_json(capsys):
    assert main(["winds", str(FB31), "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    # 176 rows of 9 levels less the blanks
    blanks = sum(9 - len(st.levels) for st in load_fb(FB31).stations.values())
    assert len(rows) == 176 * 9 - blanks
    assert {"station", "altitude_ft", "direction_deg", "speed_kt", "temperature_c"} == set(rows[0])


def test_cli_text_table_has_units(capsys):
    assert main(["winds", str(FB31), "--station", "BRL"]) == 0
    out = capsys.readouterr().out
    for unit in ("altitude ft", "direction deg", "speed kt", "temperature C", "valid 2026-04-15 18:00Z"):
        assert unit in out
    assert "    111" in out.splitlines()[-1]   # 741161


def test_cli_errors_exit_2(capsys, tmp_path):
    bad = tmp_path / "bad.txt"
    bad.write_text(_bad(MEM, MEM.replace("2358-22", "23X8-22")))
    assert main(["winds", str(bad), "--reference", "2026-04-15"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "line 113 (MEM)" in err[0]
    assert main(["winds", str(FB31), "--station", "XYZ"]) == 2


# --- the Hawaii/Pacific layout ----------------------------------------------------------------

def test_pacific_layout():
    # Synthetic (no FBHW bulletin is stored): rows laid out in the reference pack's columns for
    # FBHW/FBOC, 1000 4-8, 1500 9-13, 2000 14-18, 3000 19-23, 6000 24-31, ..., 24000 64-71.
    text = ("FBHW31 KWNO 151359\nFD1HW1\nDATA BASED ON 151200Z\n"
            "VALID 151800Z   FOR USE 1400-2100Z. TEMPS NEG ABV 24000\n\n"
            "FT  1000 1500 2000 3000    6000    9000   12000   15000   18000   24000\n"
            "HNL 0712 0815 0818 0820 0922+14 1018+09 9900+04 2625-01 2730-07 7512-21\n"
            "ITO                9900 1010+15 1112+10 1212+05 1315+00 1418-06 1520-19\n")
    b = read_fb(text, reference=date(2026, 4, 15))
    hnl = b.stations["HNL"]
    assert [lv.altitude_ft for lv in hnl.levels] == [1000, 1500, 2000, 3000, 6000, 9000, 12000,
                                                    15000, 18000, 24000]
    assert _wind(hnl.level(1000)) == (70, 12, None)        # 0712
    assert _wind(hnl.level(6000)) == (90, 22, 14)          # 0922+14
    assert hnl.level(12000).light_and_variable             # 9900+04
    assert _wind(hnl.level(24000)) == (250, 112, -21)      # 7512-21
    ito = b.stations["ITO"]
    assert ito.level(2000) is None and ito.level(3000).light_and_variable  # blanks, then 9900


def test_two_bulletins_in_one_file():
    text = FB31.read_text() + FB33.read_text()
    with pytest.raises(FlightInputError, match="line 186.*second bulletin"):
        read_fb(text, reference=date(2026, 4, 15))


# --- an independent reading of every row --------------------------------------------------------

def _by_tokens(row, levels=(3000, 6000, 9000, 12000, 18000, 24000, 30000, 34000, 39000)):
    """A second decoder that ignores the columns: split the row on blanks and align the groups
    to the right (blanks are only ever the lowest levels), then apply the pack's rules."""
    tokens = row.split()
    out = {}
    for alt, g in zip(levels[len(levels) - len(tokens) + 1:], tokens[1:]):
        dd, ss = int(g[:2]), int(g[2:4])
        rest = g[4:]
        temp = None if not rest else (int(rest) if rest[0] in "+-" else -int(rest))
        if dd == 99:
            out[alt] = (0.0, 0.0, temp)
        elif dd > 50:
            out[alt] = ((dd - 50) * 10.0, ss + 100.0, temp)
        else:
            out[alt] = (dd * 10.0, float(ss), temp)
    return out


@pytest.mark.parametrize("path", [FB31, FB33, FB35])
def test_every_row_agrees_with_a_token_reading(path):
    b = load_fb(path)
    rows = [ln for ln in path.read_text().splitlines()[8:] if ln.strip()]
    assert len(rows) == 176
    for row in rows:
        st = b.stations[row[:3]]
        assert {lv.altitude_ft: _wind(lv) for lv in st.levels} == _by_tokens(row), row


# --- a round trip through an encoder written from the rules -------------------------------------

from hypothesis import given, strategies as st  # noqa: E402


def _encode(direction, speed, temp, alt):
    if speed == 0:
        g = "9900"
    elif speed >= 100:
        g = f"{direction // 10 + 50:02d}{min(speed, 199) - 100:02d}"
    else:
        g = f"{direction // 10:02d}{speed:02d}"
    if temp is None:
        return g
    return g + (f"{-temp:02d}" if alt > 24000 else f"{temp:+03d}")


@given(direction=st.integers(1, 36).map(lambda d: 10 * d), speed=st.integers(0, 199),
       temp=st.integers(-70, 30), level=st.integers(1, 8))
def test_round_trip(direction, speed, temp, level):
    layout = ((3000, 4, 8), (6000, 9, 16), (9000, 17, 24), (12000, 25, 32), (18000, 33, 40),
              (24000, 41, 48), (30000, 49, 55), (34000, 56, 62), (39000, 63, 69))
    alt = layout[level][0]
    if alt > 24000:
        temp = -abs(temp)
    groups = ["2018"] + [_encode(250, 30, -10 if a > 24000 else 5, a) for a, _, _ in layout[1:]]
    groups[level] = _encode(direction, speed, temp, alt)
    row = "MEM" + "".join(f" {g:<{b - a}}" for (_, a, b), g in zip(layout, groups))
    text = _header("FBUS31 KWNO 151359", "151200", "151800", "1400-2100").replace(MEM, row)
    lv = read_fb(text, reference=date(2026, 4, 15)).stations["MEM"].level(alt)
    if speed == 0:
        assert lv.light_and_variable and (lv.direction_deg, lv.speed_kt) == (0, 0)
    else:
        assert (lv.direction_deg, lv.speed_kt) == (direction, speed)
        assert lv.speed_at_least == (speed == 199)
    assert lv.temperature_c == temp


def test_station_row_before_the_ft_line():
    text = FB31.read_text().replace("FT  3000    6000    9000   12000   18000   24000  30000  34000  39000\n", "")
    with pytest.raises(FlightInputError, match=r"line 8 \(ABI\): a station row before the FT line"):
        read_fb(text, reference=date(2026, 4, 15))
