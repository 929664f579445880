!> Density and the pressure altitude of Section 4.3 step 5 (Appendix A.1.4, A-14, A-15).
module fp_atmosphere
  use fp_kinds, only: dp, ABSOLUTE_ZERO_F
  use fp_status, only: MSG_LEN, FP_OK, FP_ERR_VALUE, set_error
  implicit none
  private


  public :: isa_density, density_a14, pressure_altitude_step5, check_temperatures

contains

  !> Standard-atmosphere density at density altitude h (ft), troposphere law; by definition of
  !> density altitude this is the air's density. rho0 is the sea-level density (slug/ft^3).
  pure real(dp) function isa_density(h, rho0)
    real(dp), intent(in) :: h, rho0
    isa_density = rho0 * (1.0_dp - 6.87559e-6_dp * h)**4.25588_dp
  end function isa_density

  !> A-14 (below 36,089 ft) and A-15 (above): density from an actual temperature T (deg F)
  !> and flight level hp (ft). A-15 as printed is a scan slip; read as the isothermal
  !> stratosphere law (FIDELITY F-03).
  pure real(dp) function density_a14(temp_f, hp)
    real(dp), intent(in) :: temp_f, hp
    if (hp <= 36089.0_dp) then
      density_a14 = 1.233_dp / (459.67_dp + temp_f) * (1.0_dp - 0.00000687_dp * hp)**5.2563_dp
    else
      density_a14 = 0.27544_dp / (459.67_dp + temp_f) * exp((36089.0_dp - hp) / (53.35_dp * 389.97_dp))
    end if
  end function density_a14

  !> Section 4.3 step 5: H_p = (Temp_H - 59) / (-.003566), Temp_H in deg F.
  pure real(dp) function pressure_altitude_step5(temp_f)
    real(dp), intent(in) :: temp_f
    pressure_altitude_step5 = (temp_f - 59.0_dp) / (-0.003566_dp)
  end function pressure_altitude_step5


  !> Temperatures (deg F) for A-14/A-15: each above absolute zero.
  pure subroutine check_temperatures(temp_f, status, message)
    real(dp), intent(in) :: temp_f(:)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    status = FP_OK
    message = ''
    if (.not. all(temp_f > ABSOLUTE_ZERO_F)) &
      call set_error(status, message, FP_ERR_VALUE, 'temperature: not above absolute zero')
  end subroutine check_temperatures
end module fp_atmosphere
