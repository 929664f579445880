!> The aircraft constants of Appendix B (Tables B-1, B-3) as one real array, AC(NAC),
!> indexed by the named parameters below. Python fills the array from an aircraft file;
!> the core keeps no copy of it (no module state).
module fp_aircraft
  use, intrinsic :: ieee_arithmetic, only: ieee_is_finite
  use fp_kinds, only: dp
  use fp_status, only: MSG_LEN, FP_OK, FP_ERR_SIZE, FP_ERR_AIRCRAFT, set_error
  implicit none
  private

  integer, parameter, public :: ENGINE_TURBOJET = 1   !< Figures A-1, A-3
  integer, parameter, public :: ENGINE_TURBOPROP = 2  !< Figures A-4, A-5
  integer, parameter, public :: ENGINE_PISTON = 3     !< turbocharged piston, Figures A-6, A-7

  ! K1..K20 sit at AC(1..20): AC(n) is K_n.
  integer, parameter, public :: IX_SW = 21
  integer, parameter, public :: IX_GU = 21            !< GU1..GU3 at 22..24
  integer, parameter, public :: IX_GD = 24            !< GD1..GD4 at 25..28
  integer, parameter, public :: IX_FDM = 28           !< FDM1..FDM3 at 29..31
  integer, parameter, public :: IX_WFIDLE = 32
  integer, parameter, public :: IX_L = 32             !< L1..L4 at 33..36
  integer, parameter, public :: IX_VNE = 37
  integer, parameter, public :: IX_VS = 38
  integer, parameter, public :: IX_MTOW = 39
  integer, parameter, public :: IX_OEW = 40
  integer, parameter, public :: IX_A_TAKEOFF = 40     !< A1..A5 (takeoff) at 41..45
  integer, parameter, public :: IX_A_CLIMB = 45       !< A1..A5 (climb) at 46..50
  integer, parameter, public :: IX_A_CRUISE = 50      !< A1..A5 (cruise) at 51..55
  integer, parameter, public :: NAC = 55

  !> Rows of the maximum fuel flow polynomial of Tables B-1/B-3.
  integer, parameter, public :: PHASE_TAKEOFF = 1
  integer, parameter, public :: PHASE_CLIMB = 2
  integer, parameter, public :: PHASE_CRUISE = 3

  public :: constant_name, constant_required, engine_valid, check_constants

contains

  !> The printed name of AC(idx), e.g. 'K15', 'WFIDLE', 'A3_CLIMB'; blank outside 1..NAC.
  pure function constant_name(idx) result(name)
    integer, intent(in) :: idx
    character(len=16) :: name
    character(len=*), parameter :: phase(3) = [character(len=8) :: '_TAKEOFF', '_CLIMB', '_CRUISE']
    name = ''
    select case (idx)
    case (1:20)
      write (name, '(a,i0)') 'K', idx
    case (IX_SW)
      name = 'SW'
    case (IX_GU + 1:IX_GU + 3)
      write (name, '(a,i0)') 'GU', idx - IX_GU
    case (IX_GD + 1:IX_GD + 4)
      write (name, '(a,i0)') 'GD', idx - IX_GD
    case (IX_FDM + 1:IX_FDM + 3)
      write (name, '(a,i0)') 'FDM', idx - IX_FDM
    case (IX_WFIDLE)
      name = 'WFIDLE'
    case (IX_L + 1:IX_L + 4)
      write (name, '(a,i0)') 'L', idx - IX_L
    case (IX_VNE)
      name = 'VNE'
    case (IX_VS)
      name = 'VS'
    case (IX_MTOW)
      name = 'MTOW'
    case (IX_OEW)
      name = 'OEW'
    case (IX_A_TAKEOFF + 1:IX_A_CRUISE + 5)
      write (name, '(a,i0,a)') 'A', mod(idx - IX_A_TAKEOFF - 1, 5) + 1, &
        trim(phase((idx - IX_A_TAKEOFF - 1) / 5 + 1))
    end select
  end function constant_name

  !> True where an aircraft of this engine form needs AC(idx): K1, K2 and the engine's own
  !> K constants (turbojet K7..K14, turboprop K15..K17, piston K15..K20), and every
  !> non-K constant of Tables B-1/B-3.
  pure logical function constant_required(engine, idx)
    integer, intent(in) :: engine, idx
    select case (idx)
    case (1, 2)
      constant_required = .true.
    case (3:20)
      select case (engine)
      case (ENGINE_TURBOJET)
        constant_required = idx >= 7 .and. idx <= 14
      case (ENGINE_TURBOPROP)
        constant_required = idx >= 15 .and. idx <= 17
      case (ENGINE_PISTON)
        constant_required = idx >= 15
      case default
        constant_required = .false.
      end select
    case (IX_SW:NAC)
      constant_required = .true.
    case default
      constant_required = .false.
    end select
  end function constant_required

  pure logical function engine_valid(engine)
    integer, intent(in) :: engine
    engine_valid = engine == ENGINE_TURBOJET .or. engine == ENGINE_TURBOPROP &
      .or. engine == ENGINE_PISTON
  end function engine_valid

  !> Check an aircraft's constants: the size of AC, finite values, and the physical signs.
  subroutine check_constants(engine, ac, status, message)
    integer, intent(in) :: engine
    real(dp), intent(in) :: ac(:)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    integer :: i
    status = FP_OK
    message = ''
    if (.not. engine_valid(engine)) then
      call set_error(status, message, FP_ERR_AIRCRAFT, 'engine: unknown engine form code')
      return
    end if
    if (size(ac) /= NAC) then
      call set_error(status, message, FP_ERR_SIZE, 'aircraft constants: wrong array size')
      return
    end if
    do i = 1, NAC
      if (.not. ieee_is_finite(ac(i))) then
        call set_error(status, message, FP_ERR_AIRCRAFT, trim(constant_name(i))//': not a finite number')
        return
      end if
    end do
    call positive(IX_SW)
    if (status /= FP_OK) return
    call positive(IX_VNE)
    if (status /= FP_OK) return
    call positive(IX_VS)
    if (status /= FP_OK) return
    call positive(IX_OEW)
    if (status /= FP_OK) return
    if (ac(IX_VS) >= ac(IX_VNE)) then
      call set_error(status, message, FP_ERR_AIRCRAFT, 'VS: stall speed not below VNE')
    else if (ac(IX_MTOW) <= ac(IX_OEW)) then
      call set_error(status, message, FP_ERR_AIRCRAFT, 'MTOW: not above OEW')
    else if (ac(IX_WFIDLE) < 0.0_dp) then
      call set_error(status, message, FP_ERR_AIRCRAFT, 'WFIDLE: negative idle fuel flow')
    end if
  contains
    subroutine positive(ix)
      integer, intent(in) :: ix
      if (ac(ix) <= 0.0_dp) call set_error(status, message, FP_ERR_AIRCRAFT, &
        trim(constant_name(ix))//': must be positive')
    end subroutine positive
  end subroutine check_constants
end module fp_aircraft
