!> The problem the planners solve and its moves (issue 16): the `problem` type (nodes,
!> weather at each node, courses, the mode's constants), the two modes, the node conditions
!> and ONE move model. For a move from node (i,j) at stage k-1 to (m,n) at stage k it gives
!> the burn and time (move_burn), the objective (move_objective) and the public predicates of
!> Section 4.3 step 2a: maximum fuel flow (over_max_flow, 2a(1)), descent before ascent and
!> deceleration before acceleration (descent_forbidden, deceleration_forbidden, 2a(2)-(3)),
!> the climb gradient (climb_allowed, 2a(4)), an unreachable successor (successor_unreachable,
!> 2a(5)) and no ground speed (move_burn's ok). evaluate_move applies them all in the order of
!> the text. Section 4 (fp_dynamic_program), Section 7 (fp_restricted_move) and the Section 5
!> path burn (fp_path) all call it; nothing here knows about any planner.
!>
!> Plug-ins (docs/architecture.md): a new engine form goes into fp_fuel_burn's
!> burn_from_thrust (the one place the form is chosen); a new objective term into
!> move_objective; a new node-physics mode into apply_mode and node_conditions, as the
!> physical mode (issue 17) is: density from pressure altitude and temperature, winds
!> piecewise linear between forecast levels, the true-course wind triangle; with its leg bands
!> and hemispheric rule as forbidden moves (move_forbidden).
module fp_problem
  use fp_kinds, only: dp, DEG, FT_PER_NMI, FPS_PER_KT, G_FTS2, B_FORBIDDEN, W_UNREACHABLE, &
    KE_FPS_PER_KT_1982, KE_G_1982, ABSOLUTE_ZERO_F
  use fp_status, only: MSG_LEN, FP_OK, FP_ERR_WEATHER, real_text
  use fp_aircraft, only: NAC, PHASE_CLIMB, PHASE_CRUISE, ENGINE_POLAR_JET, IX_WUNREACH, IX_VMO, IX_MMO, IX_HMAX
  use fp_atmosphere, only: density_a14, pressure_altitude_step5
  use fp_fuel_burn, only: segment_burn, max_fuel_flow, idle_fuel_flow, polar_jet_thrust
  use fp_jet_model, only: node_in_envelope
  use fp_weather, only: headwind, crosswind, temperature_at
  use fp_physical, only: route_weather, physical_density, wind_on_course
  implicit none
  private

  integer, parameter, public :: i8 = selected_int_kind(18)
  integer, parameter, public :: MODE_1982 = 1    !< what the 1982 program evidently did
  integer, parameter, public :: MODE_REPORT = 2  !< what the report's text says
  integer, parameter, public :: MODE_PHYSICAL = 3  !< real weather on pressure altitudes (issue 17)

  !> Why a move was forbidden (step 2a), counted per stage for the infeasibility message.
  integer, parameter, public :: CUT_UNREACHABLE = 1   !< 2a(5): W(m,n,k) > 90,000
  integer, parameter, public :: CUT_DESCENT = 2       !< 2a(2): descent prior to ascent
  integer, parameter, public :: CUT_DECELERATION = 3  !< 2a(3): deceleration prior to acceleration
  integer, parameter, public :: CUT_GRADIENT = 4      !< 2a(4): climb gradient
  integer, parameter, public :: CUT_GROUND_SPEED = 5  !< headwind not below the true airspeed
  integer, parameter, public :: CUT_MAX_FLOW = 6      !< 2a(1): maximum fuel flow
  integer, parameter, public :: CUT_MAX_THRUST = 7    !< 2a(1) for the polar jet: maximum thrust
  integer, parameter, public :: CUT_ENVELOPE = 8      !< a node beyond VMO, MMO or HMAX (F-74)
  integer, parameter, public :: NCUT = 8

  !> Everything a segment's burn needs, fixed before the dynamic program starts.
  type, public :: problem
    integer :: engine = 0, mode = MODE_1982
    real(dp) :: ac(NAC) = 0.0_dp
    integer :: m = 0, n = 0, p = 0
    real(dp), allocatable :: h(:, :)       !< h(i,k): density altitude of node i at stage k, ft
    real(dp), allocatable :: v(:, :)       !< v(j,k): true airspeed of node j at stage k, kt
    real(dp), allocatable :: d(:)          !< d(k): distance from departure, nmi
    real(dp), allocatable :: coef(:, :)    !< coef(:,k): C1..C6 of Section 3.3 at node k
    real(dp), allocatable :: course_out(:) !< course (deg) of the segment leaving node k
    real(dp), allocatable :: course_in(:)  !< course (deg) of the segment arriving at node k
    real(dp), allocatable :: rho(:, :)     !< rho(i,k): density at node (i,k), slug/ft^3
    !> The wind at node (i,k) on the segment leaving it and on the one arriving, as
    !> headwind + i crosswind (kt): complex numbers as plane vectors along/across the course.
    complex(dp), allocatable :: hw_out(:, :)
    complex(dp), allocatable :: hw_in(:, :)
    !> Ground speed by A-13's wind triangle (report mode) or TAS less headwind (1982, F-12).
    logical :: wind_triangle = .false.
    real(dp) :: ke_fps_per_kt = FPS_PER_KT !< the knot of the kinetic-energy term (F-28)
    real(dp) :: ke_g = G_FTS2              !< the g of the kinetic-energy term (F-28)
    real(dp) :: climb_gradient = 0.10_dp   !< step 2a(4)
    real(dp) :: two_percent = 0.02_dp      !< step 2d
    !> Step 2a(5)'s threshold and step 2b's forbidden burn, the aircraft's (FIDELITY F-76):
    !> 90,000 and 99,999 lb unless its file sets WUNREACH (then WUNREACH + 9,999).
    real(dp) :: w_unreachable = W_UNREACHABLE
    real(dp) :: b_forbidden = B_FORBIDDEN
    real(dp), allocatable :: temp(:, :)    !< temp(i,k): temperature at node (i,k), deg F
    !> env(i,j,k): node (i,j,k) within VMO, MMO and HMAX (all true without an envelope, F-74)
    logical, allocatable :: env(:, :, :)
    logical :: has_envelope = .false.
    !> The physical mode (issue 17): the waypoints' distances and forecast levels (pressure
    !> altitude ft, direction deg true from, speed kt, temperature deg C; wx_count(w) rows a
    !> waypoint), and for the stage ending at node k the leg's altitude band seg_lo(k) ..
    !> seg_hi(k) (ft) and the hemispheric rule's remainder seg_offset(k) of a level cruise
    !> altitude modulo 2,000 ft (negative: no rule).
    real(dp), allocatable :: wp_dist(:), wx_alt(:), wx_dir(:), wx_speed(:), wx_temp(:)
    integer, allocatable :: wx_count(:)
    real(dp), allocatable :: seg_lo(:), seg_hi(:), seg_offset(:)
    !> Issue 10: the cost of time in lb of fuel per second (the cost index CI, lb/h, over
    !> 3600); 0 minimises fuel alone, exactly as the report does.
    real(dp) :: time_cost = 0.0_dp
  end type problem

  public :: apply_mode, node_conditions, ground_speed, prepare_nodes, check_air, move_burn, &
    move_objective, over_max_flow, climb_allowed, descent_forbidden, deceleration_forbidden, &
    successor_unreachable, evaluate_move, set_aircraft, over_max_thrust, outside_envelope, &
    segment_temperature, move_forbidden, node_temperature

contains


  !> The aircraft of a problem: its engine form, constants, and the thresholds of steps 2a(5)
  !> and 2b (FIDELITY F-76): the report's 90,000 and 99,999 lb, or WUNREACH and WUNREACH +
  !> 9,999 when the aircraft's file sets WUNREACH (the report's pair keeps its 9,999 gap).
  pure subroutine set_aircraft(pb, engine, ac)
    type(problem), intent(inout) :: pb
    integer, intent(in) :: engine
    real(dp), intent(in) :: ac(NAC)
    pb%engine = engine
    pb%ac = ac
    pb%w_unreachable = W_UNREACHABLE
    pb%b_forbidden = B_FORBIDDEN
    if (ac(IX_WUNREACH) > 0.0_dp) then
      pb%w_unreachable = ac(IX_WUNREACH)
      pb%b_forbidden = ac(IX_WUNREACH) + (B_FORBIDDEN - W_UNREACHABLE)
    end if
    pb%has_envelope = ac(IX_VMO) > 0.0_dp .or. ac(IX_MMO) > 0.0_dp .or. ac(IX_HMAX) > 0.0_dp
  end subroutine set_aircraft

  !> What the two modes change (docs/fidelity.md): the courses of the nodes and the
  !> constants of the kinetic-energy term. pb%mode, pb%p and pb%course_* must be set up;
  !> wp_before(k) is the waypoint at or before node k.
  pure subroutine apply_mode(pb, wp_heading, wp_before)
    type(problem), intent(inout) :: pb
    real(dp), intent(in) :: wp_heading(:)
    integer, intent(in) :: wp_before(:)
    integer :: k, p
    p = pb%p
    if (pb%mode == MODE_1982) then
      ! FIDELITY F-28: the 1982 program's kinetic-energy term used its own rounded constants.
      pb%wind_triangle = .false.
      pb%ke_fps_per_kt = KE_FPS_PER_KT_1982
      pb%ke_g = KE_G_1982
      ! FIDELITY F-11: the 1982 run took the north wind (course 0) at every node but the
      ! arrival, which took the last waypoint's heading.
      pb%course_out = 0.0_dp
      pb%course_out(p) = wp_heading(size(wp_heading))
      pb%course_in = pb%course_out
    else
      pb%ke_fps_per_kt = FPS_PER_KT
      pb%ke_g = G_FTS2
      ! FIDELITY F-12: A-13, the ground speed from the wind triangle.
      pb%wind_triangle = .true.
      ! Section 4.2: a node takes its waypoint's heading, an inserted node that of D_q; a
      ! segment flies the course of the node it leaves.
      do k = 1, p
        pb%course_out(k) = wp_heading(wp_before(k))
      end do
      pb%course_in(1) = pb%course_out(1)
      pb%course_in(2:p) = pb%course_out(1:p - 1)
    end if
  end subroutine apply_mode


  !> At node k and density altitude h: temperature (Section 3.3), pressure altitude (step 5),
  !> density from A-14 with both (FIDELITY F-10), and the headwind on the segments leaving
  !> and arriving at the node (FIDELITY F-11).
  pure subroutine node_conditions(pb, k, h, temp, hp, rho, hw_out, hw_in)
    type(problem), intent(in) :: pb
    integer, intent(in) :: k
    real(dp), intent(in) :: h
    real(dp), intent(out) :: temp, hp, rho
    complex(dp), intent(out) :: hw_out, hw_in
    real(dp) :: wn, we, tc
    if (pb%mode == MODE_PHYSICAL) then
      ! FIDELITY F-45, F-46: h is the pressure altitude; the forecast's wind and temperature
      ! there, density by the ideal gas law at the ISA pressure, the wind on the true course.
      ! FIDELITY F-51: the fuel model's altitude is h, the pressure altitude.
      call route_weather(pb%wp_dist, pb%wx_count, pb%wx_alt, pb%wx_dir, pb%wx_speed, pb%wx_temp, &
        pb%d(k), h, wn, we, tc)
      temp = tc * 1.8_dp + 32.0_dp  ! the problem's temperatures are deg F, as Section 3.3's
      hp = h
      rho = physical_density(h, tc)
      hw_out = wind_on_course(wn, we, pb%course_out(k))
      hw_in = wind_on_course(wn, we, pb%course_in(k))
      return
    end if
    temp = temperature_at(pb%coef(:, k), h)
    hp = pressure_altitude_step5(temp)
    rho = density_a14(temp, hp)
    hw_out = cmplx(headwind(pb%coef(:, k), pb%course_out(k), h), crosswind(pb%coef(:, k), pb%course_out(k), h), dp)
    hw_in = cmplx(headwind(pb%coef(:, k), pb%course_in(k), h), crosswind(pb%coef(:, k), pb%course_in(k), h), dp)
  end subroutine node_conditions

  !> The temperature (deg F) at node k and altitude h: Section 3.3's fitted line, or the
  !> physical mode's forecast (F-46).
  pure real(dp) function node_temperature(pb, k, h)
    type(problem), intent(in) :: pb
    integer, intent(in) :: k
    real(dp), intent(in) :: h
    real(dp) :: wn, we, tc
    if (pb%mode == MODE_PHYSICAL) then
      call route_weather(pb%wp_dist, pb%wx_count, pb%wx_alt, pb%wx_dir, pb%wx_speed, pb%wx_temp, &
        pb%d(k), h, wn, we, tc)
      node_temperature = tc * 1.8_dp + 32.0_dp
    else
      node_temperature = temperature_at(pb%coef(:, k), h)
    end if
  end function node_temperature

  !> The physical mode's forbidden moves (issue 17) for the stage from node k-1 to k at
  !> altitudes h1 -> h2 (ft): a node outside its leg's band seg_lo(k)..seg_hi(k) (the
  !> departure and arrival excepted), and a level move at or above 3,000 ft that breaks the
  !> hemispheric rule (segments from the departure or into the arrival excepted).
  !> FIDELITY F-47. Always false in the 1982 and report modes.
  pure logical function move_forbidden(pb, k, h1, h2)
    type(problem), intent(in) :: pb
    integer, intent(in) :: k
    real(dp), intent(in) :: h1, h2
    real(dp) :: r
    move_forbidden = .false.
    if (pb%mode /= MODE_PHYSICAL) return
    if (k - 1 > 1 .and. (h1 < pb%seg_lo(k) .or. h1 > pb%seg_hi(k))) move_forbidden = .true.
    if (k < pb%p .and. (h2 < pb%seg_lo(k) .or. h2 > pb%seg_hi(k))) move_forbidden = .true.
    if (pb%seg_offset(k) >= 0.0_dp .and. h1 == h2 .and. h1 >= 3000.0_dp .and. k - 1 > 1 .and. k < pb%p) then
      r = modulo(h1 - pb%seg_offset(k), 2000.0_dp)
      if (min(r, 2000.0_dp - r) > 1.0e-6_dp) move_forbidden = .true.
    end if
  end function move_forbidden

  !> The ground speed (kt) at mean true airspeed vbar (kt) in the mean wind wbar (headwind +
  !> i crosswind): A-13's wind triangle, sqrt(vbar^2 - crosswind^2) - headwind, in report
  !> mode; vbar - headwind in 1982 mode (FIDELITY F-12). Not positive when there is none.
  pure real(dp) function ground_speed(pb, vbar, hwbar, xw2)
    type(problem), intent(in) :: pb
    real(dp), intent(in) :: vbar, hwbar, xw2
    real(dp) :: x
    if (pb%wind_triangle) then
      x = vbar**2 - xw2
      ground_speed = merge(sqrt(max(x, 0.0_dp)) - hwbar, -1.0_dp, x > 0.0_dp)
    else
      ground_speed = vbar - hwbar
    end if
  end function ground_speed

  !> Per-node quantities, once, before the dynamic program. A fitted temperature line can
  !> extrapolate to no air at all: that is an error naming the node.
  pure subroutine prepare_nodes(pb, status, message)
    type(problem), intent(inout) :: pb
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    integer :: i, j, k
    real(dp) :: hp
    status = FP_OK
    message = ''
    if (allocated(pb%rho)) deallocate (pb%rho, pb%hw_out, pb%hw_in)
    if (allocated(pb%temp)) deallocate (pb%temp)
    if (allocated(pb%env)) deallocate (pb%env)
    allocate (pb%rho(pb%m, pb%p), pb%hw_out(pb%m, pb%p), pb%hw_in(pb%m, pb%p), pb%temp(pb%m, pb%p), &
      pb%env(pb%m, size(pb%v, 1), pb%p))
    pb%env = .true.
    do k = 1, pb%p
      do i = 1, pb%m
        call node_conditions(pb, k, pb%h(i, k), pb%temp(i, k), hp, pb%rho(i, k), pb%hw_out(i, k), pb%hw_in(i, k))
        call check_air(pb, k, pb%h(i, k), pb%temp(i, k), pb%rho(i, k), status, message)
        if (status /= FP_OK) return
        if (pb%has_envelope) then
          do j = 1, size(pb%v, 1)
            pb%env(i, j, k) = node_in_envelope(pb%ac, pb%v(j, k), pb%rho(i, k), pb%temp(i, k))
          end do
        end if
      end do
    end do
  end subroutine prepare_nodes

  !> The air at a node must exist: temperature above absolute zero, density positive.
  pure subroutine check_air(pb, k, h, temp, rho, status, message)
    type(problem), intent(in) :: pb
    integer, intent(in) :: k
    real(dp), intent(in) :: h, temp, rho
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    integer :: ios
    status = FP_OK
    message = ''
    if (.not. (temp > ABSOLUTE_ZERO_F .and. rho > 0.0_dp .and. rho < 1.0_dp)) then
      write (message, '(a,i0,7a)', iostat=ios) 'weather: the fitted temperature at distance node ', k, &
        ' (', real_text(pb%d(k)), ' nmi) is ', real_text(temp), ' F at ', real_text(h), &
        ' ft, which leaves no air (check the waypoints'' weather)'
      status = FP_ERR_WEATHER
    end if
  end subroutine check_air

  !> The burn B (lb) and time T (s) of the segment from (h1, v1) at node k-1 to (h2, v2) at
  !> node k at weight w, given the two nodes' densities and winds (headwind + i crosswind).
  !> Ground speed by ground_speed (FIDELITY F-12); T is the slant distance over it (F-13);
  !> the burn is floored at idle flow (F-14). ok is false when the ground speed is not positive.
  pure subroutine move_burn(pb, k, h1, v1, rho1, hw1, h2, v2, rho2, hw2, w, b, t, ok)
    type(problem), intent(in) :: pb
    integer, intent(in) :: k
    real(dp), intent(in) :: h1, v1, rho1, h2, v2, rho2, w
    complex(dp), intent(in) :: hw1, hw2
    real(dp), intent(out) :: b, t
    logical, intent(out) :: ok
    real(dp) :: gs, dist
    gs = ground_speed(pb, 0.5_dp * (v1 + v2), 0.5_dp * (hw1%re + hw2%re), (0.5_dp * (hw1%im + hw2%im))**2)
    ok = gs > 0.0_dp
    if (.not. ok) then
      b = pb%b_forbidden
      t = 0.0_dp
      return
    end if
    dist = (pb%d(k) - pb%d(k - 1)) * FT_PER_NMI
    t = sqrt(dist**2 + (h2 - h1)**2) / (gs * FPS_PER_KT)             ! FIDELITY F-13
    if (pb%engine == ENGINE_POLAR_JET) then
      b = segment_burn(pb%engine, h1, h2, v1, v2, t, w, 0.5_dp * (rho1 + rho2), 1.0_dp, 1.0_dp, &
        pb%ac, FPS_PER_KT, pb%ke_fps_per_kt, pb%ke_g, segment_temperature(pb, k, h1, h2))
    else
      b = segment_burn(pb%engine, h1, h2, v1, v2, t, w, 0.5_dp * (rho1 + rho2), 1.0_dp, 1.0_dp, &
        pb%ac, FPS_PER_KT, pb%ke_fps_per_kt, pb%ke_g)
    end if
    b = max(b, idle_fuel_flow(pb%ac) * t)                            ! FIDELITY F-14
  end subroutine move_burn

  !> The mean temperature (deg F) of the segment from h1 at node k-1 to h2 at node k (Section
  !> 3.3's fitted temperatures at the two ends), for the polar jet's Mach and thrust.
  pure real(dp) function segment_temperature(pb, k, h1, h2)
    type(problem), intent(in) :: pb
    integer, intent(in) :: k
    real(dp), intent(in) :: h1, h2
    segment_temperature = 0.5_dp * (node_temperature(pb, k - 1, h1) + node_temperature(pb, k, h2))
  end function segment_temperature

  !> Step 2a(1) for the polar jet (FIDELITY F-76): the move's thrust F_n above the maximum
  !> thrust T_M (13)-(14) at the segment's mean condition is forbidden. Other forms: never.
  pure logical function over_max_thrust(pb, k, h1, v1, rho1, h2, v2, rho2, w, t)
    type(problem), intent(in) :: pb
    integer, intent(in) :: k
    real(dp), intent(in) :: h1, v1, rho1, h2, v2, rho2, w, t
    real(dp) :: fn, tmax, c
    over_max_thrust = .false.
    if (pb%engine /= ENGINE_POLAR_JET) return
    call polar_jet_thrust(h1, h2, v1, v2, t, w, 0.5_dp * (rho1 + rho2), segment_temperature(pb, k, h1, h2), &
      pb%ac, FPS_PER_KT, pb%ke_fps_per_kt, pb%ke_g, fn, tmax, c)
    over_max_thrust = fn > tmax
  end function over_max_thrust

  !> A node at stage k, density altitude h, TAS v (kt), density rho beyond VMO, MMO or HMAX
  !> (FIDELITY F-74); never for an aircraft without an envelope.
  pure logical function outside_envelope(pb, k, h, v, rho)
    type(problem), intent(in) :: pb
    integer, intent(in) :: k
    real(dp), intent(in) :: h, v, rho
    outside_envelope = .false.
    if (.not. pb%has_envelope) return
    outside_envelope = .not. node_in_envelope(pb%ac, v, rho, node_temperature(pb, k, h))
  end function outside_envelope


  !> Step 2a(1): the maximum fuel flow for climb or cruise, at the segment's mean altitude.
  pure logical function over_max_flow(pb, h1, h2, b, t)
    type(problem), intent(in) :: pb
    real(dp), intent(in) :: h1, h2, b, t
    integer :: phase
    phase = merge(PHASE_CLIMB, PHASE_CRUISE, h2 > h1)                ! FIDELITY F-23
    over_max_flow = b / t > max_fuel_flow(0.5_dp * (h1 + h2), phase, pb%ac)
  end function over_max_flow


  !> Step 2a(4): the climb gradient (H_m - H_i)/(D_k - D_k-1), both in feet, may not exceed
  !> the limit (the printed H_i - H_m is read as a slip, FIDELITY F-15).
  pure logical function climb_allowed(pb, k, h1, h2)
    type(problem), intent(in) :: pb
    integer, intent(in) :: k
    real(dp), intent(in) :: h1, h2
    climb_allowed = (h2 - h1) / ((pb%d(k) - pb%d(k - 1)) * FT_PER_NMI) <= pb%climb_gradient
  end function climb_allowed

  !> Step 2a(2): a descent (h2 < h1) into a successor whose ALT flag is 0, i.e. a path that
  !> climbs later, is forbidden (descent prior to ascent; FIDELITY F-16).
  pure logical function descent_forbidden(h1, h2, alt_next)
    real(dp), intent(in) :: h1, h2
    integer, intent(in) :: alt_next
    descent_forbidden = h1 > h2 .and. alt_next == 0
  end function descent_forbidden

  !> Step 2a(3): a deceleration (v2 < v1) into a successor whose VEL flag is 0 is forbidden
  !> (deceleration prior to acceleration; FIDELITY F-16).
  pure logical function deceleration_forbidden(v1, v2, vel_next)
    real(dp), intent(in) :: v1, v2
    integer, intent(in) :: vel_next
    deceleration_forbidden = v1 > v2 .and. vel_next == 0
  end function deceleration_forbidden

  !> Step 2a(5): a successor whose weight is above 90,000 lb (the aircraft's threshold, F-76)
  !> cannot reach the arrival.
  pure logical function successor_unreachable(pb, w_next)
    type(problem), intent(in) :: pb
    real(dp), intent(in) :: w_next
    successor_unreachable = w_next > pb%w_unreachable
  end function successor_unreachable

  !> THE OBJECTIVE of one move, what the planners minimise summed along a path: the fuel
  !> burn b (lb) plus the cost of its time t (s) at the cost index, b + CI t (issue 10; CI
  !> in lb/h as pb%time_cost = CI/3600 lb/s; AIAA 75-1124 eq. (3)-(4), FIDELITY F-80). With
  !> CI = 0 it is b alone and W stays the cost (Section 4.3 2d); with CI > 0 the dynamic
  !> program carries the cost beside W (the weights still from the burns) and its optimised
  !> loops form the same b + time_cost t (objective_of in fp_dynamic_program).
  pure real(dp) function move_objective(pb, b, t)
    type(problem), intent(in) :: pb
    real(dp), intent(in) :: b, t
    ! OBJECTIVE: fuel plus the cost index times the time.
    move_objective = b + pb%time_cost * t
  end function move_objective

  !> The whole of step 2a for one move from (h1, v1) at stage k-1 to (h2, v2) at stage k,
  !> whose successor has weight w_next and flags alt_next, vel_next (both 1 when the flags are
  !> not used): in the order of the text, the successor (2a(5)), the smoothness flags
  !> (2a(2), 2a(3)), the climb gradient (2a(4)), then the burn (2a(c)) with its ground speed
  !> and the maximum fuel flow (2a(1)). b is the burn (B_FORBIDDEN when forbidden), t its time,
  !> cut the CUT_* reason (0 when allowed), evaluated whether the burn was computed.
  pure subroutine evaluate_move(pb, k, h1, v1, rho1, hw1, h2, v2, rho2, hw2, w_next, alt_next, &
      vel_next, b, t, cut, evaluated)
    type(problem), intent(in) :: pb
    integer, intent(in) :: k, alt_next, vel_next
    real(dp), intent(in) :: h1, v1, rho1, h2, v2, rho2, w_next
    complex(dp), intent(in) :: hw1, hw2
    real(dp), intent(out) :: b, t
    integer, intent(out) :: cut
    logical, intent(out) :: evaluated
    logical :: ok
    b = pb%b_forbidden
    t = 0.0_dp
    evaluated = .false.
    if (successor_unreachable(pb, w_next)) then
      cut = CUT_UNREACHABLE
    else if (descent_forbidden(h1, h2, alt_next)) then
      cut = CUT_DESCENT
    else if (deceleration_forbidden(v1, v2, vel_next)) then
      cut = CUT_DECELERATION
    else if (.not. climb_allowed(pb, k, h1, h2)) then
      cut = CUT_GRADIENT
    else if (outside_envelope(pb, k - 1, h1, v1, rho1) .or. outside_envelope(pb, k, h2, v2, rho2)) then
      cut = CUT_ENVELOPE
    else
      call move_burn(pb, k, h1, v1, rho1, hw1, h2, v2, rho2, hw2, w_next, b, t, ok)
      if (.not. ok) then
        cut = CUT_GROUND_SPEED
      else
        evaluated = .true.
        cut = 0
        ! The physical mode's bands and hemispheric rule (F-47) cut a move where 2a(1) does.
        if (pb%engine == ENGINE_POLAR_JET) then
          if (over_max_thrust(pb, k, h1, v1, rho1, h2, v2, rho2, w_next, t) .or. move_forbidden(pb, k, h1, h2)) then
            cut = CUT_MAX_THRUST
            b = pb%b_forbidden
          end if
        else if (over_max_flow(pb, h1, h2, b, t) .or. move_forbidden(pb, k, h1, h2)) then
          cut = CUT_MAX_FLOW
          b = pb%b_forbidden
        end if
      end if
    end if
  end subroutine evaluate_move
end module fp_problem
