!> Small dense linear systems for the least-squares fits (Appendix E.3.2's ridge constants,
!> the turbojet constants of Appendix A fitted to the B767): one Gaussian elimination.
module fp_linear_solve
  use fp_kinds, only: dp
  implicit none
  private
  public :: solve

contains

  !> a x = b by Gaussian elimination with partial pivoting (a small and square). ok is false,
  !> and x zero, when a pivot is not above rtol times the largest |a(i,j)| (default rtol 0:
  !> only an exactly zero pivot fails).
  pure subroutine solve(a, b, x, ok, rtol)
    real(dp), intent(in) :: a(:, :), b(:)
    real(dp), intent(out) :: x(:)
    logical, intent(out) :: ok
    real(dp), intent(in), optional :: rtol
    real(dp) :: m(size(b), size(b) + 1), f, floor
    integer :: n, i, k, piv
    n = size(b)
    m(:, 1:n) = a
    m(:, n + 1) = b
    floor = 0.0_dp
    if (present(rtol)) floor = rtol * maxval(abs(a))
    ok = .true.
    do k = 1, n
      piv = k - 1 + maxloc(abs(m(k:n, k)), dim=1)
      if (.not. (abs(m(piv, k)) > floor)) then
        ok = .false.
        x = 0.0_dp
        return
      end if
      if (piv /= k) m([k, piv], :) = m([piv, k], :)
      do i = k + 1, n
        f = m(i, k) / m(k, k)
        m(i, k:n + 1) = m(i, k:n + 1) - f * m(k, k:n + 1)
      end do
    end do
    do i = n, 1, -1
      x(i) = (m(i, n + 1) - sum(m(i, i + 1:n) * x(i + 1:n))) / m(i, i)
    end do
  end subroutine solve
end module fp_linear_solve
