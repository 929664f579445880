!> Section 4.2: the nodes of the matrix in density altitude (i = 1..M), velocity (j = 1..N)
!> and distance (k = 1..P).
module fp_matrix
  use fp_kinds, only: dp
  implicit none
  private

  public :: spread_nodes, insert_distance_nodes, strictly_increasing

contains

  !> H_i = H_MIN + (i - 1)/(M - 1) (H_MAX - H_MIN), and likewise V_j.
  pure subroutine spread_nodes(lo, hi, x)
    real(dp), intent(in) :: lo, hi
    real(dp), intent(out) :: x(:)
    integer :: i, m
    m = size(x)
    do i = 1, m
      x(i) = lo + real(i - 1, dp) / real(m - 1, dp) * (hi - lo)
    end do
  end subroutine spread_nodes

  pure logical function strictly_increasing(x)
    real(dp), intent(in) :: x(:)
    integer :: i
    strictly_increasing = .true.
    do i = 2, size(x)
      if (.not. (x(i) > x(i - 1))) strictly_increasing = .false.
    end do
  end function strictly_increasing

  !> The waypoints' distances, then D_k = (D_q+1 - D_q)/2 + D_q inserted in the largest gap
  !> (the first of equal gaps) until there are P. For each node: the waypoint at or before it
  !> (wp_before) and whether it is a waypoint itself.
  pure subroutine insert_distance_nodes(wp_dist, d, wp_before, is_waypoint)
    real(dp), intent(in) :: wp_dist(:)
    real(dp), intent(out) :: d(:)
    integer, intent(out) :: wp_before(:)
    logical, intent(out) :: is_waypoint(:)
    integer :: n, p, q, k
    real(dp) :: gap
    p = size(d)
    n = size(wp_dist)
    d(1:n) = wp_dist
    is_waypoint(1:n) = .true.
    do k = 1, n
      wp_before(k) = k
    end do
    do while (n < p)
      q = 1
      gap = d(2) - d(1)
      do k = 2, n - 1
        if (d(k + 1) - d(k) > gap) then
          gap = d(k + 1) - d(k)
          q = k
        end if
      end do
      d(q + 2:n + 1) = d(q + 1:n)
      wp_before(q + 2:n + 1) = wp_before(q + 1:n)
      is_waypoint(q + 2:n + 1) = is_waypoint(q + 1:n)
      d(q + 1) = d(q) + gap / 2.0_dp
      wp_before(q + 1) = wp_before(q)
      is_waypoint(q + 1) = .false.
      n = n + 1
    end do
  end subroutine insert_distance_nodes
end module fp_matrix
