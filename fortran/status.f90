!> Status codes returned by every routine of the facade. The core never stops the process:
!> an error comes back as one of these codes and a message naming the field and the value.
module fp_status
  implicit none
  private

  integer, parameter, public :: MSG_LEN = 256

  integer, parameter, public :: FP_OK = 0
  integer, parameter, public :: FP_ERR_SIZE = 1          !< an array has the wrong size
  integer, parameter, public :: FP_ERR_VALUE = 2         !< a value is out of its domain (NaN, sign, range)
  integer, parameter, public :: FP_ERR_ORDER = 3         !< a list is not strictly increasing
  integer, parameter, public :: FP_ERR_COUNT = 4         !< a count is below 2 or above the core's limits
  integer, parameter, public :: FP_ERR_AIRCRAFT = 5      !< an aircraft constant is missing or invalid
  integer, parameter, public :: FP_ERR_WEATHER = 6       !< a waypoint has no weather, or bad weather
  integer, parameter, public :: FP_ERR_INFEASIBLE = 7    !< no path satisfies the constraints
  integer, parameter, public :: FP_ERR_CANCELLED = 8     !< the caller asked a solve to stop (its control array)
  !> The highest code; Python asks status_name for each of 0..FP_LAST (errors.py).
  integer, parameter, public :: FP_LAST = 8

  public :: set_error, real_text, status_name

contains

  !> The name of a status code (FP_OK .. FP_ERR_INFEASIBLE), blank for any other code.
  pure function status_name(code) result(name)
    integer, intent(in) :: code
    character(len=32) :: name
    character(len=32), parameter :: names(0:FP_LAST) = [character(len=32) :: 'FP_OK', 'FP_ERR_SIZE', &
      'FP_ERR_VALUE', 'FP_ERR_ORDER', 'FP_ERR_COUNT', 'FP_ERR_AIRCRAFT', 'FP_ERR_WEATHER', 'FP_ERR_INFEASIBLE', &
      'FP_ERR_CANCELLED']
    name = ''
    if (code >= 0 .and. code <= FP_LAST) name = names(code)
  end function status_name

  !> Fill status and message; the message is blank-padded.
  pure subroutine set_error(status, message, code, text)
    integer, intent(out) :: status
    character(len=*), intent(out) :: message
    integer, intent(in) :: code
    character(len=*), intent(in) :: text
    status = code
    message = text
  end subroutine set_error

  !> A real as short text for a message: fixed point when it fits, else exponent form, so
  !> that no value (huge, NaN, infinite) can overflow a message.
  pure function real_text(x) result(text)
    use, intrinsic :: ieee_arithmetic, only: ieee_is_finite
    real(kind(1.0d0)), intent(in) :: x
    character(len=:), allocatable :: text
    character(len=32) :: buf
    integer :: ios
    if (ieee_is_finite(x) .and. abs(x) < 1.0d9) then
      write (buf, '(f0.1)', iostat=ios) x
      if (buf(1:1) == '.') buf = '0'//buf
      if (buf(1:2) == '-.') buf = '-0'//buf(2:)
    else if (ieee_is_finite(x)) then
      write (buf, '(es12.4)', iostat=ios) x
    else if (x /= x) then
      buf = 'NaN'
    else
      buf = merge('Infinity ', '-Infinity', x > 0)
    end if
    text = trim(adjustl(buf))
  end function real_text
end module fp_status
