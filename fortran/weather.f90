!> Section 3.3: weather at the waypoints, fitted in density altitude, carried to the nodes.
!> Each distance node k gets the coefficients C1..C6 of WN_h = C1 + C2 h, WE_h = C3 + C4 h,
!> Temp_h = C5 + C6 h (wind in knots, from-direction components; temperature deg F) and a
!> course heading (degrees), from which WC_h = C7 + C8 h, the headwind.
module fp_weather
  use fp_kinds, only: dp, DEG
  use fp_status, only: MSG_LEN, FP_OK, FP_ERR_WEATHER, set_error
  implicit none
  private

  integer, parameter, public :: NCOEF = 6

  public :: fit_waypoint, fit_waypoints, headwind, crosswind, temperature_at, interpolate_coefficients, &
    coefficients_at

contains

  !> Section 3.3: wind (true) to magnetic by adding the variation, into north and east
  !> components, then least-squares lines over the waypoint's altitudes (one altitude: a
  !> constant; all at one altitude: the mean there). Returns C1..C6.
  pure subroutine fit_waypoint(variation, alt, wind_dir, wind_speed, temp, c, status, message)
    real(dp), intent(in) :: variation
    real(dp), intent(in) :: alt(:), wind_dir(:), wind_speed(:), temp(:)
    real(dp), intent(out) :: c(NCOEF)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    real(dp) :: wn(size(alt)), we(size(alt)), dirm(size(alt))
    status = FP_OK
    message = ''
    c = 0.0_dp
    if (size(alt) < 1) then
      call set_error(status, message, FP_ERR_WEATHER, 'weather: a waypoint has no weather')
      return
    end if
    dirm = (wind_dir + variation) * DEG
    wn = wind_speed * cos(dirm)
    we = wind_speed * sin(dirm)
    call line(alt, wn, c(1), c(2))
    call line(alt, we, c(3), c(4))
    call line(alt, temp, c(5), c(6))
  end subroutine fit_waypoint

  !> fit_waypoint for every waypoint w, whose wx_count(w) weather rows follow those of w - 1
  !> in wx_alt, wx_dir, wx_speed, wx_temp; coef(:, w) gets its C1..C6.
  pure subroutine fit_waypoints(variation, wx_count, wx_alt, wx_dir, wx_speed, wx_temp, coef, &
      status, message)
    real(dp), intent(in) :: variation(:)
    integer, intent(in) :: wx_count(:)
    real(dp), intent(in) :: wx_alt(:), wx_dir(:), wx_speed(:), wx_temp(:)
    real(dp), intent(out) :: coef(:, :)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    integer :: w, first, last
    first = 1
    status = FP_OK
    message = ''
    do w = 1, size(variation)
      last = first + wx_count(w) - 1
      call fit_waypoint(variation(w), wx_alt(first:last), wx_dir(first:last), wx_speed(first:last), &
        wx_temp(first:last), coef(:, w), status, message)
      if (status /= FP_OK) return
      first = last + 1
    end do
  end subroutine fit_waypoints

  !> Least-squares line y = a + b x; a constant when x does not vary.
  pure subroutine line(x, y, a, b)
    real(dp), intent(in) :: x(:), y(:)
    real(dp), intent(out) :: a, b
    real(dp) :: xm, ym, sxx
    xm = sum(x) / size(x)
    ym = sum(y) / size(y)
    sxx = sum((x - xm)**2)
    if (sxx > 0.0_dp) then
      b = sum((x - xm) * (y - ym)) / sxx
    else
      b = 0.0_dp
    end if
    a = ym - b * xm
  end subroutine line

  !> Section 4.2: coefficients at an inserted node, linear in distance between two waypoints.
  pure function interpolate_coefficients(c1, c2, d1, d2, d) result(c)
    real(dp), intent(in) :: c1(NCOEF), c2(NCOEF), d1, d2, d
    real(dp) :: c(NCOEF)
    real(dp) :: f
    f = (d - d1) / (d2 - d1)
    c = c1 + f * (c2 - c1)
  end function interpolate_coefficients

  !> Section 3.3: WC_h = C7 + C8 h with C7 = C1 cos(course) + C3 sin(course),
  !> C8 = C2 cos(course) + C4 sin(course); headwind in knots at density altitude h.
  pure real(dp) function headwind(c, course_deg, h)
    real(dp), intent(in) :: c(NCOEF), course_deg, h
    real(dp) :: c7, c8
    c7 = c(1) * cos(course_deg * DEG) + c(3) * sin(course_deg * DEG)
    c8 = c(2) * cos(course_deg * DEG) + c(4) * sin(course_deg * DEG)
    headwind = c7 + c8 * h
  end function headwind

  !> The wind's component across the course (kt, from the right positive) at density altitude
  !> h: -C1 sin(course) + C3 cos(course) + (-C2 sin(course) + C4 cos(course)) h. Only the
  !> wind triangle of A-13 needs it (FIDELITY F-12).
  pure real(dp) function crosswind(c, course_deg, h)
    real(dp), intent(in) :: c(NCOEF), course_deg, h
    real(dp) :: s, co
    s = sin(course_deg * DEG)
    co = cos(course_deg * DEG)
    crosswind = -c(1) * s + c(3) * co + (-c(2) * s + c(4) * co) * h
  end function crosswind

  !> Temp_h = C5 + C6 h (deg F) at density altitude h.
  pure real(dp) function temperature_at(c, h)
    real(dp), intent(in) :: c(NCOEF), h
    temperature_at = c(5) + c(6) * h
  end function temperature_at

  !> Section 3.3 at route distance d (nmi), the one rule for every planner: w is the waypoint
  !> at or before d; at a waypoint (and at the last) its own fit, between two waypoints the
  !> coefficients linear in distance (interpolate_coefficients).
  pure function coefficients_at(wpcoef, wp_dist, w, d) result(c)
    real(dp), intent(in) :: wpcoef(:, :), wp_dist(:), d
    integer, intent(in) :: w
    real(dp) :: c(NCOEF)
    if (w == size(wp_dist) .or. d == wp_dist(w)) then
      c = wpcoef(:, w)
    else
      c = interpolate_coefficients(wpcoef(:, w), wpcoef(:, w + 1), wp_dist(w), wp_dist(w + 1), d)
    end if
  end function coefficients_at
end module fp_weather
