!> Section 4.3: the restricted-search dynamic program, with the Apple II program's storage
!> (Appendix E.1.1): node weights W(i,j,k), the packed path array IOP = OH*100 + OV and the
!> packed flag array IFLAG = ALT*10 + VEL. One routine a step of Section 4.3.
module fp_dynamic_program
  use fp_kinds, only: dp, FT_PER_NMI, FPS_PER_KT, G_FTS2, B_FORBIDDEN, W_UNREACHABLE, &
    KE_FPS_PER_KT_1982, KE_G_1982
  use fp_status, only: MSG_LEN, FP_OK, FP_ERR_VALUE, FP_ERR_INFEASIBLE, FP_ERR_WEATHER, set_error, real_text
  use fp_aircraft, only: NAC, PHASE_CLIMB, PHASE_CRUISE, IX_SW, ENGINE_TURBOPROP
  use fp_atmosphere, only: density_a14, pressure_altitude_step5
  use fp_fuel_burn, only: segment_burn, max_fuel_flow, idle_fuel_flow, burn_from_thrust
  use fp_weather, only: NCOEF, headwind, crosswind, temperature_at
  implicit none
  private

  integer, parameter, public :: i8 = selected_int_kind(18)
  integer, parameter, public :: MODE_1982 = 1    !< what the 1982 program evidently did
  integer, parameter, public :: MODE_REPORT = 2  !< what the report's text says

  !> Why a move was forbidden (step 2a), counted per stage for the infeasibility message.
  integer, parameter, public :: CUT_UNREACHABLE = 1   !< 2a(5): W(m,n,k) > 90,000
  integer, parameter, public :: CUT_DESCENT = 2       !< 2a(2): descent prior to ascent
  integer, parameter, public :: CUT_DECELERATION = 3  !< 2a(3): deceleration prior to acceleration
  integer, parameter, public :: CUT_GRADIENT = 4      !< 2a(4): climb gradient
  integer, parameter, public :: CUT_GROUND_SPEED = 5  !< headwind not below the true airspeed
  integer, parameter, public :: CUT_MAX_FLOW = 6      !< 2a(1): maximum fuel flow
  integer, parameter, public :: NCUT = 6

  !> Everything a segment's burn needs, fixed before the dynamic program starts.
  type, public :: problem
    integer :: engine = 0, mode = MODE_1982
    real(dp) :: ac(NAC) = 0.0_dp
    integer :: m = 0, n = 0, p = 0
    real(dp), allocatable :: h(:, :)       !< h(i,k): density altitude of node i at stage k, ft
    real(dp), allocatable :: v(:, :)       !< v(j,k): true airspeed of node j at stage k, kt
    real(dp), allocatable :: d(:)          !< d(k): distance from departure, nmi
    real(dp), allocatable :: coef(:, :)    !< coef(:,k): C1..C6 of Section 3.3 at node k
    real(dp), allocatable :: course_out(:) !< course (deg) of the segment leaving node k
    real(dp), allocatable :: course_in(:)  !< course (deg) of the segment arriving at node k
    real(dp), allocatable :: rho(:, :)     !< rho(i,k): density at node (i,k), slug/ft^3
    !> The wind at node (i,k) on the segment leaving it and on the one arriving, as
    !> headwind + i crosswind (kt): complex numbers as plane vectors along/across the course.
    complex(dp), allocatable :: hw_out(:, :)
    complex(dp), allocatable :: hw_in(:, :)
    !> Ground speed by A-13's wind triangle (report mode) or TAS less headwind (1982, F-12).
    logical :: wind_triangle = .false.
    real(dp) :: ke_fps_per_kt = FPS_PER_KT !< the knot of the kinetic-energy term (F-28)
    real(dp) :: ke_g = G_FTS2              !< the g of the kinetic-energy term (F-28)
    real(dp) :: climb_gradient = 0.10_dp   !< step 2a(4)
    real(dp) :: two_percent = 0.02_dp      !< step 2d
  end type problem

  public :: apply_mode, infeasibility_message, node_conditions, prepare_nodes, move_burn, initial_segment, generic_segment, &
    optimum_path, path_burn, run_dynamic_program, pack_iop, pack_iflag

contains

  !> What the two modes change (docs/fidelity.md): the courses of the nodes and the
  !> constants of the kinetic-energy term. pb%mode, pb%p and pb%course_* must be set up;
  !> wp_before(k) is the waypoint at or before node k.
  pure subroutine apply_mode(pb, wp_heading, wp_before)
    type(problem), intent(inout) :: pb
    real(dp), intent(in) :: wp_heading(:)
    integer, intent(in) :: wp_before(:)
    integer :: k, p
    p = pb%p
    if (pb%mode == MODE_1982) then
      ! FIDELITY F-28: the 1982 program's kinetic-energy term used its own rounded constants.
      pb%wind_triangle = .false.
      pb%ke_fps_per_kt = KE_FPS_PER_KT_1982
      pb%ke_g = KE_G_1982
      ! FIDELITY F-11: the 1982 run took the north wind (course 0) at every node but the
      ! arrival, which took the last waypoint's heading.
      pb%course_out = 0.0_dp
      pb%course_out(p) = wp_heading(size(wp_heading))
      pb%course_in = pb%course_out
    else
      pb%ke_fps_per_kt = FPS_PER_KT
      pb%ke_g = G_FTS2
      ! FIDELITY F-12: A-13, the ground speed from the wind triangle.
      pb%wind_triangle = .true.
      ! Section 4.2: a node takes its waypoint's heading, an inserted node that of D_q; a
      ! segment flies the course of the node it leaves.
      do k = 1, p
        pb%course_out(k) = wp_heading(wp_before(k))
      end do
      pb%course_in(1) = pb%course_out(1)
      pb%course_in(2:p) = pb%course_out(1:p - 1)
    end if
  end subroutine apply_mode

  pure integer function pack_iop(oh, ov)
    integer, intent(in) :: oh, ov
    pack_iop = oh * 100 + ov
  end function pack_iop

  pure integer function pack_iflag(alt, vel)
    integer, intent(in) :: alt, vel
    pack_iflag = alt * 10 + vel
  end function pack_iflag

  !> At node k and density altitude h: temperature (Section 3.3), pressure altitude (step 5),
  !> density from A-14 with both (FIDELITY F-10), and the headwind on the segments leaving
  !> and arriving at the node (FIDELITY F-11).
  pure subroutine node_conditions(pb, k, h, temp, hp, rho, hw_out, hw_in)
    type(problem), intent(in) :: pb
    integer, intent(in) :: k
    real(dp), intent(in) :: h
    real(dp), intent(out) :: temp, hp, rho
    complex(dp), intent(out) :: hw_out, hw_in
    temp = temperature_at(pb%coef(:, k), h)
    hp = pressure_altitude_step5(temp)
    rho = density_a14(temp, hp)
    hw_out = cmplx(headwind(pb%coef(:, k), pb%course_out(k), h), crosswind(pb%coef(:, k), pb%course_out(k), h), dp)
    hw_in = cmplx(headwind(pb%coef(:, k), pb%course_in(k), h), crosswind(pb%coef(:, k), pb%course_in(k), h), dp)
  end subroutine node_conditions

  !> The ground speed (kt) at mean true airspeed vbar (kt) in the mean wind wbar (headwind +
  !> i crosswind): A-13's wind triangle, sqrt(vbar^2 - crosswind^2) - headwind, in report
  !> mode; vbar - headwind in 1982 mode (FIDELITY F-12). Not positive when there is none.
  pure real(dp) function ground_speed(pb, vbar, hwbar, xw2)
    type(problem), intent(in) :: pb
    real(dp), intent(in) :: vbar, hwbar, xw2
    real(dp) :: x
    if (pb%wind_triangle) then
      x = vbar**2 - xw2
      ground_speed = merge(sqrt(max(x, 0.0_dp)) - hwbar, -1.0_dp, x > 0.0_dp)
    else
      ground_speed = vbar - hwbar
    end if
  end function ground_speed

  !> Per-node quantities, once, before the dynamic program. A fitted temperature line can
  !> extrapolate to no air at all: that is an error naming the node.
  pure subroutine prepare_nodes(pb, status, message)
    type(problem), intent(inout) :: pb
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    integer :: i, k
    real(dp) :: temp, hp
    status = FP_OK
    message = ''
    if (allocated(pb%rho)) deallocate (pb%rho, pb%hw_out, pb%hw_in)
    allocate (pb%rho(pb%m, pb%p), pb%hw_out(pb%m, pb%p), pb%hw_in(pb%m, pb%p))
    do k = 1, pb%p
      do i = 1, pb%m
        call node_conditions(pb, k, pb%h(i, k), temp, hp, pb%rho(i, k), pb%hw_out(i, k), pb%hw_in(i, k))
        call check_air(pb, k, pb%h(i, k), temp, pb%rho(i, k), status, message)
        if (status /= FP_OK) return
      end do
    end do
  end subroutine prepare_nodes

  !> The air at a node must exist: temperature above absolute zero, density positive.
  pure subroutine check_air(pb, k, h, temp, rho, status, message)
    type(problem), intent(in) :: pb
    integer, intent(in) :: k
    real(dp), intent(in) :: h, temp, rho
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    integer :: ios
    status = FP_OK
    message = ''
    if (.not. (temp > -459.67_dp .and. rho > 0.0_dp .and. rho < 1.0_dp)) then
      write (message, '(a,i0,7a)', iostat=ios) 'weather: the fitted temperature at distance node ', k, &
        ' (', real_text(pb%d(k)), ' nmi) is ', real_text(temp), ' F at ', real_text(h), &
        ' ft, which leaves no air (check the waypoints'' weather)'
      status = FP_ERR_WEATHER
    end if
  end subroutine check_air

  !> The burn B (lb) and time T (s) of the segment from (h1, v1) at node k-1 to (h2, v2) at
  !> node k at weight w, given the two nodes' densities and winds (headwind + i crosswind).
  !> Ground speed by ground_speed (FIDELITY F-12); T is the slant distance over it (F-13);
  !> the burn is floored at idle flow (F-14). ok is false when the ground speed is not positive.
  pure subroutine move_burn(pb, k, h1, v1, rho1, hw1, h2, v2, rho2, hw2, w, b, t, ok)
    type(problem), intent(in) :: pb
    integer, intent(in) :: k
    real(dp), intent(in) :: h1, v1, rho1, h2, v2, rho2, w
    complex(dp), intent(in) :: hw1, hw2
    real(dp), intent(out) :: b, t
    logical, intent(out) :: ok
    real(dp) :: gs, dist
    gs = ground_speed(pb, 0.5_dp * (v1 + v2), 0.5_dp * (hw1%re + hw2%re), (0.5_dp * (hw1%im + hw2%im))**2)
    ok = gs > 0.0_dp
    if (.not. ok) then
      b = B_FORBIDDEN
      t = 0.0_dp
      return
    end if
    dist = (pb%d(k) - pb%d(k - 1)) * FT_PER_NMI
    t = sqrt(dist**2 + (h2 - h1)**2) / (gs * FPS_PER_KT)
    b = segment_burn(pb%engine, h1, h2, v1, v2, t, w, 0.5_dp * (rho1 + rho2), 1.0_dp, 1.0_dp, &
      pb%ac, FPS_PER_KT, pb%ke_fps_per_kt, pb%ke_g)
    b = max(b, idle_fuel_flow(pb%ac) * t)
  end subroutine move_burn

  !> Step 2a(1): the maximum fuel flow for climb or cruise, at the segment's mean altitude.
  pure logical function over_max_flow(pb, h1, h2, b, t)
    type(problem), intent(in) :: pb
    real(dp), intent(in) :: h1, h2, b, t
    integer :: phase
    phase = merge(PHASE_CLIMB, PHASE_CRUISE, h2 > h1)
    over_max_flow = b / t > max_fuel_flow(0.5_dp * (h1 + h2), phase, pb%ac)
  end function over_max_flow

  !> Step 1: from every (i,j,P-1) to the arrival (1,1,P): burn at the landing weight, no less
  !> than idle; OH = OV = 1, ALT = VEL = 1.
  pure subroutine initial_segment(pb, w, iop, iflag, evals, cuts)
    type(problem), intent(in) :: pb
    real(dp), intent(inout) :: w(:, :, :)
    integer, intent(inout) :: iop(:, :, :), iflag(:, :, :)
    integer(i8), intent(inout) :: evals
    integer, intent(inout) :: cuts(NCUT)
    integer :: i, j, p
    real(dp) :: b, t
    logical :: ok
    p = pb%p
    ! With P = 2 the stage P-1 is the departure: only (1,1,1) (step 3).
    do j = 1, merge(1, pb%n, p == 2)
      do i = 1, merge(1, pb%m, p == 2)
        b = B_FORBIDDEN
        if (climb_allowed(pb, p, pb%h(i, p - 1), pb%h(1, p))) then
          call move_burn(pb, p, pb%h(i, p - 1), pb%v(j, p - 1), pb%rho(i, p - 1), pb%hw_out(i, p - 1), &
            pb%h(1, p), pb%v(1, p), pb%rho(1, p), pb%hw_in(1, p), w(1, 1, p), b, t, ok)
          if (ok) then
            evals = evals + 1
            if (over_max_flow(pb, pb%h(i, p - 1), pb%h(1, p), b, t)) then
              b = B_FORBIDDEN
              cuts(CUT_MAX_FLOW) = cuts(CUT_MAX_FLOW) + 1
            end if
          else
            cuts(CUT_GROUND_SPEED) = cuts(CUT_GROUND_SPEED) + 1
          end if
        else
          cuts(CUT_GRADIENT) = cuts(CUT_GRADIENT) + 1
        end if
        w(i, j, p - 1) = b + w(1, 1, p)
        iop(i, j, p - 1) = pack_iop(1, 1)
        iflag(i, j, p - 1) = pack_iflag(1, 1)
      end do
    end do
  end subroutine initial_segment

  !> Step 2a(4): the climb gradient (H_m - H_i)/(D_k - D_k-1), both in feet, may not exceed
  !> the limit (the printed H_i - H_m is read as a slip, FIDELITY F-15).
  pure logical function climb_allowed(pb, k, h1, h2)
    type(problem), intent(in) :: pb
    integer, intent(in) :: k
    real(dp), intent(in) :: h1, h2
    climb_allowed = (h2 - h1) / ((pb%d(k) - pb%d(k - 1)) * FT_PER_NMI) <= pb%climb_gradient
  end function climb_allowed

  !> Step 2 for the stage from k-1 to k: for each (i,j,k-1), every (m,n,k) under the
  !> constraints of 2a, the best by 2d with the 2% rule, the flags by 2e. At k-1 = 1 only
  !> (1,1,1) (step 3). n2pct counts the states where the 2% rule kept the constant move;
  !> with diagnose, cuts counts the forbidden moves by reason (for the infeasibility message).
  !>
  !> The burn is move_burn's, evaluated for speed: what depends on the altitudes alone
  !> (slant distance, gradient, density, headwind, exp(K17 h), maximum fuel flow) once per
  !> pair (m,i), what depends on the speeds alone once per (n,j), the climbs steeper than
  !> 2a(4) never evaluated, and the inner loop over m, contiguous in W(m,n,k). For the
  !> turboprop, Figure 2-1 multiplied out: with D = K1 q/2 + 2 K2 W^2/q (q = rho S V_T^2),
  !>   B = T (K15 V_T D + K16 e^(K17 h)) + K15 W (dKE + dh),  dKE = (V_T2^2 - V_T1^2)/(2g),
  !> which needs one division a move; other engine forms go through burn_from_thrust.
  subroutine generic_segment(pb, k, w, iop, iflag, evals, n2pct, diagnose, cuts)
    type(problem), intent(in) :: pb
    integer, intent(in) :: k
    real(dp), intent(inout) :: w(:, :, :)
    integer, intent(inout) :: iop(:, :, :), iflag(:, :, :)
    integer(i8), intent(inout) :: evals
    integer, intent(inout) :: n2pct
    logical, intent(in) :: diagnose
    integer, intent(inout) :: cuts(NCUT)
    integer :: i, j, m, ilast, jlast, nm, nn, fired, cutl(NCUT)
    integer(i8) :: nev
    real(dp) :: dist, h1, idle, a1, a2, k15
    real(dp), allocatable :: dh(:, :), slant(:, :), rs(:, :), inv_rs(:, :), hwbar(:, :), e16(:, :)
    real(dp), allocatable :: e17(:, :), ffmax(:, :), xw2(:, :)
    integer, allocatable :: mtops(:), altf(:, :), velf(:, :)
    real(dp), allocatable :: wok(:, :), altd(:, :), veld(:, :), desc(:, :)
    real(dp), allocatable :: cand(:), burn(:, :), tmax(:), cmin(:), nevacc(:)
    integer, allocatable :: lst(:, :, :), pos(:, :, :), mdesc(:)
    real(dp) :: wmin
    integer :: t, n, c, mwmin, nwmin
    logical :: turboprop

    nm = pb%m
    nn = pb%n
    ilast = nm
    jlast = nn
    if (k - 1 == 1) then
      ilast = 1
      jlast = 1
    end if
    turboprop = pb%engine == ENGINE_TURBOPROP
    dist = (pb%d(k) - pb%d(k - 1)) * FT_PER_NMI
    idle = idle_fuel_flow(pb%ac)
    k15 = pb%ac(15)
    a1 = pb%ac(15) * pb%ac(1) / 2.0_dp
    a2 = 2.0_dp * pb%ac(15) * pb%ac(2)
    allocate (dh(nm, ilast), slant(nm, ilast), rs(nm, ilast), inv_rs(nm, ilast), hwbar(nm, ilast), xw2(nm, ilast), &
      e16(nm, ilast), e17(nm, ilast), ffmax(nm, ilast), mtops(ilast), altf(nm, nn), velf(nm, nn))
    do i = 1, ilast
      h1 = pb%h(i, k - 1)
      mtops(i) = 0
      do m = 1, nm
        dh(m, i) = pb%h(m, k) - h1
        slant(m, i) = sqrt(dist**2 + dh(m, i)**2)
        ! 2a(4): the nodes above mtops(i) climb too steeply (h(m,k) increases with m).
        if (climb_allowed(pb, k, h1, pb%h(m, k))) mtops(i) = m
        rs(m, i) = 0.5_dp * (pb%rho(i, k - 1) + pb%rho(m, k)) * pb%ac(IX_SW)
        inv_rs(m, i) = 1.0_dp / rs(m, i)
        hwbar(m, i) = 0.5_dp * (pb%hw_out(i, k - 1)%re + pb%hw_in(m, k)%re)
        xw2(m, i) = (0.5_dp * (pb%hw_out(i, k - 1)%im + pb%hw_in(m, k)%im))**2
        e17(m, i) = exp(pb%ac(17) * 0.5_dp * (h1 + pb%h(m, k)))
        e16(m, i) = pb%ac(16) * e17(m, i)
        ffmax(m, i) = max_fuel_flow(0.5_dp * (h1 + pb%h(m, k)), merge(PHASE_CLIMB, PHASE_CRUISE, dh(m, i) > 0.0_dp), &
          pb%ac)
      end do
    end do
    altf = iflag(:, :, k) / 10
    velf = mod(iflag(:, :, k), 10)
    allocate (wok(nm, nn), altd(nm, nn), veld(nm, nn), desc(nm, ilast), mdesc(ilast), &
      lst(nm, nn, 0:3), pos(0:nm, nn, 0:3))
    wok = merge(1.0_dp, 0.0_dp, w(:, :, k) <= W_UNREACHABLE)
    altd = real(altf, dp)
    veld = real(velf, dp)
    do i = 1, ilast
      desc(:, i) = merge(1.0_dp, 0.0_dp, pb%h(i, k - 1) > pb%h(:, k))
      mdesc(i) = count(pb%h(i, k - 1) > pb%h(:, k))  ! the descents are m = 1..mdesc(i)
    end do
    ! For each n, the successors a move may reach whatever its start, as sorted lists:
    ! lst(:,n,t) holds the reachable m (2a(5)), with ALT = 1 when t has bit 1 (for descents,
    ! 2a(2)) and VEL = 1 when t has bit 2 (for decelerations, 2a(3)); pos(x,n,t) counts the
    ! entries up to m = x.
    pos = 0
    do t = 0, 3
      do n = 1, nn
        c = 0
        do m = 1, nm
          if (w(m, n, k) <= W_UNREACHABLE .and. (iand(t, 1) == 0 .or. altf(m, n) == 1) &
              .and. (iand(t, 2) == 0 .or. velf(m, n) == 1)) then
            c = c + 1
            lst(c, n, t) = m
          end if
          pos(m, n, t) = c
        end do
      end do
    end do
    ! When no move of a state is allowed, every candidate is B_FORBIDDEN + W(m,n,k): the
    ! minimum is at the first (m outer, n inner) least W of the stage.
    wmin = minval(w(:, :, k))
    mwmin = 0
    do m = 1, nm
      n = findloc(w(m, :, k), wmin, dim=1)
      if (n > 0) then
        mwmin = m
        nwmin = n
        exit
      end if
    end do

    ! The states of a stage are independent: with an OpenMP build (meson -Dopenmp=true) they
    ! are shared out among the threads; the counts are sums, so the results are identical.
    !$omp parallel default(shared) private(i, j, nev, fired, cutl, cand, burn, tmax, cmin, nevacc) &
    !$omp reduction(+:evals, n2pct, cuts)
    allocate (cand(nm), burn(nm, nn), tmax(nm), cmin(nn), nevacc(nm))
    !$omp do collapse(2) schedule(dynamic, 4)
    do j = 1, jlast
      do i = 1, ilast
        call solve_state(i, j, cand, burn, tmax, cmin, nevacc, nev, fired, cutl)
        evals = evals + nev
        n2pct = n2pct + fired
        cuts = cuts + cutl
      end do
    end do
    !$omp end do
    deallocate (cand, burn, tmax, cmin, nevacc)
    !$omp end parallel

  contains

    !> Step 2a-2e for the state (i,j,k-1); cand, burn, tmax, cmin, nevacc are work arrays.
    subroutine solve_state(i, j, cand, burn, tmax, cmin, nevacc, nev, fired, cutl)
      integer, intent(in) :: i, j
      real(dp), intent(out) :: cand(:), burn(:, :), tmax(:), cmin(:), nevacc(:)
      integer(i8), intent(out) :: nev
      integer, intent(out) :: fired
      integer, intent(out) :: cutl(NCUT)
      integer :: mb, nb, alt, vel, mtop
      real(dp) :: h1, v1, best, bbest, bconst
      logical :: found
      fired = 0
      cutl = 0
      v1 = pb%v(j, k - 1)
      h1 = pb%h(i, k - 1)
      mtop = mtops(i)
      found = .false.
      if (.not. diagnose) call sparse_best(i, j, found, best, mb, nb, bbest, nev)
      if (found) then
        bconst = move_value(i, j, i, j)
      else if (.not. diagnose .and. bbest >= B_FORBIDDEN) then
        ! no move allowed at all: the state cannot reach the arrival (2a(5) for its predecessors)
        best = B_FORBIDDEN + wmin
        mb = mwmin
        nb = nwmin
        bconst = B_FORBIDDEN
      else
        call full_best(i, j, cand, burn, tmax, cmin, nevacc, nev, cutl, best, mb, nb)
        bbest = burn(mb, nb)
        bconst = burn(i, j)
      end if
      ! 2d: keep the constant altitude/velocity move when the best burn differs from its
      ! burn by less than 2% (FIDELITY F-17).
      if ((mb /= i .or. nb /= j) .and. bconst < B_FORBIDDEN .and. bbest < B_FORBIDDEN) then
        if (abs(bbest - bconst) < pb%two_percent * bconst) then
          mb = i
          nb = j
          best = bconst + w(i, j, k)
          fired = 1
        end if
      end if
      w(i, j, k - 1) = best
      iop(i, j, k - 1) = pack_iop(mb, nb)
      ! 2e: ALT = 0 if climbing, VEL = 0 if accelerating; otherwise the successor's flags.
      alt = altf(mb, nb)
      vel = velf(mb, nb)
      if (pb%h(mb, k) > h1) alt = 0
      if (pb%v(nb, k) > v1) vel = 0
      iflag(i, j, k - 1) = pack_iflag(alt, vel)
    end subroutine solve_state

    !> The burn of the move (i,j,k-1) -> (m,n,k), B_FORBIDDEN when 2a forbids it.
    real(dp) function move_value(i, j, m, n) result(b)
      integer, intent(in) :: i, j, m, n
      real(dp) :: h1, v1, v2, vbar, vt, vt3, inv_vt, gs, t, dke, wmn
      logical :: counted
      h1 = pb%h(i, k - 1)
      v1 = pb%v(j, k - 1)
      v2 = pb%v(n, k)
      call speeds(v1, v2, vbar, vt, vt3, inv_vt, dke)
      wmn = w(m, n, k)
      call lane(m, i, wmn, h1, vbar, vt, vt3, inv_vt, dke, b, t, gs)
      counted = gs > 0.0_dp .and. wmn <= W_UNREACHABLE .and. m <= mtops(i) &
        .and. .not. (h1 > pb%h(m, k) .and. altf(m, n) == 0) .and. .not. (v1 > v2 .and. velf(m, n) == 0)
      if (.not. counted .or. b > ffmax(m, i) * t) b = B_FORBIDDEN
    end function move_value

    !> What a move's burn needs of its two speeds v1 -> v2 (kt): the mean TAS in kt and ft/s,
    !> its cube and inverse, and the kinetic-energy change per pound (ft) of F-28.
    pure subroutine speeds(v1, v2, vbar, vt, vt3, inv_vt, dke)
      real(dp), intent(in) :: v1, v2
      real(dp), intent(out) :: vbar, vt, vt3, inv_vt, dke
      vbar = 0.5_dp * (v1 + v2)
      vt = vbar * FPS_PER_KT
      vt3 = vt**3
      inv_vt = 1.0_dp / vt
      dke = ((v2 * pb%ke_fps_per_kt)**2 - (v1 * pb%ke_fps_per_kt)**2) / (2.0_dp * pb%ke_g)
    end subroutine speeds

    !> One move's time t and burn b (F-14 floor included), gs its ground speed.
    subroutine lane(m, i, wmn, h1, vbar, vt, vt3, inv_vt, dke, b, t, gs)
      integer, intent(in) :: m, i
      real(dp), intent(in) :: wmn, h1, vbar, vt, vt3, inv_vt, dke
      real(dp), intent(out) :: b, t, gs
      real(dp) :: fn
      gs = ground_speed(pb, vbar, hwbar(m, i), xw2(m, i))
      t = slant(m, i) / (max(gs, tiny(1.0_dp)) * FPS_PER_KT)
      if (turboprop) then
        b = t * (a1 * rs(m, i) * vt3 + a2 * wmn**2 * inv_rs(m, i) * inv_vt + e16(m, i)) &
          + k15 * wmn * (dke + dh(m, i))
      else
        fn = pb%ac(1) * rs(m, i) * vt**2 / 2.0_dp + 2.0_dp * pb%ac(2) * wmn**2 * inv_rs(m, i) * inv_vt**2 &
          + wmn * (dke + dh(m, i)) / (t * vt)
        b = burn_from_thrust(pb%engine, pb%ac, t, vt, fn, h1, pb%h(m, k), e17(m, i))
      end if
      b = max(b, idle * t)                                                   ! F-14
    end subroutine lane

    !> The best move of (i,j,k-1) over the successors the lists allow, each burn evaluated
    !> once. found is false when no move is allowed, or when a forbidden move (B_FORBIDDEN
    !> + W >= B_FORBIDDEN + wmin) could still be the minimum: then full_best decides.
    subroutine sparse_best(i, j, found, best, mb, nb, bbest, nev)
      integer, intent(in) :: i, j
      logical, intent(out) :: found
      real(dp), intent(out) :: best, bbest
      integer, intent(out) :: mb, nb
      integer(i8), intent(out) :: nev
      integer :: n, m, q, t, tt, seg, q1, q2, md, mt, mbn
      real(dp) :: h1, v1, v2, vbar, vt, vt3, inv_vt, dke, b, tm, gs, c, bestn, bbn
      h1 = pb%h(i, k - 1)
      v1 = pb%v(j, k - 1)
      mt = mtops(i)
      md = min(mdesc(i), mt)
      nev = 0
      best = huge(1.0_dp)
      bbest = B_FORBIDDEN
      mb = 1
      nb = 1
      do n = 1, nn
        v2 = pb%v(n, k)
        call speeds(v1, v2, vbar, vt, vt3, inv_vt, dke)
        t = merge(2, 0, v1 > v2)
        bestn = huge(1.0_dp)
        bbn = B_FORBIDDEN
        mbn = nm + 1
        ! descents (the list with ALT = 1), then level moves and climbs up to the gradient's limit
        do seg = 1, 2
          if (seg == 1) then
            tt = t + 1
            q1 = 1
            q2 = pos(md, n, tt)
          else
            tt = t
            q1 = pos(min(mdesc(i), nm), n, tt) + 1
            q2 = pos(mt, n, tt)
          end if
          do q = q1, q2
            m = lst(q, n, tt)
            call lane(m, i, w(m, n, k), h1, vbar, vt, vt3, inv_vt, dke, b, tm, gs)
            if (.not. (gs > 0.0_dp)) cycle
            nev = nev + 1
            if (b > ffmax(m, i) * tm) cycle                                    ! 2a(1)
            c = b + w(m, n, k)
            if (c < bestn) then
              bestn = c
              bbn = b
              mbn = m
            end if
          end do
        end do
        if (bestn < best .or. (bestn == best .and. mbn < mb)) then
          best = bestn
          bbest = bbn
          mb = mbn
          nb = n
        end if
      end do
      found = best < B_FORBIDDEN + wmin
    end subroutine sparse_best

    !> Every move of (i,j,k-1) at once, vectorised over m; with diagnose, the cuts by reason.
    subroutine full_best(i, j, cand, burn, tmax, cmin, nevacc, nev, cutl, best, mb, nb)
      integer, intent(in) :: i, j
      real(dp), intent(out) :: cand(:), burn(:, :), tmax(:), cmin(:), nevacc(:)
      integer(i8), intent(out) :: nev
      integer, intent(inout) :: cutl(NCUT)
      real(dp), intent(out) :: best
      integer, intent(out) :: mb, nb
      integer :: m, n, c, mtop, m8
      real(dp) :: okd, decd, h1, v1, v2, vbar, vt, vt3, inv_vt, dke, gs, t, b, wmn, fn, acc(8), gsm(nm)
      logical :: decel
      v1 = pb%v(j, k - 1)
      h1 = pb%h(i, k - 1)
      mtop = mtops(i)
      nevacc = 0.0_dp
      do n = 1, nn
        v2 = pb%v(n, k)
        call speeds(v1, v2, vbar, vt, vt3, inv_vt, dke)
        decel = v1 > v2
        decd = merge(1.0_dp, 0.0_dp, decel)
        do m = 1, mtop
          call lane(m, i, w(m, n, k), h1, vbar, vt, vt3, inv_vt, dke, burn(m, n), t, gs)
          tmax(m) = ffmax(m, i) * t
          gsm(m) = gs
        end do
        ! 2a(2), (3), (5) and the ground speed as 0/1 factors (double lanes vectorise).
        do m = 1, mtop
          okd = merge(1.0_dp, 0.0_dp, gsm(m) > 0.0_dp) * wok(m, n) &             ! 2a(5)
            * (1.0_dp - desc(m, i) * (1.0_dp - altd(m, n))) &                     ! 2a(2), F-16
            * (1.0_dp - decd * (1.0_dp - veld(m, n)))                             ! 2a(3), F-16
          nevacc(m) = nevacc(m) + okd
          okd = okd * merge(0.0_dp, 1.0_dp, burn(m, n) > tmax(m))                 ! 2a(1)
          burn(m, n) = merge(burn(m, n), B_FORBIDDEN, okd > 0.5_dp)               ! 2b, 2c
          cand(m) = burn(m, n) + w(m, n, k)                                       ! 2d
        end do
        do m = mtop + 1, nm
          burn(m, n) = B_FORBIDDEN
          cand(m) = B_FORBIDDEN + w(m, n, k)
        end do
        ! The column's minimum (eight lanes at a time: minval's NaN care serialises it; the
        ! candidates are never NaN) and the first m that reaches it.
        acc = huge(1.0_dp)
        m8 = nm - mod(nm, 8)
        do m = 1, m8, 8
          acc = min(acc, cand(m:m + 7))
        end do
        do m = m8 + 1, nm
          acc(1) = min(acc(1), cand(m))
        end do
        cmin(n) = minval(acc)
        if (diagnose) then
          ! The first constraint of 2a that forbids each move, in the order of the text.
          do m = 1, nm
            c = 0
            if (w(m, n, k) > W_UNREACHABLE) then
              c = CUT_UNREACHABLE
            else if (h1 > pb%h(m, k) .and. altf(m, n) == 0) then
              c = CUT_DESCENT
            else if (decel .and. velf(m, n) == 0) then
              c = CUT_DECELERATION
            else if (m > mtop) then
              c = CUT_GRADIENT
            else if (.not. (gsm(m) > 0.0_dp)) then
              c = CUT_GROUND_SPEED
            else if (burn(m, n) >= B_FORBIDDEN) then
              c = CUT_MAX_FLOW
            end if
            if (c > 0) cutl(c) = cutl(c) + 1
          end do
        end if
      end do
      nev = nint(sum(nevacc), i8)
      ! 2d: the minimum, the first in the order m outer, n inner (the smallest m, then n).
      best = minval(cmin)
      mb = nm + 1
      nb = 1
      do n = 1, nn
        if (cmin(n) == best) then
          m = findloc(burn(:, n) + w(:, n, k), best, dim=1)
          if (m < mb) then
            mb = m
            nb = n
          end if
        end if
      end do
    end subroutine full_best
  end subroutine generic_segment

  !> Steps 1 to 3: backward from the arrival weight W(1,1,P) to W(1,1,1). With diagnose,
  !> cuts(:,k) counts the moves forbidden from stage k, by reason.
  subroutine run_dynamic_program(pb, landing_weight, w, iop, iflag, evals, n2pct, diagnose, cuts)
    type(problem), intent(in) :: pb
    real(dp), intent(in) :: landing_weight
    real(dp), intent(inout) :: w(:, :, :)
    integer, intent(inout) :: iop(:, :, :), iflag(:, :, :)
    integer(i8), intent(out) :: evals
    integer, intent(out) :: n2pct
    logical, intent(in) :: diagnose
    integer, intent(out) :: cuts(:, :)
    integer :: k
    evals = 0
    n2pct = 0
    cuts = 0
    w = B_FORBIDDEN
    iop = 0
    iflag = 0
    w(1, 1, pb%p) = landing_weight
    iflag(1, 1, pb%p) = pack_iflag(1, 1)
    call initial_segment(pb, w, iop, iflag, evals, cuts(:, pb%p - 1))
    do k = pb%p - 1, 2, -1
      call generic_segment(pb, k, w, iop, iflag, evals, n2pct, diagnose, cuts(:, k - 1))
    end do
  end subroutine run_dynamic_program


  !> Which constraints cut the last paths: at the distance node nearest the arrival from
  !> which no node can reach the arrival, the moves forbidden by each reason.
  pure subroutine infeasibility_message(pb, w, cuts, message)
    type(problem), intent(in) :: pb
    real(dp), intent(in) :: w(:, :, :)
    integer, intent(in) :: cuts(:, :)
    character(len=*), intent(out) :: message
    character(len=*), parameter :: names(NCUT) = [character(len=40) :: &
      'successor unreachable', 'descent before ascent', 'deceleration before acceleration', &
      'climb gradient', 'no ground speed (headwind)', 'maximum fuel flow']
    character(len=64) :: part
    integer :: k, c, ios
    do k = pb%p - 1, 1, -1
      if (k == 1) exit
      if (all(w(:, :, k) > W_UNREACHABLE)) exit
    end do
    write (message, '(a,i0,a,a,a)', iostat=ios) 'no path satisfies the constraints of Section 4.3: from distance node ', &
      k, ' (', real_text(pb%d(k)), ' nmi) every move was cut:'
    do c = 1, NCUT
      if (cuts(c, k) > 0) then
        write (part, '(1x,a,1x,i0,a)', iostat=ios) trim(names(c)), cuts(c, k), ';'
        message = trim(message)//trim(part)
      end if
    end do
  end subroutine infeasibility_message

  !> Step 4: the optimum path from the path flags, (i_k, j_k) for k = 1..P.
  pure subroutine optimum_path(pb, iop, ipath, jpath)
    type(problem), intent(in) :: pb
    integer, intent(in) :: iop(:, :, :)
    integer, intent(out) :: ipath(:), jpath(:)
    integer :: k
    ipath(1) = 1
    jpath(1) = 1
    do k = 1, pb%p - 1
      ipath(k + 1) = iop(ipath(k), jpath(k), k) / 100
      jpath(k + 1) = mod(iop(ipath(k), jpath(k), k), 100)
    end do
  end subroutine optimum_path

  !> E.1.3 items 11 and 12, Section 5: the burns along a path of density altitudes hpath and
  !> speeds vpath, forward from weight w0, each segment at the weight at its start; where
  !> wset(k) > 0 the weight at node k is set to it instead of decremented (Section 5 step 6).
  pure subroutine path_burn(pb, hpath, vpath, w0, wset, burn, weight, time, status, message)
    type(problem), intent(in) :: pb
    real(dp), intent(in) :: hpath(:), vpath(:), w0, wset(:)
    real(dp), intent(out) :: burn(:), weight(:), time(:)
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    integer :: k
    real(dp) :: temp, hp, rho1, rho2
    complex(dp) :: hwo1, hwi1, hwo2, hwi2
    logical :: ok
    status = FP_OK
    message = ''
    burn = 0.0_dp
    time = 0.0_dp
    weight(1) = w0
    if (wset(1) > 0.0_dp) weight(1) = wset(1)
    do k = 2, pb%p
      call node_conditions(pb, k - 1, hpath(k - 1), temp, hp, rho1, hwo1, hwi1)
      call check_air(pb, k - 1, hpath(k - 1), temp, rho1, status, message)
      if (status /= FP_OK) return
      call node_conditions(pb, k, hpath(k), temp, hp, rho2, hwo2, hwi2)
      call check_air(pb, k, hpath(k), temp, rho2, status, message)
      if (status /= FP_OK) return
      call move_burn(pb, k, hpath(k - 1), vpath(k - 1), rho1, hwo1, hpath(k), vpath(k), rho2, hwi2, &
        weight(k - 1), burn(k - 1), time(k - 1), ok)
      if (.not. ok) then
        write (message, '(a,i0,a,i0,a)') 'path: no ground speed on the segment from node ', k - 1, &
          ' to node ', k, ' (headwind not below the true airspeed)'
        status = FP_ERR_INFEASIBLE
        return
      end if
      weight(k) = weight(k - 1) - burn(k - 1)
      if (wset(k) > 0.0_dp) weight(k) = wset(k)
    end do
  end subroutine path_burn
end module fp_dynamic_program
