!> The physical mode's air and wind (issue 17): the International Standard Atmosphere's
!> pressure at a pressure altitude, density from it and the actual temperature by the ideal
!> gas law, winds and temperatures that vary piecewise linearly between forecast levels and
!> linearly along the route between waypoints, and the airspeeds a navigation log prints.
!> None of it is in the 1982 report; the 1982 and report modes never call it.
!>
!> Units: pressure altitude ft; temperature deg C; wind components kt, from-direction (WN the
!> north component of the direction the wind blows from, WE the east, as Section 3.3 writes
!> them); density slug/ft^3; speeds kt.
module fp_physical
  use fp_kinds, only: dp, DEG
  use fp_status, only: MSG_LEN, FP_OK, FP_ERR_WEATHER, FP_ERR_VALUE, set_error, real_text
  ! The one ISA of the core (ICAO Doc 7488: 101,325 Pa, 288.15 K, 6.5 K/km to 11 km, R =
  ! 287.05287 J/(kg K), g0 = 9.80665 m/s^2), its speed of sound and the pitot CAS formula.
  use fp_jet_model, only: isa, speed_of_sound, cas_from_tas, M_PER_FT, KG_PER_LB, G0, MPS_PER_KT, &
    R_AIR, T_SL_ISA, P_SL_ISA, LAPSE, H_TROP, T_TROP
  implicit none
  private

  real(dp), parameter, public :: KELVIN = 273.15_dp
  !> kg/m^3 in slug/ft^3: 1 slug = 1 lbf s^2/ft = KG_PER_LB G0 / M_PER_FT kg.
  real(dp), parameter, public :: SLUG_FT3_PER_KG_M3 = M_PER_FT**3 / (KG_PER_LB * G0 / M_PER_FT)

  public :: isa_temperature_k, isa_pressure, physical_density, density_altitude_of, &
    level_weather, route_weather, mach_number, calibrated_airspeed, check_profiles, &
    altimeter_pressure_altitude, wind_on_course, check_temperatures_c, check_altimeter

contains

  !> ISA temperature (K) at pressure altitude hp (ft).
  pure real(dp) function isa_temperature_k(hp)
    real(dp), intent(in) :: hp
    real(dp) :: p, rho
    call isa(hp * M_PER_FT, isa_temperature_k, p, rho)
  end function isa_temperature_k

  !> ISA pressure (Pa) at pressure altitude hp (ft), which defines the pressure altitude.
  pure real(dp) function isa_pressure(hp)
    real(dp), intent(in) :: hp
    real(dp) :: t, rho
    call isa(hp * M_PER_FT, t, isa_pressure, rho)
  end function isa_pressure

  !> Density (slug/ft^3) of air at pressure altitude hp (ft) and temperature temp_c (deg C):
  !> the ISA pressure there over R T (ideal gas). FIDELITY F-45.
  pure real(dp) function physical_density(hp, temp_c)
    real(dp), intent(in) :: hp, temp_c
    physical_density = isa_pressure(hp) / (R_AIR * (temp_c + KELVIN)) * SLUG_FT3_PER_KG_M3
  end function physical_density

  !> The density altitude (ft) of density rho (slug/ft^3): the ISA altitude of that density.
  pure real(dp) function density_altitude_of(rho)
    real(dp), intent(in) :: rho
    real(dp) :: r, rho0, rho11, n
    r = rho / SLUG_FT3_PER_KG_M3
    rho0 = P_SL_ISA / (R_AIR * T_SL_ISA)
    n = G0 / (R_AIR * LAPSE) - 1.0_dp
    rho11 = rho0 * (T_TROP / T_SL_ISA)**n
    if (r >= rho11) then
      density_altitude_of = (T_SL_ISA - T_SL_ISA * (r / rho0)**(1.0_dp / n)) / LAPSE / M_PER_FT
    else
      density_altitude_of = (H_TROP - log(r / rho11) * R_AIR * T_TROP / G0) / M_PER_FT
    end if
  end function density_altitude_of

  !> The wind (from-direction components WN, WE, kt) on a course (deg) as headwind + i
  !> crosswind (from the right positive): Section 3.3's C7 and the crosswind of F-12.
  pure complex(dp) function wind_on_course(wn, we, course_deg)
    real(dp), intent(in) :: wn, we, course_deg
    real(dp) :: c, s
    c = cos(course_deg * DEG)
    s = sin(course_deg * DEG)
    wind_on_course = cmplx(wn * c + we * s, -wn * s + we * c, dp)
  end function wind_on_course

  !> Temperatures (deg C) must be above absolute zero.
  pure subroutine check_temperatures_c(temp_c, status, message)
    real(dp), intent(in) :: temp_c(:)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    status = FP_OK
    message = ''
    if (.not. all(temp_c > -KELVIN)) call set_error(status, message, FP_ERR_VALUE, &
      'temperature: not above absolute zero (-273.15 C)')
  end subroutine check_temperatures_c

  !> Altimeter settings (inHg) must be 25 to 33 inHg.
  pure subroutine check_altimeter(setting, status, message)
    real(dp), intent(in) :: setting(:)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    status = FP_OK
    message = ''
    if (.not. all(setting >= 25.0_dp .and. setting <= 33.0_dp)) call set_error(status, message, FP_ERR_VALUE, &
      'altimeter: the setting must be 25 to 33 inHg')
  end subroutine check_altimeter

  !> The Mach number of true airspeed tas (kt) at temperature temp_c (deg C).
  pure real(dp) function mach_number(tas, temp_c)
    real(dp), intent(in) :: tas, temp_c
    mach_number = tas * MPS_PER_KT / speed_of_sound(temp_c + KELVIN)
  end function mach_number

  !> Calibrated airspeed (kt) of true airspeed tas (kt) at pressure altitude hp (ft) and
  !> temperature temp_c (deg C): fp_jet_model's subsonic pitot formula at the ISA pressure.
  pure real(dp) function calibrated_airspeed(tas, hp, temp_c)
    real(dp), intent(in) :: tas, hp, temp_c
    calibrated_airspeed = cas_from_tas(tas * MPS_PER_KT, isa_pressure(hp), temp_c + KELVIN) / MPS_PER_KT
  end function calibrated_airspeed

  !> The pressure altitude (ft) of a field at elevation elev (ft MSL) whose altimeter setting
  !> is setting (inHg): the elevation plus the ISA pressure altitude of the setting's pressure,
  !> the altimeter's own relation (an altimeter set to the setting reads the elevation).
  !> FIDELITY F-53.
  pure real(dp) function altimeter_pressure_altitude(elev, setting)
    real(dp), intent(in) :: elev, setting
    real(dp) :: p
    p = setting * 3386.389_dp  ! Pa per inHg
    altimeter_pressure_altitude = elev + T_SL_ISA / LAPSE * (1.0_dp - (p / P_SL_ISA)**(R_AIR * LAPSE / G0)) &
      / M_PER_FT
  end function altimeter_pressure_altitude

  !> Wind (WN, WE, kt, from-direction components) and temperature (deg C) at pressure
  !> altitude hp (ft) from one point's forecast levels alt (strictly increasing), dir (deg
  !> true, from), speed (kt) and temp (deg C): linear in altitude between the two levels
  !> around hp, componentwise for the wind. Below the lowest level and above the highest the
  !> wind is that level's and the temperature follows the ISA lapse from it (constant above
  !> the tropopause). FIDELITY F-46.
  pure subroutine level_weather(alt, dir, speed, temp, hp, wn, we, tc)
    real(dp), intent(in) :: alt(:), dir(:), speed(:), temp(:), hp
    real(dp), intent(out) :: wn, we, tc
    integer :: n, l
    real(dp) :: f
    n = size(alt)
    if (n == 1 .or. hp <= alt(1)) then
      l = 1
      wn = speed(l) * cos(dir(l) * DEG)
      we = speed(l) * sin(dir(l) * DEG)
      tc = temp(l) + isa_temperature_k(hp) - isa_temperature_k(alt(l))
      return
    end if
    if (hp >= alt(n)) then
      wn = speed(n) * cos(dir(n) * DEG)
      we = speed(n) * sin(dir(n) * DEG)
      tc = temp(n) + isa_temperature_k(hp) - isa_temperature_k(alt(n))
      return
    end if
    l = 1
    do while (alt(l + 1) < hp)
      l = l + 1
    end do
    f = (hp - alt(l)) / (alt(l + 1) - alt(l))
    wn = (1.0_dp - f) * speed(l) * cos(dir(l) * DEG) + f * speed(l + 1) * cos(dir(l + 1) * DEG)
    we = (1.0_dp - f) * speed(l) * sin(dir(l) * DEG) + f * speed(l + 1) * sin(dir(l + 1) * DEG)
    tc = (1.0_dp - f) * temp(l) + f * temp(l + 1)
  end subroutine level_weather

  !> Wind and temperature at distance d (nmi from the departure) and pressure altitude hp
  !> (ft): level_weather at the waypoints before and after d, linear in distance between
  !> them (FIDELITY F-46). The waypoints' rows are packed as in build_problem: wx_count(w)
  !> rows of waypoint w follow those of w - 1.
  pure subroutine route_weather(wp_dist, wx_count, wx_alt, wx_dir, wx_speed, wx_temp, d, hp, wn, we, tc)
    real(dp), intent(in) :: wp_dist(:), wx_alt(:), wx_dir(:), wx_speed(:), wx_temp(:), d, hp
    integer, intent(in) :: wx_count(:)
    real(dp), intent(out) :: wn, we, tc
    integer :: w, nwp, a1, b1, a2, b2
    real(dp) :: f, wn2, we2, tc2
    nwp = size(wp_dist)
    w = 1
    do while (w < nwp - 1 .and. wp_dist(w + 1) <= d)
      w = w + 1
    end do
    a1 = sum(wx_count(1:w - 1)) + 1
    b1 = a1 + wx_count(w) - 1
    a2 = b1 + 1
    b2 = a2 + wx_count(w + 1) - 1
    call level_weather(wx_alt(a1:b1), wx_dir(a1:b1), wx_speed(a1:b1), wx_temp(a1:b1), hp, wn, we, tc)
    call level_weather(wx_alt(a2:b2), wx_dir(a2:b2), wx_speed(a2:b2), wx_temp(a2:b2), hp, wn2, we2, tc2)
    f = (d - wp_dist(w)) / (wp_dist(w + 1) - wp_dist(w))
    f = min(max(f, 0.0_dp), 1.0_dp)
    wn = (1.0_dp - f) * wn + f * wn2
    we = (1.0_dp - f) * we + f * we2
    tc = (1.0_dp - f) * tc + f * tc2
  end subroutine route_weather

  !> The waypoints' forecast levels must be strictly increasing within each waypoint, at
  !> least one a waypoint, temperatures above absolute zero.
  pure subroutine check_profiles(wx_count, wx_alt, wx_temp, status, message)
    integer, intent(in) :: wx_count(:)
    real(dp), intent(in) :: wx_alt(:), wx_temp(:)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    integer :: w, first, l, ios
    status = FP_OK
    message = ''
    first = 1
    do w = 1, size(wx_count)
      if (wx_count(w) < 1) then
        write (message, '(a,i0,a)', iostat=ios) 'route[', w - 1, '].weather: no forecast level'
        status = FP_ERR_WEATHER; return
      end if
      do l = first + 1, first + wx_count(w) - 1
        if (.not. wx_alt(l) > wx_alt(l - 1)) then
          write (message, '(a,i0,a)', iostat=ios) 'route[', w - 1, &
            '].weather: forecast levels must be strictly increasing in altitude'
          status = FP_ERR_WEATHER; return
        end if
      end do
      do l = first, first + wx_count(w) - 1
        if (.not. wx_temp(l) > -KELVIN) then
          call set_error(status, message, FP_ERR_VALUE, 'weather: temperature '//real_text(wx_temp(l))// &
            ' C is below absolute zero'); return
        end if
      end do
      first = first + wx_count(w)
    end do
  end subroutine check_profiles
end module fp_physical
