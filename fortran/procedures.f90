!> The standard procedures of Franco, Valenzuela and Rivas ("Optimality of standard flight
!> procedures of commercial aircraft", /work/shared/reference/Franco-standard-procedures-B767.txt,
!> Section 4) flown with the polar jet of fortran/jet_model.f90, and the optima they are
!> compared with (Section 3), all in SI (m, m/s, kg, N, s):
!>   eqs. (1): dV/dt = (T - D)/m - g gamma, dm/dt = -c T, dh/dt = V gamma, dx/dt = V, T = pi T_M;
!>   (5) the constant-CAS speed law V_C(h), (6) the constant-Mach law V_M(h) = M a(h).
!> On a speed law V(h) eqs. (1) give, with E = h + V^2/(2 g), dE/dt = (T - D) V/(m g) and
!> dE/dh = 1 + V V'(h)/g, so that h is the independent variable:
!>   dt/dh = m g (1 + V V'/g) / ((T - D) V),  dm/dh = -c T dt/dh,  dx/dh = V dt/dh;
!> at constant altitude (gamma = 0) V is: dt/dV = m / (T - D); at constant speed x is.
!> Every integration is a fixed-step classical Runge-Kutta (RK4) over each segment.
!> The optima:
!>   climb (min fuel, fixed rating): the energy-state solution, h*(E) = argmin over h of
!>     c T m g / ((T - D) V) at each E (the singular arc of the paper's problem: lambda_h = 0 and
!>     H = 0 give exactly this stationarity), integrated in E (FIDELITY F-92);
!>   descent (max range, T = 0): dE/dt = -D V/(m g), x = integral (W/D) dE, h*(E) = argmax W/D
!>     (FIDELITY F-93);
!>   cruise (min fuel, constant altitude, fixed time): the singular arc of eqs. (1) with
!>     gamma = 0 and pi the control, bang-singular-bang (FIDELITY F-94).
!> The report's turboprop (the King Air) flies the same equations with the thrust law of its
!> fuel form (FIDELITY F-105): T_M = (WF_max(h) - K16 e^(K17 h))/(K15 V), its drag Figure 2-1's
!> (F-106) and its fuel flow K15 V T + K16 e^(K17 h) floored at WFIDLE in place of c T; every
!> routine takes the engine code, forces and fuel_flow choose by it. The singular-arc cruise
!> optimum is for the polar jet only (F-108).
!> No routine stops the process: status and message (fortran/status.f90).
module fp_procedures
  use, intrinsic :: ieee_arithmetic, only: ieee_is_finite
  use fp_kinds, only: dp
  use fp_status, only: MSG_LEN, FP_OK, FP_ERR_VALUE, FP_ERR_INFEASIBLE, set_error, real_text
  use fp_kinds, only: FPS_PER_KT, G_FTS2
  use fp_aircraft, only: NAC, ENGINE_POLAR_JET, PHASE_CLIMB
  use fp_fuel_burn, only: thrust_fn, turboprop_max_thrust, turboprop_fuel_flow
  use fp_performance, only: slug_per_ft3
  use fp_jet_model, only: G0, T_SL_ISA, P_SL_ISA, isa, speed_of_sound, polar_drag, max_thrust, &
    specific_fuel_consumption, tas_from_cas, cas_from_tas, M_PER_FT, KG_PER_LB, N_PER_LBF
  implicit none
  private

  !> Columns of a recorded profile: t (s), x (m), h (m), V (m/s TAS), m (kg), gamma (rad),
  !> rating pi = T/T_M, Mach, CAS (m/s).
  integer, parameter, public :: NCOL = 9
  !> Length of a result array (its entries are named by each routine).
  integer, parameter, public :: NRES = 10
  integer, parameter, public :: LAW_CAS = 1, LAW_MACH = 2
  !> RK4 steps: per level segment (in V), per speed-law segment (in h), per constant-speed or
  !> singular cruise arc (in x), and over the energy range of an energy-state solution.
  integer, parameter, public :: NS_LEVEL = 60, NS_LAW = 120, NS_CRUISE = 120, NS_ARC = 60, NS_ENERGY = 400
  real(dp), parameter :: BIG = 1.0e30_dp
  real(dp), parameter :: GOLD = 0.6180339887498949_dp
  !> Highest Mach of any point flown: the polar's K(M) of eq. (12) is singular at M = 1.
  real(dp), parameter :: MACH_LIMIT = 0.98_dp

  public :: forces, fuel_flow, law_speed, climb_procedure, climb_optimize, climb_energy_state, descent_procedure, &
    descent_optimize, descent_energy_state, cruise_procedure, cruise_optimum, cruise_dynamic_program

contains

  ! ---------------------------------------------------------------------------------------
  ! The model at a point
  ! ---------------------------------------------------------------------------------------

  !> Thrust pi T_M (N), drag (N), c (kg/(s N)) and T_M (N) at altitude h (m), TAS v (m/s), mass
  !> m (kg) and rating pi; ok is false beyond MACH_LIMIT; flow the fuel flow (kg/s) at the
  !> thrust. The polar jet: Franco et al. (11)-(16), c the SFC. A report turboprop (FIDELITY
  !> F-106): the drag of Figure 2-1's F_n at constant altitude and speed (thrust_fn: K1, K2,
  !> clean, R1 = R2 = 1) on the ISA density, T_M the maximum thrust of F-105 (the climb row of
  !> A1..A5) and c = dWF/dT = K15 V, all converted from lb, lbf, ft, ft/s and slug/ft^3.
  pure subroutine forces(engine, ac, h, v, m, rating, thrust, drag, c, tmax, ok, flow)
    integer, intent(in) :: engine
    real(dp), intent(in) :: ac(NAC), h, v, m, rating
    real(dp), intent(out) :: thrust, drag, c, tmax
    logical, intent(out) :: ok
    real(dp), intent(out), optional :: flow
    real(dp) :: temp, p, rho, mach, cl, theta, hft, vfps
    call isa(h, temp, p, rho)
    theta = temp / T_SL_ISA
    mach = v / speed_of_sound(temp)
    ok = mach > 0.0_dp .and. mach < MACH_LIMIT
    if (.not. ok) then
      thrust = 0.0_dp; drag = BIG; c = 0.0_dp; tmax = 0.0_dp
      if (present(flow)) flow = 0.0_dp
      return
    end if
    if (engine == ENGINE_POLAR_JET) then
      call polar_drag(ac, rho, v, m * G0, mach, drag, cl)
      tmax = max_thrust(ac, p / P_SL_ISA, theta, mach)
      c = specific_fuel_consumption(ac, theta, mach)
    else
      hft = h / M_PER_FT
      vfps = v / M_PER_FT
      drag = thrust_fn(hft, hft, vfps / FPS_PER_KT, vfps / FPS_PER_KT, 1.0_dp, m / KG_PER_LB, slug_per_ft3(rho), &
        1.0_dp, 1.0_dp, ac, FPS_PER_KT, FPS_PER_KT, G_FTS2) * N_PER_LBF      ! FIDELITY F-106
      tmax = max(turboprop_max_thrust(ac, hft, vfps, PHASE_CLIMB), 0.0_dp) * N_PER_LBF   ! FIDELITY F-105
      c = ac(15) * vfps * KG_PER_LB / N_PER_LBF
    end if
    thrust = rating * tmax
    if (present(flow)) flow = fuel_flow(engine, ac, h, v, thrust, c)
  end subroutine forces

  !> The fuel flow (kg/s) at thrust (N), altitude h (m), TAS v (m/s), c forces' c: the polar
  !> jet's c T; the turboprop's K15 V T + K16 exp(K17 h), floored at WFIDLE (F-105).
  pure real(dp) function fuel_flow(engine, ac, h, v, thrust, c)
    integer, intent(in) :: engine
    real(dp), intent(in) :: ac(NAC), h, v, thrust, c
    if (engine == ENGINE_POLAR_JET) then
      fuel_flow = c * thrust
    else
      fuel_flow = turboprop_fuel_flow(ac, h / M_PER_FT, v / M_PER_FT, thrust / N_PER_LBF) * KG_PER_LB
    end if
  end function fuel_flow

  !> Eq. (5) (law LAW_CAS, value the CAS in m/s) or eq. (6) (LAW_MACH, value the Mach number):
  !> the true airspeed (m/s) at altitude h (m).
  pure real(dp) function law_speed(law, value, h)
    integer, intent(in) :: law
    real(dp), intent(in) :: value, h
    real(dp) :: temp, p, rho
    call isa(h, temp, p, rho)
    if (law == LAW_CAS) then
      law_speed = tas_from_cas(value, p, temp)
    else
      law_speed = value * speed_of_sound(temp)
    end if
  end function law_speed

  !> dV/dh (1/s) of a speed law, by a central difference over 1 m.
  pure real(dp) function law_slope(law, value, h)
    integer, intent(in) :: law
    real(dp), intent(in) :: value, h
    law_slope = law_speed(law, value, h + 0.5_dp) - law_speed(law, value, h - 0.5_dp)
  end function law_slope

  !> Append one row to a profile (nothing when it is full or has no rows).
  pure subroutine put(prof, np, t, x, h, v, m, gamma, rating)
    real(dp), intent(inout) :: prof(:, :)
    integer, intent(inout) :: np
    real(dp), intent(in) :: t, x, h, v, m, gamma, rating
    real(dp) :: temp, p, rho
    if (np >= size(prof, 1)) return
    np = np + 1
    call isa(h, temp, p, rho)
    prof(np, :) = [t, x, h, v, m, gamma, rating, v / speed_of_sound(temp), cas_from_tas(v, p, temp)]
  end subroutine put

  ! ---------------------------------------------------------------------------------------
  ! Segments: y = (t s, m kg, x m)
  ! ---------------------------------------------------------------------------------------

  !> Rates d(t, m, x)/dh along speed law (law, value) at rating pi; ok false where the excess
  !> thrust has not the sign of the altitude change (dir = +1 climb, -1 descent).
  pure subroutine law_rates(engine, ac, law, value, rating, dir, h, y, f, v, gamma, ok)
    integer, intent(in) :: engine
    real(dp), intent(in) :: ac(NAC), value, rating, dir, h, y(3)
    integer, intent(in) :: law
    real(dp), intent(out) :: f(3), v, gamma
    logical, intent(out) :: ok
    real(dp) :: thrust, drag, c, tmax, dtdh, fl
    v = law_speed(law, value, h)
    call forces(engine, ac, h, v, y(2), rating, thrust, drag, c, tmax, ok, fl)
    f = 0.0_dp
    gamma = 0.0_dp
    if (.not. ok) return
    ok = (thrust - drag) * dir > 0.0_dp
    if (.not. ok) return
    dtdh = y(2) * G0 * (1.0_dp + v * law_slope(law, value, h) / G0) / ((thrust - drag) * v)
    ok = dtdh * dir > 0.0_dp
    if (.not. ok) return
    f = [dtdh, -fl * dtdh, v * dtdh]
    gamma = 1.0_dp / (v * dtdh)
  end subroutine law_rates

  !> Fly speed law (law, value) from h_a to h_b at rating pi (RK4 in h, NS_LAW steps).
  pure subroutine fly_law(engine, ac, law, value, rating, h_a, h_b, y, prof, np, ok)
    integer, intent(in) :: engine
    real(dp), intent(in) :: ac(NAC), value, rating, h_a, h_b
    integer, intent(in) :: law
    real(dp), intent(inout) :: y(3), prof(:, :)
    integer, intent(inout) :: np
    logical, intent(out) :: ok
    real(dp) :: dh, dir, h, f1(3), f2(3), f3(3), f4(3), v, gamma
    integer :: k
    dir = sign(1.0_dp, h_b - h_a)
    dh = (h_b - h_a) / NS_LAW
    do k = 1, NS_LAW
      h = h_a + (k - 1) * dh
      call law_rates(engine, ac, law, value, rating, dir, h, y, f1, v, gamma, ok)
      if (.not. ok) return
      if (k == 1 .and. np > 0) prof(np, 6) = gamma
      call law_rates(engine, ac, law, value, rating, dir, h + 0.5_dp * dh, y + 0.5_dp * dh * f1, f2, v, gamma, ok)
      if (.not. ok) return
      call law_rates(engine, ac, law, value, rating, dir, h + 0.5_dp * dh, y + 0.5_dp * dh * f2, f3, v, gamma, ok)
      if (.not. ok) return
      call law_rates(engine, ac, law, value, rating, dir, h + dh, y + dh * f3, f4, v, gamma, ok)
      if (.not. ok) return
      y = y + dh / 6.0_dp * (f1 + 2.0_dp * f2 + 2.0_dp * f3 + f4)
      call law_rates(engine, ac, law, value, rating, dir, h + dh, y, f4, v, gamma, ok)
      if (.not. ok) return
      call put(prof, np, y(1), y(3), h + dh, v, y(2), gamma, rating)
    end do
  end subroutine fly_law

  !> Rates d(t, m, x)/dV at constant altitude h and rating pi; ok false where T - D has not the
  !> sign of the speed change dir.
  pure subroutine level_rates(engine, ac, h, rating, dir, v, y, f, ok)
    integer, intent(in) :: engine
    real(dp), intent(in) :: ac(NAC), h, rating, dir, v, y(3)
    real(dp), intent(out) :: f(3)
    logical, intent(out) :: ok
    real(dp) :: thrust, drag, c, tmax, dtdv, fl
    call forces(engine, ac, h, v, y(2), rating, thrust, drag, c, tmax, ok, fl)
    f = 0.0_dp
    if (.not. ok) return
    ok = (thrust - drag) * dir > 0.0_dp
    if (.not. ok) return
    dtdv = y(2) / (thrust - drag)
    f = [dtdv, -fl * dtdv, v * dtdv]
  end subroutine level_rates

  !> Accelerate or decelerate at constant altitude h from v_a to v_b at rating pi (RK4 in V).
  pure subroutine fly_level(engine, ac, h, rating, v_a, v_b, y, prof, np, ok)
    integer, intent(in) :: engine
    real(dp), intent(in) :: ac(NAC), h, rating, v_a, v_b
    real(dp), intent(inout) :: y(3), prof(:, :)
    integer, intent(inout) :: np
    logical, intent(out) :: ok
    real(dp) :: dv, dir, v, f1(3), f2(3), f3(3), f4(3)
    integer :: k
    ok = .true.
    if (abs(v_b - v_a) < 1.0e-9_dp) return
    dir = sign(1.0_dp, v_b - v_a)
    dv = (v_b - v_a) / NS_LEVEL
    if (np > 0) prof(np, 7) = rating
    do k = 1, NS_LEVEL
      v = v_a + (k - 1) * dv
      call level_rates(engine, ac, h, rating, dir, v, y, f1, ok)
      if (.not. ok) return
      call level_rates(engine, ac, h, rating, dir, v + 0.5_dp * dv, y + 0.5_dp * dv * f1, f2, ok)
      if (.not. ok) return
      call level_rates(engine, ac, h, rating, dir, v + 0.5_dp * dv, y + 0.5_dp * dv * f2, f3, ok)
      if (.not. ok) return
      call level_rates(engine, ac, h, rating, dir, v + dv, y + dv * f3, f4, ok)
      if (.not. ok) return
      y = y + dv / 6.0_dp * (f1 + 2.0_dp * f2 + 2.0_dp * f3 + f4)
      call put(prof, np, y(1), y(3), h, v + dv, y(2), 0.0_dp, rating)
    end do
  end subroutine fly_level

  !> Level flight at constant altitude h and speed v for a distance dist (RK4 in x): T = D, so
  !> dm/dx = -c D / V; ok false where D is above pi_max T_M.
  subroutine fly_constant(engine, ac, h, v, pi_max, dist, y, prof, np, ok)
    integer, intent(in) :: engine
    real(dp), intent(in) :: ac(NAC), h, v, pi_max, dist
    real(dp), intent(inout) :: y(3), prof(:, :)
    integer, intent(inout) :: np
    logical, intent(out) :: ok
    real(dp) :: dx, f1(3), f2(3), f3(3), f4(3), tmax, drag
    integer :: k
    ok = .true.
    if (dist <= 0.0_dp) return
    dx = dist / NS_CRUISE
    do k = 1, NS_CRUISE
      call rates(y, f1)
      if (.not. ok) return
      if (k == 1 .and. np > 0) prof(np, 7) = drag / tmax
      call rates(y + 0.5_dp * dx * f1, f2)
      call rates(y + 0.5_dp * dx * f2, f3)
      call rates(y + dx * f3, f4)
      if (.not. ok) return
      y = y + dx / 6.0_dp * (f1 + 2.0_dp * f2 + 2.0_dp * f3 + f4)
      call rates(y, f4)
      call put(prof, np, y(1), y(3), h, v, y(2), 0.0_dp, drag / tmax)
    end do
  contains
    subroutine rates(yy, f)
      real(dp), intent(in) :: yy(3)
      real(dp), intent(out) :: f(3)
      real(dp) :: thrust, c
      logical :: okk
      call forces(engine, ac, h, v, yy(2), 1.0_dp, thrust, drag, c, tmax, okk)
      ok = ok .and. okk .and. drag <= pi_max * tmax
      f = [1.0_dp / v, -fuel_flow(engine, ac, h, v, drag, c) / v, 1.0_dp]
    end subroutine rates
  end subroutine fly_constant

  ! ---------------------------------------------------------------------------------------
  ! 4.1 The optimized CAS/Mach climb
  ! ---------------------------------------------------------------------------------------

  !> The CAS/Mach climb of Section 4.1 at rating pi from (h_i m, v_i m/s TAS, mass m_i kg) to
  !> (h_f, v_f): 1) level acceleration at h_i to the schedule's speed, 2) constant CAS cas_c
  !> (m/s) to the transition altitude h_2 where its Mach reaches mach_c, 3) constant Mach mach_c
  !> to h_f, 4) level acceleration at h_f to v_f. The schedule is V(h) = min(V_C(h), V_M(h)).
  !> res: 1 fuel (kg), 2 time (s), 3 range (m), 4 h_2 (m), 5 final mass (kg).
  pure subroutine climb_procedure(engine, ac, m_i, h_i, v_i, h_f, v_f, rating, cas_c, mach_c, prof, np, res, &
      status, message)
    integer, intent(in) :: engine
    real(dp), intent(in) :: ac(NAC), m_i, h_i, v_i, h_f, v_f, rating, cas_c, mach_c
    real(dp), intent(inout) :: prof(:, :)
    integer, intent(out) :: np
    real(dp), intent(out) :: res(NRES)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    real(dp) :: y(3), v1, v4, h2
    logical :: ok
    res = 0.0_dp
    np = 0
    status = FP_OK
    message = ''
    y = [0.0_dp, m_i, 0.0_dp]
    call put(prof, np, 0.0_dp, 0.0_dp, h_i, v_i, m_i, 0.0_dp, rating)
    v1 = min(law_speed(LAW_CAS, cas_c, h_i), law_speed(LAW_MACH, mach_c, h_i))
    if (v1 < v_i - 1.0e-6_dp) then
      call set_error(status, message, FP_ERR_VALUE, 'cas_c, mach_c: the schedule''s speed at h_i is below the &
        &initial speed; a climb at constant rating cannot decelerate'); return
    end if
    h2 = crossover(cas_c, mach_c, h_i, h_f)
    call fly_level(engine, ac, h_i, rating, v_i, max(v1, v_i), y, prof, np, ok)
    if (ok .and. h2 > h_i) call fly_law(engine, ac, LAW_CAS, cas_c, rating, h_i, h2, y, prof, np, ok)
    if (ok .and. h_f > h2) call fly_law(engine, ac, LAW_MACH, mach_c, rating, h2, h_f, y, prof, np, ok)
    if (.not. ok) then
      call set_error(status, message, FP_ERR_INFEASIBLE, 'climb: the thrust at rating '//real_text(rating * 100)// &
        ' % does not exceed the drag on the CAS/Mach schedule'); return
    end if
    v4 = min(law_speed(LAW_CAS, cas_c, h_f), law_speed(LAW_MACH, mach_c, h_f))
    if (v4 > v_f + 1.0e-6_dp) then
      call set_error(status, message, FP_ERR_VALUE, 'cas_c, mach_c: the schedule''s speed at h_f is above the &
        &final speed; a climb at constant rating cannot decelerate'); return
    end if
    if (np > 0) prof(np, 6) = 0.0_dp
    call fly_level(engine, ac, h_f, rating, v4, max(v4, v_f), y, prof, np, ok)
    if (.not. ok) then
      call set_error(status, message, FP_ERR_INFEASIBLE, 'climb: the thrust does not exceed the drag in the &
        &final acceleration'); return
    end if
    res(1:5) = [m_i - y(2), y(1), y(3), h2, y(2)]
  end subroutine climb_procedure

  !> The transition altitude (m): where the Mach number of CAS cas_c reaches mach_c, in
  !> [h_lo, h_hi] (h_lo when already above, h_hi when never reached); by bisection.
  pure real(dp) function crossover(cas_c, mach_c, h_lo, h_hi)
    real(dp), intent(in) :: cas_c, mach_c, h_lo, h_hi
    real(dp) :: a, b, mid
    integer :: it
    if (law_speed(LAW_CAS, cas_c, h_lo) >= law_speed(LAW_MACH, mach_c, h_lo)) then
      crossover = h_lo; return
    end if
    if (law_speed(LAW_CAS, cas_c, h_hi) <= law_speed(LAW_MACH, mach_c, h_hi)) then
      crossover = h_hi; return
    end if
    a = h_lo
    b = h_hi
    do it = 1, 60
      mid = 0.5_dp * (a + b)
      if (law_speed(LAW_CAS, cas_c, mid) < law_speed(LAW_MACH, mach_c, mid)) then
        a = mid
      else
        b = mid
      end if
    end do
    crossover = 0.5_dp * (a + b)
  end function crossover

  !> The optimization (7)-(8) of the climb: CAS_c in [cas_lo, cas_hi] (m/s) and M_c in
  !> [mach_lo, mach_hi] minimizing the fuel (a 9 x 9 grid, then nested golden sections in the
  !> best cell's neighbourhood). FIDELITY F-90 (the bounds). res: 1 fuel (kg), 2 CAS_c* (m/s),
  !> 3 M_c*, 4 evaluations.
  subroutine climb_optimize(engine, ac, m_i, h_i, v_i, h_f, v_f, rating, cas_lo, cas_hi, mach_lo, mach_hi, res, &
      status, message)
    integer, intent(in) :: engine
    real(dp), intent(in) :: ac(NAC), m_i, h_i, v_i, h_f, v_f, rating, cas_lo, cas_hi, mach_lo, mach_hi
    real(dp), intent(out) :: res(NRES)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    integer, parameter :: NG = 9, NGOLD = 28
    real(dp) :: cg(NG), mg(NG), f, best, a, b, c1, c2, f1, f2, mbest, m1, m2
    integer :: i, j, ib, jb, it, nev
    res = 0.0_dp
    status = FP_OK
    message = ''
    nev = 0
    if (.not. (cas_hi >= cas_lo .and. mach_hi >= mach_lo .and. cas_lo > 0.0_dp .and. mach_lo > 0.0_dp)) then
      call set_error(status, message, FP_ERR_VALUE, 'climb bounds: need 0 < cas_lo <= cas_hi, 0 < mach_lo <= mach_hi')
      return
    end if
    best = BIG
    ib = 1
    jb = 1
    do i = 1, NG
      cg(i) = cas_lo + (cas_hi - cas_lo) * (i - 1) / (NG - 1)
      mg(i) = mach_lo + (mach_hi - mach_lo) * (i - 1) / (NG - 1)
    end do
    do i = 1, NG
      do j = 1, NG
        f = fuel(cg(i), mg(j))
        if (f < best) then
          best = f; ib = i; jb = j
        end if
      end do
    end do
    if (best >= BIG) then
      call set_error(status, message, FP_ERR_INFEASIBLE, 'climb: no CAS/Mach schedule in the bounds is flyable')
      return
    end if
    ! outer golden section on CAS_c over the neighbouring cells, inner on M_c
    a = cg(max(ib - 1, 1))
    b = cg(min(ib + 1, NG))
    c1 = b - GOLD * (b - a)
    c2 = a + GOLD * (b - a)
    f1 = inner(c1, m1)
    f2 = inner(c2, m2)
    do it = 1, NGOLD
      if (f1 <= f2) then
        b = c2; c2 = c1; f2 = f1; m2 = m1
        c1 = b - GOLD * (b - a)
        f1 = inner(c1, m1)
      else
        a = c1; c1 = c2; f1 = f2; m1 = m2
        c2 = a + GOLD * (b - a)
        f2 = inner(c2, m2)
      end if
    end do
    if (f1 <= f2) then
      res(1:4) = [f1, c1, m1, real(nev, dp)]
    else
      res(1:4) = [f2, c2, m2, real(nev, dp)]
    end if
    ! the grid point may still be better (a flat or cornered optimum)
    if (best < res(1)) res(1:3) = [best, cg(ib), mg(jb)]
  contains
    real(dp) function fuel(cas, mach)
      real(dp), intent(in) :: cas, mach
      real(dp) :: r(NRES), dummy(0, NCOL)
      integer :: n, st
      character(len=MSG_LEN) :: msg
      nev = nev + 1
      call climb_procedure(engine, ac, m_i, h_i, v_i, h_f, v_f, rating, cas, mach, dummy, n, r, st, msg)
      fuel = merge(r(1), BIG, st == FP_OK)
    end function fuel

    !> min over M_c of the fuel at CAS_c = cas (golden section); mbest the M_c.
    real(dp) function inner(cas, mopt)
      real(dp), intent(in) :: cas
      real(dp), intent(out) :: mopt
      real(dp) :: aa, bb, d1, d2, g1, g2
      integer :: k
      aa = mg(max(jb - 1, 1))
      bb = mg(min(jb + 1, NG))
      d1 = bb - GOLD * (bb - aa)
      d2 = aa + GOLD * (bb - aa)
      g1 = fuel(cas, d1)
      g2 = fuel(cas, d2)
      do k = 1, NGOLD
        if (g1 <= g2) then
          bb = d2; d2 = d1; g2 = g1
          d1 = bb - GOLD * (bb - aa)
          g1 = fuel(cas, d1)
        else
          aa = d1; d1 = d2; g1 = g2
          d2 = aa + GOLD * (bb - aa)
          g2 = fuel(cas, d2)
        end if
      end do
      if (g1 <= g2) then
        inner = g1; mopt = d1
      else
        inner = g2; mopt = d2
      end if
      mbest = mopt
    end function inner
  end subroutine climb_optimize

  ! ---------------------------------------------------------------------------------------
  ! Energy-state optima (climb and descent)
  ! ---------------------------------------------------------------------------------------

  !> At energy height e (m) and mass m (kg): the altitude h* in [h_lo, h_hi] minimizing the
  !> climb's c T m g / ((T - D) V) (mode 1, rating pi) or the drag D (mode 2, T = 0: W/D
  !> greatest); a 48-point scan, then a golden section in the best interval. Out: h*, the
  !> rates d(t, m, x)/dE there, V, and ok (false when no altitude climbs).
  pure subroutine energy_point(engine, ac, mode, rating, e, m, h_lo, h_hi, hstar, f, v, ok)
    integer, intent(in) :: engine
    real(dp), intent(in) :: ac(NAC), rating, e, m, h_lo, h_hi
    integer, intent(in) :: mode
    real(dp), intent(out) :: hstar, f(3), v
    logical, intent(out) :: ok
    integer, parameter :: NSCAN = 48, NG = 40
    real(dp) :: top, h, best, cost, a, b, c1, c2, f1, f2, thrust, drag, c, tmax, dtde, fl
    integer :: i, ib
    logical :: okp
    top = min(h_hi, e - 40.0_dp**2 / (2.0_dp * G0))
    ok = top >= h_lo
    f = 0.0_dp
    hstar = h_lo
    v = 0.0_dp
    if (.not. ok) return
    best = BIG
    ib = 0
    do i = 0, NSCAN
      h = h_lo + (top - h_lo) * i / NSCAN
      cost = point_cost(h)
      if (cost < best) then
        best = cost; ib = i
      end if
    end do
    ok = best < BIG
    if (.not. ok) return
    a = h_lo + (top - h_lo) * max(ib - 1, 0) / NSCAN
    b = h_lo + (top - h_lo) * min(ib + 1, NSCAN) / NSCAN
    c1 = b - GOLD * (b - a)
    c2 = a + GOLD * (b - a)
    f1 = point_cost(c1)
    f2 = point_cost(c2)
    do i = 1, NG
      if (f1 <= f2) then
        b = c2; c2 = c1; f2 = f1
        c1 = b - GOLD * (b - a)
        f1 = point_cost(c1)
      else
        a = c1; c1 = c2; f1 = f2
        c2 = a + GOLD * (b - a)
        f2 = point_cost(c2)
      end if
    end do
    hstar = merge(c1, c2, f1 <= f2)
    ! a bound wins when it is the scan's best and no interior point beats it
    if (ib == 0 .and. point_cost(h_lo) <= min(f1, f2)) hstar = h_lo
    if (ib == NSCAN .and. point_cost(top) <= min(f1, f2)) hstar = top
    v = sqrt(2.0_dp * G0 * (e - hstar))
    call forces(engine, ac, hstar, v, m, merge(rating, 0.0_dp, mode == 1), thrust, drag, c, tmax, okp, fl)
    ok = okp
    if (.not. ok) return
    dtde = m * G0 / ((thrust - drag) * v)
    f = [dtde, -fl * dtde, v * dtde]
  contains
    pure real(dp) function point_cost(hh)
      real(dp), intent(in) :: hh
      real(dp) :: vv, th, dr, cc, tm, fl
      logical :: okk
      vv = sqrt(max(2.0_dp * G0 * (e - hh), 0.0_dp))
      call forces(engine, ac, hh, vv, m, merge(rating, 0.0_dp, mode == 1), th, dr, cc, tm, okk, fl)
      point_cost = BIG
      if (.not. okk) return
      if (mode == 1) then
        if (th - dr > 0.0_dp) point_cost = fl * m * G0 / ((th - dr) * vv)
      else
        point_cost = dr
      end if
    end function point_cost
  end subroutine energy_point

  !> RK4 in E from (h_i, v_i) to (h_f, v_f) on h*(E) in [min(h_i,h_f), max(h_i,h_f)] (mode 1 the
  !> climb at rating pi, mode 2 the unpowered descent). res: 1 fuel (kg), 2 time (s), 3 range
  !> (m), 4 1 when h*(E) is monotone, 5 the largest step of h* against the flight direction (m),
  !> 6 h*(E_f) (m): below h_f the last point is reached by an exchange of speed for height at
  !> constant E (a zoom, free in the energy-state model), 7 final mass (kg).
  pure subroutine energy_state(engine, ac, mode, m_i, h_i, v_i, h_f, v_f, rating, prof, np, res, status, message)
    integer, intent(in) :: engine
    real(dp), intent(in) :: ac(NAC), m_i, h_i, v_i, h_f, v_f, rating
    integer, intent(in) :: mode
    real(dp), intent(inout) :: prof(:, :)
    integer, intent(out) :: np
    real(dp), intent(out) :: res(NRES)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    real(dp) :: e_i, e_f, de, e, y(3), f1(3), f2(3), f3(3), f4(3), hs, v, hprev, back, h_lo, h_hi, gam
    real(dp) :: xprev
    integer :: k
    logical :: ok, mono
    res = 0.0_dp
    np = 0
    status = FP_OK
    message = ''
    e_i = h_i + v_i**2 / (2.0_dp * G0)
    e_f = h_f + v_f**2 / (2.0_dp * G0)
    if ((mode == 1 .and. e_f <= e_i) .or. (mode == 2 .and. e_f >= e_i)) then
      call set_error(status, message, FP_ERR_VALUE, 'energy: the final energy height must be above the initial &
        &for a climb, below for a descent'); return
    end if
    h_lo = min(h_i, h_f)
    h_hi = max(h_i, h_f)
    de = (e_f - e_i) / NS_ENERGY
    y = [0.0_dp, m_i, 0.0_dp]
    call put(prof, np, 0.0_dp, 0.0_dp, h_i, v_i, m_i, 0.0_dp, merge(rating, 0.0_dp, mode == 1))
    hprev = h_i
    xprev = 0.0_dp
    mono = .true.
    back = 0.0_dp
    do k = 1, NS_ENERGY
      e = e_i + (k - 1) * de
      call energy_point(engine, ac, mode, rating, e, y(2), h_lo, h_hi, hs, f1, v, ok)
      if (ok) call energy_point(engine, ac, mode, rating, e + 0.5_dp * de, y(2) + 0.5_dp * de * f1(2), h_lo, h_hi, hs, &
        f2, v, ok)
      if (ok) call energy_point(engine, ac, mode, rating, e + 0.5_dp * de, y(2) + 0.5_dp * de * f2(2), h_lo, h_hi, hs, &
        f3, v, ok)
      if (ok) call energy_point(engine, ac, mode, rating, e + de, y(2) + de * f3(2), h_lo, h_hi, hs, f4, v, ok)
      if (.not. ok) then
        call set_error(status, message, FP_ERR_INFEASIBLE, 'energy state: no altitude with positive excess &
          &thrust at energy height '//real_text(e)//' m'); return
      end if
      y = y + de / 6.0_dp * (f1 + 2.0_dp * f2 + 2.0_dp * f3 + f4)
      call energy_point(engine, ac, mode, rating, e + de, y(2), h_lo, h_hi, hs, f4, v, ok)
      if ((hs - hprev) * (h_f - h_i) < -1.0_dp) mono = .false.
      back = max(back, -(hs - hprev) * sign(1.0_dp, h_f - h_i))
      gam = 0.0_dp
      if (abs(y(3) - xprev) > 0.0_dp) gam = (hs - hprev) / (y(3) - xprev)
      call put(prof, np, y(1), y(3), hs, v, y(2), gam, merge(rating, 0.0_dp, mode == 1))
      hprev = hs
      xprev = y(3)
    end do
    res(1:7) = [m_i - y(2), y(1), y(3), merge(1.0_dp, 0.0_dp, mono), back, hs, y(2)]
  end subroutine energy_state

  !> The minimum-fuel climb at rating pi by the energy state (F-92); res as energy_state's.
  pure subroutine climb_energy_state(engine, ac, m_i, h_i, v_i, h_f, v_f, rating, prof, np, res, status, message)
    integer, intent(in) :: engine
    real(dp), intent(in) :: ac(NAC), m_i, h_i, v_i, h_f, v_f, rating
    real(dp), intent(inout) :: prof(:, :)
    integer, intent(out) :: np
    real(dp), intent(out) :: res(NRES)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    call energy_state(engine, ac, 1, m_i, h_i, v_i, h_f, v_f, rating, prof, np, res, status, message)
  end subroutine climb_energy_state

  !> The maximum-range unpowered descent by the energy state: h*(E) = argmax W/D (F-93).
  pure subroutine descent_energy_state(engine, ac, m, h_i, v_i, h_f, v_f, prof, np, res, status, message)
    integer, intent(in) :: engine
    real(dp), intent(in) :: ac(NAC), m, h_i, v_i, h_f, v_f
    real(dp), intent(inout) :: prof(:, :)
    integer, intent(out) :: np
    real(dp), intent(out) :: res(NRES)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    call energy_state(engine, ac, 2, m, h_i, v_i, h_f, v_f, 0.0_dp, prof, np, res, status, message)
  end subroutine descent_energy_state

  ! ---------------------------------------------------------------------------------------
  ! 4.3 The optimized constant-CAS descent
  ! ---------------------------------------------------------------------------------------

  !> The constant-CAS descent of Section 4.3, zero thrust, mass m (kg) constant: 1) level
  !> deceleration at h_i from v_i to V_C(h_i), 2) constant CAS cas_d (m/s) to h_f, 3) level
  !> deceleration at h_f to v_f. res: 1 range (m), 2 time (s), 3 0 (no fuel).
  pure subroutine descent_procedure(engine, ac, m, h_i, v_i, h_f, v_f, cas_d, prof, np, res, status, message)
    integer, intent(in) :: engine
    real(dp), intent(in) :: ac(NAC), m, h_i, v_i, h_f, v_f, cas_d
    real(dp), intent(inout) :: prof(:, :)
    integer, intent(out) :: np
    real(dp), intent(out) :: res(NRES)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    real(dp) :: y(3), v1, v3
    logical :: ok
    res = 0.0_dp
    np = 0
    status = FP_OK
    message = ''
    y = [0.0_dp, m, 0.0_dp]
    call put(prof, np, 0.0_dp, 0.0_dp, h_i, v_i, m, 0.0_dp, 0.0_dp)
    v1 = law_speed(LAW_CAS, cas_d, h_i)
    v3 = law_speed(LAW_CAS, cas_d, h_f)
    if (v1 > v_i + 1.0e-6_dp .or. v3 < v_f - 1.0e-6_dp) then
      call set_error(status, message, FP_ERR_VALUE, 'cas_d: outside [CAS_f, CAS_i]; an unpowered level &
        &segment cannot accelerate'); return
    end if
    call fly_level(engine, ac, h_i, 0.0_dp, v_i, min(v1, v_i), y, prof, np, ok)
    if (ok) call fly_law(engine, ac, LAW_CAS, cas_d, 0.0_dp, h_i, h_f, y, prof, np, ok)
    if (ok) then
      if (np > 0) prof(np, 6) = 0.0_dp
      call fly_level(engine, ac, h_f, 0.0_dp, v3, v_f, y, prof, np, ok)
    end if
    if (.not. ok) then
      call set_error(status, message, FP_ERR_INFEASIBLE, 'descent: a point beyond the polar''s Mach range'); return
    end if
    res(1:3) = [y(3), y(1), m - y(2)]
  end subroutine descent_procedure

  !> The optimization (9)-(10): CAS_d in [cas_lo, cas_hi] (m/s) of greatest range (a 21-point
  !> scan, then a golden section). res: 1 range (m), 2 CAS_d* (m/s), 3 time (s).
  subroutine descent_optimize(engine, ac, m, h_i, v_i, h_f, v_f, cas_lo, cas_hi, res, status, message)
    integer, intent(in) :: engine
    real(dp), intent(in) :: ac(NAC), m, h_i, v_i, h_f, v_f, cas_lo, cas_hi
    real(dp), intent(out) :: res(NRES)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    integer, parameter :: NSCAN = 20, NG = 40
    real(dp) :: best, c, a, b, c1, c2, f1, f2, r(NRES), dummy(0, NCOL)
    integer :: i, ib, n
    res = 0.0_dp
    status = FP_OK
    message = ''
    if (.not. (cas_hi >= cas_lo .and. cas_lo > 0.0_dp)) then
      call set_error(status, message, FP_ERR_VALUE, 'descent bounds: need 0 < cas_lo <= cas_hi'); return
    end if
    best = BIG
    ib = 0
    do i = 0, NSCAN
      c = cas_lo + (cas_hi - cas_lo) * i / NSCAN
      f1 = negrange(c)
      if (f1 < best) then
        best = f1; ib = i
      end if
    end do
    if (best >= BIG) then
      call set_error(status, message, FP_ERR_INFEASIBLE, 'descent: no CAS in the bounds is flyable'); return
    end if
    a = cas_lo + (cas_hi - cas_lo) * max(ib - 1, 0) / NSCAN
    b = cas_lo + (cas_hi - cas_lo) * min(ib + 1, NSCAN) / NSCAN
    c1 = b - GOLD * (b - a)
    c2 = a + GOLD * (b - a)
    f1 = negrange(c1)
    f2 = negrange(c2)
    do i = 1, NG
      if (f1 <= f2) then
        b = c2; c2 = c1; f2 = f1
        c1 = b - GOLD * (b - a)
        f1 = negrange(c1)
      else
        a = c1; c1 = c2; f1 = f2
        c2 = a + GOLD * (b - a)
        f2 = negrange(c2)
      end if
    end do
    c = merge(c1, c2, f1 <= f2)
    if (best < min(f1, f2)) c = cas_lo + (cas_hi - cas_lo) * ib / NSCAN
    call descent_procedure(engine, ac, m, h_i, v_i, h_f, v_f, c, dummy, n, r, status, message)
    res(1:3) = [r(1), c, r(2)]
  contains
    real(dp) function negrange(cas)
      real(dp), intent(in) :: cas
      integer :: st
      character(len=MSG_LEN) :: msg
      call descent_procedure(engine, ac, m, h_i, v_i, h_f, v_f, cas, dummy, n, r, st, msg)
      negrange = merge(-r(1), BIG, st == FP_OK)
    end function negrange
  end subroutine descent_optimize

  ! ---------------------------------------------------------------------------------------
  ! 4.2 The constant-Mach cruise with a fixed arrival time
  ! ---------------------------------------------------------------------------------------

  !> Speed change at constant altitude h from v_a to v_b: at pi_max when accelerating, at pi_min
  !> when decelerating (F-91).
  pure subroutine change_speed(engine, ac, h, pi_max, pi_min, v_a, v_b, y, prof, np, ok)
    integer, intent(in) :: engine
    real(dp), intent(in) :: ac(NAC), h, pi_max, pi_min, v_a, v_b
    real(dp), intent(inout) :: y(3), prof(:, :)
    integer, intent(inout) :: np
    logical, intent(out) :: ok
    call fly_level(engine, ac, h, merge(pi_max, pi_min, v_b > v_a), v_a, v_b, y, prof, np, ok)
  end subroutine change_speed

  !> The constant-Mach cruise of Section 4.2 at altitude h (m) from v_i to v_f (m/s) over x_f (m)
  !> in t_f (s), mass m_i (kg): 1) speed change to V_cr, 2) constant V_cr for x_2, 3) speed
  !> change to v_f; V_cr by bisection on the time, x_2 so that the distance is x_f. res: 1 fuel
  !> (kg), 2 time (s), 3 distance (m), 4 V_cr (m/s), 5 M_cr, 6 x_2 (m), 7 final mass (kg).
  subroutine cruise_procedure(engine, ac, m_i, h, v_i, v_f, x_f, t_f, pi_max, pi_min, prof, np, res, status, message)
    integer, intent(in) :: engine
    real(dp), intent(in) :: ac(NAC), m_i, h, v_i, v_f, x_f, t_f, pi_max, pi_min
    real(dp), intent(inout) :: prof(:, :)
    integer, intent(out) :: np
    real(dp), intent(out) :: res(NRES)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    real(dp) :: lo, hi, mid, t, y(3), x2, temp, p, rho, dummy(0, NCOL), tlo, thi
    integer :: it, n
    logical :: ok
    res = 0.0_dp
    np = 0
    status = FP_OK
    message = ''
    call check_cruise(v_i, v_f, x_f, t_f, pi_max, pi_min, status, message)
    if (status /= FP_OK) return
    call isa(h, temp, p, rho)
    lo = 0.9_dp * x_f / t_f
    hi = min(1.06_dp * x_f / t_f, 0.95_dp * speed_of_sound(temp))
    call fly(lo, dummy, n, tlo, y, x2, ok)
    call fly(hi, dummy, n, thi, y, x2, ok)
    if (.not. (tlo >= t_f .and. thi <= t_f)) then
      call set_error(status, message, FP_ERR_INFEASIBLE, 'cruise: no constant speed meets the arrival time '// &
        real_text(t_f / 3600.0_dp)//' h over the distance'); return
    end if
    do it = 1, 60
      mid = 0.5_dp * (lo + hi)
      call fly(mid, dummy, n, t, y, x2, ok)
      if (t > t_f) then
        lo = mid
      else
        hi = mid
      end if
    end do
    mid = 0.5_dp * (lo + hi)
    call fly(mid, prof, np, t, y, x2, ok)
    if (.not. ok) then
      call set_error(status, message, FP_ERR_INFEASIBLE, 'cruise: V_cr '//real_text(mid)//' m/s needs more &
        &than the maximum cruise thrust, or the speed changes exceed the distance'); return
    end if
    res(1:7) = [m_i - y(2), y(1), y(3), mid, mid / speed_of_sound(temp), x2, y(2)]
  contains
    !> The three segments at V_cr = vcr; x_2 from the distance (three passes, as segment 3
    !> depends on the mass at its start); t the total time (a huge time when not flyable).
    subroutine fly(vcr, pr, npr, t, y, x2, ok)
      real(dp), intent(in) :: vcr
      real(dp), intent(inout) :: pr(:, :)
      integer, intent(out) :: npr
      real(dp), intent(out) :: t, y(3), x2
      logical, intent(out) :: ok
      real(dp) :: y1(3), y2(3), x3
      integer :: pass, n0
      npr = 0
      call put(pr, npr, 0.0_dp, 0.0_dp, h, v_i, m_i, 0.0_dp, 0.0_dp)
      y1 = [0.0_dp, m_i, 0.0_dp]
      call change_speed(engine, ac, h, pi_max, pi_min, v_i, vcr, y1, pr, npr, ok)
      t = BIG
      if (.not. ok) return
      n0 = npr
      y2 = y1
      x3 = 0.0_dp
      do pass = 1, 3
        ! segment 3 from the mass at its start (first pass: the mass after segment 1)
        y = [0.0_dp, y2(2), 0.0_dp]
        call change_speed(engine, ac, h, pi_max, pi_min, vcr, v_f, y, dummy, n, ok)
        if (.not. ok) return
        x3 = y(3)
        x2 = x_f - y1(3) - x3
        ok = x2 >= 0.0_dp
        if (.not. ok) return
        y2 = y1
        npr = n0
        call fly_constant(engine, ac, h, vcr, pi_max, x2, y2, dummy, n, ok)
        if (.not. ok) return
      end do
      y2 = y1
      npr = n0
      call fly_constant(engine, ac, h, vcr, pi_max, x2, y2, pr, npr, ok)
      y = y2
      call change_speed(engine, ac, h, pi_max, pi_min, vcr, v_f, y, pr, npr, ok)
      if (ok) t = y(1)
    end subroutine fly
  end subroutine cruise_procedure

  pure subroutine check_cruise(v_i, v_f, x_f, t_f, pi_max, pi_min, status, message)
    real(dp), intent(in) :: v_i, v_f, x_f, t_f, pi_max, pi_min
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    status = FP_OK
    message = ''
    if (.not. (v_i > 0.0_dp .and. v_f > 0.0_dp .and. ieee_is_finite(v_i) .and. ieee_is_finite(v_f))) then
      call set_error(status, message, FP_ERR_VALUE, 'cruise speeds: must be positive m/s')
    else if (.not. (x_f > 0.0_dp .and. t_f > 0.0_dp .and. ieee_is_finite(x_f) .and. ieee_is_finite(t_f))) then
      call set_error(status, message, FP_ERR_VALUE, 'cruise distance, arrival time: must be positive')
    else if (.not. (pi_min >= 0.0_dp .and. pi_min < pi_max .and. pi_max <= 1.0_dp)) then
      call set_error(status, message, FP_ERR_VALUE, 'ratings: need 0 <= pi_min < pi_max <= 1')
    end if
  end subroutine check_cruise

  !> The minimum-fuel cruise at constant altitude with fixed time (F-94): bang-singular-bang,
  !> the speed changes at pi_max/pi_min and between them the singular arc of eqs. (1) with
  !> gamma = 0 and the control pi. With F = c D, H = mu c D + lambda_x V on the arc and the
  !> switching function's derivative zero give the arc as
  !>   Phi(V, m) = V + F / (c^2 (m D_m - D) - F_V) = k   (k constant, m/s),
  !> whose speed V_s(m) is flown with T = D + m V dV/dx. k is searched to meet t_f, the junction
  !> x_2 to meet x_f. res: 1 fuel (kg), 2 time (s), 3 distance (m), 4 k (m/s), 5 the arc's first
  !> speed, 6 its last (m/s), 7 x_1, 8 x_2 (m), 9 and 10 the lowest and highest rating on it.
  subroutine cruise_optimum(engine, ac, m_i, h, v_i, v_f, x_f, t_f, pi_max, pi_min, prof, np, res, status, message)
    integer, intent(in) :: engine
    real(dp), intent(in) :: ac(NAC), m_i, h, v_i, v_f, x_f, t_f, pi_max, pi_min
    real(dp), intent(inout) :: prof(:, :)
    integer, intent(out) :: np
    real(dp), intent(out) :: res(NRES)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    real(dp) :: pres(NRES), dummy(0, NCOL), k0, k1, t0, t1, k2, y(3), extra(6), temp, p, rho, vmax
    integer :: n, it
    logical :: ok
    res = 0.0_dp
    np = 0
    status = FP_OK
    message = ''
    if (engine /= ENGINE_POLAR_JET) then
      ! FIDELITY F-108: the arc's Phi assumes a fuel flow c T with c independent of T
      call set_error(status, message, FP_ERR_VALUE, 'engine: the singular-arc cruise optimum needs a fuel flow &
        &proportional to thrust (c T); the turboprop''s K15 V T + K16 exp(K17 h) is not: use the dynamic program')
      return
    end if
    call cruise_procedure(engine, ac, m_i, h, v_i, v_f, x_f, t_f, pi_max, pi_min, dummy, n, pres, status, message)
    if (status /= FP_OK) return
    call isa(h, temp, p, rho)
    vmax = 0.95_dp * speed_of_sound(temp)
    ! the start: the k whose arc speed at m_i is the procedure's V_cr; then a secant on t(k)
    k0 = phi(pres(4), m_i)
    call fly(k0, dummy, n, y, extra, ok)
    t0 = y(1)
    k1 = phi(pres(4) + 1.0_dp, m_i)
    call fly(k1, dummy, n, y, extra, ok)
    t1 = y(1)
    do it = 1, 30
      if (.not. ok .or. abs(t1 - t0) <= 0.0_dp) exit
      k2 = k1 + (t_f - t1) * (k1 - k0) / (t1 - t0)
      k0 = k1; t0 = t1
      k1 = k2
      call fly(k1, dummy, n, y, extra, ok)
      t1 = y(1)
      if (abs(t1 - t_f) < 1.0e-4_dp) exit
    end do
    if (ok) call fly(k1, prof, np, y, extra, ok)
    if (.not. ok .or. abs(y(1) - t_f) > 0.01_dp) then
      call set_error(status, message, FP_ERR_INFEASIBLE, 'cruise optimum: no singular arc meets the arrival time '// &
        real_text(t_f / 3600.0_dp)//' h'); return
    end if
    res = [m_i - y(2), y(1), y(3), k1, extra]
  contains
    !> F = c D (kg/s) at speed v, mass mm.
    pure real(dp) function flow(v, mm)
      real(dp), intent(in) :: v, mm
      real(dp) :: th, dr, cc, tm
      logical :: okk
      call forces(engine, ac, h, v, mm, 1.0_dp, th, dr, cc, tm, okk)
      flow = cc * dr
    end function flow

    !> Phi(V, m) of the singular arc; -BIG where its denominator is not negative (below the
    !> speed of least fuel flow).
    pure real(dp) function phi(v, mm)
      real(dp), intent(in) :: v, mm
      real(dp) :: th, dr, cc, tm, dm, fv, den, dp1, dm1
      logical :: okk
      call forces(engine, ac, h, v, mm, 1.0_dp, th, dr, cc, tm, okk)
      fv = (flow(v + 0.01_dp, mm) - flow(v - 0.01_dp, mm)) / 0.02_dp
      call forces(engine, ac, h, v, mm + 1.0_dp, 1.0_dp, th, dp1, cc, tm, okk)
      call forces(engine, ac, h, v, mm - 1.0_dp, 1.0_dp, th, dm1, cc, tm, okk)
      call forces(engine, ac, h, v, mm, 1.0_dp, th, dr, cc, tm, okk)
      dm = (dp1 - dm1) / 2.0_dp
      den = cc**2 * (mm * dm - dr) - fv
      phi = -BIG
      if (den < 0.0_dp) phi = v + cc * dr / den
    end function phi

    !> V_s(m): the root of Phi(V, m) = k (Phi increases with V where F is convex), by bisection
    !> between 100 m/s and vmax.
    pure real(dp) function arc_speed(k, mm)
      real(dp), intent(in) :: k, mm
      real(dp) :: a, b, c, fa, fb, fc
      integer :: i
      a = 100.0_dp
      b = vmax
      do i = 1, 14
        c = 0.5_dp * (a + b)
        if (phi(c, mm) < k) then
          a = c
        else
          b = c
        end if
      end do
      ! then regula falsi (Illinois) in the bracket, Phi being smooth there
      fa = phi(a, mm) - k
      fb = phi(b, mm) - k
      c = 0.5_dp * (a + b)
      do i = 1, 8
        if (fa <= -BIG / 2 .or. fb - fa <= 0.0_dp) exit
        c = b - fb * (b - a) / (fb - fa)
        fc = phi(c, mm) - k
        if (abs(fc) < 1.0e-10_dp .or. b - a < 1.0e-10_dp) exit
        if (fc < 0.0_dp) then
          a = c; fa = fc; fb = 0.5_dp * fb
        else
          b = c; fb = fc; fa = 0.5_dp * fa
        end if
      end do
      arc_speed = c
    end function arc_speed

    !> Rates d(t, m, x)/dx on the arc, and the rating T/T_M.
    pure subroutine arc_rates(k, yy, f, v, rating)
      real(dp), intent(in) :: k, yy(3)
      real(dp), intent(out) :: f(3), v, rating
      real(dp) :: vm, th, dr, cc, tm, dmdx
      logical :: okk
      v = arc_speed(k, yy(2))
      vm = (arc_speed(k, yy(2) + 5.0_dp) - arc_speed(k, yy(2) - 5.0_dp)) / 10.0_dp
      call forces(engine, ac, h, v, yy(2), 1.0_dp, th, dr, cc, tm, okk)
      ! T = D + m V dV/dx, dV/dx = V_m dm/dx, dm/dx = -c T / V
      dmdx = -cc * dr / (v * (1.0_dp + cc * yy(2) * vm))
      f = [1.0_dp / v, dmdx, 1.0_dp]
      rating = (dr + yy(2) * v * vm * dmdx) / tm
    end subroutine arc_rates

    !> Bang-singular-bang at k: speed change to V_s(m), the arc to x_2, speed change to v_f;
    !> x_2 by a secant on the distance. ex: V_s first, last, x_1, x_2, rating min, max.
    subroutine fly(k, pr, npr, y, ex, ok)
      real(dp), intent(in) :: k
      real(dp), intent(inout) :: pr(:, :)
      integer, intent(out) :: npr
      real(dp), intent(out) :: y(3), ex(6)
      logical, intent(out) :: ok
      real(dp) :: y1(3), vs, a0, a1, d0, d1, a2, rmin, rmax
      integer :: pass, n0
      ex = 0.0_dp
      npr = 0
      call put(pr, npr, 0.0_dp, 0.0_dp, h, v_i, m_i, 0.0_dp, 0.0_dp)
      ! first arc: to the arc speed of the mass at the junction (fixed point, three passes)
      vs = arc_speed(k, m_i)
      do pass = 1, 3
        y1 = [0.0_dp, m_i, 0.0_dp]
        call change_speed(engine, ac, h, pi_max, pi_min, v_i, vs, y1, dummy, n, ok)
        if (.not. ok) then
          y = [BIG, m_i, 0.0_dp]; return
        end if
        vs = arc_speed(k, y1(2))
      end do
      y = [0.0_dp, m_i, 0.0_dp]
      call change_speed(engine, ac, h, pi_max, pi_min, v_i, vs, y, pr, npr, ok)
      n0 = npr
      ex(1) = vs
      ex(3) = y1(3)
      a0 = max(x_f - y1(3) - 30000.0_dp, 0.0_dp)
      d0 = total(k, y1, a0, dummy, n, y, rmin, rmax, ok)
      a1 = max(a0 - 10000.0_dp, 0.0_dp)
      d1 = total(k, y1, a1, dummy, n, y, rmin, rmax, ok)
      do pass = 1, 12
        if (abs(d1 - d0) <= 0.0_dp) exit
        a2 = a1 + (x_f - d1) * (a1 - a0) / (d1 - d0)
        a0 = a1; d0 = d1
        a1 = max(a2, 0.0_dp)
        d1 = total(k, y1, a1, dummy, n, y, rmin, rmax, ok)
        if (abs(d1 - x_f) < 1.0e-4_dp) exit
      end do
      npr = n0
      d1 = total(k, y1, a1, pr, npr, y, rmin, rmax, ok)
      ex(2) = arc_speed(k, y(2))
      ex(4) = y1(3) + a1
      ex(5) = rmin
      ex(6) = rmax
    end subroutine fly

    !> Fly the arc at k for a distance len from the first junction state y1, then the last
    !> speed change; the total distance (BIG when not flyable), y the final state, rmin/rmax
    !> the rating's range on the arc.
    real(dp) function total(k, y1, len, prr, nn, y, rmin, rmax, ok)
      real(dp), intent(in) :: k, y1(3), len
      real(dp), intent(inout) :: prr(:, :)
      integer, intent(inout) :: nn
      real(dp), intent(out) :: y(3), rmin, rmax
      logical, intent(out) :: ok
      real(dp) :: dx, f1(3), f2(3), f3(3), f4(3), v, r, vs
      integer :: j
      y = y1
      dx = len / NS_ARC
      rmin = BIG
      rmax = -BIG
      do j = 1, NS_ARC
        call arc_rates(k, y, f1, v, r)
        rmin = min(rmin, r); rmax = max(rmax, r)
        if (j == 1 .and. nn > 0) prr(nn, 7) = r
        call arc_rates(k, y + 0.5_dp * dx * f1, f2, v, r)
        call arc_rates(k, y + 0.5_dp * dx * f2, f3, v, r)
        call arc_rates(k, y + dx * f3, f4, v, r)
        y = y + dx / 6.0_dp * (f1 + 2.0_dp * f2 + 2.0_dp * f3 + f4)
        call arc_rates(k, y, f4, v, r)
        rmin = min(rmin, r); rmax = max(rmax, r)
        call put(prr, nn, y(1), y(3), h, v, y(2), 0.0_dp, r)
      end do
      vs = arc_speed(k, y(2))
      call change_speed(engine, ac, h, pi_max, pi_min, vs, v_f, y, prr, nn, ok)
      total = merge(y(3), BIG, ok)
      if (.not. ok) y(1) = BIG
    end function total
  end subroutine cruise_optimum
  !> The minimum-fuel cruise with fixed time by a dynamic program over speed (F-94's check): the
  !> distance x_f in nstage equal stages, the speed on the grid v_lo, v_lo + dv, ... v_hi (v_i
  !> and v_f on it); a stage from speed V1 to V2 flies constant acceleration (V^2 linear in x):
  !> T = m (V2^2 - V1^2)/(2 dx) + D(Vbar), t = 2 dx/(V1 + V2), fuel c T t at Vbar = (V1 + V2)/2,
  !> allowed when pi_min T_M <= T <= pi_max T_M. The objective fuel + CI t (CI, kg/s, the cost
  !> index) is minimized backward from (x_f, v_f); the tables take the mass of each stage from
  !> the constant-Mach procedure's fuel (linear in x), the chosen path is then flown forward with
  !> its own mass. CI is bisected until the path's times bracket t_f, and the fuel at t_f is
  !> interpolated between the two. res: 1 fuel (kg) at t_f, 2 CI (kg/s), 3 and 4 the bracketing
  !> times (s), 5 and 6 their fuels (kg), 7 CI solves. prof: the path at the stage ends.
  subroutine cruise_dynamic_program(engine, ac, m_i, h, v_i, v_f, x_f, t_f, pi_max, pi_min, nstage, v_lo, v_hi, dv, &
      prof, np, res, status, message)
    integer, intent(in) :: engine
    real(dp), intent(in) :: ac(NAC), m_i, h, v_i, v_f, x_f, t_f, pi_max, pi_min, v_lo, v_hi, dv
    integer, intent(in) :: nstage
    real(dp), intent(inout) :: prof(:, :)
    integer, intent(out) :: np
    real(dp), intent(out) :: res(NRES)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    real(dp), allocatable :: dtab(:, :), ctab(:, :), ttab(:, :), mk(:), jn(:), jc(:)
    integer, allocatable :: choice(:, :), path(:)
    real(dp) :: pres(NRES), dummy(0, NCOL), dx, vbar, th, ci_a, ci_b, ci, t, fuel, t_a, t_b, f_a, f_b
    integer :: nv, ji, jf, k, s, n, it, nsolve
    logical :: ok
    res = 0.0_dp
    np = 0
    call cruise_procedure(engine, ac, m_i, h, v_i, v_f, x_f, t_f, pi_max, pi_min, dummy, n, pres, status, message)
    if (status /= FP_OK) return
    if (.not. (nstage >= 2 .and. nstage <= 100000 .and. dv > 0.0_dp .and. v_hi > v_lo .and. v_lo > 0.0_dp)) then
      call set_error(status, message, FP_ERR_VALUE, 'dynamic program: need 2 or more stages, dv > 0, 0 < v_lo < v_hi')
      return
    end if
    nv = nint((v_hi - v_lo) / dv) + 1
    ji = nint((v_i - v_lo) / dv) + 1
    jf = nint((v_f - v_lo) / dv) + 1
    if (nv > 20000 .or. abs(v_lo + (ji - 1) * dv - v_i) > 1.0e-6_dp .or. abs(v_lo + (jf - 1) * dv - v_f) > 1.0e-6_dp &
        .or. ji < 1 .or. ji > nv .or. jf < 1 .or. jf > nv) then
      call set_error(status, message, FP_ERR_VALUE, 'dynamic program: v_i and v_f must be nodes of the speed grid')
      return
    end if
    dx = x_f / nstage
    allocate (dtab(2:2 * nv, nstage), ctab(2:2 * nv, nstage), ttab(2:2 * nv, nstage), mk(nstage), jn(nv), jc(nv), &
      choice(nv, nstage), path(0:nstage))
    do k = 1, nstage
      mk(k) = m_i - pres(1) * (k - 0.5_dp) / nstage
      do s = 2, 2 * nv
        vbar = v_lo + 0.5_dp * (s - 2) * dv
        call forces(engine, ac, h, vbar, mk(k), 1.0_dp, th, dtab(s, k), ctab(s, k), ttab(s, k), ok)
        if (.not. ok) dtab(s, k) = BIG
      end do
    end do
    ! bisection on CI: a higher cost index flies faster
    ci_a = -5.0_dp
    ci_b = 5.0_dp
    nsolve = 0
    call solve(ci_a, t_a, f_a)
    call solve(ci_b, t_b, f_b)
    if (.not. (t_a >= t_f .and. t_b <= t_f)) then
      call set_error(status, message, FP_ERR_INFEASIBLE, 'dynamic program: no cost index in -5..5 kg/s meets the &
        &arrival time'); return
    end if
    do it = 1, 60
      ci = 0.5_dp * (ci_a + ci_b)
      call solve(ci, t, fuel)
      if (t >= t_f) then
        ci_a = ci; t_a = t; f_a = fuel
      else
        ci_b = ci; t_b = t; f_b = fuel
      end if
      if (ci_b - ci_a < 1.0e-7_dp) exit
    end do
    fuel = f_a
    if (t_a > t_b) fuel = f_a + (f_b - f_a) * (t_a - t_f) / (t_a - t_b)
    call solve(ci_a, t, f_a, record=.true.)
    res(1:7) = [fuel, 0.5_dp * (ci_a + ci_b), t_a, t_b, f_a, f_b, real(nsolve, dp)]
  contains
    !> Backward over the stages at cost index c, then the chosen path flown forward with its own
    !> mass: time tt (s) and fuel ff (kg).
    subroutine solve(c, tt, ff, record)
      real(dp), intent(in) :: c
      real(dp), intent(out) :: tt, ff
      logical, intent(in), optional :: record
      real(dp) :: best, cost, v1, v2, tm, dr, cc, tstage, thrust, m, y(3)
      integer :: kk, j, j2, jb
      logical :: okk
      nsolve = nsolve + 1
      jn = BIG
      jn(jf) = 0.0_dp
      do kk = nstage, 1, -1
        do j = 1, nv
          v1 = v_lo + (j - 1) * dv
          best = BIG
          jb = 0
          do j2 = 1, nv
            if (jn(j2) >= BIG) cycle
            v2 = v_lo + (j2 - 1) * dv
            thrust = mk(kk) * (v2**2 - v1**2) / (2.0_dp * dx) + dtab(j + j2, kk)
            if (thrust > pi_max * ttab(j + j2, kk) .or. thrust < pi_min * ttab(j + j2, kk)) cycle
            tstage = 2.0_dp * dx / (v1 + v2)
            cost = jn(j2) + (fuel_flow(engine, ac, h, v_lo + 0.5_dp * (j + j2 - 2) * dv, thrust, ctab(j + j2, kk)) + c) &
              * tstage
            if (cost < best) then
              best = cost; jb = j2
            end if
          end do
          jc(j) = best
          choice(j, kk) = jb
        end do
        jn = jc
      end do
      tt = BIG
      ff = BIG
      if (jn(ji) >= BIG) return
      path(0) = ji
      do kk = 1, nstage
        path(kk) = choice(path(kk - 1), kk)
      end do
      m = m_i
      y = [0.0_dp, m_i, 0.0_dp]
      if (present(record)) call put(prof, np, 0.0_dp, 0.0_dp, h, v_i, m_i, 0.0_dp, 0.0_dp)
      do kk = 1, nstage
        v1 = v_lo + (path(kk - 1) - 1) * dv
        v2 = v_lo + (path(kk) - 1) * dv
        call forces(engine, ac, h, 0.5_dp * (v1 + v2), y(2), 1.0_dp, thrust, dr, cc, tm, okk)
        thrust = y(2) * (v2**2 - v1**2) / (2.0_dp * dx) + dr
        tstage = 2.0_dp * dx / (v1 + v2)
        y = y + [tstage, -fuel_flow(engine, ac, h, 0.5_dp * (v1 + v2), max(thrust, 0.0_dp), cc) * tstage, dx]
        if (present(record)) call put(prof, np, y(1), y(3), h, v2, y(2), 0.0_dp, thrust / tm)
      end do
      tt = y(1)
      ff = m_i - y(2)
    end subroutine solve
  end subroutine cruise_dynamic_program
end module fp_procedures
