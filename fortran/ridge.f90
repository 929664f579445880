!> Section 7.2 and Appendix E.3.2: the "ridge" functions of the restricted-move technique,
!> altitude h = f(I_p, I_d) and velocity V = f(I_k, I_d), and the determination of their
!> constants from a pilot's handbook climb/cruise/descent table (E.3.1). The constants sit in
!> one real array RC(NRIDGE) indexed by the report's numbers: RC(n) is C_n (C8, C9 are not
!> used by the report either), then the base speed, the reference trip and the reference plane.
!> Readings (docs/section7.md, S7-02 .. S7-05):
!>   h = C1 exp(-C2 (I_p - C3)^2) [1 - exp(-C5 x) - exp(-C6 |x - C4|^C7)]
!>   V = VB + (C10 - VB) exp(-C11 (I_k - C12)^2) [1 - exp(-C14 x) - exp(-C15 |x - C13|^C16)]
!> with x = K_t d_g the continuous distance index of E.3.2 (0 at departure, C4 at arrival).
module fp_ridge
  use, intrinsic :: ieee_arithmetic, only: ieee_is_finite
  use fp_kinds, only: dp
  use fp_linear_solve, only: solve
  use fp_status, only: MSG_LEN, FP_OK, FP_ERR_SIZE, FP_ERR_VALUE, FP_ERR_COUNT, set_error
  implicit none
  private

  integer, parameter, public :: IX_VB = 17     !< base speed of the velocity ridge, kt (S7-04)
  integer, parameter, public :: IX_DREF = 18   !< trip distance the constants were fitted for, nmi
  integer, parameter, public :: IX_NREF = 19   !< plane size (I_p, I_k = 1..NREF) C2, C3, C11, C12 hold for
  integer, parameter, public :: NRIDGE = 19

  public :: ridge_factor, ridge_altitude, ridge_velocity, trip_constants, check_ridge, fit_ridge

contains

  !> The distance part of both ridges (E.3.2): 1 - e^(-a x) - e^(-b |x - xe|^c). The first
  !> term is the maximum performance climb, the second the descent to the arrival at x = xe.
  pure real(dp) function ridge_factor(x, a, b, c, xe)
    real(dp), intent(in) :: x, a, b, c, xe
    ridge_factor = 1.0_dp - exp(-a * x) - exp(-b * abs(x - xe)**c)
  end function ridge_factor

  !> Section 7.2 / E.3.2: the altitude (ft, density altitude) at potential-energy index ip
  !> and distance index x.
  pure real(dp) function ridge_altitude(rc, ip, x)
    real(dp), intent(in) :: rc(NRIDGE), ip, x
    ridge_altitude = rc(1) * exp(-rc(2) * (ip - rc(3))**2) * ridge_factor(x, rc(5), rc(6), rc(7), rc(4))
  end function ridge_altitude

  !> Section 7.2: the velocity (kt TAS) at kinetic-energy index ik and distance index x, on a
  !> base speed VB (S7-04: the printed form alone is 0 kt at both ends).
  pure real(dp) function ridge_velocity(rc, ik, x)
    real(dp), intent(in) :: rc(NRIDGE), ik, x
    ridge_velocity = rc(IX_VB) + (rc(10) - rc(IX_VB)) * exp(-rc(11) * (ik - rc(12))**2) &
      * ridge_factor(x, rc(14), rc(15), rc(16), rc(13))
  end function ridge_velocity

  !> The constants of one trip (S7-06): C1 is the trip's ceiling; C5, C14 scale with the trip
  !> distance D and C6, C15 with D^C7, D^C16, so that climb and descent keep their length in
  !> nautical miles; C3, C12 keep their place and C2, C11 their edge value on an nk x np plane.
  pure subroutine trip_constants(rc, ceiling, trip, nk, np, rt)
    real(dp), intent(in) :: rc(NRIDGE), ceiling, trip
    integer, intent(in) :: nk, np
    real(dp), intent(out) :: rt(NRIDGE)
    real(dp) :: s, span
    rt = rc
    s = trip / rc(IX_DREF)
    span = rc(IX_NREF) - 1.0_dp
    rt(1) = ceiling
    rt(5) = rc(5) * s
    rt(6) = rc(6) * s**rc(7)
    rt(14) = rc(14) * s
    rt(15) = rc(15) * s**rc(16)
    rt(3) = 1.0_dp + (rc(3) - 1.0_dp) * real(np - 1, dp) / span
    rt(2) = rc(2) * (span / real(np - 1, dp))**2
    rt(12) = 1.0_dp + (rc(12) - 1.0_dp) * real(nk - 1, dp) / span
    rt(11) = rc(11) * (span / real(nk - 1, dp))**2
    rt(IX_NREF) = real(max(nk, np), dp)
  end subroutine trip_constants

  !> The constants a planner needs, finite and of the right sign.
  pure subroutine check_ridge(rc, status, message)
    real(dp), intent(in) :: rc(:)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    integer :: i
    status = FP_OK
    message = ''
    if (size(rc) /= NRIDGE) then
      call set_error(status, message, FP_ERR_SIZE, 'ridge constants: wrong array size'); return
    end if
    do i = 1, NRIDGE
      if (i == 8 .or. i == 9) cycle
      if (.not. ieee_is_finite(rc(i))) then
        write (message, '(a,i0,a)') 'ridge constants: constant ', i, ' is not a finite number'
        status = FP_ERR_VALUE; return
      end if
      if (any(i == [1, 2, 4, 5, 6, 7, 10, 11, 13, 14, 15, 16, IX_VB, IX_DREF]) .and. .not. (rc(i) > 0.0_dp)) then
        write (message, '(a,i0,a)') 'ridge constants: constant ', i, ' must be positive'
        status = FP_ERR_VALUE; return
      end if
    end do
    if (rc(IX_NREF) < 2.0_dp) then
      call set_error(status, message, FP_ERR_VALUE, 'ridge constants: the reference plane needs 2 points at least'); return
    end if
    if (.not. (rc(10) > rc(IX_VB))) then
      call set_error(status, message, FP_ERR_VALUE, 'ridge constants: C10 must be above the base speed VB'); return
    end if
  end subroutine check_ridge

  !> E.3.2 as a tool. From a handbook table of distance dist (nmi), altitude alt (ft) and
  !> velocity vel (kt) along a maximum performance climb, cruise and descent of a trip of
  !> trip_distance nmi, for a plane of nref x nref nodes and `points` distance indices:
  !>   I_d = K_t d_g, K_t = points / trip_distance (E.3.2, "I_d Determination");
  !>   C1 = the table's highest altitude, C10 its highest speed (Section 7.2: trip maximum);
  !>   C3 = C12 = (nref + 1)/2, the middle of the cross-section;
  !>   C2 = ln(C1 / lowest altitude) / ((nref - 1)/2)^2, the edges of the cross-section at the
  !>        table's lowest altitude (S7-02), and C11 = C2 ("the v function is similar");
  !>   C4 = C13 = points;
  !>   C5, C6, C7 and C14, C15, C16, VB by least squares on the table (the table is the ridge,
  !>        I_p = C3, I_k = C12).
  !> Returns the constants, each row's I_d, the fitted values and the rms residuals.
  pure subroutine fit_ridge(trip_distance, points, nref, dist, alt, vel, rc, id, alt_fit, vel_fit, &
      alt_rms, vel_rms, status, message)
    real(dp), intent(in) :: trip_distance
    integer, intent(in) :: points, nref
    real(dp), intent(in) :: dist(:), alt(:), vel(:)
    real(dp), intent(out) :: rc(NRIDGE), id(:), alt_fit(:), vel_fit(:), alt_rms, vel_rms
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    integer :: n, i
    real(dp) :: pa(3), pv(4)

    status = FP_OK
    message = ''
    rc = 0.0_dp
    alt_rms = 0.0_dp
    vel_rms = 0.0_dp
    n = size(dist)
    if (any([size(alt), size(vel), size(id), size(alt_fit), size(vel_fit)] /= n)) then
      call set_error(status, message, FP_ERR_SIZE, 'handbook table: columns of different sizes'); return
    end if
    if (n < 5) then
      call set_error(status, message, FP_ERR_COUNT, 'handbook table: at least 5 rows for 4 fitted constants'); return
    end if
    if (points < 2 .or. nref < 2) then
      call set_error(status, message, FP_ERR_COUNT, 'ridge fit: points and plane size must be 2 at least'); return
    end if
    do i = 1, n
      if (.not. (ieee_is_finite(dist(i)) .and. ieee_is_finite(alt(i)) .and. ieee_is_finite(vel(i)))) then
        write (message, '(a,i0,a)') 'handbook table: row ', i, ': not a finite number'
        status = FP_ERR_VALUE; return
      end if
      if (dist(i) < 0.0_dp .or. dist(i) > trip_distance .or. alt(i) <= 0.0_dp .or. vel(i) <= 0.0_dp) then
        write (message, '(a,i0,a)') 'handbook table: row ', i, &
          ': distance outside the trip, or altitude or velocity not positive'
        status = FP_ERR_VALUE; return
      end if
    end do
    if (.not. (trip_distance > 0.0_dp .and. ieee_is_finite(trip_distance))) then
      call set_error(status, message, FP_ERR_VALUE, 'trip_distance: must be positive'); return
    end if
    if (.not. (maxval(alt) > minval(alt) .and. maxval(vel) > minval(vel))) then
      call set_error(status, message, FP_ERR_VALUE, 'handbook table: altitude and velocity must vary'); return
    end if

    id = real(points, dp) / trip_distance * dist
    rc(1) = maxval(alt)
    rc(10) = maxval(vel)
    rc(3) = 0.5_dp * real(nref + 1, dp)
    rc(12) = rc(3)
    rc(2) = log(rc(1) / minval(alt)) / (0.5_dp * real(nref - 1, dp))**2
    rc(11) = rc(2)
    rc(4) = real(points, dp)
    rc(13) = rc(4)
    rc(IX_DREF) = trip_distance
    rc(IX_NREF) = real(nref, dp)

    call best_fit(id, alt, rc(1), rc(4), .false., pa, status, message)
    if (status /= FP_OK) return
    rc(5:7) = pa
    call best_fit(id, vel, rc(10), rc(13), .true., pv, status, message)
    if (status /= FP_OK) return
    rc(14:16) = pv(1:3)
    rc(IX_VB) = pv(4)
    do i = 1, n
      alt_fit(i) = ridge_altitude(rc, rc(3), id(i))
      vel_fit(i) = ridge_velocity(rc, rc(12), id(i))
    end do
    alt_rms = sqrt(sum((alt_fit - alt)**2) / n)
    vel_rms = sqrt(sum((vel_fit - vel)**2) / n)
  end subroutine fit_ridge

  !> Least squares of y = top R(x) (base .false.: 3 constants a, b, c) or
  !> y = vb + (top - vb) R(x) (base .true.: a, b, c, vb), R = ridge_factor(x, a, b, c, xe),
  !> by Levenberg-Marquardt from a fixed grid of starting points; a, b, c are kept positive by
  !> fitting their logarithms. The best of all starts is returned.
  pure subroutine best_fit(x, y, top, xe, base, p, status, message)
    real(dp), intent(in) :: x(:), y(:), top, xe
    logical, intent(in) :: base
    real(dp), intent(out) :: p(:)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    real(dp), parameter :: a0(3) = [0.3_dp, 1.0_dp, 3.0_dp], b0(3) = [0.01_dp, 0.1_dp, 1.0_dp], &
      c0(4) = [0.5_dp, 1.0_dp, 2.0_dp, 3.0_dp]
    real(dp) :: q(size(p)), cost, best
    integer :: ia, ib, ic
    status = FP_OK
    message = ''
    best = huge(1.0_dp)
    p = 0.0_dp
    do ia = 1, 3
      do ib = 1, 3
        do ic = 1, 4
          q(1:3) = log([a0(ia), b0(ib), c0(ic)])
          if (base) q(4) = minval(y)
          call marquardt(x, y, top, xe, base, q, cost)
          if (cost < best) then
            best = cost
            p(1:3) = exp(q(1:3))
            if (base) p(4) = q(4)
          end if
        end do
      end do
    end do
    if (.not. (best < huge(1.0_dp))) call set_error(status, message, FP_ERR_VALUE, &
      'ridge fit: no start converged')
  end subroutine best_fit

  !> Residuals f(x_i) - y_i of the model and their Jacobian in q = (ln a, ln b, ln c [, vb]).
  pure subroutine model(x, y, top, xe, base, q, r, jac)
    real(dp), intent(in) :: x(:), y(:), top, xe, q(:)
    logical, intent(in) :: base
    real(dp), intent(out) :: r(:), jac(:, :)
    real(dp) :: a, b, c, vb, scale, ea, u, uc, eb, rf
    integer :: i
    a = exp(q(1))
    b = exp(q(2))
    c = exp(q(3))
    vb = 0.0_dp
    if (base) vb = q(4)
    scale = top - vb
    do i = 1, size(x)
      ea = exp(-a * x(i))
      u = abs(x(i) - xe)
      uc = 0.0_dp
      if (u > 0.0_dp) uc = u**c
      eb = exp(-b * uc)
      rf = 1.0_dp - ea - eb
      r(i) = vb + scale * rf - y(i)
      jac(i, 1) = scale * x(i) * ea * a
      jac(i, 2) = scale * uc * eb * b
      jac(i, 3) = 0.0_dp
      if (u > 0.0_dp) jac(i, 3) = scale * b * uc * log(u) * eb * c
      if (base) jac(i, 4) = 1.0_dp - rf
    end do
  end subroutine model

  !> Levenberg-Marquardt iterations from q; on return q is the minimum found and cost the sum
  !> of squared residuals (huge when the iteration failed).
  pure subroutine marquardt(x, y, top, xe, base, q, cost)
    real(dp), intent(in) :: x(:), y(:), top, xe
    logical, intent(in) :: base
    real(dp), intent(inout) :: q(:)
    real(dp), intent(out) :: cost
    real(dp) :: r(size(x)), jac(size(x), size(q)), rt(size(x)), jt(size(x), size(q))
    real(dp) :: a(size(q), size(q)), g(size(q)), step(size(q)), qt(size(q)), lambda, trial
    integer :: it, i
    logical :: ok
    lambda = 1.0e-3_dp
    call model(x, y, top, xe, base, q, r, jac)
    cost = sum(r**2)
    do it = 1, 2000
      g = matmul(transpose(jac), r)
      a = matmul(transpose(jac), jac)
      do i = 1, size(q)
        a(i, i) = a(i, i) * (1.0_dp + lambda) + 1.0e-300_dp
      end do
      call solve(a, -g, step, ok)
      if (.not. ok) exit
      qt = q + step
      if (any(abs(qt(1:3)) > 30.0_dp)) then
        lambda = lambda * 10.0_dp
        if (lambda > 1.0e12_dp) exit
        cycle
      end if
      call model(x, y, top, xe, base, qt, rt, jt)
      trial = sum(rt**2)
      if (trial < cost .and. trial == trial) then
        if (cost - trial <= 1.0e-15_dp * cost .and. maxval(abs(step)) < 1.0e-10_dp) then
          q = qt
          cost = trial
          exit
        end if
        q = qt
        r = rt
        jac = jt
        cost = trial
        lambda = max(lambda / 10.0_dp, 1.0e-12_dp)
      else
        lambda = lambda * 10.0_dp
        if (lambda > 1.0e12_dp) exit
      end if
    end do
    if (.not. (cost == cost)) cost = huge(1.0_dp)
  end subroutine marquardt
end module fp_ridge
