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

  public :: set_error

contains

  !> Fill status and message; the message is blank-padded.
  pure subroutine set_error(status, message, code, text)
    integer, intent(out) :: status
    character(len=*), intent(out) :: message
    integer, intent(in) :: code
    character(len=*), intent(in) :: text
    status = code
    message = text
  end subroutine set_error
end module fp_status
