!> The facade wrapped for Python by f90wrap, and nothing else: plain arrays and scalars in,
!> preallocated arrays, a status code and a message out. Every size is checked here, since
!> f2py does not; every value is checked by the module that owns it (fp_aircraft,
!> fp_fuel_burn, fp_flight, fp_ridge, fp_restricted_move, fp_path), and the planners are
!> fp_planner's. A flight's scalars come as one options array indexed by fp_flight's OPT_*
!> (names from flight_option_name), its waypoints, weather levels, updates and a plan's path
!> and counts as tables of named columns (table_column_name), so that new inputs extend an
!> array, not the signatures.
!> Each wrapper is marked f2py `threadsafe` (tools/generate_wrappers.py): the GIL is released
!> while the core runs, which keeps no state between calls.
module fuelplan_api
  use fp_kinds, only: dp
  use fp_status, only: MSG_LEN, FP_OK, FP_ERR_SIZE, FP_ERR_VALUE, FP_LAST, set_error, status_name
  use fp_aircraft, only: NAC, constant_name, constant_required, check_constants, PHASE_TAKEOFF, PHASE_CRUISE
  use fp_atmosphere, only: isa_density, density_a14, pressure_altitude_step5, check_temperatures
  use fp_fuel_burn, only: drag_multiplier_r1, drag_multiplier_r2, segment_burn, max_fuel_flow, check_segments
  use fp_problem, only: i8
  use fp_matrix, only: insert_distance_nodes, strictly_increasing
  use fp_flight, only: NOPT, option_name, NWP, NWX, NUPD, NCNT, TABLE_COUNTS, flight_column_count => table_column_count, &
    flight_column_name => table_column_name
  use fp_path, only: NPATH, path_column_name
  use fp_ridge, only: NRIDGE, fit_ridge
  use fp_planner, only: plan_section_4, plan_section_7, check_move_model
  use fp_physical, only: physical_density, density_altitude_of, route_weather, mach_number, &
    calibrated_airspeed, check_profiles, altimeter_pressure_altitude, wind_on_course, &
    check_temperatures_c, check_altimeter, isa_temperature_k, KELVIN
  use fp_dynamic_program, only: NCONTROL
  implicit none
  private

  !> The path table's number in table_name (after fp_flight's TABLE_WAYPOINTS .. TABLE_COUNTS).
  integer, parameter :: TABLE_PATH = TABLE_COUNTS + 1

  ! i8 is public so that the generated wrapper, which uses this module whole, sees the kind.
  public :: i8
  public :: aircraft_size, aircraft_constant_name, aircraft_constant_required, check_aircraft, &
    status_last, status_code_name, flight_option_count, flight_option_name, control_size, &
    fuel_burn, fuel_flow_limit, density_isa, density_actual, pressure_altitude, plan, &
    restricted_move_plan, ridge_constants_fit, move_model_check, table_count, table_name, table_column_count, &
    table_column_name
  ! Issue 11 (the B767 and the fitted turbojet): the block at the end of this file.
  public :: aircraft_derive, level_performance, tas_for_mach, jet_ceiling, turbojet_constants_fit, path_speeds
  ! Issue 12 (the standard procedures of Franco et al.): the block at the end of this file.
  public :: procedure_columns, procedure_results, procedure_speeds, procedure_point, procedure_climb, &
    procedure_climb_optimize, &
    procedure_climb_optimum, procedure_descent, procedure_descent_optimize, procedure_descent_optimum, &
    procedure_cruise, procedure_cruise_optimum, procedure_cruise_dp
  public :: energy_state, energy_state_size, energy_state_name  ! issue 10 (block at the end)

  ! Issue 17 (the physical mode): the block at the end of this file.
  public :: physical_air, physical_route_weather, airspeeds, field_pressure_altitude, isa_temperature, &
    distance_nodes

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

  !> Check an aircraft's constants (fp_aircraft's check_constants).
  subroutine check_aircraft(engine, ac, status, message)
    integer, intent(in) :: engine
    real(dp), intent(in) :: ac(:)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    call check_constants(engine, ac, status, message)
  end subroutine check_aircraft

  !> The highest status code (fp_status); the codes are 0..status_last().
  integer function status_last()
    status_last = FP_LAST
  end function status_last

  !> The name of status code `code` (FP_OK, FP_ERR_...), blank outside 0..status_last().
  subroutine status_code_name(code, name)
    integer, intent(in) :: code
    character(len=32), intent(out) :: name
    name = status_name(code)
  end subroutine status_code_name

  !> NCONTROL, the length of the control array of `plan` (fp_dynamic_program's CTL_*).
  integer function control_size()
    control_size = NCONTROL
  end function control_size

  !> NOPT, the length of a flight's options array (fp_flight).
  integer function flight_option_count()
    flight_option_count = NOPT
  end function flight_option_count

  !> The name of option idx (1..NOPT), blank outside.
  subroutine flight_option_name(idx, name)
    integer, intent(in) :: idx
    character(len=32), intent(out) :: name
    name = option_name(idx)
  end subroutine flight_option_name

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
    integer :: i
    call check_constants(engine, ac, status, message)
    if (status /= FP_OK) return
    call check_segments(h1, h2, v1, v2, t, w, rho, burn, flap, fps_per_kt, ke_fps_per_kt, ke_g, status, message)
    if (status /= FP_OK) return
    r1 = drag_multiplier_r1(flap, gear_down /= 0, ac)
    r2 = drag_multiplier_r2(flap, ac)
    do i = 1, size(burn)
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
    call check_temperatures(temp_f, status, message)
    if (status /= FP_OK) return
    do i = 1, size(rho)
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

  !> Sections 3 to 5 in one call (fp_planner's plan_section_4): check the flight, build the
  !> matrix (4.2), run the dynamic program (4.3 steps 1-3), take the optimum path (step 4) and
  !> its pressure altitudes (step 5), burn it forward from W(1,1,1) (E.1.3 item 11), and fly the
  !> updated path of Section 5 (E.1.3 item 12). A flight crosses as named-column tables
  !> (names: flight_option_name, table_column_name): opt(NOPT), its scalars by fp_flight's
  !> OPT_*; waypoints (nwp, WPT_*); wx_count (nwp), each waypoint's weather levels, rows of
  !> weather (sum(wx_count), WX_*); updates (P, UPDATE_*), the user's density altitude, speed and
  !> weight at a node, NaN where none is given (row 1's weight: a new departure weight).
  !> alt_nodes (M) and vel_nodes (N) are read when the options altitude_given /
  !> velocity_given are 1, else filled. The mode (1982, report, physical) is the option mode;
  !> the physical mode reads the waypoints' leg bands and hemispheric remainders (F-45..F-47).
  !> Out, allocated by the caller: dist_nodes (P); w, iop, iflag (M,N,P); nodes (2,P), the
  !> optimum path's altitude and velocity indices; path and upd_path (P, NPATH), the optimum
  !> and the updated path by fp_path's PATH_COL_* (segment k's burn and time in row k, row P's
  !> unused); counts (NCNT, int64) by fp_flight's CNT_*. control (NCONTROL, int64) lets the
  !> caller follow and stop a long solve from another thread while this one runs without the
  !> GIL: the core writes the stages done and in all (CTL_STAGE, CTL_STAGES) and stops at the
  !> next state when the caller sets CTL_CANCEL non-zero, returning FP_ERR_CANCELLED.
  subroutine plan(engine, ac, opt, alt_nodes, vel_nodes, waypoints, wx_count, weather, updates, dist_nodes, &
      w, iop, iflag, nodes, path, upd_path, control, counts, status, message)
    integer, intent(in) :: engine
    real(dp), intent(in) :: ac(:), opt(:)
    real(dp), intent(inout) :: alt_nodes(:), vel_nodes(:)
    real(dp), intent(in) :: waypoints(:, :), weather(:, :), updates(:, :)
    integer, intent(in) :: wx_count(:)
    real(dp), intent(inout) :: dist_nodes(:)
    real(dp), intent(inout) :: w(:, :, :)
    integer, intent(inout) :: iop(:, :, :), iflag(:, :, :), nodes(:, :)
    real(dp), intent(inout) :: path(:, :), upd_path(:, :)
    integer(i8), intent(inout) :: control(:), counts(:)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    integer :: m, n, p

    status = FP_OK
    message = ''
    m = size(alt_nodes)
    n = size(vel_nodes)
    p = size(dist_nodes)
    if (size(counts) /= NCNT) then
      call set_error(status, message, FP_ERR_SIZE, 'counts: wrong array size'); return
    end if
    counts = 0
    if (size(ac) /= NAC) then
      call set_error(status, message, FP_ERR_SIZE, 'aircraft constants: wrong array size'); return
    end if
    if (size(opt) /= NOPT) then
      call set_error(status, message, FP_ERR_SIZE, 'options: wrong array size'); return
    end if
    call flight_tables(waypoints, wx_count, weather, status, message)
    if (status /= FP_OK) return
    if (any(shape(w) /= [m, n, p]) .or. any(shape(iop) /= [m, n, p]) .or. any(shape(iflag) /= [m, n, p])) then
      call set_error(status, message, FP_ERR_SIZE, 'W, IOP, IFLAG: must be M x N x P'); return
    end if
    if (p < 2 .or. any(shape(updates) /= [p, NUPD]) .or. any(shape(nodes) /= [2, p]) &
        .or. any(shape(path) /= [p, NPATH]) .or. any(shape(upd_path) /= [p, NPATH])) then
      call set_error(status, message, FP_ERR_SIZE, 'updates, nodes, path tables: must have P rows (nodes: 2 x P)')
      return
    end if
    if (size(control) /= NCONTROL) then
      call set_error(status, message, FP_ERR_SIZE, 'control: wrong array size'); return
    end if
    call plan_section_4(engine, ac, opt, alt_nodes, vel_nodes, waypoints, wx_count, weather, updates, &
      dist_nodes, w, iop, iflag, nodes, path, upd_path, counts, status, message, control=control)
  end subroutine plan

  !> The flight tables' shapes: waypoints (nwp, NWP), wx_count (nwp), weather (sum, NWX).
  pure subroutine flight_tables(waypoints, wx_count, weather, status, message)
    real(dp), intent(in) :: waypoints(:, :), weather(:, :)
    integer, intent(in) :: wx_count(:)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    status = FP_OK
    message = ''
    if (size(waypoints, 2) /= NWP .or. size(wx_count) /= size(waypoints, 1)) then
      call set_error(status, message, FP_ERR_SIZE, 'waypoints: table of the wrong shape (nwp x NWP, wx_count nwp)')
    else if (size(weather, 2) /= NWX) then
      call set_error(status, message, FP_ERR_SIZE, 'weather: table of the wrong shape (levels x NWX)')
    end if
  end subroutine flight_tables

  !> The number of tables whose columns are named (table_column_count / table_column_name):
  !> 1 waypoints, 2 weather, 3 updates, 4 counts (fp_flight's TABLE_*), 5 path (fp_path).
  integer function table_count()
    table_count = TABLE_PATH
  end function table_count

  !> The name of table `table` (1..table_count()), blank outside.
  subroutine table_name(table, name)
    integer, intent(in) :: table
    character(len=32), intent(out) :: name
    character(len=32), parameter :: names(TABLE_PATH) = [character(len=32) :: 'waypoints', 'weather', &
      'updates', 'counts', 'path']
    name = ''
    if (table >= 1 .and. table <= TABLE_PATH) name = names(table)
  end subroutine table_name

  !> The number of columns of table `table`, 0 outside.
  integer function table_column_count(table)
    integer, intent(in) :: table
    if (table == TABLE_PATH) then
      table_column_count = NPATH
    else
      table_column_count = flight_column_count(table)
    end if
  end function table_column_count

  !> The name of column idx of table `table`, blank outside.
  subroutine table_column_name(table, idx, name)
    integer, intent(in) :: table, idx
    character(len=32), intent(out) :: name
    if (table == TABLE_PATH) then
      name = path_column_name(idx)
    else
      name = flight_column_name(table, idx)
    end if
  end subroutine table_column_name

  !> Section 7 (Figure 7-2, 7.3): the restricted-move planner (fp_planner's plan_section_7).
  !> The flight's options and tables are those of `plan` (its waypoints' limit columns are not
  !> read) and are checked by the same build_problem (the
  !> Section 4 matrix it builds is not used; altitude and velocity nodes are spread). ridge
  !> holds the aircraft's constants for its reference trip (fp_ridge layout); they are scaled
  !> to this trip (its last waypoint) and to the plane, nk x np, the shape of node_h. The option
  !> constrained = 1 applies Section 4.3's constraints (maximum fuel flow, smoothness, climb
  !> gradient). Out: node_h, node_v (nk,np), the density altitude and TAS of every node;
  !> id_dist(q), the distance of each diagonal, q = nk + np - 1; w (nk,np), the weights; move
  !> (nk,np), 1 for the I_k move, 2 for the I_p move; nodes (2,q), the optimum path's I_k
  !> and I_p; path (q, NPATH), its table as plan's (burns forward from W(1,1), E.1.3 item 11);
  !> moves, the plane's move count; counts (NCNT), the fuel-burn calculations made and
  !> mtow_exceeded (no 2% rule: 0); ridge_trip, the constants used.
  subroutine restricted_move_plan(engine, ac, ridge, opt, waypoints, wx_count, weather, node_h, node_v, &
      id_dist, w, move, nodes, path, ridge_trip, moves, counts, status, message)
    integer, intent(in) :: engine
    real(dp), intent(in) :: ac(:), ridge(:), opt(:)
    real(dp), intent(in) :: waypoints(:, :), weather(:, :)
    integer, intent(in) :: wx_count(:)
    real(dp), intent(inout) :: node_h(:, :), node_v(:, :), id_dist(:), w(:, :)
    integer, intent(inout) :: move(:, :), nodes(:, :)
    real(dp), intent(inout) :: path(:, :)
    real(dp), intent(inout) :: ridge_trip(:)
    integer, intent(out) :: moves
    integer(i8), intent(inout) :: counts(:)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    integer :: nk, np, q

    moves = 0
    status = FP_OK
    message = ''
    if (size(counts) /= NCNT) then
      call set_error(status, message, FP_ERR_SIZE, 'counts: wrong array size'); return
    end if
    counts = 0
    nk = size(node_h, 1)
    np = size(node_h, 2)
    q = nk + np - 1
    if (size(ac) /= NAC) then
      call set_error(status, message, FP_ERR_SIZE, 'aircraft constants: wrong array size'); return
    end if
    if (size(ridge) /= NRIDGE) then
      call set_error(status, message, FP_ERR_SIZE, 'ridge constants: wrong array size'); return
    end if
    if (size(opt) /= NOPT) then
      call set_error(status, message, FP_ERR_SIZE, 'options: wrong array size'); return
    end if
    if (any(shape(node_v) /= [nk, np]) .or. any(shape(w) /= [nk, np]) .or. any(shape(move) /= [nk, np])) then
      call set_error(status, message, FP_ERR_SIZE, 'plane arrays: must all be nk x np'); return
    end if
    call flight_tables(waypoints, wx_count, weather, status, message)
    if (status /= FP_OK) return
    if (size(id_dist) /= q .or. any(shape(nodes) /= [2, q]) .or. any(shape(path) /= [q, NPATH])) then
      call set_error(status, message, FP_ERR_SIZE, 'path tables: must have nk + np - 1 rows (nodes: 2 rows)'); return
    end if
    if (size(ridge_trip) /= NRIDGE) then
      call set_error(status, message, FP_ERR_SIZE, 'ridge_trip: wrong array size'); return
    end if
    call plan_section_7(engine, ac, ridge, opt, waypoints, wx_count, weather, node_h, node_v, id_dist, w, &
      move, nodes, path, ridge_trip, moves, counts, status, message)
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

  !> The check of issue 16: the dynamic program's optimised loop against the move model on
  !> every move of a flight (fp_planner's check_move_model; inputs as `plan`'s). compared, the
  !> moves with a positive ground speed in both; mismatched_ok, the moves where only one of
  !> them has one; max_burn_diff (lb), max_burn_rel and max_time_diff (s), the largest
  !> differences of the burn and the time.
  subroutine move_model_check(engine, ac, opt, alt_nodes, vel_nodes, waypoints, wx_count, weather, dist_nodes, &
      compared, mismatched_ok, max_burn_diff, max_burn_rel, max_time_diff, status, message)
    integer, intent(in) :: engine
    real(dp), intent(in) :: ac(:), opt(:)
    real(dp), intent(inout) :: alt_nodes(:), vel_nodes(:)
    real(dp), intent(in) :: waypoints(:, :), weather(:, :)
    integer, intent(in) :: wx_count(:)
    real(dp), intent(inout) :: dist_nodes(:)
    integer(i8), intent(out) :: compared, mismatched_ok
    real(dp), intent(out) :: max_burn_diff, max_burn_rel, max_time_diff
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    compared = 0
    mismatched_ok = 0
    max_burn_diff = 0.0_dp
    max_burn_rel = 0.0_dp
    max_time_diff = 0.0_dp
    status = FP_OK
    message = ''
    if (size(ac) /= NAC .or. size(opt) /= NOPT) then
      call set_error(status, message, FP_ERR_SIZE, 'aircraft constants, options: wrong array size'); return
    end if
    call flight_tables(waypoints, wx_count, weather, status, message)
    if (status /= FP_OK) return
    call check_move_model(engine, ac, opt, alt_nodes, vel_nodes, waypoints, wx_count, weather, dist_nodes, &
      compared, mismatched_ok, max_burn_diff, max_burn_rel, max_time_diff, status, message)
  end subroutine move_model_check

  ! ---------------------------------------------------------------------------------------
  ! Issue 11: the B767-300ER of Franco et al. (the polar jet, fortran/jet_model.f90), the
  ! level-flight performance table (fortran/performance.f90) and the turbojet form fitted to
  ! the B767 (fortran/turbojet_fit.f90). Sizes checked here, values by the modules.
  ! ---------------------------------------------------------------------------------------

  !> fp_jet_model's derive_polar_jet: an aircraft's derived constants, in place, before
  !> check_aircraft (the polar jet's SW and VNE; nothing for the other forms).
  subroutine aircraft_derive(engine, ac, status, message)
    use fp_jet_model, only: derive_polar_jet
    integer, intent(in) :: engine
    real(dp), intent(inout) :: ac(:)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    if (size(ac) /= NAC) then
      call set_error(status, message, FP_ERR_SIZE, 'aircraft constants: wrong array size'); return
    end if
    call derive_polar_jet(engine, ac, status, message)
  end subroutine aircraft_derive

  !> fp_performance's performance_table: level flight at ISA at the points (h(i) ft, v(i) kt
  !> TAS), weight w (lb): fuel flow (lb/h), drag (lbf), maximum thrust (lbf) and fuel flow
  !> (lb/h), Mach, CAS (kt), C_L, limit (0 within, 1 above the maximum thrust, 2 beyond
  !> VMO/MMO/HMAX); fps_per_kt the knot of the report's forms (F-01).
  subroutine level_performance(engine, ac, h, v, w, fps_per_kt, flow, drag, thrust_max, flow_max, mach, &
      cas, cl, limit, status, message)
    use fp_performance, only: performance_table
    integer, intent(in) :: engine
    real(dp), intent(in) :: ac(:), h(:), v(:)
    real(dp), intent(in) :: w, fps_per_kt
    real(dp), intent(inout) :: flow(:), drag(:), thrust_max(:), flow_max(:), mach(:), cas(:), cl(:)
    integer, intent(inout) :: limit(:)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    call check_aircraft(engine, ac, status, message)
    if (status /= FP_OK) return
    if (any([size(v), size(flow), size(drag), size(thrust_max), size(flow_max), size(mach), size(cas), &
             size(cl), size(limit)] /= size(h))) then
      call set_error(status, message, FP_ERR_SIZE, 'performance: arrays of different sizes'); return
    end if
    call performance_table(engine, ac, h, v, w, fps_per_kt, flow, drag, thrust_max, flow_max, mach, cas, cl, &
      limit, status, message)
  end subroutine level_performance

  !> fp_performance's tas_of_mach: true airspeed (kt) of Mach numbers at ISA altitudes (ft).
  subroutine tas_for_mach(h, mach, v, status, message)
    use fp_performance, only: tas_of_mach
    real(dp), intent(in) :: h(:), mach(:)
    real(dp), intent(inout) :: v(:)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    if (size(mach) /= size(h) .or. size(v) /= size(h)) then
      call set_error(status, message, FP_ERR_SIZE, 'tas_for_mach: arrays of different sizes'); return
    end if
    call tas_of_mach(h, mach, v, status, message)
  end subroutine tas_for_mach

  !> fp_jet_model's jet_thrust_ceiling: the polar jet's thrust ceiling (ft, ISA) at weight w
  !> (lb) with the residual climb roc_fpm (ft/min).
  subroutine jet_ceiling(engine, ac, w, roc_fpm, ceiling_ft, status, message)
    use fp_jet_model, only: jet_thrust_ceiling
    integer, intent(in) :: engine
    real(dp), intent(in) :: ac(:)
    real(dp), intent(in) :: w, roc_fpm
    real(dp), intent(out) :: ceiling_ft
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    ceiling_ft = 0.0_dp
    call check_aircraft(engine, ac, status, message)
    if (status /= FP_OK) return
    call jet_thrust_ceiling(engine, ac, w, roc_fpm, ceiling_ft, status, message)
  end subroutine jet_ceiling

  !> fp_turbojet_fit's fit_turbojet: the report's turbojet constants acm (NAC) fitted to the
  !> polar jet ac over hgrid (ft) x mgrid x wgrid (lb), C_L at most cl_max; sched(5) the
  !> maximum-flow rows' speeds (takeoff Mach; climb CAS kt, Mach; cruise CAS kt, Mach).
  !> Per point (h fastest, then Mach, then weight): used, v_kt, cl, ref_flow and fit_flow
  !> (lb/h); a_sd (%), lam_sd(2) (%), npts.
  subroutine turbojet_constants_fit(engine, ac, hgrid, mgrid, wgrid, cl_max, sched, acm, used, v_kt, cl, &
      ref_flow, fit_flow, a_sd, lam_sd, npts, status, message)
    use fp_turbojet_fit, only: fit_turbojet, check_fit_inputs
    integer, intent(in) :: engine
    real(dp), intent(in) :: ac(:), hgrid(:), mgrid(:), wgrid(:), sched(:)
    real(dp), intent(in) :: cl_max
    real(dp), intent(inout) :: acm(:), v_kt(:), cl(:), ref_flow(:), fit_flow(:), lam_sd(:)
    integer, intent(inout) :: used(:)
    real(dp), intent(out) :: a_sd
    integer, intent(out) :: npts, status
    character(len=MSG_LEN), intent(out) :: message
    real(dp) :: acm_(NAC), lam(2)
    a_sd = 0.0_dp
    npts = 0
    call check_aircraft(engine, ac, status, message)
    if (status /= FP_OK) return
    if (size(acm) /= NAC .or. size(lam_sd) /= 2) then
      call set_error(status, message, FP_ERR_SIZE, 'turbojet fit: acm must have NAC, lam_sd 2 elements'); return
    end if
    call check_fit_inputs(engine, cl_max, sched, status, message)
    if (status /= FP_OK) return
    call fit_turbojet(ac, hgrid, mgrid, wgrid, cl_max, sched, acm_, used, v_kt, cl, ref_flow, fit_flow, &
      a_sd, lam, npts, status, message)
    acm = acm_
    lam_sd = lam
  end subroutine turbojet_constants_fit

  !> fp_performance's path_mach_cas: Mach and CAS (kt) at path nodes of pressure altitude hp
  !> (ft, step 5) and TAS v (kt).
  subroutine path_speeds(hp, v, mach, cas, status, message)
    use fp_performance, only: path_mach_cas
    real(dp), intent(in) :: hp(:), v(:)
    real(dp), intent(inout) :: mach(:), cas(:)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    status = FP_OK
    message = ''
    if (any([size(v), size(mach), size(cas)] /= size(hp))) then
      call set_error(status, message, FP_ERR_SIZE, 'path_speeds: arrays of different sizes'); return
    end if
    call path_mach_cas(hp, v, mach, cas)
  end subroutine path_speeds

  ! ---------------------------------------------------------------------------------------
  ! Issue 12: the standard procedures of Franco, Valenzuela and Rivas and their optima
  ! (fortran/procedures.f90), for the polar jet and the report's turboprop (F-105); SI throughout: weights N, altitudes m,
  ! speeds m/s (CAS where named cas, else TAS), distances m, times s. A profile prof is
  ! (rows, procedure_columns()): t, x, h, V, m, gamma, rating, Mach, CAS; np rows are filled.
  ! res has procedure_results() entries, named in fortran/procedures.f90 for each routine.
  ! ---------------------------------------------------------------------------------------

  !> The number of columns of a procedure profile.
  integer function procedure_columns()
    use fp_procedures, only: NCOL
    procedure_columns = NCOL
  end function procedure_columns

  !> The length of a procedure result array.
  integer function procedure_results()
    use fp_procedures, only: NRES
    procedure_results = NRES
  end function procedure_results

  !> Speeds of law (1 constant CAS, 2 constant Mach) of value (CAS m/s, or Mach) at altitudes
  !> h (m): TAS (m/s), CAS (m/s) and Mach.
  subroutine procedure_speeds(law, value, h, tas, cas, mach, status, message)
    use fp_jet_model, only: isa, speed_of_sound, cas_from_tas
    use fp_procedures, only: law_speed
    integer, intent(in) :: law
    real(dp), intent(in) :: value, h(:)
    real(dp), intent(inout) :: tas(:), cas(:), mach(:)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    real(dp) :: temp, p, rho
    integer :: i
    status = FP_OK
    message = ''
    if (any([size(tas), size(cas), size(mach)] /= size(h))) then
      call set_error(status, message, FP_ERR_SIZE, 'speeds: arrays of different sizes'); return
    end if
    if (law /= 1 .and. law /= 2) then
      call set_error(status, message, FP_ERR_VALUE, 'law: 1 (constant CAS) or 2 (constant Mach)'); return
    end if
    if (.not. (value > 0.0_dp)) then
      call set_error(status, message, FP_ERR_VALUE, 'speed: must be positive'); return
    end if
    do i = 1, size(h)
      if (.not. (h(i) >= 0.0_dp .and. h(i) <= 20000.0_dp)) then
        call set_error(status, message, FP_ERR_VALUE, 'altitude: must be 0 to 20,000 m (the ISA)'); return
      end if
      call isa(h(i), temp, p, rho)
      tas(i) = law_speed(law, value, h(i))
      cas(i) = cas_from_tas(tas(i), p, temp)
      mach(i) = tas(i) / speed_of_sound(temp)
    end do
  end subroutine procedure_speeds

  !> The checks every procedure shares: a polar jet or a report turboprop (F-109), sizes, a positive weight, altitudes in the
  !> ISA's 0 to 20 km.
  subroutine procedure_check(engine, ac, w, alts, prof, res, status, message)
    use fp_aircraft, only: ENGINE_POLAR_JET, ENGINE_TURBOPROP
    use fp_status, only: FP_ERR_AIRCRAFT
    use fp_procedures, only: NCOL, NRES
    integer, intent(in) :: engine
    real(dp), intent(in) :: ac(:), w, alts(:), prof(:, :), res(:)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    call check_aircraft(engine, ac, status, message)
    if (status /= FP_OK) return
    ! FIDELITY F-109: the polar jet, and the report's turboprop through F-105's maximum thrust;
    ! the turbojet and piston forms have no maximum-thrust law derived
    if (engine /= ENGINE_POLAR_JET .and. engine /= ENGINE_TURBOPROP) then
      call set_error(status, message, FP_ERR_AIRCRAFT, 'engine: the procedures need a maximum thrust T_M(V, h): &
        &the polar jet, or the report''s turboprop (F-105); none is derived for the turbojet or piston form'); return
    end if
    if (size(prof, 2) /= NCOL .or. size(res) /= NRES) then
      call set_error(status, message, FP_ERR_SIZE, 'procedure arrays: prof needs procedure_columns() columns, &
        &res procedure_results() entries'); return
    end if
    if (.not. (w > 0.0_dp .and. w < 1.0e8_dp)) then
      call set_error(status, message, FP_ERR_VALUE, 'weight: must be a positive weight in N'); return
    end if
    if (any(.not. (alts >= 0.0_dp .and. alts <= 20000.0_dp))) then
      call set_error(status, message, FP_ERR_VALUE, 'altitude: must be 0 to 20,000 m (the ISA)'); return
    end if
  end subroutine procedure_check

  !> The procedures' model at points (FIDELITY F-105, F-106): at ISA altitudes h (m), TAS v
  !> (m/s), weight w (N) and rating: the thrust pi T_M (N), drag (N), fuel flow at that thrust
  !> (kg/s) and the maximum thrust T_M (N); also the flow (kg/s) at the given thrusts fn (N).
  subroutine procedure_point(engine, ac, w, h, v, rating, fn, thrust, drag, flow, tmax, flow_at, status, message)
    use fp_jet_model, only: G0
    use fp_procedures, only: forces, fuel_flow, NCOL, NRES
    integer, intent(in) :: engine
    real(dp), intent(in) :: ac(:), w, h(:), v(:), rating, fn(:)
    real(dp), intent(inout) :: thrust(:), drag(:), flow(:), tmax(:), flow_at(:)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    real(dp) :: dummy(0, NCOL), r(NRES), c
    integer :: i
    logical :: ok
    call procedure_check(engine, ac, w, h, dummy, r, status, message)
    if (status /= FP_OK) return
    if (any([size(v), size(fn), size(thrust), size(drag), size(flow), size(tmax), size(flow_at)] /= size(h))) then
      call set_error(status, message, FP_ERR_SIZE, 'procedure_point: arrays of different sizes'); return
    end if
    if (.not. (rating >= 0.0_dp .and. rating <= 1.0_dp)) then
      call set_error(status, message, FP_ERR_VALUE, 'rating: the thrust fraction pi must be in [0, 1]'); return
    end if
    do i = 1, size(h)
      if (.not. (v(i) > 0.0_dp .and. fn(i) >= 0.0_dp)) then
        call set_error(status, message, FP_ERR_VALUE, 'speed, thrust: need v > 0 m/s and fn >= 0 N'); return
      end if
      call forces(engine, ac, h(i), v(i), w / G0, rating, thrust(i), drag(i), c, tmax(i), ok, flow(i))
      if (.not. ok) then
        call set_error(status, message, FP_ERR_VALUE, 'speed: beyond the procedures'' Mach limit 0.98'); return
      end if
      flow_at(i) = fuel_flow(engine, ac, h(i), v(i), fn(i), c)
    end do
  end subroutine procedure_point

  !> Initial and final TAS (m/s) of a climb (CAS cas_i at h_i, Mach mach_f at h_f) or of a
  !> descent (Mach mach_i at h_i, CAS cas_f at h_f).
  subroutine end_speeds(descent, h_i, s_i, h_f, s_f, v_i, v_f, status, message)
    use fp_procedures, only: law_speed, LAW_CAS, LAW_MACH
    logical, intent(in) :: descent
    real(dp), intent(in) :: h_i, s_i, h_f, s_f
    real(dp), intent(out) :: v_i, v_f
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    status = FP_OK
    message = ''
    v_i = 0.0_dp
    v_f = 0.0_dp
    if (.not. (s_i > 0.0_dp .and. s_f > 0.0_dp)) then
      call set_error(status, message, FP_ERR_VALUE, 'end speeds: must be positive'); return
    end if
    if (descent) then
      if (.not. (h_i > h_f .and. s_i < 1.0_dp)) then
        call set_error(status, message, FP_ERR_VALUE, 'descent: h_i must be above h_f, mach_i below 1'); return
      end if
      v_i = law_speed(LAW_MACH, s_i, h_i)
      v_f = law_speed(LAW_CAS, s_f, h_f)
    else
      if (.not. (h_f > h_i .and. s_f < 1.0_dp)) then
        call set_error(status, message, FP_ERR_VALUE, 'climb: h_f must be above h_i, mach_f below 1'); return
      end if
      v_i = law_speed(LAW_CAS, s_i, h_i)
      v_f = law_speed(LAW_MACH, s_f, h_f)
    end if
  end subroutine end_speeds

  !> Section 4.1's CAS/Mach climb at weight w_i (N) and rating (0 < rating <= 1) from CAS cas_i
  !> at h_i to Mach mach_f at h_f, on the schedule cas_c (m/s CAS), mach_c. res: fuel (kg), time
  !> (s), range (m), transition altitude (m), final mass (kg).
  subroutine procedure_climb(engine, ac, w_i, h_i, cas_i, h_f, mach_f, rating, cas_c, mach_c, prof, np, res, &
      status, message)
    use fp_jet_model, only: G0
    use fp_procedures, only: climb_procedure
    integer, intent(in) :: engine
    real(dp), intent(in) :: ac(:), w_i, h_i, cas_i, h_f, mach_f, rating, cas_c, mach_c
    real(dp), intent(inout) :: prof(:, :), res(:)
    integer, intent(out) :: np, status
    character(len=MSG_LEN), intent(out) :: message
    real(dp) :: v_i, v_f
    np = 0
    call procedure_check(engine, ac, w_i, [h_i, h_f], prof, res, status, message)
    if (status == FP_OK) call end_speeds(.false., h_i, cas_i, h_f, mach_f, v_i, v_f, status, message)
    if (status == FP_OK) call check_rating(rating, status, message)
    if (status /= FP_OK) return
    if (.not. (cas_c > 0.0_dp .and. mach_c > 0.0_dp .and. mach_c < 1.0_dp)) then
      call set_error(status, message, FP_ERR_VALUE, 'cas_c, mach_c: must be positive, mach_c below 1'); return
    end if
    call climb_procedure(engine, ac, w_i / G0, h_i, v_i, h_f, v_f, rating, cas_c, mach_c, prof, np, res, status, message)
  end subroutine procedure_climb

  subroutine check_rating(rating, status, message)
    real(dp), intent(in) :: rating
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    status = FP_OK
    message = ''
    if (.not. (rating > 0.0_dp .and. rating <= 1.0_dp)) then
      call set_error(status, message, FP_ERR_VALUE, 'rating: the thrust fraction pi must be in (0, 1]')
    end if
  end subroutine check_rating

  !> (7)-(8): the CAS/Mach schedule of least fuel with cas_lo <= CAS_c <= cas_hi (m/s) and
  !> mach_lo <= M_c <= mach_hi (FIDELITY F-90). res: fuel (kg), CAS_c* (m/s), M_c*, evaluations.
  subroutine procedure_climb_optimize(engine, ac, w_i, h_i, cas_i, h_f, mach_f, rating, cas_lo, cas_hi, &
      mach_lo, mach_hi, res, status, message)
    use fp_jet_model, only: G0
    use fp_procedures, only: climb_optimize, NCOL
    integer, intent(in) :: engine
    real(dp), intent(in) :: ac(:), w_i, h_i, cas_i, h_f, mach_f, rating, cas_lo, cas_hi, mach_lo, mach_hi
    real(dp), intent(inout) :: res(:)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    real(dp) :: v_i, v_f, dummy(0, NCOL)
    call procedure_check(engine, ac, w_i, [h_i, h_f], dummy, res, status, message)
    if (status == FP_OK) call end_speeds(.false., h_i, cas_i, h_f, mach_f, v_i, v_f, status, message)
    if (status == FP_OK) call check_rating(rating, status, message)
    if (status /= FP_OK) return
    if (.not. (mach_hi < 1.0_dp)) then
      call set_error(status, message, FP_ERR_VALUE, 'mach_hi: must be below 1'); return
    end if
    call climb_optimize(engine, ac, w_i / G0, h_i, v_i, h_f, v_f, rating, cas_lo, cas_hi, mach_lo, mach_hi, res, &
      status, message)
  end subroutine procedure_climb_optimize

  !> The minimum-fuel climb at the rating by the energy state (F-92). res: fuel (kg), time (s),
  !> range (m), 1 if h*(E) is monotone, its largest backward step (m), h*(E_f) (m), final mass.
  subroutine procedure_climb_optimum(engine, ac, w_i, h_i, cas_i, h_f, mach_f, rating, prof, np, res, &
      status, message)
    use fp_jet_model, only: G0
    use fp_procedures, only: climb_energy_state
    integer, intent(in) :: engine
    real(dp), intent(in) :: ac(:), w_i, h_i, cas_i, h_f, mach_f, rating
    real(dp), intent(inout) :: prof(:, :), res(:)
    integer, intent(out) :: np, status
    character(len=MSG_LEN), intent(out) :: message
    real(dp) :: v_i, v_f
    np = 0
    call procedure_check(engine, ac, w_i, [h_i, h_f], prof, res, status, message)
    if (status == FP_OK) call end_speeds(.false., h_i, cas_i, h_f, mach_f, v_i, v_f, status, message)
    if (status == FP_OK) call check_rating(rating, status, message)
    if (status /= FP_OK) return
    call climb_energy_state(engine, ac, w_i / G0, h_i, v_i, h_f, v_f, rating, prof, np, res, status, message)
  end subroutine procedure_climb_optimum

  !> Section 4.3's constant-CAS unpowered descent at weight w (N) from Mach mach_i at h_i to
  !> CAS cas_f at h_f with CAS cas_d (m/s). res: range (m), time (s).
  subroutine procedure_descent(engine, ac, w, h_i, mach_i, h_f, cas_f, cas_d, prof, np, res, status, message)
    use fp_jet_model, only: G0
    use fp_procedures, only: descent_procedure
    integer, intent(in) :: engine
    real(dp), intent(in) :: ac(:), w, h_i, mach_i, h_f, cas_f, cas_d
    real(dp), intent(inout) :: prof(:, :), res(:)
    integer, intent(out) :: np, status
    character(len=MSG_LEN), intent(out) :: message
    real(dp) :: v_i, v_f
    np = 0
    call procedure_check(engine, ac, w, [h_i, h_f], prof, res, status, message)
    if (status == FP_OK) call end_speeds(.true., h_i, mach_i, h_f, cas_f, v_i, v_f, status, message)
    if (status /= FP_OK) return
    call descent_procedure(engine, ac, w / G0, h_i, v_i, h_f, v_f, cas_d, prof, np, res, status, message)
  end subroutine procedure_descent

  !> (9)-(10): the descent CAS in [cas_lo, cas_hi] (m/s) of greatest range. res: range (m),
  !> CAS_d* (m/s), time (s).
  subroutine procedure_descent_optimize(engine, ac, w, h_i, mach_i, h_f, cas_f, cas_lo, cas_hi, res, &
      status, message)
    use fp_jet_model, only: G0
    use fp_procedures, only: descent_optimize, NCOL
    integer, intent(in) :: engine
    real(dp), intent(in) :: ac(:), w, h_i, mach_i, h_f, cas_f, cas_lo, cas_hi
    real(dp), intent(inout) :: res(:)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    real(dp) :: v_i, v_f, dummy(0, NCOL)
    call procedure_check(engine, ac, w, [h_i, h_f], dummy, res, status, message)
    if (status == FP_OK) call end_speeds(.true., h_i, mach_i, h_f, cas_f, v_i, v_f, status, message)
    if (status /= FP_OK) return
    call descent_optimize(engine, ac, w / G0, h_i, v_i, h_f, v_f, cas_lo, cas_hi, res, status, message)
  end subroutine procedure_descent_optimize

  !> The maximum-range unpowered descent by the energy state (F-93). res: 0, time (s), range
  !> (m), 1 if h*(E) is monotone, its largest backward step (m), h*(E_f) (m), mass (kg).
  subroutine procedure_descent_optimum(engine, ac, w, h_i, mach_i, h_f, cas_f, prof, np, res, status, message)
    use fp_jet_model, only: G0
    use fp_procedures, only: descent_energy_state
    integer, intent(in) :: engine
    real(dp), intent(in) :: ac(:), w, h_i, mach_i, h_f, cas_f
    real(dp), intent(inout) :: prof(:, :), res(:)
    integer, intent(out) :: np, status
    character(len=MSG_LEN), intent(out) :: message
    real(dp) :: v_i, v_f
    np = 0
    call procedure_check(engine, ac, w, [h_i, h_f], prof, res, status, message)
    if (status == FP_OK) call end_speeds(.true., h_i, mach_i, h_f, cas_f, v_i, v_f, status, message)
    if (status /= FP_OK) return
    call descent_energy_state(engine, ac, w / G0, h_i, v_i, h_f, v_f, prof, np, res, status, message)
  end subroutine procedure_descent_optimum

  !> Section 4.2's constant-Mach cruise at altitude h (m) from TAS v_i to v_f (m/s) over x_f (m)
  !> arriving at t_f (s), speed changes at pi_max / pi_min (F-91). res: fuel (kg), time (s),
  !> distance (m), V_cr (m/s), M_cr, x_2 (m), final mass (kg).
  subroutine procedure_cruise(engine, ac, w_i, h, v_i, v_f, x_f, t_f, pi_max, pi_min, prof, np, res, &
      status, message)
    use fp_jet_model, only: G0
    use fp_procedures, only: cruise_procedure
    integer, intent(in) :: engine
    real(dp), intent(in) :: ac(:), w_i, h, v_i, v_f, x_f, t_f, pi_max, pi_min
    real(dp), intent(inout) :: prof(:, :), res(:)
    integer, intent(out) :: np, status
    character(len=MSG_LEN), intent(out) :: message
    np = 0
    call procedure_check(engine, ac, w_i, [h], prof, res, status, message)
    if (status /= FP_OK) return
    call cruise_procedure(engine, ac, w_i / G0, h, v_i, v_f, x_f, t_f, pi_max, pi_min, prof, np, res, status, message)
  end subroutine procedure_cruise

  !> The minimum-fuel cruise with the same ends and time: bang-singular-bang (F-94). res: fuel
  !> (kg), time (s), distance (m), k (m/s), the arc's first and last speeds (m/s), x_1, x_2 (m),
  !> the lowest and highest rating on the arc.
  subroutine procedure_cruise_optimum(engine, ac, w_i, h, v_i, v_f, x_f, t_f, pi_max, pi_min, prof, np, res, &
      status, message)
    use fp_jet_model, only: G0
    use fp_procedures, only: cruise_optimum
    integer, intent(in) :: engine
    real(dp), intent(in) :: ac(:), w_i, h, v_i, v_f, x_f, t_f, pi_max, pi_min
    real(dp), intent(inout) :: prof(:, :), res(:)
    integer, intent(out) :: np, status
    character(len=MSG_LEN), intent(out) :: message
    np = 0
    call procedure_check(engine, ac, w_i, [h], prof, res, status, message)
    if (status /= FP_OK) return
    call cruise_optimum(engine, ac, w_i / G0, h, v_i, v_f, x_f, t_f, pi_max, pi_min, prof, np, res, status, message)
  end subroutine procedure_cruise_optimum
  !> The cruise's dynamic program over speed with the cost index searched for t_f (F-94's
  !> check): nstage equal stages, speeds v_lo to v_hi in steps dv (m/s; v_i, v_f on the grid).
  !> res: fuel (kg) at t_f, CI (kg/s), the bracketing times (s) and fuels (kg), CI solves.
  subroutine procedure_cruise_dp(engine, ac, w_i, h, v_i, v_f, x_f, t_f, pi_max, pi_min, nstage, v_lo, v_hi, dv, &
      prof, np, res, status, message)
    use fp_jet_model, only: G0
    use fp_procedures, only: cruise_dynamic_program
    integer, intent(in) :: engine, nstage
    real(dp), intent(in) :: ac(:), w_i, h, v_i, v_f, x_f, t_f, pi_max, pi_min, v_lo, v_hi, dv
    real(dp), intent(inout) :: prof(:, :), res(:)
    integer, intent(out) :: np, status
    character(len=MSG_LEN), intent(out) :: message
    np = 0
    call procedure_check(engine, ac, w_i, [h], prof, res, status, message)
    if (status /= FP_OK) return
    call cruise_dynamic_program(engine, ac, w_i / G0, h, v_i, v_f, x_f, t_f, pi_max, pi_min, nstage, v_lo, v_hi, dv, &
      prof, np, res, status, message)
  end subroutine procedure_cruise_dp

  ! ---- issue 17: the physical mode's air, weather and airspeeds ------------------------------

  !> The physical mode's air (issue 17): density (slug/ft^3) and density altitude (ft) at
  !> pressure altitudes hp (ft) and temperatures temp_c (deg C). FIDELITY F-45.
  subroutine physical_air(hp, temp_c, rho, density_altitude, status, message)
    real(dp), intent(in) :: hp(:), temp_c(:)
    real(dp), intent(inout) :: rho(:), density_altitude(:)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    integer :: i
    call same_size(size(hp), size(rho), status, message)
    if (status == FP_OK) call same_size(size(temp_c), size(rho), status, message)
    if (status == FP_OK) call same_size(size(density_altitude), size(rho), status, message)
    if (status /= FP_OK) return
    call check_temperatures_c(temp_c, status, message)
    if (status /= FP_OK) return
    do i = 1, size(rho)
      rho(i) = physical_density(hp(i), temp_c(i))
      density_altitude(i) = density_altitude_of(rho(i))
    end do
  end subroutine physical_air

  !> The physical mode's weather (issue 17) at route distances d (nmi) and pressure
  !> altitudes hp (ft) on true courses course (deg): temperature (deg C), density
  !> (slug/ft^3), headwind and crosswind (kt; crosswind from the right positive), from the
  !> waypoints' forecast levels (the columns of plan's weather table, one array each:
  !> pressure altitude ft, direction deg true from, speed kt, temperature deg C). FIDELITY F-46.
  subroutine physical_route_weather(wp_dist, wx_count, wx_alt, wx_dir, wx_speed, wx_temp, d, hp, course, &
      temp_c, rho, headwind, crosswind, status, message)
    real(dp), intent(in) :: wp_dist(:), wx_alt(:), wx_dir(:), wx_speed(:), wx_temp(:)
    integer, intent(in) :: wx_count(:)
    real(dp), intent(in) :: d(:), hp(:), course(:)
    real(dp), intent(inout) :: temp_c(:), rho(:), headwind(:), crosswind(:)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    integer :: i
    real(dp) :: wn, we
    complex(dp) :: hw
    status = FP_OK
    message = ''
    if (size(wx_count) /= size(wp_dist) .or. size(wp_dist) < 2 .or. sum(wx_count) /= size(wx_alt) &
        .or. size(wx_dir) /= size(wx_alt) .or. size(wx_speed) /= size(wx_alt) .or. size(wx_temp) /= size(wx_alt)) then
      call set_error(status, message, FP_ERR_SIZE, 'weather: arrays of different sizes'); return
    end if
    call same_size(size(d), size(hp), status, message)
    if (status == FP_OK) call same_size(size(d), size(course), status, message)
    if (status == FP_OK) call same_size(size(d), size(temp_c), status, message)
    if (status == FP_OK) call same_size(size(d), size(rho), status, message)
    if (status == FP_OK) call same_size(size(d), size(headwind), status, message)
    if (status == FP_OK) call same_size(size(d), size(crosswind), status, message)
    if (status /= FP_OK) return
    call check_profiles(wx_count, wx_alt, wx_temp, status, message)
    if (status /= FP_OK) return
    do i = 1, size(d)
      call route_weather(wp_dist, wx_count, wx_alt, wx_dir, wx_speed, wx_temp, d(i), hp(i), wn, we, temp_c(i))
      rho(i) = physical_density(hp(i), temp_c(i))
      hw = wind_on_course(wn, we, course(i))
      headwind(i) = hw%re
      crosswind(i) = hw%im
    end do
  end subroutine physical_route_weather

  !> Calibrated airspeed (kt) and Mach number of true airspeeds tas (kt) at pressure
  !> altitudes hp (ft) and temperatures temp_c (deg C), subsonic compressible flow.
  subroutine airspeeds(hp, temp_c, tas, cas, mach, status, message)
    real(dp), intent(in) :: hp(:), temp_c(:), tas(:)
    real(dp), intent(inout) :: cas(:), mach(:)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    integer :: i
    call same_size(size(hp), size(cas), status, message)
    if (status == FP_OK) call same_size(size(temp_c), size(cas), status, message)
    if (status == FP_OK) call same_size(size(tas), size(cas), status, message)
    if (status == FP_OK) call same_size(size(mach), size(cas), status, message)
    if (status /= FP_OK) return
    call check_temperatures_c(temp_c, status, message)
    if (status /= FP_OK) return
    do i = 1, size(cas)
      mach(i) = mach_number(tas(i), temp_c(i))
      cas(i) = calibrated_airspeed(tas(i), hp(i), temp_c(i))
    end do
  end subroutine airspeeds

  !> Pressure altitudes (ft) of fields at elevations elev (ft MSL) with altimeter settings
  !> setting (inHg, 25 to 33). FIDELITY F-53.
  subroutine field_pressure_altitude(elev, setting, hp, status, message)
    real(dp), intent(in) :: elev(:), setting(:)
    real(dp), intent(inout) :: hp(:)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    integer :: i
    call same_size(size(elev), size(hp), status, message)
    if (status == FP_OK) call same_size(size(setting), size(hp), status, message)
    if (status /= FP_OK) return
    call check_altimeter(setting, status, message)
    if (status /= FP_OK) return
    do i = 1, size(hp)
      hp(i) = altimeter_pressure_altitude(elev(i), setting(i))
    end do
  end subroutine field_pressure_altitude

  !> The ISA temperature (deg C) at pressure altitudes hp (ft).
  subroutine isa_temperature(hp, temp_c, status, message)
    real(dp), intent(in) :: hp(:)
    real(dp), intent(inout) :: temp_c(:)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    integer :: i
    call same_size(size(hp), size(temp_c), status, message)
    if (status /= FP_OK) return
    do i = 1, size(hp)
      temp_c(i) = isa_temperature_k(hp(i)) - KELVIN
    end do
  end subroutine isa_temperature

  !> Section 4.2's distance nodes d (nmi) for waypoints at wp_dist (nmi, strictly increasing,
  !> the first 0): the waypoints, then midpoints inserted in the largest gap, as `plan` places
  !> them; size(d) = P >= size(wp_dist). The physical mode samples its weather at these nodes
  !> (issue 17, FIDELITY F-100).
  subroutine distance_nodes(wp_dist, d, status, message)
    real(dp), intent(in) :: wp_dist(:)
    real(dp), intent(inout) :: d(:)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    integer :: wp_before(size(d))
    logical :: is_wp(size(d))
    status = FP_OK
    message = ''
    if (size(wp_dist) < 2 .or. size(d) < size(wp_dist)) then
      call set_error(status, message, FP_ERR_SIZE, 'distance nodes: at least as many as the waypoints (two or more)')
      return
    end if
    if (wp_dist(1) /= 0.0_dp .or. .not. strictly_increasing(wp_dist)) then
      call set_error(status, message, FP_ERR_VALUE, 'waypoints.distance: must start at 0 and be strictly increasing')
      return
    end if
    call insert_distance_nodes(wp_dist, d, wp_before, is_wp)
  end subroutine distance_nodes

  ! ---- Issue 10: the energy-state optimum (fp_energy_state), one block. ----

  !> Sizes of the energy state: kind 1 the summary, 2 the schedule columns, 3 the inputs.
  integer function energy_state_size(kind)
    use fp_energy_state, only: NSUMMARY, NCOL, NEOPT
    integer, intent(in) :: kind
    select case (kind)
    case (1)
      energy_state_size = NSUMMARY
    case (2)
      energy_state_size = NCOL
    case default
      energy_state_size = NEOPT
    end select
  end function energy_state_size

  !> The name of entry idx of the summary (kind 1), the schedule columns (2) or the inputs (3).
  subroutine energy_state_name(kind, idx, name)
    use fp_energy_state, only: summary_name, column_name, input_name
    integer, intent(in) :: kind, idx
    character(len=32), intent(out) :: name
    select case (kind)
    case (1)
      name = summary_name(idx)
    case (2)
      name = column_name(idx)
    case default
      name = input_name(idx)
    end select
  end subroutine energy_state_name

  !> AIAA 75-1124 eqs. (9)-(24): the energy-state optimum (fp_energy_state) for the inputs
  !> opt(energy_state_size(3)) named by energy_state_name(3, .); out summary(energy_state_size(1))
  !> and the climb and descent schedules (energy_state_size(2), n), n >= 3, in flight order.
  subroutine energy_state(engine, ac, opt, summary, climb, descent, status, message)
    use fp_energy_state, only: es_problem, build_energy_state, solve_energy_state, NSUMMARY, NCOL, NEOPT
    integer, intent(in) :: engine
    real(dp), intent(in) :: ac(:), opt(:)
    real(dp), intent(inout) :: summary(:), climb(:, :), descent(:, :)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    type(es_problem) :: pb
    real(dp) :: e_dep, e_arr, range_ft, s(NSUMMARY)
    if (size(opt) /= NEOPT .or. size(summary) /= NSUMMARY .or. size(climb, 1) /= NCOL &
        .or. any(shape(descent) /= shape(climb)) .or. size(climb, 2) < 3) then
      call set_error(status, message, FP_ERR_SIZE, 'energy_state: inputs, summary or schedules of the wrong shape')
      return
    end if
    call build_energy_state(engine, ac, opt, pb, e_dep, e_arr, range_ft, status, message)
    if (status /= FP_OK) return
    call solve_energy_state(pb, e_dep, e_arr, range_ft, s, climb, descent, status, message)
    summary = s
  end subroutine energy_state
end module fuelplan_api
