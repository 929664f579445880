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
  !> The Boeing 767-300ER model of Franco, Valenzuela and Rivas (Appendix, eq. (11)-(16)):
  !> compressible drag polar, maximum thrust and SFC laws (fortran/jet_model.f90).
  integer, parameter, public :: ENGINE_POLAR_JET = 4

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
  !> The polar jet's constants in the paper's SI units (FIDELITY F-70): S_REF (m^2), T_SL (N),
  !> C_SL (kg/(s N)), L_H (J/kg), CD0_I, CD1_I, CD2_I, then Table 1's k0j, k1j, k2j (j = 1..5).
  integer, parameter, public :: IX_PJ = 55
  integer, parameter, public :: IX_S_REF = 56
  integer, parameter, public :: IX_T_SL = 57
  integer, parameter, public :: IX_C_SL = 58
  integer, parameter, public :: IX_L_H = 59
  integer, parameter, public :: IX_CD0I = 60
  integer, parameter, public :: IX_CD1I = 61
  integer, parameter, public :: IX_CD2I = 62
  integer, parameter, public :: IX_K0J = 62           !< k01..k05 at 63..67
  integer, parameter, public :: IX_K1J = 67           !< k11..k15 at 68..72
  integer, parameter, public :: IX_K2J = 72           !< k21..k25 at 73..77
  !> The speed and altitude envelope, any engine form, 0 where none is given (F-74): VMO (kt
  !> CAS), MMO, HMAX (ft, pressure altitude); and the step 2a(5) threshold WUNREACH (lb), 0 for
  !> the report's 90,000 (F-76).
  integer, parameter, public :: IX_VMO = 78
  integer, parameter, public :: IX_MMO = 79
  integer, parameter, public :: IX_HMAX = 80
  integer, parameter, public :: IX_WUNREACH = 81
  integer, parameter, public :: NAC = 81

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
    case (IX_S_REF)
      name = 'S_REF'
    case (IX_T_SL)
      name = 'T_SL'
    case (IX_C_SL)
      name = 'C_SL'
    case (IX_L_H)
      name = 'L_H'
    case (IX_CD0I)
      name = 'CD0_I'
    case (IX_CD1I)
      name = 'CD1_I'
    case (IX_CD2I)
      name = 'CD2_I'
    case (IX_K0J + 1:IX_K2J + 5)
      write (name, '(a,i0,a,i0)') 'K', (idx - IX_K0J - 1) / 5, '_', mod(idx - IX_K0J - 1, 5) + 1
    case (IX_VMO)
      name = 'VMO'
    case (IX_MMO)
      name = 'MMO'
    case (IX_HMAX)
      name = 'HMAX'
    case (IX_WUNREACH)
      name = 'WUNREACH'
    end select
  end function constant_name

  !> True where an aircraft of this engine form needs AC(idx): K1, K2 and the engine's own
  !> K constants (turbojet K7..K14, turboprop K15..K17, piston K15..K20), and every
  !> non-K constant of Tables B-1/B-3. The polar jet needs its own SI constants, VNE (derived
  !> when 0), VS, MTOW, OEW, WFIDLE, VMO, MMO and HMAX; SW is derived from S_REF.
  pure logical function constant_required(engine, idx)
    integer, intent(in) :: engine, idx
    if (engine == ENGINE_POLAR_JET) then
      constant_required = (idx > IX_PJ .and. idx <= IX_HMAX) .or. any(idx == [IX_VS, IX_MTOW, &
        IX_OEW, IX_WFIDLE])
      return
    end if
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
    case (IX_SW:IX_A_CRUISE + 5)
      constant_required = .true.
    case default
      constant_required = .false.
    end select
  end function constant_required

  pure logical function engine_valid(engine)
    integer, intent(in) :: engine
    engine_valid = engine == ENGINE_TURBOJET .or. engine == ENGINE_TURBOPROP &
      .or. engine == ENGINE_PISTON .or. engine == ENGINE_POLAR_JET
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
