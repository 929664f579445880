!> Kinds and the physical and report constants shared by every module of the core.
module fp_kinds
  implicit none
  private

  integer, parameter, public :: dp = selected_real_kind(15, 307)

  !> Gravitational acceleration, ft/s^2 (A-8).
  real(dp), parameter, public :: G_FTS2 = 32.174_dp
  !> One nautical mile in feet (international nautical mile).
  real(dp), parameter, public :: FT_PER_NMI = 6076.1155_dp
  !> One knot in ft/s, as the dynamic program and Table B-4 use it (FIDELITY F-01).
  real(dp), parameter, public :: FPS_PER_KT = FT_PER_NMI / 3600.0_dp
  !> The kinetic-energy term's constants in the 1982 program: 1 kt = 1.68 ft/s and
  !> g = 32.17 ft/s^2 (FIDELITY F-28).
  real(dp), parameter, public :: KE_FPS_PER_KT_1982 = 1.68_dp
  real(dp), parameter, public :: KE_G_1982 = 32.17_dp
  real(dp), parameter, public :: PI = 3.14159265358979323846_dp
  real(dp), parameter, public :: DEG = PI / 180.0_dp
  !> Absolute zero in degrees Fahrenheit: no air at or below it.
  real(dp), parameter, public :: ABSOLUTE_ZERO_F = -459.67_dp

  !> Section 4.3 step 2b: the fuel burn given to a forbidden move.
  real(dp), parameter, public :: B_FORBIDDEN = 99999.0_dp
  !> Section 4.3 step 2a(5): a node weight above this marks a node that cannot be reached.
  real(dp), parameter, public :: W_UNREACHABLE = 90000.0_dp
end module fp_kinds
