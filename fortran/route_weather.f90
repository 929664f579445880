!> Section 3.3 weather at any list of route distances, as a `problem` that node_conditions,
!> move_burn and path_burn accept. It follows fp_flight's build_problem exactly (the same
!> waypoint fits, the same linear interpolation between waypoints, the same course rules of
!> both modes, FIDELITY F-11) for distances that need not be Section 4.2's inserted nodes,
!> such as the I_d diagonals of Section 7. The Section 4 problem is not touched.
module fp_route_weather
  use fp_kinds, only: dp
  use fp_status, only: MSG_LEN, FP_OK, FP_ERR_ORDER, FP_ERR_VALUE, set_error
  use fp_aircraft, only: NAC
  use fp_weather, only: NCOEF, fit_waypoints, coefficients_at
  use fp_matrix, only: strictly_increasing
  use fp_problem, only: problem, apply_mode, set_aircraft
  implicit none
  private

  public :: weather_problem

contains

  !> A problem holding, at each distance d(k) (nmi, strictly increasing, d(1) = 0 and the last
  !> the arrival waypoint), the weather coefficients and courses; no node matrix (m = n = 0);
!> climb_gradient is step 2a(4)'s limit.
  !> The waypoints are taken as already checked by build_problem.
  pure subroutine weather_problem(engine, ac, mode, wp_dist, wp_heading, wp_variation, wx_count, &
      wx_alt, wx_dir, wx_speed, wx_temp, d, climb_gradient, pb, status, message)
    integer, intent(in) :: engine, mode
    real(dp), intent(in) :: climb_gradient
    real(dp), intent(in) :: ac(NAC)
    real(dp), intent(in) :: wp_dist(:), wp_heading(:), wp_variation(:)
    integer, intent(in) :: wx_count(:)
    real(dp), intent(in) :: wx_alt(:), wx_dir(:), wx_speed(:), wx_temp(:)
    real(dp), intent(in) :: d(:)
    type(problem), intent(out) :: pb
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    integer :: nwp, p, k, w
    integer :: wp_before(size(d))
    real(dp) :: wpcoef(NCOEF, size(wp_dist))

    status = FP_OK
    message = ''
    nwp = size(wp_dist)
    p = size(d)
    if (.not. strictly_increasing(d) .or. p < 2) then
      call set_error(status, message, FP_ERR_ORDER, 'route distances: must be strictly increasing'); return
    end if
    if (d(1) /= wp_dist(1) .or. abs(d(p) - wp_dist(nwp)) > 1.0e-9_dp * wp_dist(nwp)) then
      call set_error(status, message, FP_ERR_VALUE, 'route distances: must run from the departure to the arrival'); return
    end if

    call fit_waypoints(wp_variation, wx_count, wx_alt, wx_dir, wx_speed, wx_temp, wpcoef, status, message)
    if (status /= FP_OK) return

    call set_aircraft(pb, engine, ac)
    pb%mode = mode
    pb%p = p
    pb%climb_gradient = climb_gradient
    allocate (pb%d(p), pb%coef(NCOEF, p), pb%course_out(p), pb%course_in(p))
    pb%d = d
    pb%d(p) = wp_dist(nwp)
    do k = 1, p
      ! The waypoint at or before d(k) (the arrival waypoint for the last distance).
      wp_before(k) = 1
      do w = 1, nwp
        if (wp_dist(w) <= pb%d(k)) wp_before(k) = w
      end do
      pb%coef(:, k) = coefficients_at(wpcoef, wp_dist, wp_before(k), pb%d(k))
    end do
    call apply_mode(pb, wp_heading, wp_before)
  end subroutine weather_problem
end module fp_route_weather
