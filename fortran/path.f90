!> Section 4.3 steps 4 and 5 and Section 5: the optimum path from the path flags IOP, its
!> pressure altitudes, its burns forward from W(1,1,1) (E.1.3 item 11), and the updated path
!> of Section 5 (E.1.3 item 12). Every burn is fp_problem's move model (move_burn).
module fp_path
  use, intrinsic :: ieee_arithmetic, only: ieee_is_finite, ieee_is_nan
  use fp_kinds, only: dp
  use fp_status, only: MSG_LEN, FP_OK, FP_ERR_VALUE, FP_ERR_INFEASIBLE, set_error
  use fp_problem, only: problem, node_conditions, check_air, move_burn
  use fp_dynamic_program, only: unpack_iop
  implicit none
  private

  !> wset(k) below this: no weight set at node k (Section 5 step 6).
  real(dp), parameter, public :: NO_WEIGHT = -1.0_dp

  !> A planned path crosses the facade as one table (P x NPATH): at node k its altitude
  !> (density altitude ft; pressure altitude in the physical mode), TAS kt, pressure altitude
  !> ft and weight lb, and the burn (lb) and time (s) of segment k, node k to k+1, so that the
  !> last row's burn and time are unused (0). Its nodes are a (2, P) integer table: row 1 the
  !> altitude index, row 2 the velocity index (Section 4.3 step 4).
  integer, parameter, public :: PATH_COL_H = 1, PATH_COL_V = 2, PATH_COL_HP = 3, &
    PATH_COL_BURN = 4, PATH_COL_TIME = 5, PATH_COL_WEIGHT = 6
  integer, parameter, public :: NPATH = 6

  public :: step_4_optimum_path, step_5_pressure_altitudes, path_burn, section_5_update, path_column_name

contains

  !> The name of path column idx (1..NPATH), as Python's Plan names the field; blank outside.
  pure function path_column_name(idx) result(name)
    integer, intent(in) :: idx
    character(len=32) :: name
    character(len=32), parameter :: names(NPATH) = [character(len=32) :: 'density_altitude', 'tas', &
      'pressure_altitude', 'segment_burn', 'segment_time', 'weight']
    name = ''
    if (idx >= 1 .and. idx <= NPATH) name = names(idx)
  end function path_column_name

  !> Step 4: the optimum path from the path flags, (i_k, j_k) for k = 1..P.
  pure subroutine step_4_optimum_path(pb, iop, ipath, jpath)
    type(problem), intent(in) :: pb
    integer, intent(in) :: iop(:, :, :)
    integer, intent(out) :: ipath(:), jpath(:)
    integer :: k
    ipath(1) = 1
    jpath(1) = 1
    do k = 1, pb%p - 1
      call unpack_iop(iop(ipath(k), jpath(k), k), ipath(k + 1), jpath(k + 1))
    end do
  end subroutine step_4_optimum_path

  !> Step 5: the pressure altitude (ft) at each node of a path of density altitudes h (ft).
  pure subroutine step_5_pressure_altitudes(pb, h, hp)
    type(problem), intent(in) :: pb
    real(dp), intent(in) :: h(:)
    real(dp), intent(out) :: hp(:)
    integer :: k
    real(dp) :: temp, rho
    complex(dp) :: hwo, hwi
    do k = 1, size(h)
      call node_conditions(pb, k, h(k), temp, hp(k), rho, hwo, hwi)
    end do
  end subroutine step_5_pressure_altitudes

  !> E.1.3 items 11 and 12, Section 5: the burns along a path of density altitudes hpath and
  !> speeds vpath, forward from weight w0, each segment at the weight at its start; where
  !> wset(k) > 0 the weight at node k is set to it instead of decremented (Section 5 step 6).
  pure subroutine path_burn(pb, hpath, vpath, w0, wset, burn, weight, time, status, message)
    type(problem), intent(in) :: pb
    real(dp), intent(in) :: hpath(:), vpath(:), w0, wset(:)
    real(dp), intent(out) :: burn(:), weight(:), time(:)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    integer :: k
    real(dp) :: temp, hp, rho1, rho2
    complex(dp) :: hwo1, hwi1, hwo2, hwi2
    logical :: ok
    status = FP_OK
    message = ''
    burn = 0.0_dp
    time = 0.0_dp
    weight(1) = w0
    if (wset(1) > 0.0_dp) weight(1) = wset(1)
    do k = 2, pb%p
      call node_conditions(pb, k - 1, hpath(k - 1), temp, hp, rho1, hwo1, hwi1)
      call check_air(pb, k - 1, hpath(k - 1), temp, rho1, status, message)
      if (status /= FP_OK) return
      call node_conditions(pb, k, hpath(k), temp, hp, rho2, hwo2, hwi2)
      call check_air(pb, k, hpath(k), temp, rho2, status, message)
      if (status /= FP_OK) return
      call move_burn(pb, k, hpath(k - 1), vpath(k - 1), rho1, hwo1, hpath(k), vpath(k), rho2, hwi2, &
        weight(k - 1), burn(k - 1), time(k - 1), ok)
      if (.not. ok) then
        write (message, '(a,i0,a,i0,a)') 'path: no ground speed on the segment from node ', k - 1, &
          ' to node ', k, ' (headwind not below the true airspeed)'
        status = FP_ERR_INFEASIBLE
        return
      end if
      weight(k) = weight(k - 1) - burn(k - 1)
      if (wset(k) > 0.0_dp) weight(k) = wset(k)
    end do
  end subroutine path_burn

  !> Section 5: the optimum path (path_h, path_v) with the user's updates upd_h, upd_v, upd_w
  !> (density altitude ft, TAS kt, weight lb at a node; NaN where none is given; upd_w(1) a
  !> new departure weight) checked, applied, and flown forward from w0 (W(1,1,1)).
  pure subroutine section_5_update(pb, path_h, path_v, w0, upd_h, upd_v, upd_w, h, v, hp, burn, time, &
      weight, status, message)
    type(problem), intent(in) :: pb
    real(dp), intent(in) :: path_h(:), path_v(:), w0, upd_h(:), upd_v(:), upd_w(:)
    real(dp), intent(out) :: h(:), v(:), hp(:), burn(:), time(:), weight(:)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    integer :: k, p, ios
    real(dp) :: wset(size(path_h))
    status = FP_OK
    message = ''
    p = size(path_h)
    if (.not. (ieee_is_nan(upd_h(1)) .and. ieee_is_nan(upd_v(1)))) then
      call set_error(status, message, FP_ERR_VALUE, &
        'updates: only the weight can be changed at the departure point (Section 5, step 3)'); return
    end if
    h = path_h
    v = path_v
    do k = 1, p
      if (.not. ieee_is_nan(upd_h(k))) h(k) = upd_h(k)
      if (.not. ieee_is_nan(upd_v(k))) v(k) = upd_v(k)
      wset(k) = NO_WEIGHT
      if (.not. ieee_is_nan(upd_w(k))) wset(k) = upd_w(k)
    end do
    do k = 1, p
      if (.not. ieee_is_finite(h(k))) then
        write (message, '(a,i0,a)', iostat=ios) 'updates: node ', k, ': altitude must be finite'
        status = FP_ERR_VALUE; return
      end if
      if (.not. (ieee_is_finite(v(k)) .and. v(k) > 0.0_dp)) then
        write (message, '(a,i0,a)', iostat=ios) 'updates: node ', k, ': velocity must be finite and positive'
        status = FP_ERR_VALUE; return
      end if
      if (.not. ieee_is_nan(upd_w(k)) .and. .not. (upd_w(k) > 0.0_dp .and. ieee_is_finite(upd_w(k)))) then
        write (message, '(a,i0,a)', iostat=ios) 'updates: node ', k, ': weight must be a positive finite number'
        status = FP_ERR_VALUE; return
      end if
    end do
    call step_5_pressure_altitudes(pb, h, hp)
    call path_burn(pb, h, v, w0, wset, burn, weight, time, status, message)
  end subroutine section_5_update
end module fp_path
