!> Level-flight performance of any aircraft the core has: fuel flow, drag, the maximum thrust
!> and fuel flow, Mach and CAS, at ISA. The report's forms (Appendix A) take the density of
!> the ISA at the altitude (F-02's law below the tropopause, the isothermal layer above; F-75)
!> and their level-flight F_n = drag; the polar jet takes fortran/jet_model.f90.
module fp_performance
  use, intrinsic :: ieee_arithmetic, only: ieee_is_finite
  use fp_kinds, only: dp
  use fp_status, only: MSG_LEN, FP_OK, FP_ERR_VALUE, set_error
  use fp_atmosphere, only: density_a14
  use fp_aircraft, only: NAC, ENGINE_TURBOJET, ENGINE_TURBOPROP, ENGINE_PISTON, ENGINE_POLAR_JET, &
    IX_SW, PHASE_CRUISE
  use fp_fuel_burn, only: thrust_fn, segment_burn, max_fuel_flow, turboprop_max_thrust
  use fp_jet_model, only: M_PER_FT, KG_PER_LB, N_PER_LBF, MPS_PER_KT, R_AIR, H_ISA_TOP, isa, speed_of_sound, &
    cas_from_tas, level_flight, envelope_ok, slug_ft3_to_si
  implicit none
  private

  !> limit codes of a performance point
  integer, parameter, public :: PERF_OK = 0
  integer, parameter, public :: PERF_OVER_THRUST = 1    !< drag above the maximum thrust (or flow)
  integer, parameter, public :: PERF_OVER_ENVELOPE = 2  !< beyond VMO, MMO or HMAX

  public :: level_point, slug_per_ft3, performance_table, tas_of_mach, path_mach_cas

contains

  !> kg/m^3 in slug/ft^3 (1 slug = 14.593903 kg, 1 ft^3 = 0.028316847 m^3).
  elemental real(dp) function slug_per_ft3(rho_si)
    real(dp), intent(in) :: rho_si
    slug_per_ft3 = rho_si * M_PER_FT**3 / (KG_PER_LB * 9.80665_dp / M_PER_FT)
  end function slug_per_ft3

  !> One point of level, unaccelerated flight at ISA altitude h (ft), true airspeed v (kt),
  !> weight w (lb); fps_per_kt is the knot the report's forms take (F-01). Out: fuel flow
  !> (lb/h), drag (lbf), maximum thrust at this speed (lbf), maximum fuel flow (lb/h; the
  !> cruise row of Tables B-1/B-3, or c T_M for the polar jet), Mach, CAS (kt), C_L, limit.
  pure subroutine level_point(engine, ac, h, v, w, fps_per_kt, flow, drag, thrust_max, flow_max, mach, &
      cas, cl, limit)
    integer, intent(in) :: engine
    real(dp), intent(in) :: ac(NAC), h, v, w, fps_per_kt
    real(dp), intent(out) :: flow, drag, thrust_max, flow_max, mach, cas, cl
    integer, intent(out) :: limit
    real(dp) :: temp, p, rho, vt, rho_e, ffm, a, d_n, t_n, c, f_kg, cas_m
    call isa(h * M_PER_FT, temp, p, rho)
    mach = v * MPS_PER_KT / speed_of_sound(temp)
    cas = cas_from_tas(v * MPS_PER_KT, p, temp) / MPS_PER_KT
    limit = PERF_OK
    if (engine == ENGINE_POLAR_JET) then
      call level_flight(ac, h * M_PER_FT, v * MPS_PER_KT, w * KG_PER_LB * 9.80665_dp, d_n, t_n, c, f_kg, &
        mach, cas_m, cl)
      cas = cas_m / MPS_PER_KT
      drag = d_n / N_PER_LBF
      thrust_max = t_n / N_PER_LBF
      flow = f_kg / KG_PER_LB * 3600.0_dp
      flow_max = c * t_n / KG_PER_LB * 3600.0_dp
    else
      rho_e = slug_per_ft3(rho)
      vt = v * fps_per_kt
      cl = w / (0.5_dp * rho_e * vt**2 * ac(IX_SW))
      drag = thrust_fn(h, h, v, v, 3600.0_dp, w, rho_e, 1.0_dp, 1.0_dp, ac, fps_per_kt, fps_per_kt, 32.174_dp)
      flow = segment_burn(engine, h, h, v, v, 3600.0_dp, w, rho_e, 1.0_dp, 1.0_dp, ac, fps_per_kt, &
        fps_per_kt, 32.174_dp)
      ffm = max_fuel_flow(h, PHASE_CRUISE, ac)
      flow_max = ffm * 3600.0_dp
      ! The thrust at which the form's flow (lb/s) reaches the maximum, in level flight.
      select case (engine)
      case (ENGINE_TURBOPROP)
        thrust_max = turboprop_max_thrust(ac, h, vt, PHASE_CRUISE)       ! FIDELITY F-105
      case (ENGINE_PISTON)
        thrust_max = (ffm - ac(17)) / (ac(16) * vt)
      case (ENGINE_TURBOJET)
        a = ac(10) * exp(ac(11) * vt) + ac(12) * h**2 + ac(13) * h + ac(14)
        thrust_max = ffm * a
        if (thrust_max >= ac(7)) thrust_max = (ffm - ac(9)) / (1.0_dp / a + ac(8))
      case default
        thrust_max = 0.0_dp
      end select
    end if
    if (drag > thrust_max) limit = PERF_OVER_THRUST
    if (.not. envelope_ok(ac, mach, cas, h)) limit = PERF_OVER_ENVELOPE
  end subroutine level_point

  !> level_point at every (h(i) ft, v(i) kt) at weight w (lb), the values checked first.
  pure subroutine performance_table(engine, ac, h, v, w, fps_per_kt, flow, drag, thrust_max, flow_max, mach, &
      cas, cl, limit, status, message)
    integer, intent(in) :: engine
    real(dp), intent(in) :: ac(NAC), h(:), v(:), w, fps_per_kt
    real(dp), intent(out) :: flow(:), drag(:), thrust_max(:), flow_max(:), mach(:), cas(:), cl(:)
    integer, intent(out) :: limit(:)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    integer :: i
    status = FP_OK
    message = ''
    if (.not. (w > 0.0_dp .and. ieee_is_finite(w))) then
      call set_error(status, message, FP_ERR_VALUE, 'weight: must be a positive finite weight in lb'); return
    end if
    if (.not. (fps_per_kt > 0.0_dp .and. ieee_is_finite(fps_per_kt))) then
      call set_error(status, message, FP_ERR_VALUE, 'fps_per_kt: must be positive'); return
    end if
    do i = 1, size(h)
      call check_altitude(h(i), status, message)
      if (status /= FP_OK) return
      if (.not. (ieee_is_finite(v(i)) .and. v(i) > 0.0_dp)) then
        call set_error(status, message, FP_ERR_VALUE, 'tas: must be a positive finite speed in kt'); return
      end if
      call level_point(engine, ac, h(i), v(i), w, fps_per_kt, flow(i), drag(i), thrust_max(i), flow_max(i), &
        mach(i), cas(i), cl(i), limit(i))
    end do
  end subroutine performance_table

  !> True airspeed (kt) of Mach numbers mach(i) at ISA altitudes h(i) (ft).
  pure subroutine tas_of_mach(h, mach, v, status, message)
    real(dp), intent(in) :: h(:), mach(:)
    real(dp), intent(out) :: v(:)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    real(dp) :: temp, p, rho
    integer :: i
    status = FP_OK
    message = ''
    do i = 1, size(h)
      if (.not. (mach(i) > 0.0_dp .and. mach(i) < 1.0_dp)) then
        call set_error(status, message, FP_ERR_VALUE, 'mach: must be between 0 and 1'); return
      end if
      call check_altitude(h(i), status, message)
      if (status /= FP_OK) return
      call isa(h(i) * M_PER_FT, temp, p, rho)
      v(i) = mach(i) * speed_of_sound(temp) / MPS_PER_KT
    end do
  end subroutine tas_of_mach

  !> Mach number and CAS (kt) at path nodes of pressure altitude hp (ft, Section 4.3 step 5)
  !> and true airspeed v (kt): the node's temperature is step 5's read back, 59 - 0.003566 hp
  !> (deg F), its density A-14/A-15's, its pressure rho R Theta (F-76).
  pure subroutine path_mach_cas(hp, v, mach, cas)
    real(dp), intent(in) :: hp(:), v(:)
    real(dp), intent(out) :: mach(:), cas(:)
    real(dp) :: temp_f, temp, p
    integer :: i
    do i = 1, size(hp)
      temp_f = 59.0_dp - 0.003566_dp * hp(i)
      temp = (temp_f + 459.67_dp) / 1.8_dp
      p = slug_ft3_to_si(density_a14(temp_f, hp(i))) * R_AIR * temp
      mach(i) = v(i) * MPS_PER_KT / speed_of_sound(temp)
      cas(i) = cas_from_tas(v(i) * MPS_PER_KT, p, temp) / MPS_PER_KT
    end do
  end subroutine path_mach_cas

  pure subroutine check_altitude(h, status, message)
    real(dp), intent(in) :: h
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    status = FP_OK
    message = ''
    if (.not. (ieee_is_finite(h) .and. h >= 0.0_dp .and. h <= H_ISA_TOP / M_PER_FT)) &
      call set_error(status, message, FP_ERR_VALUE, 'altitude: must be 0 to 65,616 ft (the ISA to 20 km)')
  end subroutine check_altitude
end module fp_performance
