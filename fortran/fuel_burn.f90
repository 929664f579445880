!> The fuel-burn model of Section 2 and Appendix A: one function a form, each citing its
!> equation. Inputs are the segment's end altitudes h1, h2 (ft), end true airspeeds v1, v2
!> (knots; fps_per_kt converts them), time t (s), weight w (lb), mean density rho
!> (slug/ft^3) and the drag multipliers r1, r2 (Figure 2-2/A-2). Burns are in pounds.
module fp_fuel_burn
  use, intrinsic :: ieee_arithmetic, only: ieee_is_finite
  use fp_kinds, only: dp
  use fp_status, only: MSG_LEN, FP_OK, FP_ERR_SIZE, FP_ERR_VALUE, set_error
  use fp_aircraft, only: ENGINE_TURBOJET, ENGINE_TURBOPROP, ENGINE_PISTON, ENGINE_POLAR_JET, IX_SW, IX_GU, &
    IX_GD, IX_FDM, IX_WFIDLE, IX_A_TAKEOFF, NAC
  use fp_jet_model, only: polar_jet_state, isa, M_PER_FT
  implicit none
  private

  public :: drag_multiplier_r1, drag_multiplier_r2, thrust_fn, turboprop_form, piston_form, &
    turbojet_form, burn_from_thrust, segment_burn, max_fuel_flow, idle_fuel_flow, check_segments, &
    polar_jet_form, polar_jet_thrust, turboprop_max_thrust, turboprop_fuel_flow

contains

  !> Figure 2-2/A-2: R1, the parasite-drag multiplier, flap angle f (deg), gear up or down.
  pure real(dp) function drag_multiplier_r1(f, gear_down, ac)
    real(dp), intent(in) :: f
    logical, intent(in) :: gear_down
    real(dp), intent(in) :: ac(NAC)
    if (gear_down) then
      drag_multiplier_r1 = ((ac(IX_GD + 1) * f + ac(IX_GD + 2)) * f + ac(IX_GD + 3)) * f + ac(IX_GD + 4)
    else
      drag_multiplier_r1 = ((ac(IX_GU + 1) * f + ac(IX_GU + 2)) * f + ac(IX_GU + 3)) * f + 1.0_dp
    end if
  end function drag_multiplier_r1

  !> Figure 2-2/A-2: R2, the induced-drag multiplier, flap angle f (deg).
  pure real(dp) function drag_multiplier_r2(f, ac)
    real(dp), intent(in) :: f
    real(dp), intent(in) :: ac(NAC)
    drag_multiplier_r2 = ((ac(IX_FDM + 1) * f + ac(IX_FDM + 2)) * f + ac(IX_FDM + 3)) * f + 1.0_dp
  end function drag_multiplier_r2

  !> F_n of Figures 2-1, A-1, A-3..A-7 (A-12, A-19): drag, then the kinetic- and
  !> potential-energy terms. V_T is the segment's mean true airspeed (Section 2.1:
  !> changes within an increment are linear). Figure A-7's "2 R2 K2^2 W" is read as
  !> 2 R2 K2 W^2, as in Figure A-6 (FIDELITY F-04). The kinetic-energy term is A-8 over
  !> T V_T, W/(2g) (V_T2^2 - V_T1^2) / (T V_T), with its own knot and g (ke_fps_per_kt,
  !> ke_g); with the same constants as V_T it is Figure 2-1's W/(gT) (V_T2 - V_T1) exactly
  !> (FIDELITY F-28).
  pure real(dp) function thrust_fn(h1, h2, v1, v2, t, w, rho, r1, r2, ac, fps_per_kt, ke_fps_per_kt, ke_g)
    real(dp), intent(in) :: h1, h2, v1, v2, t, w, rho, r1, r2, fps_per_kt, ke_fps_per_kt, ke_g
    real(dp), intent(in) :: ac(NAC)
    real(dp) :: vt, q
    vt = 0.5_dp * (v1 + v2) * fps_per_kt
    q = rho * ac(IX_SW) * vt**2
    thrust_fn = r1 * ac(1) * q / 2.0_dp + 2.0_dp * r2 * ac(2) * w**2 / q &
      + w / (2.0_dp * ke_g) * ((v2 * ke_fps_per_kt)**2 - (v1 * ke_fps_per_kt)**2) / (t * vt) &
      + w / (t * vt) * (h2 - h1)
  end function thrust_fn

  !> Figure 2-1/A-4/A-5 (A-20): B = K15 T V_T F_n + K16 T exp(K17 h), h the mean altitude
  !> (FIDELITY F-25); e17 = exp(K17 (h1 + h2)/2), which depends on the altitudes alone.
  elemental real(dp) function turboprop_form(k15, k16, t, vt, fn, e17)
    real(dp), intent(in) :: k15, k16, t, vt, fn, e17
    turboprop_form = k15 * t * vt * fn + k16 * t * e17
  end function turboprop_form

  !> The turboprop form read as an engine (FIDELITY F-105): Figure 2-1/A-5's burn per second
  !> at thrust F_n is WF = K15 V_T F_n + K16 exp(K17 h) (turboprop_form with T = 1 s), and
  !> Table 2-1's limit WF <= A1 h^4 + ... + A5 (max_fuel_flow, row phase) then bounds F_n:
  !>   F_n,max(V_T, h) = (WF_max(h) - K16 exp(K17 h)) / (K15 V_T)   (lbf; V_T ft/s, h ft),
  !> the thrust at which the form's flow reaches the maximum fuel flow.
  pure real(dp) function turboprop_max_thrust(ac, h, vt, phase)
    real(dp), intent(in) :: ac(NAC), h, vt
    integer, intent(in) :: phase
    turboprop_max_thrust = (max_fuel_flow(h, phase, ac) - turboprop_form(ac(15), ac(16), 1.0_dp, vt, 0.0_dp, &
      exp(ac(17) * h))) / (ac(15) * vt)
  end function turboprop_max_thrust

  !> The turboprop's fuel flow (lb/s) at thrust fn (lbf), V_T vt (ft/s), altitude h (ft):
  !> turboprop_form over 1 s, floored at the idle flow WFIDLE as every burn is (F-14, F-105).
  pure real(dp) function turboprop_fuel_flow(ac, h, vt, fn)
    real(dp), intent(in) :: ac(NAC), h, vt, fn
    turboprop_fuel_flow = max(turboprop_form(ac(15), ac(16), 1.0_dp, vt, fn, exp(ac(17) * h)), idle_fuel_flow(ac))
  end function turboprop_fuel_flow

  !> Figure A-6/A-7 (A-28): the lean and rich fuel flows blended by
  !> delta = exp(K15 (1/T) [|h2 - h1| + (h2 - h1)]), which is 1 unless climbing (F-26).
  pure real(dp) function piston_form(ac, t, vt, fn, dh)
    real(dp), intent(in) :: ac(NAC)
    real(dp), intent(in) :: t, vt, fn, dh
    real(dp) :: delta
    delta = 1.0_dp
    if (dh > 0.0_dp) delta = exp(ac(15) / t * (abs(dh) + dh))         ! FIDELITY F-26
    piston_form = delta * t * (ac(16) * vt * fn + ac(17)) &
      + t * (1.0_dp - delta) * (ac(18) * vt**2 * fn**2 + ac(19) * vt * fn + ac(20))
  end function piston_form

  !> Figure A-1/A-3 (A-10, A-11): B = T V_T F_n / (V_T A) + T LAM1, with
  !> A = K10 exp(K11 V_T) + K12 (h1^2 + h1 h2 + h2^2)/3 + K13 (h1 + h2)/2 + K14 (A-6, A-7)
  !> and LAM1 = K8 F_n + K9 when F_n reaches K7, else 0.
  pure real(dp) function turbojet_form(ac, t, vt, fn, h1, h2)
    real(dp), intent(in) :: ac(NAC)
    real(dp), intent(in) :: t, vt, fn, h1, h2
    real(dp) :: a, lam1
    a = ac(10) * exp(ac(11) * vt) + ac(12) * (h1**2 + h1 * h2 + h2**2) / 3.0_dp &
      + ac(13) * (h1 + h2) / 2.0_dp + ac(14)
    lam1 = 0.0_dp
    if (fn >= ac(7)) lam1 = ac(8) * fn + ac(9)
    turbojet_form = t * vt * fn / (vt * a) + t * lam1
  end function turbojet_form

  !> The polar jet (Franco et al. (15)-(16), fortran/jet_model.f90): B = c max(F_n, 0) T, c in
  !> lb/(lbf s); the thrust never goes below idle thrust 0 (FIDELITY F-78: the paper's descent
  !> is unpowered).
  elemental real(dp) function polar_jet_form(c, t, fn)
    real(dp), intent(in) :: c, t, fn
    polar_jet_form = c * max(fn, 0.0_dp) * t
  end function polar_jet_form

  !> F_n of Figure 2-1 with the polar jet's drag in place of the K1, K2 polar: the drag of
  !> (11)-(12) at the segment's mean condition, then the same kinetic- and potential-energy
  !> terms as thrust_fn (F-28 constants). Also the maximum thrust tmax (lbf) and c
  !> (lb/(lbf s)) at the mean condition; temp_f is the mean temperature (deg F).
  pure subroutine polar_jet_thrust(h1, h2, v1, v2, t, w, rho, temp_f, ac, fps_per_kt, ke_fps_per_kt, ke_g, &
      fn, tmax, c)
    real(dp), intent(in) :: h1, h2, v1, v2, t, w, rho, temp_f, fps_per_kt, ke_fps_per_kt, ke_g
    real(dp), intent(in) :: ac(NAC)
    real(dp), intent(out) :: fn, tmax, c
    real(dp) :: vt, drag
    call polar_jet_state(ac, 0.5_dp * (v1 + v2), rho, temp_f, w, drag, tmax, c)
    vt = 0.5_dp * (v1 + v2) * fps_per_kt
    fn = drag + w / (2.0_dp * ke_g) * ((v2 * ke_fps_per_kt)**2 - (v1 * ke_fps_per_kt)**2) / (t * vt) &
      + w / (t * vt) * (h2 - h1)
  end subroutine polar_jet_thrust

  !> The burn from the thrust F_n by the aircraft's engine form.
  pure real(dp) function burn_from_thrust(engine, ac, t, vt, fn, h1, h2, e17, c_jet)
    integer, intent(in) :: engine
    real(dp), intent(in) :: ac(NAC)
    real(dp), intent(in) :: t, vt, fn, h1, h2, e17
    real(dp), intent(in), optional :: c_jet  !< the polar jet's c at the segment, lb/(lbf s)
    select case (engine)
    case (ENGINE_POLAR_JET)
      burn_from_thrust = 0.0_dp
      if (present(c_jet)) burn_from_thrust = polar_jet_form(c_jet, t, fn)
    case (ENGINE_TURBOJET)
      burn_from_thrust = turbojet_form(ac, t, vt, fn, h1, h2)
    case (ENGINE_PISTON)
      burn_from_thrust = piston_form(ac, t, vt, fn, h2 - h1)
    case default
      burn_from_thrust = turboprop_form(ac(15), ac(16), t, vt, fn, e17)
    end select
  end function burn_from_thrust

  !> The burn of one segment: F_n (thrust_fn), then the engine's form.
  pure real(dp) function segment_burn(engine, h1, h2, v1, v2, t, w, rho, r1, r2, ac, fps_per_kt, &
      ke_fps_per_kt, ke_g, temp_f)
    integer, intent(in) :: engine
    real(dp), intent(in) :: h1, h2, v1, v2, t, w, rho, r1, r2, fps_per_kt, ke_fps_per_kt, ke_g
    real(dp), intent(in) :: ac(NAC)
    real(dp), intent(in), optional :: temp_f  !< the polar jet's mean temperature, deg F (ISA's at the mean altitude when absent)
    real(dp) :: fn, e17, tmax, c, tf, tk, p, r
    if (engine == ENGINE_POLAR_JET) then
      if (present(temp_f)) then
        tf = temp_f
      else
        call isa(0.25_dp * (h1 + h2) * M_PER_FT * 2.0_dp, tk, p, r)
        tf = tk * 1.8_dp - 459.67_dp
      end if
      call polar_jet_thrust(h1, h2, v1, v2, t, w, rho, tf, ac, fps_per_kt, ke_fps_per_kt, ke_g, fn, tmax, c)
      segment_burn = burn_from_thrust(engine, ac, t, 0.5_dp * (v1 + v2) * fps_per_kt, fn, h1, h2, 0.0_dp, c)
      return
    end if
    fn = thrust_fn(h1, h2, v1, v2, t, w, rho, r1, r2, ac, fps_per_kt, ke_fps_per_kt, ke_g)
    e17 = 0.0_dp
    if (engine == ENGINE_TURBOPROP) e17 = exp(ac(17) * 0.5_dp * (h1 + h2))
    segment_burn = burn_from_thrust(engine, ac, t, 0.5_dp * (v1 + v2) * fps_per_kt, fn, h1, h2, e17)
  end function segment_burn

  !> Table 2-1's performance limit: maximum fuel flow A1 h^4 + A2 h^3 + A3 h^2 + A4 h + A5
  !> (lb/s, h ft) of the takeoff, climb or cruise row of Tables B-1/B-3.
  pure real(dp) function max_fuel_flow(h, phase, ac)
    real(dp), intent(in) :: h
    integer, intent(in) :: phase
    real(dp), intent(in) :: ac(NAC)
    integer :: i0
    i0 = IX_A_TAKEOFF + 5 * (phase - 1)
    max_fuel_flow = (((ac(i0 + 1) * h + ac(i0 + 2)) * h + ac(i0 + 3)) * h + ac(i0 + 4)) * h + ac(i0 + 5)
  end function max_fuel_flow

  !> Table 2-1's other limit: idle fuel flow WFIDLE (lb/s), the floor of every burn.
  pure real(dp) function idle_fuel_flow(ac)
    real(dp), intent(in) :: ac(NAC)
    idle_fuel_flow = ac(IX_WFIDLE)
  end function idle_fuel_flow

  !> The inputs of fuel_burn's segments checked: same sizes, finite, and the physical signs.
  pure subroutine check_segments(h1, h2, v1, v2, t, w, rho, burn, flap, fps_per_kt, ke_fps_per_kt, ke_g, &
      status, message)
    real(dp), intent(in) :: h1(:), h2(:), v1(:), v2(:), t(:), w(:), rho(:), burn(:)
    real(dp), intent(in) :: flap, fps_per_kt, ke_fps_per_kt, ke_g
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    integer :: i, n
    status = FP_OK
    message = ''
    n = size(burn)
    if (any([size(h1), size(h2), size(v1), size(v2), size(t), size(w), size(rho)] /= n)) then
      call set_error(status, message, FP_ERR_SIZE, 'segments: arrays of different sizes')
      return
    end if
    if (.not. ieee_is_finite(flap) .or. flap < 0.0_dp) then
      call set_error(status, message, FP_ERR_VALUE, 'flap: must be a finite angle >= 0 deg')
      return
    end if
    if (.not. (fps_per_kt > 0.0_dp .and. ke_fps_per_kt > 0.0_dp .and. ke_g > 0.0_dp)) then
      call set_error(status, message, FP_ERR_VALUE, 'fps_per_kt, ke_fps_per_kt, ke_g: must be positive')
      return
    end if
    do i = 1, n
      if (.not. (ieee_is_finite(h1(i)) .and. ieee_is_finite(h2(i)))) then
        call set_error(status, message, FP_ERR_VALUE, 'altitude: not a finite number')
      else if (.not. (v1(i) > 0.0_dp .and. v2(i) > 0.0_dp .and. ieee_is_finite(v1(i) + v2(i)))) then
        call set_error(status, message, FP_ERR_VALUE, 'velocity: must be a positive finite speed')
      else if (.not. (t(i) > 0.0_dp .and. ieee_is_finite(t(i)))) then
        call set_error(status, message, FP_ERR_VALUE, 'time: must be a positive finite time')
      else if (.not. (w(i) > 0.0_dp .and. ieee_is_finite(w(i)))) then
        call set_error(status, message, FP_ERR_VALUE, 'weight: must be a positive finite weight')
      else if (.not. (rho(i) > 0.0_dp .and. ieee_is_finite(rho(i)))) then
        call set_error(status, message, FP_ERR_VALUE, 'density: must be a positive finite density')
      end if
      if (status /= FP_OK) return
    end do
  end subroutine check_segments
end module fp_fuel_burn
