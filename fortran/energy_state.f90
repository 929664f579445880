!> The energy-state optimum of Erzberger, Barman and McLean, "Optimum flight profiles for short
!> haul missions", AIAA Paper 75-1124 (1975), eqs. (9)-(24), for the aircraft model of CR-3533
!> (Section 2, Appendix A): an independent check on the dynamic program. Calm air, the standard
!> atmosphere, a fixed weight in each segment. At most three segments: a climb (energy E = h + V^2/2g rising),
!> a cruise at E_max, a descent; E is the independent variable of the climb and the descent,
!> the controls (true airspeed V and thrust F_n) are chosen pointwise in E.
!>
!> The integrand P of eq. (4) is P = c_fuel W_F + c_time (lb/s), W_F the fuel flow (lb/s):
!> c_fuel = 1, c_time = CI/3600 for a cost index CI in lb/h, or c_fuel = sigma and c_time =
!> (1 - sigma) U/3600 for eq. (4)'s sigma (FIDELITY F-80, the unit U in docs/fidelity.md).
!>
!> Depends only on the lower modules (kinds, status, aircraft, atmosphere, jet_model, fuel_burn).
!> The polar jet (issue 11's B767): its drag, maximum thrust and c of fp_jet_model, fuel flow
!> c max(F_n, 0), thrust from 0 (F-78) to the maximum, and the node envelope (VMO, MMO, HMAX).
module fp_energy_state
  use fp_kinds, only: dp, G_FTS2, FPS_PER_KT, FT_PER_NMI
  use fp_status, only: MSG_LEN, FP_OK, FP_ERR_VALUE, FP_ERR_INFEASIBLE, set_error, real_text
  use, intrinsic :: ieee_arithmetic, only: ieee_is_finite
  use fp_aircraft, only: NAC, IX_SW, IX_VS, IX_VNE, PHASE_CLIMB, PHASE_CRUISE, ENGINE_TURBOJET, &
    ENGINE_PISTON, ENGINE_POLAR_JET, check_constants
  use fp_jet_model, only: polar_jet_state, node_in_envelope
  use fp_atmosphere, only: density_a14
  use fp_fuel_burn, only: turboprop_form, piston_form, turbojet_form, polar_jet_form, max_fuel_flow, &
    idle_fuel_flow
  implicit none
  private

  integer, parameter, public :: SEG_CLIMB = 1
  integer, parameter, public :: SEG_DESCENT = 2

  !> The end of the climb and descent integrations: |dE/dt| no less than 0.98 ft/s, the paper's
  !> "the integration process is stopped when |Edot| <= 0.3 m/sec" (FIDELITY F-83).
  real(dp), parameter, public :: EDOT_MIN = 0.3_dp / 0.3048_dp

  !> The summary of a solution, summary(ES_...), and its schedules, sched(COL_..., node).
  integer, parameter, public :: ES_FUEL = 1        !< lb
  integer, parameter, public :: ES_TIME = 2        !< s
  integer, parameter, public :: ES_COST = 3        !< J of eq. (14), lb (c_fuel W_F + c_time) s
  integer, parameter, public :: ES_EMAX = 4        !< ft
  integer, parameter, public :: ES_LAMBDA = 5      !< lambda_opt(E_max), lb per nmi
  integer, parameter, public :: ES_CRUISE_H = 6    !< altitude at E_max, ft
  integer, parameter, public :: ES_CRUISE_V = 7    !< true airspeed at E_max, kt
  integer, parameter, public :: ES_CRUISE_WF = 8   !< fuel flow at E_max, lb/h
  integer, parameter, public :: ES_CLIMB_NMI = 9
  integer, parameter, public :: ES_CRUISE_NMI = 10
  integer, parameter, public :: ES_DESCENT_NMI = 11
  integer, parameter, public :: ES_CLIMB_FUEL = 12   !< lb
  integer, parameter, public :: ES_CRUISE_FUEL = 13  !< lb
  integer, parameter, public :: ES_DESCENT_FUEL = 14 !< lb
  integer, parameter, public :: ES_CLIMB_TIME = 15   !< s
  integer, parameter, public :: ES_CRUISE_TIME = 16  !< s
  integer, parameter, public :: ES_DESCENT_TIME = 17 !< s
  integer, parameter, public :: ES_ESTAR = 18        !< the energy of the least lambda_opt, ft
  integer, parameter, public :: NSUMMARY = 18

  !> The inputs, opt(EO_...): a named-index array (names from input_name).
  integer, parameter, public :: EO_WEIGHT_CLIMB = 1    !< lb
  integer, parameter, public :: EO_WEIGHT_CRUISE = 2   !< lb
  integer, parameter, public :: EO_WEIGHT_DESCENT = 3  !< lb
  integer, parameter, public :: EO_LOWEST_ALTITUDE = 4 !< ft
  integer, parameter, public :: EO_CEILING = 5         !< ft
  integer, parameter, public :: EO_DEP_ALT = 6         !< ft
  integer, parameter, public :: EO_DEP_VEL = 7         !< kt TAS
  integer, parameter, public :: EO_ARR_ALT = 8         !< ft
  integer, parameter, public :: EO_ARR_VEL = 9         !< kt TAS
  integer, parameter, public :: EO_RANGE = 10          !< nmi
  integer, parameter, public :: EO_FUEL_WEIGHT = 11    !< c_fuel of P, 1 (or sigma)
  integer, parameter, public :: EO_TIME_WEIGHT = 12    !< c_time of P, lb/s (CI/3600)
  integer, parameter, public :: EO_GRADIENT_CAP = 13   !< largest climb dE/dx, 0 none
  integer, parameter, public :: NEOPT = 13

  integer, parameter, public :: COL_E = 1       !< energy, ft
  integer, parameter, public :: COL_H = 2       !< altitude, ft
  integer, parameter, public :: COL_V = 3       !< true airspeed, kt
  integer, parameter, public :: COL_FN = 4      !< thrust F_n, lb
  integer, parameter, public :: COL_WF = 5      !< fuel flow, lb/h
  integer, parameter, public :: COL_EDOT = 6    !< dE/dt, ft/s
  integer, parameter, public :: COL_X = 7       !< distance from the start of the segment, nmi
  integer, parameter, public :: COL_T = 8       !< time from the start of the segment, s
  integer, parameter, public :: COL_FUEL = 9    !< fuel from the start of the segment, lb
  integer, parameter, public :: COL_POWER = 10  !< thrust power F_n V, hp
  integer, parameter, public :: COL_THROTTLE = 11 !< (W_F - WFIDLE)/(max flow - WFIDLE), 0..1
  integer, parameter, public :: NCOL = 11

  !> One energy-state problem.
  type, public :: es_problem
    integer :: engine = 0
    real(dp) :: ac(NAC) = 0.0_dp
    !> The weight (lb) of the climb, the cruise and the descent, each held fixed (the method's
    !> fixed mass, FIDELITY F-87); weight is the one in use.
    real(dp) :: weights(3) = 0.0_dp
    real(dp) :: weight = 0.0_dp
    real(dp) :: h_low = 0.0_dp           !< the lowest altitude allowed, ft
    real(dp) :: ceiling = 0.0_dp         !< the highest, ft
    real(dp) :: c_fuel = 1.0_dp, c_time = 0.0_dp
    real(dp) :: gradient_cap = 0.0_dp    !< largest climb dE/dx (0: none), FIDELITY F-85
    integer :: nv = 25, nf = 9           !< the coarse grid of the pointwise minimisation
  end type es_problem

  !> What a speed at an energy fixes: altitude, drag, exp(K17 h), the thrust and flow limits.
  type :: es_speed
    real(dp) :: e = 0.0_dp, v = 0.0_dp, vt = 0.0_dp, h = 0.0_dp, d = 0.0_dp, e17 = 0.0_dp
    real(dp) :: fn_lo = 0.0_dp, fn_hi = 0.0_dp, wfmax = 0.0_dp
  end type es_speed

  !> The optimum controls at one energy.
  type, public :: es_point
    real(dp) :: e = 0.0_dp, h = 0.0_dp, v = 0.0_dp, fn = 0.0_dp, wf = 0.0_dp, edot = 0.0_dp
    real(dp) :: wfmax = 0.0_dp, value = huge(1.0_dp)
    logical :: ok = .false.
  end type es_point

  public :: input_name, build_energy_state, summary_name, column_name, energy_of, standard_density, cruise_lambda, best_control, &
    solve_energy_state

contains

  pure function input_name(idx) result(name)
    integer, intent(in) :: idx
    character(len=32) :: name
    character(len=32), parameter :: names(NEOPT) = [character(len=32) :: 'weight_climb', 'weight_cruise', &
      'weight_descent', 'lowest_altitude', 'service_ceiling', 'departure.altitude', 'departure.velocity', &
      'arrival.altitude', 'arrival.velocity', 'range', 'fuel_weight', 'time_weight', 'climb_energy_gradient']
    name = ''
    if (idx >= 1 .and. idx <= NEOPT) name = names(idx)
  end function input_name

  !> Check the inputs opt(NEOPT) and the aircraft, and build the problem; the end energies
  !> (ft) and the range (ft).
  subroutine build_energy_state(engine, ac, opt, pb, e_dep, e_arr, range_ft, status, message)
    integer, intent(in) :: engine
    real(dp), intent(in) :: ac(:), opt(NEOPT)
    type(es_problem), intent(out) :: pb
    real(dp), intent(out) :: e_dep, e_arr, range_ft
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    integer :: i
    e_dep = 0.0_dp
    e_arr = 0.0_dp
    range_ft = 0.0_dp
    call check_constants(engine, ac, status, message)
    if (status /= FP_OK) return
    do i = 1, NEOPT
      if (.not. ieee_is_finite(opt(i))) then
        call set_error(status, message, FP_ERR_VALUE, trim(input_name(i))//': not a finite number'); return
      end if
    end do
    if (.not. all(opt(EO_WEIGHT_CLIMB:EO_WEIGHT_DESCENT) > 0.0_dp)) then
      call set_error(status, message, FP_ERR_VALUE, 'landing_weight: the weights must be positive'); return
    end if
    if (.not. (opt(EO_RANGE) > 0.0_dp)) then
      call set_error(status, message, FP_ERR_VALUE, 'range: must be positive'); return
    end if
    if (.not. (opt(EO_CEILING) > opt(EO_LOWEST_ALTITUDE))) then
      call set_error(status, message, FP_ERR_VALUE, 'service_ceiling: must be above the lowest altitude'); return
    end if
    do i = EO_DEP_ALT, EO_ARR_ALT, EO_ARR_ALT - EO_DEP_ALT
      if (opt(i) < opt(EO_LOWEST_ALTITUDE) .or. opt(i) > opt(EO_CEILING)) then
        call set_error(status, message, FP_ERR_VALUE, trim(input_name(i))//': '//real_text(opt(i))// &
          ' ft outside the lowest altitude to the service ceiling'); return
      end if
      if (.not. (opt(i + 1) > 0.0_dp)) then
        call set_error(status, message, FP_ERR_VALUE, trim(input_name(i + 1))//': must be positive'); return
      end if
    end do
    if (opt(EO_FUEL_WEIGHT) < 0.0_dp .or. opt(EO_TIME_WEIGHT) < 0.0_dp &
        .or. opt(EO_FUEL_WEIGHT) + opt(EO_TIME_WEIGHT) <= 0.0_dp) then
      call set_error(status, message, FP_ERR_VALUE, 'cost_index: the fuel and time weights must be >= 0, not both 0')
      return
    end if
    if (opt(EO_GRADIENT_CAP) < 0.0_dp) then
      call set_error(status, message, FP_ERR_VALUE, 'climb_energy_gradient: must not be negative'); return
    end if
    pb%engine = engine
    pb%ac = ac
    pb%weights = opt(EO_WEIGHT_CLIMB:EO_WEIGHT_DESCENT)
    pb%weight = opt(EO_WEIGHT_CRUISE)
    pb%h_low = opt(EO_LOWEST_ALTITUDE)
    pb%ceiling = opt(EO_CEILING)
    pb%c_fuel = opt(EO_FUEL_WEIGHT)
    pb%c_time = opt(EO_TIME_WEIGHT)
    pb%gradient_cap = opt(EO_GRADIENT_CAP)
    e_dep = energy_of(opt(EO_DEP_ALT), opt(EO_DEP_VEL))
    e_arr = energy_of(opt(EO_ARR_ALT), opt(EO_ARR_VEL))
    range_ft = opt(EO_RANGE) * FT_PER_NMI
  end subroutine build_energy_state

  pure function summary_name(idx) result(name)
    integer, intent(in) :: idx
    character(len=16) :: name
    character(len=16), parameter :: names(NSUMMARY) = [character(len=16) :: 'fuel_lb', 'time_s', &
      'cost_lb', 'e_max_ft', 'lambda_lb_nmi', 'cruise_alt_ft', 'cruise_tas_kt', 'cruise_wf_lbh', &
      'climb_nmi', 'cruise_nmi', 'descent_nmi', 'climb_fuel_lb', 'cruise_fuel_lb', 'descent_fuel_lb', &
      'climb_time_s', 'cruise_time_s', 'descent_time_s', 'e_star_ft']
    name = ''
    if (idx >= 1 .and. idx <= NSUMMARY) name = names(idx)
  end function summary_name

  pure function column_name(idx) result(name)
    integer, intent(in) :: idx
    character(len=16) :: name
    character(len=16), parameter :: names(NCOL) = [character(len=16) :: 'energy_ft', 'altitude_ft', &
      'tas_kt', 'thrust_lb', 'fuel_flow_lbh', 'edot_fts', 'distance_nmi', 'time_s', 'fuel_lb', &
      'power_hp', 'throttle']
    name = ''
    if (idx >= 1 .and. idx <= NCOL) name = names(idx)
  end function column_name

  !> E = h + V^2/2g (ft), V in kt.
  pure real(dp) function energy_of(h, v)
    real(dp), intent(in) :: h, v
    energy_of = h + (v * FPS_PER_KT)**2 / (2.0_dp * G_FTS2)
  end function energy_of

  !> The standard atmosphere as the core reads a standard day: the temperature of step 5's
  !> lapse, 59 - 0.003566 h deg F (isothermal above 36,089 ft), and A-14/A-15 at h
  !> (FIDELITY F-82).
  pure real(dp) function standard_density(h)
    real(dp), intent(in) :: h
    standard_density = density_a14(standard_temperature(h), h)
  end function standard_density

  !> The standard day's temperature (deg F) at h (ft), step 5's lapse (F-82).
  pure real(dp) function standard_temperature(h)
    real(dp), intent(in) :: h
    standard_temperature = 59.0_dp - 0.003566_dp * min(h, 36089.0_dp)
  end function standard_temperature

  !> Drag of Figure 2-1 in level, unaccelerated flight: K1 q/2 + 2 K2 W^2/q, q = rho S V_T^2.
  pure real(dp) function drag(pb, h, vt)
    type(es_problem), intent(in) :: pb
    real(dp), intent(in) :: h, vt
    real(dp) :: q, tmax, c
    if (pb%engine == ENGINE_POLAR_JET) then
      call polar_jet_state(pb%ac, vt / FPS_PER_KT, standard_density(h), standard_temperature(h), pb%weight, &
        drag, tmax, c)
      return
    end if
    q = standard_density(h) * pb%ac(IX_SW) * vt**2
    drag = pb%ac(1) * q / 2.0_dp + 2.0_dp * pb%ac(2) * pb%weight**2 / q
  end function drag

  !> The polar jet's maximum thrust (lbf) and c (lb/(lbf s)) at (h, vt); and whether the
  !> point is inside its envelope.
  pure subroutine jet_limits(pb, h, vt, tmax, c, inside)
    type(es_problem), intent(in) :: pb
    real(dp), intent(in) :: h, vt
    real(dp), intent(out) :: tmax, c
    logical, intent(out) :: inside
    real(dp) :: d, rho, tf
    rho = standard_density(h)
    tf = standard_temperature(h)
    call polar_jet_state(pb%ac, vt / FPS_PER_KT, rho, tf, pb%weight, d, tmax, c)
    inside = node_in_envelope(pb%ac, vt / FPS_PER_KT, rho, tf)
  end subroutine jet_limits

  !> The fuel flow (lb/s) of the engine form at thrust fn, true airspeed vt (ft/s), altitude h
  !> and climb rate hdot (ft/s): the segment forms of fuel_burn over one second, no less than
  !> idle (FIDELITY F-14). For the piston's mixture blend the climb rate is dE/dt (FIDELITY F-84).
  pure real(dp) function flow(pb, h, vt, fn, hdot)
    type(es_problem), intent(in) :: pb
    real(dp), intent(in) :: h, vt, fn, hdot
    real(dp) :: tmax, c
    logical :: inside
    if (pb%engine == ENGINE_POLAR_JET) then
      call jet_limits(pb, h, vt, tmax, c, inside)
      flow = flow_e17(pb, h, vt, fn, hdot, c)
    else
      flow = flow_e17(pb, h, vt, fn, hdot, exp(pb%ac(17) * h))
    end if
  end function flow

  !> flow with e17 = exp(K17 h) given (the turboprop's altitude term; the polar jet's c).
  pure real(dp) function flow_e17(pb, h, vt, fn, hdot, e17) result(flow)
    type(es_problem), intent(in) :: pb
    real(dp), intent(in) :: h, vt, fn, hdot, e17
    select case (pb%engine)
    case (ENGINE_POLAR_JET)
      flow = polar_jet_form(e17, 1.0_dp, fn)
    case (ENGINE_TURBOJET)
      flow = turbojet_form(pb%ac, 1.0_dp, vt, fn, h, h)
    case (ENGINE_PISTON)
      flow = piston_form(pb%ac, 1.0_dp, vt, fn, hdot)
    case default
      flow = turboprop_form(pb%ac(15), pb%ac(16), 1.0_dp, vt, fn, e17)
    end select
    flow = max(flow, idle_fuel_flow(pb%ac))
  end function flow_e17

  !> The thrust whose fuel flow (no floor) is target (lb/s), at (h, vt) with drag d (lb):
  !> closed forms where the form is linear in F_n (turboprop; turbojet on each side of K7;
  !> piston level or descending, delta = 1); for a climbing piston the root lies between the
  !> lean (delta = 1) and the rich (delta = 0) forms' roots and is found by bisection there.
  pure real(dp) function thrust_for_flow(pb, h, vt, d, target) result(fn)
    type(es_problem), intent(in) :: pb
    real(dp), intent(in) :: h, vt, d, target
    real(dp) :: a, fa, lean, rich, pw, disc, lo, hi, c
    integer :: it
    select case (pb%engine)
    case (ENGINE_TURBOJET)
      ! A-10, A-11: W_F = F_n/A + LAM1, LAM1 = K8 F_n + K9 from F_n = K7 on.
      a = pb%ac(10) * exp(pb%ac(11) * vt) + pb%ac(12) * h**2 + pb%ac(13) * h + pb%ac(14)
      fn = (target - pb%ac(9)) / (1.0_dp / a + pb%ac(8))
      if (fn < pb%ac(7)) fn = min(target * a, pb%ac(7) * (1.0_dp - 1.0e-12_dp))
    case (ENGINE_PISTON)
      ! A-28 lean (delta = 1): W_F = K16 P + K17, P = V_T F_n.
      lean = (target - pb%ac(17)) / (pb%ac(16) * vt)
      fn = lean
      if (lean <= d) return
      ! climbing: delta = exp(2 K15 dE/dt) < 1 blends in the rich K18 P^2 + K19 P + K20.
      disc = pb%ac(19)**2 - 4.0_dp * pb%ac(18) * (pb%ac(20) - target)
      if (pb%ac(18) > 0.0_dp .and. disc >= 0.0_dp) then
        pw = (-pb%ac(19) + sqrt(disc)) / (2.0_dp * pb%ac(18))
      else if (pb%ac(19) > 0.0_dp) then
        pw = (target - pb%ac(20)) / pb%ac(19)
      else
        pw = lean * vt
      end if
      rich = pw / vt
      lo = max(min(lean, rich), d)
      hi = max(lean, rich, d)
      fa = piston_form(pb%ac, 1.0_dp, vt, hi, (hi - d) * vt / pb%weight) - target
      if (fa <= 0.0_dp) then
        fn = hi
        return
      end if
      do it = 1, 40
        c = 0.5_dp * (lo + hi)
        if (piston_form(pb%ac, 1.0_dp, vt, c, (c - d) * vt / pb%weight) > target) then
          hi = c
        else
          lo = c
        end if
      end do
      fn = lo
    case default
      ! Figure A-5: K15 V_T F_n + K16 exp(K17 h).
      fn = (target - pb%ac(16) * exp(pb%ac(17) * h)) / (pb%ac(15) * vt)
    end select
  end function thrust_for_flow

  !> The thrust range at (h, vt) with drag d: from the thrust of idle flow WFIDLE (a form below
  !> idle is floored at idle, F-14; the energy-state controls start at idle, FIDELITY F-81) to that of
  !> the maximum flow of Table 2-1 (climb row in the climb, cruise row otherwise).
  pure subroutine thrust_range(pb, h, vt, d, phase, fn_lo, fn_hi, wfmax)
    type(es_problem), intent(in) :: pb
    real(dp), intent(in) :: h, vt, d
    integer, intent(in) :: phase
    real(dp), intent(out) :: fn_lo, fn_hi, wfmax
    real(dp) :: tmax, c
    logical :: inside
    if (pb%engine == ENGINE_POLAR_JET) then
      ! idle thrust 0 (F-78) to the maximum thrust; no fuel-flow row (F-76); the envelope
      call jet_limits(pb, h, vt, tmax, c, inside)
      fn_lo = 0.0_dp
      fn_hi = merge(tmax, -1.0_dp, inside)
      wfmax = max(c * tmax, idle_fuel_flow(pb%ac))
      return
    end if
    wfmax = max_fuel_flow(h, phase, pb%ac)
    fn_lo = thrust_for_flow(pb, h, vt, d, idle_fuel_flow(pb%ac))
    fn_hi = thrust_for_flow(pb, h, vt, d, wfmax)
    if (fn_hi < fn_lo) fn_hi = fn_lo - 1.0_dp  ! no thrust within the limits
  end subroutine thrust_range

  !> The true-airspeed range (kt) at energy e: VS..VNE (true airspeeds, as the dynamic
  !> program's velocity nodes) and h = e - V^2/2g within h_low..ceiling.
  pure subroutine speed_range(pb, e, vmin, vmax)
    type(es_problem), intent(in) :: pb
    real(dp), intent(in) :: e
    real(dp), intent(out) :: vmin, vmax
    vmin = pb%ac(IX_VS)
    vmax = pb%ac(IX_VNE)
    if (e > pb%ceiling) vmin = max(vmin, sqrt(2.0_dp * G_FTS2 * (e - pb%ceiling)) / FPS_PER_KT)
    if (e >= pb%h_low) then
      vmax = min(vmax, sqrt(2.0_dp * G_FTS2 * (e - pb%h_low)) / FPS_PER_KT)
    else
      vmax = -1.0_dp
    end if
  end subroutine speed_range

  !> Eq. (11), (17): lambda = P/V in cruise (dE/dt = 0, F_n = D), the cruise flow within the
  !> cruise row's limit; at speed v (kt) and energy e. huge() when not admissible.
  pure subroutine cruise_cost(pb, e, v, wf, lam)
    type(es_problem), intent(in) :: pb
    real(dp), intent(in) :: e, v
    real(dp), intent(out) :: wf, lam
    real(dp) :: h, vt, d, wfmax, fn_lo, fn_hi
    vt = v * FPS_PER_KT
    h = e - vt**2 / (2.0_dp * G_FTS2)
    d = drag(pb, h, vt)
    if (pb%engine == ENGINE_POLAR_JET) then
      call thrust_range(pb, h, vt, d, PHASE_CRUISE, fn_lo, fn_hi, wfmax)
      if (d > fn_hi) wfmax = -1.0_dp   ! beyond the thrust or outside the envelope
    else
      wfmax = max_fuel_flow(h, PHASE_CRUISE, pb%ac)
    end if
    wf = flow(pb, h, vt, d, 0.0_dp)
    lam = huge(1.0_dp)
    if (wf <= wfmax) lam = (pb%c_fuel * wf + pb%c_time) / vt
  end subroutine cruise_cost

  !> Eq. (17): lambda_opt(e) (lb per ft) and its speed v (kt), minimised over the speed range
  !> (a grid, then golden sections about the best). ok false when no cruise is admissible.
  pure subroutine cruise_lambda(pb, e, lam, v, wf, ok)
    type(es_problem), intent(in) :: pb
    real(dp), intent(in) :: e
    real(dp), intent(out) :: lam, v, wf
    logical, intent(out) :: ok
    integer, parameter :: NG = 201
    real(dp) :: vmin, vmax, x, c, a, b, x1, x2, f1, f2, w1
    integer :: i, ib
    real(dp), parameter :: GR = 0.6180339887498949_dp
    call speed_range(pb, e, vmin, vmax)
    lam = huge(1.0_dp)
    v = 0.0_dp
    wf = 0.0_dp
    ok = .false.
    if (vmax < vmin) return
    ib = 0
    do i = 1, NG
      x = vmin + (vmax - vmin) * real(i - 1, dp) / real(NG - 1, dp)
      call cruise_cost(pb, e, x, w1, c)
      if (c < lam) then
        lam = c
        v = x
        ib = i
      end if
    end do
    if (ib == 0) return
    ok = .true.
    a = max(vmin, v - (vmax - vmin) / real(NG - 1, dp))
    b = min(vmax, v + (vmax - vmin) / real(NG - 1, dp))
    x1 = b - GR * (b - a)
    x2 = a + GR * (b - a)
    call cruise_cost(pb, e, x1, w1, f1)
    call cruise_cost(pb, e, x2, w1, f2)
    do i = 1, 60
      if (f1 < f2) then
        b = x2
        x2 = x1
        f2 = f1
        x1 = b - GR * (b - a)
        call cruise_cost(pb, e, x1, w1, f1)
      else
        a = x1
        x1 = x2
        f1 = f2
        x2 = a + GR * (b - a)
        call cruise_cost(pb, e, x2, w1, f2)
      end if
    end do
    x = 0.5_dp * (a + b)
    call cruise_cost(pb, e, x, w1, c)
    if (c < lam) then
      lam = c
      v = x
    end if
    call cruise_cost(pb, e, v, wf, lam)
  end subroutine cruise_lambda

  !> The integrand of eq. (18) (climb) or (19) (descent) at speed v (kt) and thrust fn,
  !> (P - lambda V)/|dE/dt|; pt filled, pt%ok false when the control is not admissible. sp holds
  !> what depends on the speed alone (speed_state).
  pure subroutine evaluate(pb, seg, lam, sp, fn, pt)
    type(es_problem), intent(in) :: pb
    real(dp), intent(in) :: lam, fn
    integer, intent(in) :: seg
    type(es_speed), intent(in) :: sp
    type(es_point), intent(out) :: pt
    real(dp) :: edot, wf
    pt%ok = .false.
    if (fn < sp%fn_lo - 1.0e-9_dp * abs(sp%fn_lo) .or. fn > sp%fn_hi + 1.0e-9_dp * abs(sp%fn_hi)) return
    edot = (fn - sp%d) * sp%vt / pb%weight
    if (seg == SEG_CLIMB) then
      if (edot < EDOT_MIN * (1.0_dp - 1.0e-9_dp)) return
      if (pb%gradient_cap > 0.0_dp .and. edot / sp%vt > pb%gradient_cap * (1.0_dp + 1.0e-9_dp)) return
    else
      if (edot > -EDOT_MIN * (1.0_dp - 1.0e-9_dp)) return
    end if
    wf = flow_e17(pb, sp%h, sp%vt, fn, max(edot, 0.0_dp), sp%e17)
    if (wf > sp%wfmax * (1.0_dp + 1.0e-12_dp)) return
    pt%ok = .true.
    pt%e = sp%e
    pt%h = sp%h
    pt%v = sp%v
    pt%fn = fn
    pt%wf = wf
    pt%edot = edot
    pt%wfmax = sp%wfmax
    pt%value = (pb%c_fuel * wf + pb%c_time - lam * sp%vt) / abs(edot)
  end subroutine evaluate

  !> What a speed v (kt) at energy e gives, and the thrusts tried there: nf levels from the
  !> least to the greatest admissible, the bounds included (the integrand is a ratio of two
  !> functions linear in F_n for the turboprop, so its minimum is often at a bound).
  pure subroutine thrust_levels(pb, e, seg, v, fns, sp)
    type(es_problem), intent(in) :: pb
    real(dp), intent(in) :: e, v
    integer, intent(in) :: seg
    real(dp), intent(out) :: fns(:)
    type(es_speed), intent(out) :: sp
    real(dp) :: a, b
    integer :: l, nf
    sp%e = e
    sp%v = v
    sp%vt = v * FPS_PER_KT
    sp%h = e - sp%vt**2 / (2.0_dp * G_FTS2)
    sp%d = drag(pb, sp%h, sp%vt)
    sp%e17 = exp(pb%ac(17) * sp%h)
    if (pb%engine == ENGINE_POLAR_JET) then
      block
        real(dp) :: tmax
        logical :: inside
        call jet_limits(pb, sp%h, sp%vt, tmax, sp%e17, inside)   ! e17 holds the jet's c
      end block
    end if
    call thrust_range(pb, sp%h, sp%vt, sp%d, merge(PHASE_CLIMB, PHASE_CRUISE, seg == SEG_CLIMB), sp%fn_lo, sp%fn_hi, sp%wfmax)
    if (seg == SEG_CLIMB) then
      a = max(sp%fn_lo, sp%d + EDOT_MIN * pb%weight / sp%vt)
      b = sp%fn_hi
      if (pb%gradient_cap > 0.0_dp) b = min(b, sp%d + pb%gradient_cap * pb%weight)
    else
      a = sp%fn_lo
      b = min(sp%fn_hi, sp%d - EDOT_MIN * pb%weight / sp%vt)
    end if
    nf = size(fns)
    do l = 1, nf
      fns(l) = a + (b - a) * real(l - 1, dp) / real(nf - 1, dp)
    end do
    if (b < a) fns = a - abs(a) - 1.0_dp  ! empty: below fn_lo, rejected by evaluate
  end subroutine thrust_levels

  !> Eq. (18)/(19): the controls minimising the integrand at energy e, over the admissible
  !> speeds and thrusts: a grid of nv speeds and nf thrusts, then a finer grid about the best.
  pure function best_control(pb, e, seg, lam) result(best)
    type(es_problem), intent(in) :: pb
    real(dp), intent(in) :: e, lam
    integer, intent(in) :: seg
    type(es_point) :: best
    type(es_point) :: pt
    type(es_speed) :: sp
    real(dp) :: vmin, vmax, v, dv, lo, hi, dfn
    real(dp), allocatable :: fns(:)
    integer :: i, l, pass, nv
    call speed_range(pb, e, vmin, vmax)
    best%ok = .false.
    best%value = huge(1.0_dp)
    best%e = e
    if (vmax < vmin) return
    allocate (fns(pb%nf))
    nv = pb%nv
    lo = vmin
    hi = vmax
    do pass = 1, 4
      dv = (hi - lo) / real(nv - 1, dp)
      do i = 1, nv
        v = lo + dv * real(i - 1, dp)
        call thrust_levels(pb, e, seg, v, fns, sp)
        if (pass > 1 .and. best%ok) then
          ! about the best thrust, unless it is a bound
          dfn = (fns(pb%nf) - fns(1)) / real(pb%nf - 1, dp)
          call keep(pt, fns(1))
          call keep(pt, fns(pb%nf))
          do l = 1, pb%nf
            call keep(pt, min(fns(pb%nf), max(fns(1), best%fn + dfn * real(l - (pb%nf + 1) / 2, dp) &
              / real(pass, dp))))
          end do
        else
          do l = 1, pb%nf
            call keep(pt, fns(l))
          end do
        end if
      end do
      if (.not. best%ok) return
      lo = max(vmin, best%v - 2.0_dp * dv)
      hi = min(vmax, best%v + 2.0_dp * dv)
      if (hi <= lo) exit
      nv = 11
    end do

  contains

    pure subroutine keep(pt, fn)
      type(es_point), intent(inout) :: pt
      real(dp), intent(in) :: fn
      call evaluate(pb, seg, lam, sp, fn, pt)
      if (pt%ok .and. pt%value < best%value) best = pt
    end subroutine keep
  end function best_control

  !> Eqs. (15), (37), (38) by the trapezoidal rule on n energies from e_from to e_max, closer
  !> together near e_max where dE/dt goes to its least: the optimum controls at each (pts),
  !> the segment's distance (ft), time (s), fuel (lb) and cost J (lb).
  pure subroutine integrate(pb, seg, e_from, e_max, lam, pts, dist, time, fuel, cost, ok)
    type(es_problem), intent(in) :: pb
    integer, intent(in) :: seg
    real(dp), intent(in) :: e_from, e_max, lam
    type(es_point), intent(out) :: pts(:)
    real(dp), intent(out) :: dist, time, fuel, cost
    logical, intent(out) :: ok
    integer :: k, n
    real(dp) :: s, de, r1, r2
    n = size(pts)
    dist = 0.0_dp
    time = 0.0_dp
    fuel = 0.0_dp
    cost = 0.0_dp
    ok = .true.
    do k = 1, n
      s = real(k - 1, dp) / real(n - 1, dp)
      pts(k) = best_control(pb, e_from + (e_max - e_from) * (1.0_dp - (1.0_dp - s)**2), seg, lam)
      if (.not. pts(k)%ok) then
        ok = .false.
        return
      end if
    end do
    do k = 1, n - 1
      de = abs(pts(k + 1)%e - pts(k)%e)
      r1 = 1.0_dp / abs(pts(k)%edot)
      r2 = 1.0_dp / abs(pts(k + 1)%edot)
      time = time + 0.5_dp * de * (r1 + r2)
      dist = dist + 0.5_dp * de * (pts(k)%v * r1 + pts(k + 1)%v * r2) * FPS_PER_KT
      fuel = fuel + 0.5_dp * de * (pts(k)%wf * r1 + pts(k + 1)%wf * r2)
    end do
    cost = pb%c_fuel * fuel + pb%c_time * time
  end subroutine integrate

  !> Eq. (23): the climb and descent for a maximum energy e_max with lambda = lambda_opt(e_max).
  pure subroutine profile(pb, e_dep, e_arr, e_max, up, dn, lam, rng, ok)
    type(es_problem), intent(in) :: pb
    real(dp), intent(in) :: e_dep, e_arr, e_max
    type(es_point), intent(out) :: up(:), dn(:)
    real(dp), intent(out) :: lam, rng(4, 2)   ! (dist, time, fuel, cost) x (climb, descent)
    logical, intent(out) :: ok
    real(dp) :: v, wf
    type(es_problem) :: seg
    seg = pb
    seg%weight = pb%weights(2)
    call cruise_lambda(seg, e_max, lam, v, wf, ok)
    if (.not. ok) return
    seg%weight = pb%weights(1)
    call integrate(seg, SEG_CLIMB, e_dep, e_max, lam, up, rng(1, 1), rng(2, 1), rng(3, 1), rng(4, 1), ok)
    if (.not. ok) return
    seg%weight = pb%weights(3)
    call integrate(seg, SEG_DESCENT, e_arr, e_max, lam, dn, rng(1, 2), rng(2, 2), rng(3, 2), rng(4, 2), ok)
  end subroutine profile

  !> Can the aircraft climb through energy e (an admissible control with dE/dt > 0)?
  pure logical function can_climb(pb, e)
    type(es_problem), intent(in) :: pb
    real(dp), intent(in) :: e
    type(es_point) :: pt
    type(es_problem) :: up
    up = pb
    up%weight = pb%weights(1)
    pt = best_control(up, e, SEG_CLIMB, 0.0_dp)
    can_climb = pt%ok
  end function can_climb

  !> The energy-state optimum for range range_ft (ft) from energy e_dep to e_arr (ft):
  !> E* minimising lambda_opt (eq. (22)) over the energies the aircraft can climb to; a cruise
  !> at E* when the climb and descent to E* are shorter than the range, else E_max < E* found
  !> by bisection on R(E_max) = R (eq. (23), case (1) of the paper; FIDELITY F-86).
  !> summary(NSUMMARY) and the schedules up(NCOL, n), dn(NCOL, n) (descent listed from E_max
  !> down to e_arr) are filled.
  pure subroutine solve_energy_state(pb, e_dep, e_arr, range_ft, summary, up, dn, status, message)
    type(es_problem), intent(in) :: pb
    type(es_problem) :: pc
    real(dp), intent(in) :: e_dep, e_arr, range_ft
    real(dp), intent(out) :: summary(NSUMMARY), up(:, :), dn(:, :)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    integer, parameter :: NE = 161, NSCAN = 16
    type(es_point), allocatable :: pu(:), pd(:)
    real(dp) :: e_lo, e_top, e_star, lam_star, lam, v, wf, rng(4, 2), a, b, c, lam_e, best
    real(dp) :: x1, x2, f1, f2, rc, vc, wfc, hc
    real(dp), parameter :: GR = 0.6180339887498949_dp
    integer :: i, ib, it, n
    logical :: ok

    status = FP_OK
    message = ''
    summary = 0.0_dp
    up = 0.0_dp
    dn = 0.0_dp
    n = size(up, 2)
    allocate (pu(n), pd(n))
    pc = pb
    pc%weight = pb%weights(2)
    e_lo = max(e_dep, e_arr)
    if (.not. can_climb(pb, min(e_dep, e_arr))) then
      call set_error(status, message, FP_ERR_INFEASIBLE, 'energy state: no admissible climb at the lower end energy ' &
        //real_text(min(e_dep, e_arr))//' ft'); return
    end if
    ! The highest energy the aircraft can climb through, below the ceiling at VNE.
    e_top = energy_of(pb%ceiling, pb%ac(IX_VNE))
    if (.not. can_climb(pb, e_top)) then
      a = e_lo
      b = e_top
      do it = 1, 50
        c = 0.5_dp * (a + b)
        if (can_climb(pb, c)) then
          a = c
        else
          b = c
        end if
      end do
      e_top = a
    end if
    if (e_top <= e_lo) then
      call set_error(status, message, FP_ERR_INFEASIBLE, 'energy state: the aircraft cannot climb above the end energy ' &
        //real_text(e_lo)//' ft'); return
    end if
    ! Eq. (22): E*, the least lambda_opt over e_lo..e_top.
    best = huge(1.0_dp)
    ib = 0
    do i = 1, NE
      c = e_lo + (e_top - e_lo) * real(i - 1, dp) / real(NE - 1, dp)
      call cruise_lambda(pc, c, lam_e, v, wf, ok)
      if (ok .and. lam_e < best) then
        best = lam_e
        ib = i
      end if
    end do
    if (ib == 0) then
      call set_error(status, message, FP_ERR_INFEASIBLE, 'energy state: no admissible cruise'); return
    end if
    a = e_lo + (e_top - e_lo) * real(max(ib - 2, 0), dp) / real(NE - 1, dp)
    b = e_lo + (e_top - e_lo) * real(min(ib, NE - 1), dp) / real(NE - 1, dp)
    x1 = b - GR * (b - a)
    x2 = a + GR * (b - a)
    f1 = lambda_at(x1)
    f2 = lambda_at(x2)
    do it = 1, 60
      if (f1 < f2) then
        b = x2
        x2 = x1
        f2 = f1
        x1 = b - GR * (b - a)
        f1 = lambda_at(x1)
      else
        a = x1
        x1 = x2
        f1 = f2
        x2 = a + GR * (b - a)
        f2 = lambda_at(x2)
      end if
    end do
    e_star = 0.5_dp * (a + b)
    if (lambda_at(e_star) > best) e_star = e_lo + (e_top - e_lo) * real(ib - 1, dp) / real(NE - 1, dp)
    lam_star = lambda_at(e_star)

    ! FIDELITY F-86: J(E_max) of eq. (24) over a scan of E_max, each the climb and the descent
    ! of eqs. (18)-(19) with lambda_opt(E_max), plus a cruise at E_max for what remains of the
    ! range (none when E_max meets the range, eq. (23)); the least J, refined by golden sections.
    best = huge(1.0_dp)
    c = -1.0_dp
    a = e_lo
    call total_cost(a, f1, ok)
    if (ok) then
      best = f1
      c = a
    end if
    do i = 1, NSCAN
      b = e_lo + (e_top - e_lo) * real(i, dp) / real(NSCAN, dp)
      if (i == NSCAN .or. (e_star > a .and. e_star < b)) then
        ! E* on the scan
        x1 = min(e_star, b)
        call total_cost(x1, f2, ok)
        if (ok .and. f2 < best) then
          best = f2
          c = x1
        end if
      end if
      call total_cost(b, f2, ok)
      if (ok .and. f2 < best) then
        best = f2
        c = b
      end if
      a = b
    end do
    if (c < 0.0_dp) then
      call set_error(status, message, FP_ERR_INFEASIBLE, 'energy state: the range '//real_text(range_ft / FT_PER_NMI) &
        //' nmi is shorter than the least climb and descent between the end energies, or no climb and descent' &
        //' is admissible'); return
    end if
    ! Golden sections about the best of the scan.
    a = max(e_lo, c - (e_top - e_lo) / real(NSCAN, dp))
    b = min(e_top, c + (e_top - e_lo) / real(NSCAN, dp))
    x1 = b - GR * (b - a)
    x2 = a + GR * (b - a)
    call total_cost(x1, f1, ok)
    call total_cost(x2, f2, ok)
    do it = 1, 20
      if (f1 < f2) then
        b = x2
        x2 = x1
        f2 = f1
        x1 = b - GR * (b - a)
        call total_cost(x1, f1, ok)
      else
        a = x1
        x1 = x2
        f1 = f2
        x2 = a + GR * (b - a)
        call total_cost(x2, f2, ok)
      end if
    end do
    if (min(f1, f2) < best) c = merge(x1, x2, f1 < f2)
    call profile(pb, e_dep, e_arr, c, pu, pd, lam, rng, ok)
    call cruise_lambda(pc, c, lam, vc, wfc, ok)
    rc = max(range_ft - rng(1, 1) - rng(1, 2), 0.0_dp)
    hc = c - (vc * FPS_PER_KT)**2 / (2.0_dp * G_FTS2)
    summary(ES_EMAX) = c
    summary(ES_ESTAR) = e_star
    summary(ES_LAMBDA) = lam * FT_PER_NMI
    summary(ES_CRUISE_H) = hc
    summary(ES_CRUISE_V) = vc
    summary(ES_CRUISE_WF) = wfc * 3600.0_dp
    summary(ES_CLIMB_NMI) = rng(1, 1) / FT_PER_NMI
    summary(ES_DESCENT_NMI) = rng(1, 2) / FT_PER_NMI
    summary(ES_CRUISE_NMI) = rc / FT_PER_NMI
    summary(ES_CLIMB_TIME) = rng(2, 1)
    summary(ES_DESCENT_TIME) = rng(2, 2)
    summary(ES_CRUISE_TIME) = rc / (vc * FPS_PER_KT)
    summary(ES_CLIMB_FUEL) = rng(3, 1)
    summary(ES_DESCENT_FUEL) = rng(3, 2)
    summary(ES_CRUISE_FUEL) = wfc * summary(ES_CRUISE_TIME)
    summary(ES_FUEL) = summary(ES_CLIMB_FUEL) + summary(ES_CRUISE_FUEL) + summary(ES_DESCENT_FUEL)
    summary(ES_TIME) = summary(ES_CLIMB_TIME) + summary(ES_CRUISE_TIME) + summary(ES_DESCENT_TIME)
    summary(ES_COST) = pb%c_fuel * summary(ES_FUEL) + pb%c_time * summary(ES_TIME)
    call fill(pu, up, .false.)
    call fill(pd, dn, .true.)

  contains

    !> J of the profile with maximum energy e (lb); ok false when it is not admissible or
    !> longer than the range.
    pure subroutine total_cost(e, j, ok)
      real(dp), intent(in) :: e
      real(dp), intent(out) :: j
      logical, intent(out) :: ok
      real(dp) :: lam1, r(4, 2)
      type(es_point) :: qu(n), qd(n)
      j = huge(1.0_dp)
      call profile(pb, e_dep, e_arr, e, qu, qd, lam1, r, ok)
      if (.not. ok) return
      ok = r(1, 1) + r(1, 2) <= range_ft
      if (ok) j = r(4, 1) + r(4, 2) + lam1 * (range_ft - r(1, 1) - r(1, 2))
    end subroutine total_cost

    pure real(dp) function lambda_at(e)
      real(dp), intent(in) :: e
      real(dp) :: v1, w1
      logical :: ok1
      call cruise_lambda(pc, e, lambda_at, v1, w1, ok1)
    end function lambda_at

    !> The schedule columns; the descent's in flight order (from E_max down).
    pure subroutine fill(pts, s, reverse)
      type(es_point), intent(in) :: pts(:)
      real(dp), intent(out) :: s(:, :)
      logical, intent(in) :: reverse
      integer :: k, j, m, jp
      real(dp) :: de, r1, r2, idle
      m = size(pts)
      idle = idle_fuel_flow(pb%ac)
      s = 0.0_dp
      do k = 1, m
        j = merge(m + 1 - k, k, reverse)
        s(COL_E, k) = pts(j)%e
        s(COL_H, k) = pts(j)%h
        s(COL_V, k) = pts(j)%v
        s(COL_FN, k) = pts(j)%fn
        s(COL_WF, k) = pts(j)%wf * 3600.0_dp
        s(COL_EDOT, k) = pts(j)%edot
        s(COL_POWER, k) = pts(j)%fn * pts(j)%v * FPS_PER_KT / 550.0_dp
        s(COL_THROTTLE, k) = 0.0_dp
        if (pts(j)%wfmax > idle) s(COL_THROTTLE, k) = (pts(j)%wf - idle) / (pts(j)%wfmax - idle)
        if (k > 1) then
          jp = merge(j + 1, j - 1, reverse)
          de = abs(pts(j)%e - pts(jp)%e)
          r1 = 1.0_dp / abs(pts(jp)%edot)
          r2 = 1.0_dp / abs(pts(j)%edot)
          s(COL_T, k) = s(COL_T, k - 1) + 0.5_dp * de * (r1 + r2)
          s(COL_X, k) = s(COL_X, k - 1) + 0.5_dp * de * (pts(jp)%v * r1 + pts(j)%v * r2) * FPS_PER_KT / FT_PER_NMI
          s(COL_FUEL, k) = s(COL_FUEL, k - 1) + 0.5_dp * de * (pts(jp)%wf * r1 + pts(j)%wf * r2)
        end if
      end do
    end subroutine fill
  end subroutine solve_energy_state
end module fp_energy_state
