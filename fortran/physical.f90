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
  implicit none
  private

  !> ISA (ICAO Doc 7488, ISO 2533): sea-level pressure Pa, temperature K, lapse K/m below
  !> the tropopause at 11,000 m, gas constant of dry air J/(kg K), g0 m/s^2, gamma.
  real(dp), parameter, public :: ISA_P0 = 101325.0_dp
  real(dp), parameter, public :: ISA_T0 = 288.15_dp
  real(dp), parameter, public :: ISA_LAPSE = 0.0065_dp
  real(dp), parameter, public :: ISA_H_TROP = 11000.0_dp
  real(dp), parameter, public :: ISA_R = 287.05287_dp
  real(dp), parameter, public :: ISA_G0 = 9.80665_dp
  real(dp), parameter, public :: GAMMA_AIR = 1.4_dp
  real(dp), parameter, public :: KELVIN = 273.15_dp
  real(dp), parameter :: M_PER_FT = 0.3048_dp
  !> kg/m^3 in slug/ft^3: 1 slug = 14.59390294 kg, 1 ft^3 = 0.3048^3 m^3.
  real(dp), parameter, public :: SLUG_FT3_PER_KG_M3 = 0.3048_dp**3 / 14.59390294_dp
  real(dp), parameter :: MPS_PER_KT = 1852.0_dp / 3600.0_dp

  public :: isa_temperature_k, isa_pressure, physical_density, density_altitude_of, &
    level_weather, route_weather, mach_number, calibrated_airspeed, check_profiles, &
    altimeter_pressure_altitude

contains

  !> ISA temperature (K) at pressure altitude hp (ft): the lapse to 11,000 m, then 216.65 K.
  pure real(dp) function isa_temperature_k(hp)
    real(dp), intent(in) :: hp
    isa_temperature_k = ISA_T0 - ISA_LAPSE * min(hp * M_PER_FT, ISA_H_TROP)
  end function isa_temperature_k

  !> ISA pressure (Pa) at pressure altitude hp (ft), which defines the pressure altitude:
  !> P0 (T/T0)^(g0/(R L)) below the tropopause, exponential above it.
  pure real(dp) function isa_pressure(hp)
    real(dp), intent(in) :: hp
    real(dp) :: z, t11
    z = hp * M_PER_FT
    if (z <= ISA_H_TROP) then
      isa_pressure = ISA_P0 * (isa_temperature_k(hp) / ISA_T0)**(ISA_G0 / (ISA_R * ISA_LAPSE))
    else
      t11 = ISA_T0 - ISA_LAPSE * ISA_H_TROP
      isa_pressure = ISA_P0 * (t11 / ISA_T0)**(ISA_G0 / (ISA_R * ISA_LAPSE)) &
        * exp(-ISA_G0 * (z - ISA_H_TROP) / (ISA_R * t11))
    end if
  end function isa_pressure

  !> Density (slug/ft^3) of air at pressure altitude hp (ft) and temperature temp_c (deg C):
  !> the ISA pressure there over R T (ideal gas). FIDELITY F-45.
  pure real(dp) function physical_density(hp, temp_c)
    real(dp), intent(in) :: hp, temp_c
    physical_density = isa_pressure(hp) / (ISA_R * (temp_c + KELVIN)) * SLUG_FT3_PER_KG_M3
  end function physical_density

  !> The density altitude (ft) of density rho (slug/ft^3): the ISA altitude of that density.
  pure real(dp) function density_altitude_of(rho)
    real(dp), intent(in) :: rho
    real(dp) :: r, rho0, rho11, t11, n
    r = rho / SLUG_FT3_PER_KG_M3
    rho0 = ISA_P0 / (ISA_R * ISA_T0)
    n = ISA_G0 / (ISA_R * ISA_LAPSE) - 1.0_dp
    t11 = ISA_T0 - ISA_LAPSE * ISA_H_TROP
    rho11 = rho0 * (t11 / ISA_T0)**n
    if (r >= rho11) then
      density_altitude_of = (ISA_T0 - ISA_T0 * (r / rho0)**(1.0_dp / n)) / ISA_LAPSE / M_PER_FT
    else
      density_altitude_of = (ISA_H_TROP - log(r / rho11) * ISA_R * t11 / ISA_G0) / M_PER_FT
    end if
  end function density_altitude_of

  !> The pressure altitude (ft) of a field at elevation elev (ft MSL) whose altimeter setting
  !> is setting (inHg): the elevation plus the ISA pressure altitude of the setting's pressure,
  !> the altimeter's own relation (an altimeter set to the setting reads the elevation).
  !> FIDELITY F-53.
  pure real(dp) function altimeter_pressure_altitude(elev, setting)
    real(dp), intent(in) :: elev, setting
    real(dp) :: p
    p = setting * 3386.389_dp  ! Pa per inHg
    altimeter_pressure_altitude = elev + ISA_T0 / ISA_LAPSE * (1.0_dp - (p / ISA_P0)**(ISA_R * ISA_LAPSE / ISA_G0)) &
      / M_PER_FT
  end function altimeter_pressure_altitude

  !> The speed of sound's Mach number of true airspeed tas (kt) at temperature temp_c (deg C).
  pure real(dp) function mach_number(tas, temp_c)
    real(dp), intent(in) :: tas, temp_c
    mach_number = tas * MPS_PER_KT / sqrt(GAMMA_AIR * ISA_R * (temp_c + KELVIN))
  end function mach_number

  !> Calibrated airspeed (kt) of true airspeed tas (kt) at pressure altitude hp (ft) and
  !> temperature temp_c (deg C), subsonic compressible flow: the impact pressure
  !> qc = P ((1 + 0.2 M^2)^3.5 - 1), then CAS = a0 sqrt(5 ((qc/P0 + 1)^(2/7) - 1)).
  pure real(dp) function calibrated_airspeed(tas, hp, temp_c)
    real(dp), intent(in) :: tas, hp, temp_c
    real(dp) :: m, qc, a0
    m = mach_number(tas, temp_c)
    qc = isa_pressure(hp) * ((1.0_dp + 0.2_dp * m**2)**3.5_dp - 1.0_dp)
    a0 = sqrt(GAMMA_AIR * ISA_R * ISA_T0)
    calibrated_airspeed = a0 * sqrt(5.0_dp * ((qc / ISA_P0 + 1.0_dp)**(2.0_dp / 7.0_dp) - 1.0_dp)) / MPS_PER_KT
  end function calibrated_airspeed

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
