!> The facade wrapped for Python by f90wrap: plain arrays and scalars in, preallocated
!> arrays, a status code and a message out. Every size is checked here, since f2py does not.
module fuelplan_api
  use, intrinsic :: ieee_arithmetic, only: ieee_is_finite
  use fp_kinds, only: dp, W_UNREACHABLE
  use fp_status, only: MSG_LEN, FP_OK, FP_ERR_SIZE, FP_ERR_VALUE, FP_ERR_AIRCRAFT, FP_ERR_INFEASIBLE, &
    set_error
  use fp_aircraft, only: NAC, constant_name, constant_required, engine_valid, IX_SW, IX_MTOW, &
    IX_OEW, IX_VNE, IX_VS, IX_WFIDLE, PHASE_TAKEOFF, PHASE_CRUISE
  use fp_atmosphere, only: isa_density, density_a14, pressure_altitude_step5
  use fp_fuel_burn, only: drag_multiplier_r1, drag_multiplier_r2, segment_burn, max_fuel_flow
  use fp_dynamic_program, only: problem, i8, run_dynamic_program, optimum_path, path_burn, &
    node_conditions, infeasibility_message, NCUT
  use fp_flight, only: build_problem
  use fp_ridge, only: NRIDGE, check_ridge, trip_constants, fit_ridge
  use fp_route_weather, only: weather_problem
  use fp_restricted_move, only: plane_move_count, diagonal_distances, plane_nodes, &
    run_restricted_move, restricted_path
  use, intrinsic :: ieee_arithmetic, only: ieee_is_nan
  implicit none
  private

  ! i8 is public so that the generated wrapper, which uses this module whole, sees the kind.
  public :: i8
  public :: aircraft_size, aircraft_constant_name, aircraft_constant_required, check_aircraft, &
    fuel_burn, fuel_flow_limit, density_isa, density_actual, pressure_altitude, plan, &
    restricted_move_plan, ridge_constants_fit

contains

  !> NAC, the length of the aircraft constants array.
  integer function aircraft_size()
    aircraft_size = NAC
  end function aircraft_size

  !> The printed name of constant idx (1..NAC), blank outside.
  subroutine aircraft_constant_name(idx, name)
    integer, intent(in) :: idx
    character(len=16), intent(out) :: name
    name = constant_name(idx)
  end subroutine aircraft_constant_name

  !> 1 where an aircraft with this engine form needs constant idx, else 0.
  integer function aircraft_constant_required(engine, idx)
    integer, intent(in) :: engine, idx
    aircraft_constant_required = merge(1, 0, constant_required(engine, idx))
  end function aircraft_constant_required

  !> Check an aircraft's constants: the size of AC, finite values, and the physical signs.
  subroutine check_aircraft(engine, ac, status, message)
    integer, intent(in) :: engine
    real(dp), intent(in) :: ac(:)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    integer :: i
    status = FP_OK
    message = ''
    if (.not. engine_valid(engine)) then
      call set_error(status, message, FP_ERR_AIRCRAFT, 'engine: unknown engine form code')
      return
    end if
    if (size(ac) /= NAC) then
      call set_error(status, message, FP_ERR_SIZE, 'aircraft constants: wrong array size')
      return
    end if
    do i = 1, NAC
      if (.not. ieee_is_finite(ac(i))) then
        call set_error(status, message, FP_ERR_AIRCRAFT, trim(constant_name(i))//': not a finite number')
        return
      end if
    end do
    call positive(IX_SW)
    if (status /= FP_OK) return
    call positive(IX_VNE)
    if (status /= FP_OK) return
    call positive(IX_VS)
    if (status /= FP_OK) return
    call positive(IX_OEW)
    if (status /= FP_OK) return
    if (ac(IX_VS) >= ac(IX_VNE)) then
      call set_error(status, message, FP_ERR_AIRCRAFT, 'VS: stall speed not below VNE')
    else if (ac(IX_MTOW) <= ac(IX_OEW)) then
      call set_error(status, message, FP_ERR_AIRCRAFT, 'MTOW: not above OEW')
    else if (ac(IX_WFIDLE) < 0.0_dp) then
      call set_error(status, message, FP_ERR_AIRCRAFT, 'WFIDLE: negative idle fuel flow')
    end if
  contains
    subroutine positive(ix)
      integer, intent(in) :: ix
      if (ac(ix) <= 0.0_dp) call set_error(status, message, FP_ERR_AIRCRAFT, &
        trim(constant_name(ix))//': must be positive')
    end subroutine positive
  end subroutine check_aircraft

  !> Section 2.2 / Appendix A: the fuel burn (lb) of each segment i, from its end altitudes
  !> h1, h2 (ft), end true airspeeds v1, v2 (kt), time t (s), weight w (lb) and mean density
  !> rho (slug/ft^3), in the configuration flap (deg) and gear_down (0 or 1).
  !> The kinetic-energy term takes its own knot and g, ke_fps_per_kt and ke_g (FIDELITY F-28;
  !> pass fps_per_kt and 32.174 for Figure 2-1 as printed).
  subroutine fuel_burn(engine, ac, h1, h2, v1, v2, t, w, rho, flap, gear_down, fps_per_kt, &
                       ke_fps_per_kt, ke_g, burn, status, message)
    integer, intent(in) :: engine
    real(dp), intent(in) :: ac(:)
    real(dp), intent(in) :: h1(:), h2(:), v1(:), v2(:), t(:), w(:), rho(:)
    real(dp), intent(in) :: flap
    integer, intent(in) :: gear_down
    real(dp), intent(in) :: fps_per_kt, ke_fps_per_kt, ke_g
    real(dp), intent(inout) :: burn(:)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    real(dp) :: r1, r2
    integer :: i, n
    call check_aircraft(engine, ac, status, message)
    if (status /= FP_OK) return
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
    r1 = drag_multiplier_r1(flap, gear_down /= 0, ac)
    r2 = drag_multiplier_r2(flap, ac)
    do i = 1, n
      burn(i) = segment_burn(engine, h1(i), h2(i), v1(i), v2(i), t(i), w(i), rho(i), r1, r2, ac, fps_per_kt, &
        ke_fps_per_kt, ke_g)
    end do
  end subroutine fuel_burn

  !> Table 2-1: the maximum fuel flow (lb/s) at altitudes h (ft) for phase 1 takeoff,
  !> 2 climb, 3 cruise.
  subroutine fuel_flow_limit(ac, h, phase, flow, status, message)
    real(dp), intent(in) :: ac(:)
    real(dp), intent(in) :: h(:)
    integer, intent(in) :: phase
    real(dp), intent(inout) :: flow(:)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    integer :: i
    status = FP_OK
    message = ''
    if (size(ac) /= NAC .or. size(flow) /= size(h)) then
      call set_error(status, message, FP_ERR_SIZE, 'fuel_flow_limit: wrong array size')
      return
    end if
    if (phase < PHASE_TAKEOFF .or. phase > PHASE_CRUISE) then
      call set_error(status, message, FP_ERR_VALUE, 'phase: must be takeoff, climb or cruise')
      return
    end if
    do i = 1, size(h)
      flow(i) = max_fuel_flow(h(i), phase, ac)
    end do
  end subroutine fuel_flow_limit

  !> Standard-atmosphere density (slug/ft^3) at density altitudes h (ft), sea-level rho0.
  subroutine density_isa(h, rho0, rho, status, message)
    real(dp), intent(in) :: h(:)
    real(dp), intent(in) :: rho0
    real(dp), intent(inout) :: rho(:)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    integer :: i
    call same_size(size(h), size(rho), status, message)
    if (status /= FP_OK) return
    do i = 1, size(h)
      rho(i) = isa_density(h(i), rho0)
    end do
  end subroutine density_isa

  !> A-14/A-15: density (slug/ft^3) from temperature temp_f (deg F) at flight level hp (ft).
  subroutine density_actual(temp_f, hp, rho, status, message)
    real(dp), intent(in) :: temp_f(:), hp(:)
    real(dp), intent(inout) :: rho(:)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    integer :: i
    call same_size(size(temp_f), size(rho), status, message)
    if (status == FP_OK) call same_size(size(hp), size(rho), status, message)
    if (status /= FP_OK) return
    do i = 1, size(rho)
      if (.not. (temp_f(i) > -459.67_dp)) then
        call set_error(status, message, FP_ERR_VALUE, 'temperature: not above absolute zero')
        return
      end if
      rho(i) = density_a14(temp_f(i), hp(i))
    end do
  end subroutine density_actual

  !> Section 4.3 step 5: pressure altitude (ft) from the temperature (deg F) at a node.
  subroutine pressure_altitude(temp_f, hp, status, message)
    real(dp), intent(in) :: temp_f(:)
    real(dp), intent(inout) :: hp(:)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    integer :: i
    call same_size(size(temp_f), size(hp), status, message)
    if (status /= FP_OK) return
    do i = 1, size(hp)
      hp(i) = pressure_altitude_step5(temp_f(i))
    end do
  end subroutine pressure_altitude

  pure subroutine same_size(n_in, n_out, status, message)
    integer, intent(in) :: n_in, n_out
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    status = FP_OK
    message = ''
    if (n_in /= n_out) call set_error(status, message, FP_ERR_SIZE, 'arrays: input and output sizes differ')
  end subroutine same_size

  !> Sections 3 to 5 in one call: check the flight, build the matrix (4.2), run the dynamic
  !> program (4.3 steps 1-3), take the optimum path (step 4) and its pressure altitudes
  !> (step 5), burn it forward from W(1,1,1) (E.1.3 item 11), and fly the updated path of
  !> Section 5 (E.1.3 item 12): upd_h, upd_v, upd_w hold the user's density altitude, speed
  !> and weight at a node, NaN where none is given (upd_w(1) is a new departure weight).
  !> mode: 1 the 1982 program, 2 the report's text. Arrays are allocated by the caller:
  !> alt_nodes(M), vel_nodes(N), dist_nodes(P), w/iop/iflag(M,N,P), path arrays (P), segment
  !> arrays (P-1). mtow_exceeded is 1 when W(1,1,1) is above MTOW (E.1.3 item 9).
  subroutine plan(engine, ac, mode, ceiling, dep_alt, dep_vel, arr_alt, arr_vel, landing_weight, &
      alt_given, alt_nodes, vel_given, vel_nodes, wp_dist, wp_heading, wp_variation, wx_count, &
      wx_alt, wx_dir, wx_speed, wx_temp, climb_gradient, two_percent, upd_h, upd_v, upd_w, &
      dist_nodes, w, iop, iflag, ipath, jpath, path_h, path_v, path_hp, seg_burn, seg_time, &
      path_weight, upd_path_h, upd_path_v, upd_hp, upd_burn, upd_time, upd_weight, evals, n2pct, &
      mtow_exceeded, status, message)
    integer, intent(in) :: engine, mode, alt_given, vel_given
    real(dp), intent(in) :: ac(:)
    real(dp), intent(in) :: ceiling, dep_alt, dep_vel, arr_alt, arr_vel, landing_weight
    real(dp), intent(inout) :: alt_nodes(:), vel_nodes(:)
    real(dp), intent(in) :: wp_dist(:), wp_heading(:), wp_variation(:)
    integer, intent(in) :: wx_count(:)
    real(dp), intent(in) :: wx_alt(:), wx_dir(:), wx_speed(:), wx_temp(:)
    real(dp), intent(in) :: climb_gradient, two_percent
    real(dp), intent(in) :: upd_h(:), upd_v(:), upd_w(:)
    real(dp), intent(inout) :: dist_nodes(:)
    real(dp), intent(inout) :: w(:, :, :)
    integer, intent(inout) :: iop(:, :, :), iflag(:, :, :)
    integer, intent(inout) :: ipath(:), jpath(:)
    real(dp), intent(inout) :: path_h(:), path_v(:), path_hp(:), seg_burn(:), seg_time(:), path_weight(:)
    real(dp), intent(inout) :: upd_path_h(:), upd_path_v(:), upd_hp(:), upd_burn(:), upd_time(:), upd_weight(:)
    integer(i8), intent(out) :: evals
    integer, intent(out) :: n2pct, mtow_exceeded
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    type(problem) :: pb
    integer :: m, n, p, k
    real(dp) :: wset(size(dist_nodes))
    integer, allocatable :: cuts(:, :)

    evals = 0
    n2pct = 0
    mtow_exceeded = 0
    call check_aircraft(engine, ac, status, message)
    if (status /= FP_OK) return
    m = size(alt_nodes)
    n = size(vel_nodes)
    p = size(dist_nodes)
    if (any(shape(w) /= [m, n, p]) .or. any(shape(iop) /= [m, n, p]) .or. any(shape(iflag) /= [m, n, p])) then
      call set_error(status, message, FP_ERR_SIZE, 'W, IOP, IFLAG: must be M x N x P'); return
    end if
    if (any([size(ipath), size(jpath), size(path_h), size(path_v), size(path_hp), size(path_weight), &
             size(upd_h), size(upd_v), size(upd_w), size(upd_path_h), size(upd_path_v), size(upd_hp), &
             size(upd_weight)] /= p) .or. p < 2) then
      call set_error(status, message, FP_ERR_SIZE, 'path arrays: must have P elements'); return
    end if
    if (any([size(seg_burn), size(seg_time), size(upd_burn), size(upd_time)] /= p - 1)) then
      call set_error(status, message, FP_ERR_SIZE, 'segment arrays: must have P - 1 elements'); return
    end if
    call build_problem(engine, ac, mode, ceiling, dep_alt, dep_vel, arr_alt, arr_vel, landing_weight, &
      alt_given, alt_nodes, vel_given, vel_nodes, wp_dist, wp_heading, wp_variation, wx_count, &
      wx_alt, wx_dir, wx_speed, wx_temp, climb_gradient, two_percent, dist_nodes, pb, status, message)
    if (status /= FP_OK) return

    allocate (cuts(NCUT, p))
    call run_dynamic_program(pb, landing_weight, w, iop, iflag, evals, n2pct, .false., cuts)
    if (w(1, 1, 1) > W_UNREACHABLE) then
      ! Run again, counting which constraints cut the paths, for the message.
      call run_dynamic_program(pb, landing_weight, w, iop, iflag, evals, n2pct, .true., cuts)
      status = FP_ERR_INFEASIBLE
      call infeasibility_message(pb, w, cuts, message)
      return
    end if
    call optimum_path(pb, iop, ipath, jpath)
    do k = 1, p
      path_h(k) = pb%h(ipath(k), k)
      path_v(k) = pb%v(jpath(k), k)
    end do
    call pressure_altitudes(pb, path_h, path_hp)
    wset = -1.0_dp
    call path_burn(pb, path_h, path_v, w(1, 1, 1), wset, seg_burn, path_weight, seg_time, status, message)
    if (status /= FP_OK) return
    if (w(1, 1, 1) > ac(IX_MTOW)) mtow_exceeded = 1

    ! Section 5: the updated path.
    if (.not. (ieee_is_nan(upd_h(1)) .and. ieee_is_nan(upd_v(1)))) then
      call set_error(status, message, FP_ERR_VALUE, &
        'updates: only the weight can be changed at the departure point (Section 5, step 3)'); return
    end if
    upd_path_h = path_h
    upd_path_v = path_v
    do k = 1, p
      if (.not. ieee_is_nan(upd_h(k))) upd_path_h(k) = upd_h(k)
      if (.not. ieee_is_nan(upd_v(k))) upd_path_v(k) = upd_v(k)
      wset(k) = -1.0_dp
      if (.not. ieee_is_nan(upd_w(k))) wset(k) = upd_w(k)
    end do
    do k = 1, p
      if (.not. (ieee_is_finite(upd_path_h(k)) .and. ieee_is_finite(upd_path_v(k)) .and. upd_path_v(k) > 0.0_dp)) then
        write (message, '(a,i0,a)') 'updates: node ', k, ': altitude and velocity must be finite, velocity positive'
        status = FP_ERR_VALUE; return
      end if
      if (.not. ieee_is_nan(upd_w(k)) .and. .not. (upd_w(k) > 0.0_dp .and. ieee_is_finite(upd_w(k)))) then
        write (message, '(a,i0,a)') 'updates: node ', k, ': weight must be a positive finite number'
        status = FP_ERR_VALUE; return
      end if
    end do
    call pressure_altitudes(pb, upd_path_h, upd_hp)
    call path_burn(pb, upd_path_h, upd_path_v, w(1, 1, 1), wset, upd_burn, upd_weight, upd_time, status, message)
  end subroutine plan

  !> Section 7 (Figure 7-2, 7.3): the restricted-move planner. The flight's inputs are those
  !> of `plan` and are checked by the same build_problem (the Section 4 matrix it builds is not
  !> used; altitude and velocity nodes are spread, alt_given = vel_given = 0). ridge holds the
  !> aircraft's constants for its reference trip (fp_ridge layout); they are scaled to this
  !> trip (its last waypoint) and to the plane, nk x np, the shape of node_h. constrained = 1
  !> applies Section 4.3's constraints (maximum fuel flow, smoothness, climb gradient).
  !> Out: node_h, node_v (nk,np), the density altitude and TAS of every node; id_dist(q), the
  !> distance of each diagonal, q = nk + np - 1; w (nk,np), the weights; move (nk,np), 1 for
  !> the I_k move, 2 for the I_p move; kpath, ppath (q), the optimum path; path_h, path_v,
  !> path_hp (q), its density altitude, TAS and pressure altitude; seg_burn, seg_time (q-1),
  !> its burns forward from W(1,1) (E.1.3 item 11); path_weight (q); moves, the plane's move
  !> count; evals, the fuel-burn calculations made; ridge_trip, the constants used.
  subroutine restricted_move_plan(engine, ac, ridge, mode, ceiling, dep_alt, dep_vel, arr_alt, arr_vel, &
      landing_weight, wp_dist, wp_heading, wp_variation, wx_count, wx_alt, wx_dir, wx_speed, wx_temp, &
      constrained, climb_gradient, node_h, node_v, id_dist, w, move, kpath, ppath, path_h, path_v, &
      path_hp, seg_burn, seg_time, path_weight, ridge_trip, moves, evals, mtow_exceeded, status, message)
    integer, intent(in) :: engine, mode, constrained
    real(dp), intent(in) :: ac(:), ridge(:)
    real(dp), intent(in) :: ceiling, dep_alt, dep_vel, arr_alt, arr_vel, landing_weight
    real(dp), intent(in) :: wp_dist(:), wp_heading(:), wp_variation(:)
    integer, intent(in) :: wx_count(:)
    real(dp), intent(in) :: wx_alt(:), wx_dir(:), wx_speed(:), wx_temp(:)
    real(dp), intent(in) :: climb_gradient
    real(dp), intent(inout) :: node_h(:, :), node_v(:, :), id_dist(:), w(:, :)
    integer, intent(inout) :: move(:, :), kpath(:), ppath(:)
    real(dp), intent(inout) :: path_h(:), path_v(:), path_hp(:), seg_burn(:), seg_time(:), path_weight(:)
    real(dp), intent(inout) :: ridge_trip(:)
    integer, intent(out) :: moves, mtow_exceeded
    integer(i8), intent(out) :: evals
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    type(problem) :: pb4, pb
    integer :: nk, np, q, k
    real(dp) :: alt2(2), vel2(2), trip, wset(size(id_dist))
    real(dp), allocatable :: d4(:)

    moves = 0
    evals = 0
    mtow_exceeded = 0
    call check_aircraft(engine, ac, status, message)
    if (status /= FP_OK) return
    call check_ridge(ridge, status, message)
    if (status /= FP_OK) return
    nk = size(node_h, 1)
    np = size(node_h, 2)
    q = nk + np - 1
    if (nk < 2 .or. np < 2 .or. nk > 99 .or. np > 99) then
      call set_error(status, message, FP_ERR_VALUE, 'plane: I_k and I_p must each run over 2 to 99 nodes'); return
    end if
    if (any(shape(node_v) /= [nk, np]) .or. any(shape(w) /= [nk, np]) .or. any(shape(move) /= [nk, np])) then
      call set_error(status, message, FP_ERR_SIZE, 'plane arrays: must all be nk x np'); return
    end if
    if (any([size(id_dist), size(kpath), size(ppath), size(path_h), size(path_v), size(path_hp), &
             size(path_weight)] /= q)) then
      call set_error(status, message, FP_ERR_SIZE, 'path arrays: must have nk + np - 1 elements'); return
    end if
    if (any([size(seg_burn), size(seg_time)] /= q - 1) .or. size(ridge_trip) /= NRIDGE) then
      call set_error(status, message, FP_ERR_SIZE, 'segment arrays: must have nk + np - 2 elements'); return
    end if

    ! The same checks of the flight as the Section 4 planner.
    allocate (d4(max(q, size(wp_dist))))
    call build_problem(engine, ac, mode, ceiling, dep_alt, dep_vel, arr_alt, arr_vel, landing_weight, &
      0, alt2, 0, vel2, wp_dist, wp_heading, wp_variation, wx_count, wx_alt, wx_dir, wx_speed, wx_temp, &
      climb_gradient, 0.0_dp, d4, pb4, status, message)
    if (status /= FP_OK) return

    trip = wp_dist(size(wp_dist))
    call diagonal_distances(trip, id_dist)
    call weather_problem(engine, ac, mode, wp_dist, wp_heading, wp_variation, wx_count, wx_alt, wx_dir, &
      wx_speed, wx_temp, id_dist, pb, status, message)
    if (status /= FP_OK) return
    call trip_constants(ridge, ceiling, trip, nk, np, ridge_trip)
    call plane_nodes(ridge_trip, trip, id_dist, dep_alt, dep_vel, arr_alt, arr_vel, node_h, node_v)
    moves = plane_move_count(nk, np)
    call run_restricted_move(pb, node_h, node_v, landing_weight, constrained /= 0, climb_gradient, w, move, evals)
    if (w(1, 1) > W_UNREACHABLE) then
      if (constrained /= 0) then
        call set_error(status, message, FP_ERR_INFEASIBLE, 'no restricted-move path satisfies the constraints ' &
          //'of Section 4.3 (maximum fuel flow, climb gradient, smoothness)')
      else
        call set_error(status, message, FP_ERR_INFEASIBLE, 'no restricted-move path has a positive ground speed')
      end if
      return
    end if
    call restricted_path(move, kpath, ppath)
    do k = 1, q
      path_h(k) = node_h(kpath(k), ppath(k))
      path_v(k) = node_v(kpath(k), ppath(k))
    end do
    call pressure_altitudes(pb, path_h, path_hp)
    wset = -1.0_dp
    call path_burn(pb, path_h, path_v, w(1, 1), wset, seg_burn, path_weight, seg_time, status, message)
    if (status /= FP_OK) return
    if (w(1, 1) > ac(IX_MTOW)) mtow_exceeded = 1
  end subroutine restricted_move_plan

  !> E.3.2 as a tool (fp_ridge's fit_ridge): the ridge constants of an aircraft from a
  !> handbook climb/cruise/descent table of a trip of trip_distance nmi, for a plane of
  !> plane x plane nodes and `points` distance indices. Out: ridge (NRIDGE constants), id (the
  !> rows' I_d), alt_fit, vel_fit (the fitted ridge at the rows) and the rms residuals.
  subroutine ridge_constants_fit(trip_distance, points, plane, dist, alt, vel, ridge, id, alt_fit, &
      vel_fit, alt_rms, vel_rms, status, message)
    real(dp), intent(in) :: trip_distance
    integer, intent(in) :: points, plane
    real(dp), intent(in) :: dist(:), alt(:), vel(:)
    real(dp), intent(inout) :: ridge(:), id(:), alt_fit(:), vel_fit(:)
    real(dp), intent(out) :: alt_rms, vel_rms
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    real(dp) :: rc(NRIDGE)
    alt_rms = 0.0_dp
    vel_rms = 0.0_dp
    if (size(ridge) /= NRIDGE) then
      call set_error(status, message, FP_ERR_SIZE, 'ridge constants: wrong array size'); return
    end if
    call fit_ridge(trip_distance, points, plane, dist, alt, vel, rc, id, alt_fit, vel_fit, alt_rms, &
      vel_rms, status, message)
    ridge = rc
  end subroutine ridge_constants_fit

  !> Section 4.3 step 5 along a path of density altitudes.
  pure subroutine pressure_altitudes(pb, h, hp)
    type(problem), intent(in) :: pb
    real(dp), intent(in) :: h(:)
    real(dp), intent(out) :: hp(:)
    integer :: k
    real(dp) :: temp, rho
    complex(dp) :: hwo, hwi
    do k = 1, size(h)
      call node_conditions(pb, k, h(k), temp, hp(k), rho, hwo, hwi)
    end do
  end subroutine pressure_altitudes
end module fuelplan_api
