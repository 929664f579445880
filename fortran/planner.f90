!> The planners end to end, for the facade: Section 4 (the matrix, steps 1 to 5, Section 5)
!> and Section 7 (the restricted-move plane), each from a checked flight to its results, and
!> the check of the dynamic program's optimised loop against the move model. Sizes are the
!> facade's to check; values are checked where their data live (fp_aircraft, fp_flight,
!> fp_ridge, fp_restricted_move, fp_path).
module fp_planner
  use fp_kinds, only: dp
  use fp_status, only: MSG_LEN, FP_OK, FP_ERR_INFEASIBLE, FP_ERR_VALUE, FP_ERR_CANCELLED, set_error
  use fp_aircraft, only: check_constants, IX_MTOW
  use fp_problem, only: problem, i8, NCUT, move_burn
  use fp_dynamic_program, only: run_dynamic_program, step_2_stage, infeasibility_message, CTL_CANCEL, &
    CTL_STAGE, CTL_STAGES
  use fp_path, only: NO_WEIGHT, PATH_COL_H, PATH_COL_V, PATH_COL_HP, PATH_COL_BURN, PATH_COL_TIME, PATH_COL_WEIGHT, &
    step_4_optimum_path, step_5_pressure_altitudes, path_burn, section_5_update
  use fp_flight, only: NOPT, OPT_DIAGNOSE, OPT_CONSTRAINED, OPT_CLIMB_GRADIENT, OPT_MODE, OPT_CEILING, &
    OPT_DEP_ALT, OPT_DEP_VEL, OPT_ARR_ALT, OPT_ARR_VEL, OPT_LANDING_WEIGHT, OPT_ALT_GIVEN, &
    OPT_VEL_GIVEN, OPT_TWO_PERCENT, OPT_COST_INDEX, build_problem, flag_option, WPT_DISTANCE, WPT_HEADING, &
    WPT_VARIATION, WPT_MIN_ALTITUDE, WPT_MAX_ALTITUDE, WPT_LEVEL_OFFSET, WX_ALTITUDE, WX_WIND_DIRECTION, &
    WX_WIND_SPEED, WX_TEMPERATURE, UPDATE_ALTITUDE, UPDATE_VELOCITY, UPDATE_WEIGHT, CNT_EVALUATIONS, CNT_TWO_PERCENT, &
    CNT_MTOW_EXCEEDED
  use fp_ridge, only: check_ridge, trip_constants
  use fp_route_weather, only: weather_problem
  use fp_restricted_move, only: check_plane, plane_move_count, diagonal_distances, plane_nodes, &
    run_restricted_move, restricted_path
  implicit none
  private

  public :: plan_section_4, plan_section_7, check_move_model

contains

  !> Sections 3 to 5 (see the facade's plan): the problem, the dynamic program (4.3 steps
  !> 1-3), the optimum path (step 4) and its pressure altitudes (step 5), its burns forward from
  !> W(1,1,1) (E.1.3 item 11), and Section 5's updated path (item 12). An infeasible flight is
  !> FP_ERR_INFEASIBLE; with the option `diagnose` = 1 the dynamic program is run a second
  !> time counting the cuts by reason, for the message.
  subroutine plan_section_4(engine, ac, opt, alt_nodes, vel_nodes, waypoints, wx_count, weather, updates, &
      dist_nodes, w, iop, iflag, nodes, path, upd_path, counts, status, message, control)
    integer, intent(in) :: engine
    real(dp), intent(in) :: ac(:), opt(NOPT)
    real(dp), intent(inout) :: alt_nodes(:), vel_nodes(:)
    !> The flight's tables (fp_flight's WPT_*, WX_*, UPDATE_*), sizes checked by the facade.
    real(dp), intent(in) :: waypoints(:, :), weather(:, :), updates(:, :)
    integer, intent(in) :: wx_count(:)
    real(dp), intent(inout) :: dist_nodes(:)
    real(dp), intent(inout) :: w(:, :, :)
    integer, intent(inout) :: iop(:, :, :), iflag(:, :, :)
    !> The optimum path: its nodes (2, P) and its table (P, NPATH, fp_path's PATH_COL_*); the
    !> updated path of Section 5 in upd_path (the same columns, on the same nodes' row 1 and 2
    !> of its own: Section 5 may leave the nodes).
    integer, intent(inout) :: nodes(:, :)
    real(dp), intent(inout) :: path(:, :), upd_path(:, :)
    !> fp_flight's CNT_*: evaluations, the 2% rule's states, mtow_exceeded.
    integer(i8), intent(inout) :: counts(:)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    !> A long solve's control array (fp_dynamic_program's CTL_*), to follow and stop it.
    integer(i8), intent(inout), optional :: control(:)
    type(problem) :: pb
    integer :: k, p, n2pct, mtow_exceeded
    integer(i8) :: evals
    real(dp) :: wset(size(dist_nodes))
    integer, allocatable :: cuts(:, :)

    counts = 0
    p = size(dist_nodes)
    path(p, PATH_COL_BURN) = 0.0_dp
    path(p, PATH_COL_TIME) = 0.0_dp
    upd_path(p, PATH_COL_BURN) = 0.0_dp
    upd_path(p, PATH_COL_TIME) = 0.0_dp
    call section_4(status, message)
    counts(CNT_EVALUATIONS) = evals
    counts(CNT_TWO_PERCENT) = n2pct
    counts(CNT_MTOW_EXCEEDED) = mtow_exceeded

  contains

    subroutine section_4(status, message)
      integer, intent(out) :: status
      character(len=MSG_LEN), intent(out) :: message
    associate (ipath => nodes(1, :), jpath => nodes(2, :), &
               path_h => path(:, PATH_COL_H), path_v => path(:, PATH_COL_V), path_hp => path(:, PATH_COL_HP), &
               seg_burn => path(1:p - 1, PATH_COL_BURN), seg_time => path(1:p - 1, PATH_COL_TIME), &
               path_weight => path(:, PATH_COL_WEIGHT), &
               upd_path_h => upd_path(:, PATH_COL_H), upd_path_v => upd_path(:, PATH_COL_V), upd_hp => upd_path(:, PATH_COL_HP), &
               upd_burn => upd_path(1:p - 1, PATH_COL_BURN), upd_time => upd_path(1:p - 1, PATH_COL_TIME), &
               upd_weight => upd_path(:, PATH_COL_WEIGHT), &
               upd_h => updates(:, UPDATE_ALTITUDE), upd_v => updates(:, UPDATE_VELOCITY), upd_w => updates(:, UPDATE_WEIGHT))
    evals = 0
    n2pct = 0
    mtow_exceeded = 0
    call check_constants(engine, ac, status, message)
    if (status /= FP_OK) return
    call build_problem(engine, ac, opt, alt_nodes, vel_nodes, waypoints(:, WPT_DISTANCE), waypoints(:, WPT_HEADING), &
      waypoints(:, WPT_VARIATION), wx_count, weather(:, WX_ALTITUDE), weather(:, WX_WIND_DIRECTION), &
      weather(:, WX_WIND_SPEED), weather(:, WX_TEMPERATURE), dist_nodes, pb, status, message, &
      waypoints(:, WPT_MIN_ALTITUDE), waypoints(:, WPT_MAX_ALTITUDE), waypoints(:, WPT_LEVEL_OFFSET))
    if (status /= FP_OK) return

    allocate (cuts(NCUT, p))
    call run_dynamic_program(pb, opt(OPT_LANDING_WEIGHT), w, iop, iflag, evals, n2pct, .false., cuts, control)
    if (present(control)) then
      if (control(CTL_CANCEL) /= 0) then
        write (message, '(a,i0,a,i0,a)') 'cancelled: the dynamic program stopped in stage ', &
          control(CTL_STAGE) + 1, ' of ', control(CTL_STAGES), ' (Section 4.3 step 3)'
        status = FP_ERR_CANCELLED
        return
      end if
    end if
    if (w(1, 1, 1) > pb%w_unreachable) then
      status = FP_ERR_INFEASIBLE
      if (flag_option(opt, OPT_DIAGNOSE) == 1) then
        ! The diagnosis asked for: again, counting which constraints cut the paths.
        call run_dynamic_program(pb, opt(OPT_LANDING_WEIGHT), w, iop, iflag, evals, n2pct, .true., cuts)
        call infeasibility_message(pb, w, cuts, message)
      else
        message = 'no path satisfies the constraints of Section 4.3 (plan with diagnose = 1 for the cuts)'
      end if
      return
    end if
    call step_4_optimum_path(pb, iop, ipath, jpath)
    do k = 1, p
      path_h(k) = pb%h(ipath(k), k)
      path_v(k) = pb%v(jpath(k), k)
    end do
    call step_5_pressure_altitudes(pb, path_h, path_hp)
    wset = NO_WEIGHT
    call path_burn(pb, path_h, path_v, w(1, 1, 1), wset, seg_burn, path_weight, seg_time, status, message)
    if (status /= FP_OK) return
    if (w(1, 1, 1) > ac(IX_MTOW)) mtow_exceeded = 1
    call section_5_update(pb, path_h, path_v, w(1, 1, 1), upd_h, upd_v, upd_w, upd_path_h, upd_path_v, &
      upd_hp, upd_burn, upd_time, upd_weight, status, message)
    end associate
    end subroutine section_4
  end subroutine plan_section_4

  !> Section 7 (see the facade's restricted_move_plan).
  subroutine plan_section_7(engine, ac, ridge, opt, waypoints, wx_count, weather, node_h, node_v, id_dist, w, &
      move, nodes, path, ridge_trip, moves, counts, status, message)
    integer, intent(in) :: engine
    real(dp), intent(in) :: ac(:), ridge(:), opt(NOPT)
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
    integer :: mtow_exceeded
    integer(i8) :: evals

    counts = 0
    path(size(path, 1), PATH_COL_BURN) = 0.0_dp
    path(size(path, 1), PATH_COL_TIME) = 0.0_dp
    call section_7(status, message)
    counts(CNT_EVALUATIONS) = evals
    counts(CNT_MTOW_EXCEEDED) = mtow_exceeded

  contains

    subroutine section_7(status, message)
      integer, intent(out) :: status
      character(len=MSG_LEN), intent(out) :: message
    type(problem) :: pb4, pb
    integer :: nk, np, q, k
    real(dp) :: alt2(2), vel2(2), trip, wset(size(id_dist)), opt4(NOPT)
    real(dp), allocatable :: d4(:)
    logical :: constrained

    associate (wp_dist => waypoints(:, WPT_DISTANCE), wp_heading => waypoints(:, WPT_HEADING), &
               wp_variation => waypoints(:, WPT_VARIATION), wx_alt => weather(:, WX_ALTITUDE), &
               wx_dir => weather(:, WX_WIND_DIRECTION), wx_speed => weather(:, WX_WIND_SPEED), &
               wx_temp => weather(:, WX_TEMPERATURE), kpath => nodes(1, :), ppath => nodes(2, :), &
               path_h => path(:, PATH_COL_H), path_v => path(:, PATH_COL_V), path_hp => path(:, PATH_COL_HP), &
               seg_burn => path(1:size(path, 1) - 1, PATH_COL_BURN), seg_time => path(1:size(path, 1) - 1, PATH_COL_TIME), &
               path_weight => path(:, PATH_COL_WEIGHT))
    moves = 0
    evals = 0
    mtow_exceeded = 0
    nk = size(node_h, 1)
    np = size(node_h, 2)
    q = nk + np - 1
    call check_constants(engine, ac, status, message)
    if (status /= FP_OK) return
    call check_ridge(ridge, status, message)
    if (status /= FP_OK) return
    call check_plane(nk, np, status, message)
    if (status /= FP_OK) return

    ! The same checks of the flight as the Section 4 planner (its matrix is not used: altitude
    ! and velocity nodes spread, no 2% rule).
    opt4 = opt
    opt4(OPT_ALT_GIVEN) = 0.0_dp
    opt4(OPT_VEL_GIVEN) = 0.0_dp
    opt4(OPT_TWO_PERCENT) = 0.0_dp
    allocate (d4(max(q, size(wp_dist))))
    call build_problem(engine, ac, opt4, alt2, vel2, wp_dist, wp_heading, wp_variation, wx_count, wx_alt, &
      wx_dir, wx_speed, wx_temp, d4, pb4, status, message)
    if (status /= FP_OK) return
    if (opt(OPT_COST_INDEX) > 0.0_dp) then
      ! Section 7's plane keeps one array, W, as weight and cost: fuel only (issue 10).
      call set_error(status, message, FP_ERR_VALUE, &
        'cost_index: the restricted-move planner (Section 7) minimises fuel only; plan with cost_index = 0')
      return
    end if
    constrained = flag_option(opt, OPT_CONSTRAINED) == 1

    trip = wp_dist(size(wp_dist))
    call diagonal_distances(trip, id_dist)
    call weather_problem(engine, ac, flag_option(opt, OPT_MODE), wp_dist, wp_heading, wp_variation, wx_count, &
      wx_alt, wx_dir, wx_speed, wx_temp, id_dist, opt(OPT_CLIMB_GRADIENT), pb, status, message)
    if (status /= FP_OK) return
    call trip_constants(ridge, opt(OPT_CEILING), trip, nk, np, ridge_trip)
    call plane_nodes(ridge_trip, trip, id_dist, opt(OPT_DEP_ALT), opt(OPT_DEP_VEL), opt(OPT_ARR_ALT), &
      opt(OPT_ARR_VEL), node_h, node_v)
    moves = plane_move_count(nk, np)
    call run_restricted_move(pb, node_h, node_v, opt(OPT_LANDING_WEIGHT), constrained, w, move, evals)
    if (w(1, 1) > pb%w_unreachable) then
      if (constrained) then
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
    call step_5_pressure_altitudes(pb, path_h, path_hp)
    wset = NO_WEIGHT
    call path_burn(pb, path_h, path_v, w(1, 1), wset, seg_burn, path_weight, seg_time, status, message)
    if (status /= FP_OK) return
    if (w(1, 1) > ac(IX_MTOW)) mtow_exceeded = 1
    end associate
    end subroutine section_7
  end subroutine plan_section_7

  !> The dynamic program's optimised loop (step_2_stage) against the move model (move_burn) on
  !> every move of every stage 1..P-2 -> 2..P-1 of a flight, at the weights W of its solution:
  !> compared, the moves with a positive ground speed in both; mismatched_ok, the moves where
  !> one has a ground speed and the other not; max_burn_diff (lb) and max_time_diff (s), the
  !> largest absolute differences; max_burn_rel, the largest relative difference of the burn.
  subroutine check_move_model(engine, ac, opt, alt_nodes, vel_nodes, waypoints, wx_count, weather, dist_nodes, &
      compared, mismatched_ok, max_burn_diff, max_burn_rel, max_time_diff, status, message)
    integer, intent(in) :: engine
    real(dp), intent(in) :: ac(:), opt(NOPT)
    real(dp), intent(inout) :: alt_nodes(:), vel_nodes(:)
    real(dp), intent(in) :: waypoints(:, :), weather(:, :)
    integer, intent(in) :: wx_count(:)
    real(dp), intent(inout) :: dist_nodes(:)
    integer(i8), intent(out) :: compared, mismatched_ok
    real(dp), intent(out) :: max_burn_diff, max_burn_rel, max_time_diff
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    type(problem) :: pb
    integer :: m, n, p, k, i, j, mm, nn, ilast, jlast, n2pct
    integer(i8) :: evals
    real(dp), allocatable :: w(:, :, :), lb(:, :, :, :), lt(:, :, :, :), lg(:, :, :, :)
    integer, allocatable :: iop(:, :, :), iflag(:, :, :), cuts(:, :)
    real(dp) :: b, t
    logical :: ok

    compared = 0
    mismatched_ok = 0
    max_burn_diff = 0.0_dp
    max_burn_rel = 0.0_dp
    max_time_diff = 0.0_dp
    call check_constants(engine, ac, status, message)
    if (status /= FP_OK) return
    call build_problem(engine, ac, opt, alt_nodes, vel_nodes, waypoints(:, WPT_DISTANCE), waypoints(:, WPT_HEADING), &
      waypoints(:, WPT_VARIATION), wx_count, weather(:, WX_ALTITUDE), weather(:, WX_WIND_DIRECTION), &
      weather(:, WX_WIND_SPEED), weather(:, WX_TEMPERATURE), dist_nodes, pb, status, message, &
      waypoints(:, WPT_MIN_ALTITUDE), waypoints(:, WPT_MAX_ALTITUDE), waypoints(:, WPT_LEVEL_OFFSET))
    if (status /= FP_OK) return
    m = pb%m
    n = pb%n
    p = pb%p
    allocate (w(m, n, p), iop(m, n, p), iflag(m, n, p), cuts(NCUT, p), lb(m, n, m, n), lt(m, n, m, n), &
      lg(m, n, m, n))
    call run_dynamic_program(pb, opt(OPT_LANDING_WEIGHT), w, iop, iflag, evals, n2pct, .false., cuts)
    do k = 2, p - 1
      ilast = merge(1, m, k == 2)
      jlast = merge(1, n, k == 2)
      call step_2_stage(pb, k, w, iop, iflag, evals, n2pct, .false., cuts(:, k - 1), &
        lb(:, :, 1:ilast, 1:jlast), lt(:, :, 1:ilast, 1:jlast), lg(:, :, 1:ilast, 1:jlast))
      do j = 1, jlast
        do i = 1, ilast
          do nn = 1, n
            do mm = 1, m
              call move_burn(pb, k, pb%h(i, k - 1), pb%v(j, k - 1), pb%rho(i, k - 1), pb%hw_out(i, k - 1), &
                pb%h(mm, k), pb%v(nn, k), pb%rho(mm, k), pb%hw_in(mm, k), w(mm, nn, k), b, t, ok)
              if (ok .neqv. (lg(mm, nn, i, j) > 0.0_dp)) then
                mismatched_ok = mismatched_ok + 1
              else if (ok) then
                compared = compared + 1
                max_burn_diff = max(max_burn_diff, abs(lb(mm, nn, i, j) - b))
                max_burn_rel = max(max_burn_rel, abs(lb(mm, nn, i, j) - b) / abs(b))
                max_time_diff = max(max_time_diff, abs(lt(mm, nn, i, j) - t))
              end if
            end do
          end do
        end do
      end do
    end do
  end subroutine check_move_model
end module fp_planner
