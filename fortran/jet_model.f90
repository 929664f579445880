!> The Boeing 767-300ER model of Franco, Valenzuela and Rivas, "Standard flight procedures
!> ... B767" (the Appendix, /work/shared/reference/Franco-standard-procedures-B767.txt lines
!> 219-256), with the International Standard Atmosphere the paper uses (line 125). Everything
!> here is in SI: altitude m (geopotential = pressure altitude in ISA), speed m/s, force N,
!> mass flow kg/s. The constants sit in the aircraft array AC at the polar jet's slots
!> (fortran/aircraft.f90, IX_S_REF ...), in the paper's units.
!>   (11) C_D = (CD0_I + sum k0j K^j) + (CD1_I + sum k1j K^j) C_L + (CD2_I + sum k2j K^j) C_L^2
!>   (12) K(M) = (M - 0.4)^2 / sqrt(1 - M^2)
!>   (13)-(14) T_M = T_SL delta (1 + 0.2 M^2)^3.5 (1 - 0.49 sqrt M) / theta  (W_TO cancels, F-71)
!>   (15)-(16) c = c_SL sqrt(theta) (1 + 1.2 M)                             (L_H, a_SL cancel, F-73)
module fp_jet_model
  use, intrinsic :: ieee_arithmetic, only: ieee_is_finite
  use fp_kinds, only: dp
  use fp_status, only: MSG_LEN, FP_OK, FP_ERR_AIRCRAFT, FP_ERR_VALUE, set_error
  use fp_aircraft, only: NAC, IX_S_REF, IX_T_SL, IX_C_SL, IX_CD0I, IX_CD1I, IX_CD2I, IX_K0J, &
    IX_K1J, IX_K2J, IX_VMO, IX_MMO, IX_HMAX, IX_SW, IX_VNE, ENGINE_POLAR_JET
  implicit none
  private

  !> Exact unit conversions (international foot, pound, knot; standard gravity; FIDELITY F-70).
  real(dp), parameter, public :: M_PER_FT = 0.3048_dp
  real(dp), parameter, public :: KG_PER_LB = 0.45359237_dp
  real(dp), parameter, public :: G0 = 9.80665_dp                      !< m/s^2
  real(dp), parameter, public :: N_PER_LBF = KG_PER_LB * G0           !< 4.4482216152605 N
  real(dp), parameter, public :: MPS_PER_KT = 1852.0_dp / 3600.0_dp
  !> ISA (ICAO Doc 7488): sea level, the troposphere's lapse rate and the tropopause.
  real(dp), parameter, public :: R_AIR = 287.05287_dp                 !< J/(kg K)
  real(dp), parameter, public :: KAPPA = 1.4_dp                       !< the paper's kappa (line 246)
  real(dp), parameter, public :: T_SL_ISA = 288.15_dp                 !< K
  real(dp), parameter, public :: P_SL_ISA = 101325.0_dp               !< Pa
  real(dp), parameter, public :: LAPSE = 0.0065_dp                    !< K/m
  real(dp), parameter, public :: H_TROP = 11000.0_dp                  !< m
  real(dp), parameter, public :: T_TROP = T_SL_ISA - LAPSE * H_TROP   !< 216.65 K
  real(dp), parameter, public :: H_ISA_TOP = 20000.0_dp               !< top of the isothermal layer, m

  public :: isa, speed_of_sound, compressibility_k, drag_coefficient, polar_drag, max_thrust, &
    specific_fuel_consumption, cas_from_tas, tas_from_cas, level_flight, envelope_ok, thrust_ceiling, &
    envelope_tas_max, isa_pressure_altitude, slug_ft3_to_si, polar_jet_state, node_in_envelope, &
    derive_polar_jet, jet_thrust_ceiling

contains

  !> ISA at geopotential altitude h (m): temperature (K), pressure (Pa), density (kg/m^3),
  !> the troposphere's linear law to 11 km and the isothermal layer above it (to 20 km).
  pure subroutine isa(h, temp, p, rho)
    real(dp), intent(in) :: h
    real(dp), intent(out) :: temp, p, rho
    real(dp), parameter :: expo = G0 / (R_AIR * LAPSE)   ! 5.25588
    real(dp) :: p_trop
    p_trop = P_SL_ISA * (T_TROP / T_SL_ISA)**expo
    if (h <= H_TROP) then
      temp = T_SL_ISA - LAPSE * h
      p = P_SL_ISA * (temp / T_SL_ISA)**expo
    else
      temp = T_TROP
      p = p_trop * exp(-G0 * (h - H_TROP) / (R_AIR * T_TROP))
    end if
    rho = p / (R_AIR * temp)
  end subroutine isa

  !> a = sqrt(kappa R Theta), m/s, at temperature temp (K).
  elemental real(dp) function speed_of_sound(temp)
    real(dp), intent(in) :: temp
    speed_of_sound = sqrt(KAPPA * R_AIR * temp)
  end function speed_of_sound

  !> Eq. (12): K(M) = (M - 0.4)^2 / sqrt(1 - M^2), as printed at every M < 1 (FIDELITY F-75).
  elemental real(dp) function compressibility_k(mach)
    real(dp), intent(in) :: mach
    compressibility_k = (mach - 0.4_dp)**2 / sqrt(1.0_dp - mach**2)
  end function compressibility_k

  !> Eq. (11) with Table 1: C_D(C_L, M).
  pure real(dp) function drag_coefficient(ac, cl, mach)
    real(dp), intent(in) :: ac(NAC), cl, mach
    real(dp) :: k, c0, c1, c2
    integer :: j
    k = compressibility_k(mach)
    c0 = ac(IX_CD0I)
    c1 = ac(IX_CD1I)
    c2 = ac(IX_CD2I)
    do j = 1, 5
      c0 = c0 + ac(IX_K0J + j) * k**j
      c1 = c1 + ac(IX_K1J + j) * k**j
      c2 = c2 + ac(IX_K2J + j) * k**j
    end do
    drag_coefficient = c0 + c1 * cl + c2 * cl**2
  end function drag_coefficient

  !> D = 1/2 rho V^2 S C_D with C_L = W / (1/2 rho V^2 S) (line 221, L = W): drag (N) at density
  !> rho (kg/m^3), true airspeed v (m/s), weight w (N), Mach number mach; and C_L.
  pure subroutine polar_drag(ac, rho, v, w, mach, drag, cl)
    real(dp), intent(in) :: ac(NAC), rho, v, w, mach
    real(dp), intent(out) :: drag, cl
    real(dp) :: qs
    qs = 0.5_dp * rho * v**2 * ac(IX_S_REF)
    cl = w / qs
    drag = qs * drag_coefficient(ac, cl, mach)
  end subroutine polar_drag

  !> Eq. (13)-(14): the maximum thrust (N) of both engines (FIDELITY F-71, FIDELITY F-72) at pressure ratio delta,
  !> temperature ratio theta and Mach number mach; W_TO cancels.
  pure real(dp) function max_thrust(ac, delta, theta, mach)
    real(dp), intent(in) :: ac(NAC), delta, theta, mach
    max_thrust = ac(IX_T_SL) * delta * (1.0_dp + 0.5_dp * (KAPPA - 1.0_dp) * mach**2)**(KAPPA / (KAPPA - 1.0_dp)) &
      * (1.0_dp - 0.49_dp * sqrt(mach)) / theta
  end function max_thrust

  !> Eq. (15)-(16): the specific fuel consumption c (kg/(s N)) at temperature ratio theta and
  !> Mach number mach; a_SL and L_H cancel (FIDELITY F-73).
  pure real(dp) function specific_fuel_consumption(ac, theta, mach)
    real(dp), intent(in) :: ac(NAC), theta, mach
    specific_fuel_consumption = ac(IX_C_SL) * sqrt(theta) * (1.0_dp + 1.2_dp * mach)
  end function specific_fuel_consumption

  !> Calibrated airspeed (m/s) from true airspeed v (m/s) at pressure p (Pa) and temperature
  !> temp (K): the subsonic impact pressure q_c = p [(1 + 0.2 M^2)^3.5 - 1] read back at ISA
  !> sea level, CAS = a_SL sqrt(5 [(q_c/p_SL + 1)^(2/7) - 1]).
  pure real(dp) function cas_from_tas(v, p, temp)
    real(dp), intent(in) :: v, p, temp
    real(dp) :: mach, qc
    mach = v / speed_of_sound(temp)
    qc = p * ((1.0_dp + 0.2_dp * mach**2)**3.5_dp - 1.0_dp)
    cas_from_tas = speed_of_sound(T_SL_ISA) * sqrt(5.0_dp * ((qc / P_SL_ISA + 1.0_dp)**(2.0_dp / 7.0_dp) - 1.0_dp))
  end function cas_from_tas

  !> The inverse of cas_from_tas: true airspeed (m/s) of calibrated airspeed cas (m/s).
  pure real(dp) function tas_from_cas(cas, p, temp)
    real(dp), intent(in) :: cas, p, temp
    real(dp) :: qc, mach
    qc = P_SL_ISA * ((1.0_dp + 0.2_dp * (cas / speed_of_sound(T_SL_ISA))**2)**3.5_dp - 1.0_dp)
    mach = sqrt(5.0_dp * ((qc / p + 1.0_dp)**(2.0_dp / 7.0_dp) - 1.0_dp))
    tas_from_cas = mach * speed_of_sound(temp)
  end function tas_from_cas

  !> Level, unaccelerated flight at ISA altitude h (m), true airspeed v (m/s), weight w (N):
  !> thrust = drag (N), the maximum thrust (N), c (kg/(s N)), fuel flow c D (kg/s), Mach, CAS
  !> (m/s) and C_L.
  pure subroutine level_flight(ac, h, v, w, drag, thrust_max, c, flow, mach, cas, cl)
    real(dp), intent(in) :: ac(NAC), h, v, w
    real(dp), intent(out) :: drag, thrust_max, c, flow, mach, cas, cl
    real(dp) :: temp, p, rho, theta
    call isa(h, temp, p, rho)
    theta = temp / T_SL_ISA
    mach = v / speed_of_sound(temp)
    call polar_drag(ac, rho, v, w, mach, drag, cl)
    thrust_max = max_thrust(ac, p / P_SL_ISA, theta, mach)
    c = specific_fuel_consumption(ac, theta, mach)
    flow = c * drag
    cas = cas_from_tas(v, p, temp)
  end subroutine level_flight

  !> The speed and altitude envelope (FIDELITY F-74): Mach at most MMO, CAS at most VMO (kt) and the
  !> pressure altitude hp (ft) at most HMAX, each only where the aircraft gives it (> 0).
  pure logical function envelope_ok(ac, mach, cas_kt, hp_ft)
    real(dp), intent(in) :: ac(NAC), mach, cas_kt, hp_ft
    real(dp), parameter :: tol = 1.0e-9_dp
    envelope_ok = .true.
    if (ac(IX_MMO) > 0.0_dp) envelope_ok = envelope_ok .and. mach <= ac(IX_MMO) + tol
    if (ac(IX_VMO) > 0.0_dp) envelope_ok = envelope_ok .and. cas_kt <= ac(IX_VMO) + tol
    if (ac(IX_HMAX) > 0.0_dp) envelope_ok = envelope_ok .and. hp_ft <= ac(IX_HMAX) + tol
  end function envelope_ok

  !> The highest true airspeed (kt) of the VMO/MMO envelope in ISA up to HMAX: MMO at the
  !> crossover altitude, where VMO's Mach reaches MMO (the TAS at VMO rises with altitude, at
  !> MMO it falls to the tropopause).
  pure real(dp) function envelope_tas_max(ac)
    real(dp), intent(in) :: ac(NAC)
    real(dp) :: h, temp, p, rho, v, best, top
    integer :: i
    best = 0.0_dp
    top = merge(ac(IX_HMAX) * M_PER_FT, H_ISA_TOP, ac(IX_HMAX) > 0.0_dp)
    do i = 0, 2000
      h = top * real(i, dp) / 2000.0_dp
      call isa(h, temp, p, rho)
      v = huge(1.0_dp)
      if (ac(IX_MMO) > 0.0_dp) v = ac(IX_MMO) * speed_of_sound(temp)
      if (ac(IX_VMO) > 0.0_dp) v = min(v, tas_from_cas(ac(IX_VMO) * MPS_PER_KT, p, temp))
      best = max(best, v)
    end do
    envelope_tas_max = best / MPS_PER_KT
  end function envelope_tas_max

  !> The thrust ceiling (m, ISA): the highest altitude at which, at some Mach number of the
  !> envelope (0.3 to MMO, CAS at most VMO), the maximum thrust exceeds the drag by the
  !> rate of climb roc (m/s): T_M - D >= W roc / V. w is the weight (N). By bisection on the
  !> altitude between 0 and 20 km; 0 when even sea level falls short.
  pure real(dp) function thrust_ceiling(ac, w, roc)
    real(dp), intent(in) :: ac(NAC), w, roc
    real(dp) :: lo, hi, mid
    integer :: it
    if (.not. climbs(0.0_dp)) then
      thrust_ceiling = 0.0_dp
      return
    end if
    lo = 0.0_dp
    hi = H_ISA_TOP
    if (climbs(hi)) then
      thrust_ceiling = hi
      return
    end if
    do it = 1, 60
      mid = 0.5_dp * (lo + hi)
      if (climbs(mid)) then
        lo = mid
      else
        hi = mid
      end if
    end do
    thrust_ceiling = lo
  contains
    pure logical function climbs(h)
      real(dp), intent(in) :: h
      real(dp) :: temp, p, rho, a, mach, v, cl, mmax, d
      integer :: i
      call isa(h, temp, p, rho)
      a = speed_of_sound(temp)
      mmax = merge(ac(IX_MMO), 0.95_dp, ac(IX_MMO) > 0.0_dp)
      climbs = .false.
      do i = 0, 400
        mach = 0.3_dp + (mmax - 0.3_dp) * real(i, dp) / 400.0_dp
        v = mach * a
        if (ac(IX_VMO) > 0.0_dp) then
          if (cas_from_tas(v, p, temp) > ac(IX_VMO) * MPS_PER_KT) cycle
        end if
        call polar_drag(ac, rho, v, w, mach, d, cl)
        if (max_thrust(ac, p / P_SL_ISA, temp / T_SL_ISA, mach) - d >= w * roc / v) then
          climbs = .true.
          return
        end if
      end do
    end function climbs
  end function thrust_ceiling

  !> The ISA pressure altitude (m) of pressure p (Pa): the inverse of isa's p(h).
  pure real(dp) function isa_pressure_altitude(p)
    real(dp), intent(in) :: p
    real(dp), parameter :: expo = G0 / (R_AIR * LAPSE)
    real(dp) :: p_trop
    p_trop = P_SL_ISA * (T_TROP / T_SL_ISA)**expo
    if (p >= p_trop) then
      isa_pressure_altitude = (T_SL_ISA - T_SL_ISA * (p / P_SL_ISA)**(1.0_dp / expo)) / LAPSE
    else
      isa_pressure_altitude = H_TROP - R_AIR * T_TROP / G0 * log(p / p_trop)
    end if
  end function isa_pressure_altitude

  !> slug/ft^3 in kg/m^3 (1 slug = 0.45359237 x 9.80665 / 0.3048 kg).
  elemental real(dp) function slug_ft3_to_si(rho)
    real(dp), intent(in) :: rho
    slug_ft3_to_si = rho * (KG_PER_LB * G0 / M_PER_FT) / M_PER_FT**3
  end function slug_ft3_to_si

  !> The polar jet at a segment's mean condition, in the planner's units: mean true airspeed
  !> v (kt), density rho (slug/ft^3), temperature temp_f (deg F), weight w (lb). Out: the drag
  !> (lbf) of (11)-(12), the maximum thrust tmax (lbf) of (13)-(14) and c (lb/(lbf s)) of
  !> (15)-(16) (c_SI x g0). The pressure is the ideal gas's p = rho R Theta, as A-14 builds
  !> rho from the flight level and the temperature (F-76).
  pure subroutine polar_jet_state(ac, v, rho, temp_f, w, drag, tmax, c)
    real(dp), intent(in) :: ac(NAC), v, rho, temp_f, w
    real(dp), intent(out) :: drag, tmax, c
    real(dp) :: temp, rho_si, vs, mach, d, cl, theta
    temp = (temp_f + 459.67_dp) / 1.8_dp
    theta = temp / T_SL_ISA
    rho_si = slug_ft3_to_si(rho)
    vs = v * MPS_PER_KT
    mach = vs / speed_of_sound(temp)
    call polar_drag(ac, rho_si, vs, w * KG_PER_LB * G0, mach, d, cl)
    drag = d / N_PER_LBF
    tmax = max_thrust(ac, rho_si * R_AIR * temp / P_SL_ISA, theta, mach) / N_PER_LBF
    c = specific_fuel_consumption(ac, theta, mach) * G0
  end subroutine polar_jet_state

  !> A node within the envelope (F-74): true airspeed v (kt) in air of density rho (slug/ft^3)
  !> and temperature temp_f (deg F); Mach, CAS and the pressure altitude from p = rho R Theta.
  pure logical function node_in_envelope(ac, v, rho, temp_f)
    real(dp), intent(in) :: ac(NAC), v, rho, temp_f
    real(dp) :: temp, p
    temp = (temp_f + 459.67_dp) / 1.8_dp
    p = slug_ft3_to_si(rho) * R_AIR * temp
    node_in_envelope = envelope_ok(ac, v * MPS_PER_KT / speed_of_sound(temp), &
      cas_from_tas(v * MPS_PER_KT, p, temp) / MPS_PER_KT, isa_pressure_altitude(p) / M_PER_FT)
  end function node_in_envelope

  !> An aircraft's derived constants, in place, before fp_aircraft's check_constants. For the
  !> polar jet its own constants are checked, then SW (ft^2) = S_REF / 0.3048^2 (FIDELITY F-70)
  !> and, when 0, VNE (kt TAS) = the envelope's highest TAS (F-74). Other forms: nothing.
  pure subroutine derive_polar_jet(engine, ac, status, message)
    integer, intent(in) :: engine
    real(dp), intent(inout) :: ac(NAC)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    status = FP_OK
    message = ''
    if (engine /= ENGINE_POLAR_JET) return
    if (.not. (ac(IX_S_REF) > 0.0_dp .and. ieee_is_finite(ac(IX_S_REF)))) then
      call set_error(status, message, FP_ERR_AIRCRAFT, 'S_REF: must be a positive area in m^2')
    else if (.not. (ac(IX_T_SL) > 0.0_dp .and. ieee_is_finite(ac(IX_T_SL)))) then
      call set_error(status, message, FP_ERR_AIRCRAFT, 'T_SL: must be a positive thrust in N')
    else if (.not. (ac(IX_C_SL) > 0.0_dp .and. ieee_is_finite(ac(IX_C_SL)))) then
      call set_error(status, message, FP_ERR_AIRCRAFT, 'C_SL: must be a positive kg/(s N)')
    else if (.not. (ac(IX_MMO) > 0.0_dp .and. ac(IX_MMO) < 1.0_dp)) then
      call set_error(status, message, FP_ERR_AIRCRAFT, 'MMO: must be between 0 and 1')
    else if (.not. (ac(IX_VMO) > 0.0_dp .and. ieee_is_finite(ac(IX_VMO)))) then
      call set_error(status, message, FP_ERR_AIRCRAFT, 'VMO: must be a positive CAS in kt')
    else if (.not. (ac(IX_HMAX) > 0.0_dp .and. ac(IX_HMAX) <= H_ISA_TOP / M_PER_FT)) then
      call set_error(status, message, FP_ERR_AIRCRAFT, 'HMAX: must be 0 to 65,616 ft (the ISA to 20 km)')
    end if
    if (status /= FP_OK) return
    ac(IX_SW) = ac(IX_S_REF) / M_PER_FT**2
    if (.not. (ac(IX_VNE) > 0.0_dp)) ac(IX_VNE) = envelope_tas_max(ac)
  end subroutine derive_polar_jet

  !> The thrust ceiling (ft, ISA) at weight w (lb) with the residual climb roc_fpm (ft/min),
  !> checked: thrust_ceiling in the planner's units.
  pure subroutine jet_thrust_ceiling(engine, ac, w, roc_fpm, ceiling_ft, status, message)
    integer, intent(in) :: engine
    real(dp), intent(in) :: ac(NAC), w, roc_fpm
    real(dp), intent(out) :: ceiling_ft
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    status = FP_OK
    message = ''
    ceiling_ft = 0.0_dp
    if (engine /= ENGINE_POLAR_JET) then
      call set_error(status, message, FP_ERR_AIRCRAFT, 'engine: the thrust ceiling needs the polar jet model'); return
    end if
    if (.not. (w > 0.0_dp .and. ieee_is_finite(w))) then
      call set_error(status, message, FP_ERR_VALUE, 'weight: must be a positive finite weight in lb'); return
    end if
    if (.not. (roc_fpm >= 0.0_dp .and. ieee_is_finite(roc_fpm))) then
      call set_error(status, message, FP_ERR_VALUE, 'rate of climb: must be finite and >= 0 ft/min'); return
    end if
    ceiling_ft = thrust_ceiling(ac, w * KG_PER_LB * G0, roc_fpm * M_PER_FT / 60.0_dp) / M_PER_FT
  end subroutine jet_thrust_ceiling
end module fp_jet_model
