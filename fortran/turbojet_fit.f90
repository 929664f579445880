!> The report's turbojet form (Appendix A.1, Figures A-1/A-3) fitted to the polar jet model
!> (fortran/jet_model.f90), the way Appendix B determined the King Air's and the 421C's
!> constants from reference data (its References 1 and 2 give the technique; the report
!> says only "least squares" for the weather fits). FIDELITY F-77:
!>   K1, K2:   C_D = K1 + K2 C_L^2 (A-5 over q S), weighted least squares of the relative
!>             drag error over the envelope's points;
!>   K10..K14: F_n/W_f = A = K10 e^(K11 V_T) + K12 h^2 + K13 h + K14 (A-6; V_T ft/s, h ft,
!>             A in lbf s/lb = 1/(g0 c)), linear least squares of the relative error for each
!>             K11, the nonlinear K11 by a scan and a golden-section search;
!>   K7..K9:   LAM1 = K8 F_n + K9 when F_n >= K7 (A-11): the least-squares line of the
!>             remaining fuel-flow error against F_n; kept only when it lowers the SD of the
!>             % error by 0.01 (percentage point) or more, else K7 is above any thrust (T_SL);
!>   A1..A5:   the maximum fuel flow c T_M (lb/s) along a speed schedule, a quartic in h (ft)
!>             by least squares, per row (takeoff, climb, cruise);
!>   WFIDLE:   the polar jet's idle flow (F-78).
module fp_turbojet_fit
  use fp_kinds, only: dp
  use fp_linear_solve, only: solve
  use, intrinsic :: ieee_arithmetic, only: ieee_is_finite
  use fp_status, only: MSG_LEN, FP_OK, FP_ERR_SIZE, FP_ERR_VALUE, FP_ERR_COUNT, FP_ERR_AIRCRAFT, set_error
  use fp_aircraft, only: NAC, ENGINE_POLAR_JET, IX_SW, IX_S_REF, IX_T_SL, IX_GD, IX_WFIDLE, IX_VNE, IX_VS, IX_MTOW, &
    IX_OEW, IX_A_TAKEOFF, IX_VMO, IX_MMO, IX_HMAX, IX_WUNREACH
  use fp_jet_model, only: M_PER_FT, KG_PER_LB, N_PER_LBF, MPS_PER_KT, G0, P_SL_ISA, T_SL_ISA, isa, &
    speed_of_sound, polar_drag, max_thrust, specific_fuel_consumption, cas_from_tas, tas_from_cas, &
    envelope_ok, envelope_tas_max
  implicit none
  !> a pivot below this times the largest |a(i,j)| makes a normal-equation system singular
  real(dp), parameter :: SINGULAR_RTOL = 1.0e-14_dp
  private

  public :: fit_turbojet, check_fit_inputs

contains

  !> Fit the turbojet form to the polar jet ac over the grid hgrid (ft) x mgrid (Mach) x wgrid
  !> (lb), keeping the points inside the envelope (VMO, MMO, HMAX), with drag below the maximum
  !> thrust and C_L at most cl_max. Schedules of the maximum-flow rows: takeoff at Mach
  !> sched(1); climb at CAS sched(2) kt up to Mach sched(3); cruise at CAS sched(4) kt up to
  !> Mach sched(5); each from 0 ft to HMAX.
  !> Out: acm, the turbojet aircraft (NAC); per grid point (nh nm nw, h fastest then Mach then
  !> weight) used(1/0), v_kt, cl, the reference flow ref_flow (lb/h, c D) and the form's
  !> fit_flow (lb/h); a_sd, the SD (%) of the A fit alone; lam_sd(2), the SD (%) of the fuel
  !> flow without and with the least-squares LAM1; npts, the points used.
  pure subroutine fit_turbojet(ac, hgrid, mgrid, wgrid, cl_max, sched, acm, used, v_kt, cl, ref_flow, &
      fit_flow, a_sd, lam_sd, npts, status, message)
    real(dp), intent(in) :: ac(NAC), hgrid(:), mgrid(:), wgrid(:), cl_max, sched(5)
    real(dp), intent(out) :: acm(NAC)
    integer, intent(out) :: used(:)
    real(dp), intent(out) :: v_kt(:), cl(:), ref_flow(:), fit_flow(:), a_sd, lam_sd(2)
    integer, intent(out) :: npts, status
    character(len=MSG_LEN), intent(out) :: message
    integer :: nh, nm, nw, n, i, j, l, ip, it
    real(dp), allocatable :: hp(:), vf(:), cdr(:), clp(:), aref(:), fn(:), wf(:), wfit(:), err(:)
    real(dp) :: temp, p, rho, a, v, d, tm, c, cas_kt, x(4), sol(4), best, k11, lo, hi, g1, g2, f1, f2
    real(dp) :: m2(2, 2), r2(2), s2(2), rs(2), sd0, sd1
    real(dp), parameter :: gr = 0.6180339887498949_dp
    logical :: ok

    status = FP_OK
    message = ''
    acm = 0.0_dp
    used = 0
    v_kt = 0.0_dp
    cl = 0.0_dp
    ref_flow = 0.0_dp
    fit_flow = 0.0_dp
    a_sd = 0.0_dp
    lam_sd = 0.0_dp
    npts = 0
    nh = size(hgrid)
    nm = size(mgrid)
    nw = size(wgrid)
    n = nh * nm * nw
    if (any([size(used), size(v_kt), size(cl), size(ref_flow), size(fit_flow)] /= n)) then
      call set_error(status, message, FP_ERR_SIZE, 'fit grid: output arrays must have nh x nm x nw elements'); return
    end if
    if (any(mgrid <= 0.0_dp) .or. any(mgrid >= 1.0_dp) .or. any(wgrid <= 0.0_dp) .or. any(hgrid < 0.0_dp)) then
      call set_error(status, message, FP_ERR_VALUE, 'fit grid: Mach in (0, 1), weights positive, altitudes >= 0 ft')
      return
    end if

    ! The envelope's points and the reference model at each (SI inside, report units out).
    allocate (hp(n), vf(n), cdr(n), clp(n), aref(n), fn(n), wf(n), wfit(n), err(n))
    ip = 0
    do l = 1, nw
      do j = 1, nm
        do i = 1, nh
          ip = ip + 1
          call isa(hgrid(i) * M_PER_FT, temp, p, rho)
          a = speed_of_sound(temp)
          v = mgrid(j) * a
          cas_kt = cas_from_tas(v, p, temp) / MPS_PER_KT
          call polar_drag(ac, rho, v, wgrid(l) * KG_PER_LB * G0, mgrid(j), d, cl(ip))
          tm = max_thrust(ac, p / P_SL_ISA, temp / T_SL_ISA, mgrid(j))
          c = specific_fuel_consumption(ac, temp / T_SL_ISA, mgrid(j))
          v_kt(ip) = v / MPS_PER_KT
          ref_flow(ip) = c * d / KG_PER_LB * 3600.0_dp
          if (envelope_ok(ac, mgrid(j), cas_kt, hgrid(i)) .and. d <= tm .and. cl(ip) <= cl_max) used(ip) = 1
          hp(ip) = hgrid(i)
          vf(ip) = v / M_PER_FT
          clp(ip) = cl(ip)
          cdr(ip) = d / (0.5_dp * rho * v**2 * ac(IX_S_REF))
          aref(ip) = 1.0_dp / (G0 * c)
          fn(ip) = d / N_PER_LBF
          wf(ip) = ref_flow(ip) / 3600.0_dp
        end do
      end do
    end do
    npts = count(used == 1)
    if (npts < 6) then
      call set_error(status, message, FP_ERR_COUNT, 'fit grid: fewer than 6 points inside the envelope'); return
    end if

    ! K1, K2: minimise sum ((K1 + K2 CL^2 - CD) / CD)^2.
    m2 = 0.0_dp
    r2 = 0.0_dp
    do ip = 1, n
      if (used(ip) == 0) cycle
      s2 = [1.0_dp, clp(ip)**2] / cdr(ip)
      m2(1, :) = m2(1, :) + s2(1) * s2
      m2(2, :) = m2(2, :) + s2(2) * s2
      r2 = r2 + s2
    end do
    call solve(m2, r2, rs, ok, rtol=SINGULAR_RTOL)
    if (.not. ok) then
      call set_error(status, message, FP_ERR_VALUE, 'fit: the drag polar K1, K2 is singular'); return
    end if
    acm(1:2) = rs

    ! K10..K14: for each K11 the linear least squares of the relative error of A.
    best = huge(1.0_dp)
    k11 = 0.0_dp
    do it = -200, 200
      if (it == 0) cycle
      g1 = 1.0e-4_dp * real(it, dp)
      call a_fit(g1, x, f1)
      if (f1 < best) then
        best = f1
        k11 = g1
      end if
    end do
    lo = k11 - 1.0e-4_dp
    hi = k11 + 1.0e-4_dp
    g1 = hi - gr * (hi - lo)
    g2 = lo + gr * (hi - lo)
    call a_fit(g1, x, f1)
    call a_fit(g2, x, f2)
    do it = 1, 100
      if (f1 < f2) then
        hi = g2
        g2 = g1
        f2 = f1
        g1 = hi - gr * (hi - lo)
        call a_fit(g1, x, f1)
      else
        lo = g1
        g1 = g2
        f1 = f2
        g2 = lo + gr * (hi - lo)
        call a_fit(g2, x, f2)
      end if
    end do
    k11 = 0.5_dp * (lo + hi)
    call a_fit(k11, sol, best)
    if (.not. (best < huge(1.0_dp))) then
      call set_error(status, message, FP_ERR_VALUE, 'fit: the F_n/W_f form found no K11'); return
    end if
    acm(10) = sol(1)
    acm(11) = k11
    acm(12) = sol(2)
    acm(13) = sol(3)
    acm(14) = sol(4)
    a_sd = 100.0_dp * sqrt(best / real(npts, dp))

    ! The form's fuel flow without LAM1, and the least-squares LAM1 line of what remains.
    do ip = 1, n
      wfit(ip) = form_flow(ip, 0.0_dp, 0.0_dp)
    end do
    err = 0.0_dp
    where (used == 1) err = 100.0_dp * (wf - wfit) / wf
    sd0 = pct_sd(err)
    m2 = 0.0_dp
    r2 = 0.0_dp
    do ip = 1, n
      if (used(ip) == 0) cycle
      s2 = [fn(ip), 1.0_dp] / wf(ip)
      m2(1, :) = m2(1, :) + s2(1) * s2
      m2(2, :) = m2(2, :) + s2(2) * s2
      r2 = r2 + s2 * (wf(ip) - wfit(ip)) / wf(ip)
    end do
    call solve(m2, r2, rs, ok, rtol=SINGULAR_RTOL)
    sd1 = sd0
    if (ok) then
      do ip = 1, n
        if (used(ip) == 1) err(ip) = 100.0_dp * (wf(ip) - form_flow(ip, rs(1), rs(2))) / wf(ip)
      end do
      sd1 = pct_sd(err)
    end if
    lam_sd = [sd0, sd1]
    if (ok .and. sd0 - sd1 >= 0.01_dp) then
      acm(7) = 0.0_dp
      acm(8:9) = rs
    else
      acm(7) = ac(IX_T_SL) / N_PER_LBF
      acm(8:9) = 0.0_dp
    end if
    do ip = 1, n
      fit_flow(ip) = 3600.0_dp * form_flow(ip, acm(8), acm(9))
    end do

    ! The aircraft's other constants: wing area, R1 = R2 = 1 (no flap or gear data), the
    ! maximum-flow rows, idle, the speeds, weights and the envelope (MMO at most the grid's).
    acm(IX_SW) = ac(IX_S_REF) / M_PER_FT**2
    acm(IX_GD + 4) = 1.0_dp
    acm(IX_WFIDLE) = ac(IX_WFIDLE)
    acm(IX_VS) = ac(IX_VS)
    acm(IX_MTOW) = ac(IX_MTOW)
    acm(IX_OEW) = ac(IX_OEW)
    acm(IX_VMO) = ac(IX_VMO)
    acm(IX_MMO) = min(ac(IX_MMO), maxval(mgrid))   ! FIDELITY F-79: plans stay in the fit's envelope
    acm(IX_HMAX) = ac(IX_HMAX)
    acm(IX_WUNREACH) = ac(IX_WUNREACH)
    acm(IX_VNE) = envelope_tas_max(acm)
    call flow_row(0.0_dp, sched(1), acm(IX_A_TAKEOFF + 1:IX_A_TAKEOFF + 5))
    call flow_row(sched(2), sched(3), acm(IX_A_TAKEOFF + 6:IX_A_TAKEOFF + 10))
    call flow_row(sched(4), sched(5), acm(IX_A_TAKEOFF + 11:IX_A_TAKEOFF + 15))

  contains

    !> sum over the used points of ((A(K11) - A_ref)/A_ref)^2 at the least-squares K10, K12..K14
    !> (coefficients out in coef: K10, K12, K13, K14); huge when singular.
    pure subroutine a_fit(g, coef, a_cost)
      real(dp), intent(in) :: g
      real(dp), intent(out) :: coef(4), a_cost
      real(dp) :: mm(4, 4), rr(4), s(4), hs, q
      integer :: k
      logical :: okk
      mm = 0.0_dp
      rr = 0.0_dp
      do k = 1, n
        if (used(k) == 0) cycle
        hs = hp(k) / 1.0e4_dp
        s = [exp(g * vf(k)), hs**2, hs, 1.0_dp] / aref(k)
        mm = mm + spread(s, 2, 4) * spread(s, 1, 4)
        rr = rr + s
      end do
      call solve(mm, rr, coef, okk, rtol=SINGULAR_RTOL)
      if (.not. okk) then
        a_cost = huge(1.0_dp)
        return
      end if
      coef(2) = coef(2) / 1.0e8_dp
      coef(3) = coef(3) / 1.0e4_dp
      a_cost = 0.0_dp
      do k = 1, n
        if (used(k) == 0) cycle
        q = coef(1) * exp(g * vf(k)) + coef(2) * hp(k)**2 + coef(3) * hp(k) + coef(4)
        a_cost = a_cost + ((q - aref(k)) / aref(k))**2
      end do
    end subroutine a_fit

    !> The turbojet form's level flow (lb/s) at point k: F_n / A + LAM1 with K8 = p8, K9 = p9
    !> applied to every point (Figure A-1, the A-7 mean altitude terms at h1 = h2 = h).
    pure real(dp) function form_flow(k, p8, p9)
      integer, intent(in) :: k
      real(dp), intent(in) :: p8, p9
      real(dp) :: aa, ff
      aa = acm(10) * exp(acm(11) * vf(k)) + acm(12) * hp(k)**2 + acm(13) * hp(k) + acm(14)
      ff = (acm(1) + acm(2) * clp(k)**2) * fn(k) / cdr(k)   ! (K1 + K2 C_L^2) q S, lbf
      form_flow = ff / aa + p8 * ff + p9
    end function form_flow

    !> The population SD of the used points' % errors e.
    pure real(dp) function pct_sd(e)
      real(dp), intent(in) :: e(:)
      real(dp) :: mean
      mean = sum(e, mask=used == 1) / real(npts, dp)
      pct_sd = sqrt(sum((e - mean)**2, mask=used == 1) / real(npts, dp))
    end function pct_sd

    !> A1..A5 of one row: the quartic least squares of c T_M (lb/s) over 0 ft .. HMAX (ft),
    !> at CAS cas_kt (0: none) up to Mach mach.
    pure subroutine flow_row(cas_kt_s, mach_s, row)
      real(dp), intent(in) :: cas_kt_s, mach_s
      real(dp), intent(out) :: row(5)
      real(dp) :: mm(5, 5), rr(5), s(5), coef(5), hft, t, pp, rr_, vv, mach, top, y
      integer :: k
      logical :: okk
      top = merge(ac(IX_HMAX), 45000.0_dp, ac(IX_HMAX) > 0.0_dp)
      mm = 0.0_dp
      rr = 0.0_dp
      do k = 0, 100
        hft = top * real(k, dp) / 100.0_dp
        call isa(hft * M_PER_FT, t, pp, rr_)
        vv = mach_s * speed_of_sound(t)
        if (cas_kt_s > 0.0_dp) vv = min(vv, tas_from_cas(cas_kt_s * MPS_PER_KT, pp, t))
        mach = vv / speed_of_sound(t)
        y = specific_fuel_consumption(ac, t / T_SL_ISA, mach) * max_thrust(ac, pp / P_SL_ISA, t / T_SL_ISA, mach) &
          / KG_PER_LB
        s = [(hft / 1.0e4_dp)**4, (hft / 1.0e4_dp)**3, (hft / 1.0e4_dp)**2, hft / 1.0e4_dp, 1.0_dp]
        mm = mm + spread(s, 2, 5) * spread(s, 1, 5)
        rr = rr + s * y
      end do
      call solve(mm, rr, coef, okk, rtol=SINGULAR_RTOL)
      row = coef / [1.0e16_dp, 1.0e12_dp, 1.0e8_dp, 1.0e4_dp, 1.0_dp]
    end subroutine flow_row
  end subroutine fit_turbojet

  !> The fit needs the polar jet, a positive C_L limit and a schedule of 5 non-negative speeds.
  pure subroutine check_fit_inputs(engine, cl_max, sched, status, message)
    integer, intent(in) :: engine
    real(dp), intent(in) :: cl_max, sched(:)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    status = FP_OK
    message = ''
    if (engine /= ENGINE_POLAR_JET) then
      call set_error(status, message, FP_ERR_AIRCRAFT, 'engine: the turbojet fit needs the polar jet model')
    else if (size(sched) /= 5) then
      call set_error(status, message, FP_ERR_SIZE, 'schedule: 5 speeds (takeoff M; climb CAS, M; cruise CAS, M)')
    else if (.not. (cl_max > 0.0_dp .and. ieee_is_finite(cl_max))) then
      call set_error(status, message, FP_ERR_VALUE, 'cl_max: must be positive')
    else if (any(.not. ieee_is_finite(sched)) .or. any(sched < 0.0_dp)) then
      call set_error(status, message, FP_ERR_VALUE, 'schedule: the speeds must be finite and >= 0')
    end if
  end subroutine check_fit_inputs
end module fp_turbojet_fit
