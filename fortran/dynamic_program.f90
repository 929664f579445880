!> Section 4.3: the restricted-search dynamic program, steps 1 to 3, with the Apple II
!> program's storage (Appendix E.1.1): node weights W(i,j,k), the packed path array
!> IOP = OH*100 + OV and the packed flag array IFLAG = ALT*10 + VEL. One routine a step:
!> step_1_last_segment, step_2_stage, step_3_backward. The moves themselves (burn, time, the
!> constraints of 2a) are fp_problem's move model; step_2_stage evaluates that model in an
!> optimised form, which tests/test_dynamic_program.py checks against the model on every move
!> (the facade's move_model_check). Steps 4 and 5 and Section 5 are fp_path's.
module fp_dynamic_program
  use fp_kinds, only: dp, FT_PER_NMI, FPS_PER_KT
  use fp_status, only: real_text
  use fp_aircraft, only: PHASE_CLIMB, PHASE_CRUISE, IX_SW, ENGINE_TURBOPROP, ENGINE_POLAR_JET
  use fp_fuel_burn, only: max_fuel_flow, idle_fuel_flow, burn_from_thrust, polar_jet_thrust
  use fp_problem, only: problem, i8, NCUT, CUT_UNREACHABLE, CUT_DESCENT, CUT_DECELERATION, &
    CUT_GRADIENT, CUT_GROUND_SPEED, CUT_MAX_FLOW, CUT_MAX_THRUST, CUT_ENVELOPE, climb_allowed, evaluate_move, &
    move_forbidden, move_objective
  implicit none
  private

  !> IOP = OH*100 + OV and IFLAG = ALT*10 + VEL (Appendix E.1.1).
  !> A long solve's control array (issue 15), passed by the caller: the caller sets
  !> control(CTL_CANCEL) non-zero to stop the solve at the next state; the core writes the
  !> stages done, control(CTL_STAGE), of control(CTL_STAGES) = P - 1, and within the stage
  !> being solved the states done, control(CTL_STATE), of control(CTL_STATES).
  integer, parameter, public :: CTL_CANCEL = 1, CTL_STAGE = 2, CTL_STAGES = 3, CTL_STATE = 4, &
    CTL_STATES = 5, NCONTROL = 5
  integer, parameter, public :: IOP_BASE = 100
  integer, parameter, public :: IFLAG_BASE = 10
  !> With a cost index, the objective of a forbidden move: far above any cost to go (CI x time
  !> can pass the forbidden burn, so that cannot mark a forbidden objective).
  real(dp), parameter, public :: OBJECTIVE_FORBIDDEN = 1.0e30_dp

  public :: pack_iop, pack_iflag, unpack_iop, step_1_last_segment, step_2_stage, step_3_backward, &
    run_dynamic_program, infeasibility_message

contains

  !> IOP = OH*100 + OV.
  pure integer function pack_iop(oh, ov)
    integer, intent(in) :: oh, ov
    pack_iop = oh * IOP_BASE + ov
  end function pack_iop

  !> IFLAG = ALT*10 + VEL.
  pure integer function pack_iflag(alt, vel)
    integer, intent(in) :: alt, vel
    pack_iflag = alt * IFLAG_BASE + vel
  end function pack_iflag

  !> OH and OV from IOP.
  pure subroutine unpack_iop(iop, oh, ov)
    integer, intent(in) :: iop
    integer, intent(out) :: oh, ov
    oh = iop / IOP_BASE
    ov = mod(iop, IOP_BASE)
  end subroutine unpack_iop

  !> A candidate's objective with a cost index: move_objective (fp_problem's, the one place the
  !> objective is chosen) for an allowed move; a forbidden burn (pb%b_forbidden) is marked as
  !> OBJECTIVE_FORBIDDEN, its time meaning nothing.
  pure elemental real(dp) function objective_of(pb, b, t)
    type(problem), intent(in) :: pb
    real(dp), intent(in) :: b, t
    objective_of = merge(move_objective(pb, b, t), OBJECTIVE_FORBIDDEN, b < pb%b_forbidden)
  end function objective_of


  !> Step 1: from every (i,j,P-1) to the arrival (1,1,P): burn at the landing weight, no less
  !> than idle; OH = OV = 1, ALT = VEL = 1.
  !> With cost present (a cost index, issue 10) the cost to go, objective_of(b, t) summed, is
  !> kept there beside the weights.
  pure subroutine step_1_last_segment(pb, w, iop, iflag, evals, cuts, cost)
    type(problem), intent(in) :: pb
    real(dp), intent(inout) :: w(:, :, :)
    integer, intent(inout) :: iop(:, :, :), iflag(:, :, :)
    integer(i8), intent(inout) :: evals
    integer, intent(inout) :: cuts(NCUT)
    real(dp), intent(inout), optional :: cost(:, :, :)
    integer :: i, j, p, cut
    real(dp) :: b, t
    logical :: evaluated
    p = pb%p
    ! With P = 2 the stage P-1 is the departure: only (1,1,1) (step 3).
    do j = 1, merge(1, pb%n, p == 2)
      do i = 1, merge(1, pb%m, p == 2)
        ! The arrival (1,1,P) is reachable and has ALT = VEL = 1: of 2a only the climb
        ! gradient, the ground speed and the maximum fuel flow can forbid the move.
        call evaluate_move(pb, p, pb%h(i, p - 1), pb%v(j, p - 1), pb%rho(i, p - 1), pb%hw_out(i, p - 1), &
          pb%h(1, p), pb%v(1, p), pb%rho(1, p), pb%hw_in(1, p), w(1, 1, p), 1, 1, b, t, cut, evaluated)
        if (evaluated) evals = evals + 1
        if (cut > 0) cuts(cut) = cuts(cut) + 1
        w(i, j, p - 1) = b + w(1, 1, p)
        if (present(cost)) cost(i, j, p - 1) = objective_of(pb, b, t) + cost(1, 1, p)
        iop(i, j, p - 1) = pack_iop(1, 1)
        iflag(i, j, p - 1) = pack_iflag(1, 1)                     ! FIDELITY F-27
      end do
    end do
  end subroutine step_1_last_segment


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
  !>
  !> With lane_burn, lane_time, lane_gs present (shape M x N x M x N, or x 1 x 1 at k-1 = 1)
  !> the stage is not solved: they receive the optimised loop's burn, time and ground speed of
  !> every move (m,n,k) <- (i,j,k-1), for the check against the move model.
  !> With cost present (a cost index, issue 10): the moves are chosen by the objective
  !> b + CI t + cost(m,n,k) (fp_problem's move_objective), the cost to go kept in cost and the
  !> weights still from the burns, W(i,j,k-1) = b + W(m,n,k) of the chosen move (FIDELITY
  !> F-18); the 2% rule compares the burns (FIDELITY F-89). With control present (issue 15):
  !> the caller's cancel flag is read before every state and the states done are counted.
  subroutine step_2_stage(pb, k, w, iop, iflag, evals, n2pct, diagnose, cuts, lane_burn, lane_time, lane_gs, &
      cost, control)
    type(problem), intent(in) :: pb
    integer, intent(in) :: k
    real(dp), intent(inout) :: w(:, :, :)
    integer, intent(inout) :: iop(:, :, :), iflag(:, :, :)
    integer(i8), intent(inout) :: evals
    integer, intent(inout) :: n2pct
    logical, intent(in) :: diagnose
    integer(i8), intent(inout), volatile, optional :: control(:)
    integer, intent(inout) :: cuts(NCUT)
    real(dp), intent(out), optional :: lane_burn(:, :, :, :), lane_time(:, :, :, :), lane_gs(:, :, :, :)
    real(dp), intent(inout), optional :: cost(:, :, :)
    integer :: i, j, m, ilast, jlast, nm, nn, fired, cutl(NCUT)
    integer(i8) :: nev
    real(dp) :: dist, h1, idle, a1, a2, k15
    real(dp), allocatable :: dh(:, :), slant(:, :), rs(:, :), inv_rs(:, :), hwbar(:, :), e16(:, :)
    real(dp), allocatable :: e17(:, :), ffmax(:, :), xw2(:, :), rhobar(:, :), tbar(:, :)
    integer, allocatable :: mtops(:), altf(:, :), velf(:, :)
    real(dp), allocatable :: wok(:, :), altd(:, :), veld(:, :), desc(:, :)
    real(dp), allocatable :: cand(:), burn(:, :), tmax(:), cmin(:), nevacc(:), tim(:, :), cref(:, :)
    integer, allocatable :: lst(:, :, :), pos(:, :, :), mdesc(:)
    real(dp) :: wmin, tc, forb
    integer :: t, n, c, mwmin, nwmin
    logical :: turboprop, wind_triangle, polar, timed

    nm = pb%m
    nn = pb%n
    ilast = nm
    jlast = nn
    if (k - 1 == 1) then
      ilast = 1
      jlast = 1
    end if
    turboprop = pb%engine == ENGINE_TURBOPROP
    wind_triangle = pb%wind_triangle
    polar = pb%engine == ENGINE_POLAR_JET
    ! Issue 10: the candidates are b + cref(m,n), and with a cost index b + tc t + cref(m,n),
    ! the objective of fp_problem's move_objective plus the cost to go: cref = W(:,:,k) for
    ! fuel alone (the report's 2d, unchanged), cref = cost(:,:,k) and tc = CI/3600 with a cost
    ! index; forb is a forbidden move's objective (the forbidden burn, or OBJECTIVE_FORBIDDEN).
    timed = present(cost)
    tc = 0.0_dp
    forb = pb%b_forbidden
    if (timed) then
      tc = pb%time_cost
      forb = OBJECTIVE_FORBIDDEN
    end if
    dist = (pb%d(k) - pb%d(k - 1)) * FT_PER_NMI
    idle = idle_fuel_flow(pb%ac)
    k15 = pb%ac(15)
    a1 = pb%ac(15) * pb%ac(1) / 2.0_dp
    a2 = 2.0_dp * pb%ac(15) * pb%ac(2)
    allocate (dh(nm, ilast), slant(nm, ilast), rs(nm, ilast), inv_rs(nm, ilast), hwbar(nm, ilast), xw2(nm, ilast), &
      e16(nm, ilast), e17(nm, ilast), ffmax(nm, ilast), mtops(ilast), altf(nm, nn), velf(nm, nn), &
      rhobar(nm, ilast), tbar(nm, ilast))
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
        ! The polar jet: no fuel-flow limit, its thrust limit instead (lane's over, F-76).
        if (polar) ffmax(m, i) = huge(1.0_dp)
        ! The physical mode's bands and hemispheric rule (FIDELITY F-47) forbid a move as 2a(1)
        ! does, as evaluate_move counts them.
        if (move_forbidden(pb, k, h1, pb%h(m, k))) ffmax(m, i) = -huge(1.0_dp)
        rhobar(m, i) = 0.5_dp * (pb%rho(i, k - 1) + pb%rho(m, k))
        tbar(m, i) = 0.5_dp * (pb%temp(i, k - 1) + pb%temp(m, k))
      end do
    end do
    altf = iflag(:, :, k) / IFLAG_BASE        ! ALT(m,n,k)
    velf = mod(iflag(:, :, k), IFLAG_BASE)    ! VEL(m,n,k)
    if (present(lane_burn)) then
      call every_lane()
      return
    end if
    allocate (wok(nm, nn), altd(nm, nn), veld(nm, nn), desc(nm, ilast), mdesc(ilast), &
      lst(nm, nn, 0:3), pos(0:nm, nn, 0:3))
    wok = merge(1.0_dp, 0.0_dp, w(:, :, k) <= pb%w_unreachable)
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
          if (w(m, n, k) <= pb%w_unreachable .and. (iand(t, 1) == 0 .or. altf(m, n) == 1) &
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
    allocate (cref(nm, nn))
    if (timed) then
      cref = cost(:, :, k)
    else
      cref = w(:, :, k)
    end if
    wmin = minval(cref)
    mwmin = 0
    do m = 1, nm
      n = findloc(cref(m, :), wmin, dim=1)
      if (n > 0) then
        mwmin = m
        nwmin = n
        exit
      end if
    end do

    ! The states of a stage are independent: with an OpenMP build (meson -Dopenmp=true) they
    ! are shared out among the threads; the counts are sums, so the results are identical.
    !$omp parallel default(shared) private(i, j, nev, fired, cutl, cand, burn, tmax, cmin, nevacc, tim) &
    !$omp reduction(+:evals, n2pct, cuts)
    allocate (cand(nm), burn(nm, nn), tmax(nm), cmin(nn), nevacc(nm), tim(nm, nn))
    !$omp do collapse(2) schedule(dynamic, 4)
    do j = 1, jlast
      do i = 1, ilast
        if (present(control)) then
          if (control(CTL_CANCEL) /= 0) cycle  ! asked to stop: the stage is abandoned
          !$omp atomic
          control(CTL_STATE) = control(CTL_STATE) + 1
        end if
        call solve_state(i, j, cand, burn, tmax, cmin, nevacc, tim, nev, fired, cutl)
        evals = evals + nev
        n2pct = n2pct + fired
        cuts = cuts + cutl
      end do
    end do
    !$omp end do
    deallocate (cand, burn, tmax, cmin, nevacc, tim)
    !$omp end parallel

  contains

    !> fp_problem's ground_speed, here so that the compiler inlines it into the loops over m
    !> (a call into another module would stop them vectorising); move_model_check asserts
    !> that it gives the model's verdict and time on every move.
    pure real(dp) function lane_ground_speed(vbar, hwbar, xw2) result(gs)
      real(dp), intent(in) :: vbar, hwbar, xw2
      real(dp) :: x
      if (wind_triangle) then
        x = vbar**2 - xw2
        gs = merge(sqrt(max(x, 0.0_dp)) - hwbar, -1.0_dp, x > 0.0_dp)
      else
        gs = vbar - hwbar
      end if
    end function lane_ground_speed

    !> The optimised burn, time and ground speed of every move of the stage (the check).
    subroutine every_lane()
      integer :: ii, jj, mm, nn2
      real(dp) :: vbar, vt, vt3, inv_vt, dke
      logical :: over
      do jj = 1, jlast
        do ii = 1, ilast
          do nn2 = 1, nn
            call speeds(pb%v(jj, k - 1), pb%v(nn2, k), vbar, vt, vt3, inv_vt, dke)
            do mm = 1, nm
              call lane(mm, ii, w(mm, nn2, k), pb%h(ii, k - 1), pb%v(jj, k - 1), pb%v(nn2, k), vbar, vt, vt3, &
                inv_vt, dke, lane_burn(mm, nn2, ii, jj), lane_time(mm, nn2, ii, jj), lane_gs(mm, nn2, ii, jj), over)
            end do
          end do
        end do
      end do
    end subroutine every_lane

    !> Step 2a-2e for the state (i,j,k-1); cand, burn, tmax, cmin, nevacc are work arrays.
    subroutine solve_state(i, j, cand, burn, tmax, cmin, nevacc, tim, nev, fired, cutl)
      integer, intent(in) :: i, j
      real(dp), intent(out) :: cand(:), burn(:, :), tmax(:), cmin(:), nevacc(:), tim(:, :)
      integer(i8), intent(out) :: nev
      integer, intent(out) :: fired
      integer, intent(out) :: cutl(NCUT)
      integer :: oh, ov, alt, vel, mtop  ! OH, OV, ALT, VEL of step 2e
      real(dp) :: h1, v1, best, bbest, bconst, tconst
      logical :: found
      fired = 0
      cutl = 0
      v1 = pb%v(j, k - 1)
      h1 = pb%h(i, k - 1)
      mtop = mtops(i)
      found = .false.
      if (.not. diagnose) call sparse_best(i, j, found, best, oh, ov, bbest, nev)
      tconst = 0.0_dp
      if (found) then
        bconst = move_value(i, j, i, j, tconst)
      else if (.not. diagnose .and. bbest >= pb%b_forbidden) then
        ! no move allowed at all: the state cannot reach the arrival (2a(5) for its predecessors)
        best = forb + wmin
        oh = mwmin
        ov = nwmin
        bbest = pb%b_forbidden
        bconst = pb%b_forbidden
      else
        call full_best(i, j, cand, burn, tmax, cmin, nevacc, tim, nev, cutl, best, oh, ov)
        bbest = burn(oh, ov)
        bconst = burn(i, j)
        if (timed) tconst = tim(i, j)
      end if
      ! 2d: keep the constant altitude/velocity move when the best burn differs from its
      ! burn by less than 2% (FIDELITY F-17; with a cost index still the burns, F-89).
      if ((oh /= i .or. ov /= j) .and. bconst < pb%b_forbidden .and. bbest < pb%b_forbidden) then
        if (abs(bbest - bconst) < pb%two_percent * bconst) then
          oh = i
          ov = j
          bbest = bconst
          if (timed) then
            best = objective_of(pb, bconst, tconst) + cost(i, j, k)
          else
            best = bconst + w(i, j, k)
          end if
          fired = 1
        end if
      end if
      if (timed) then
        cost(i, j, k - 1) = best
        best = bbest + w(oh, ov, k)   ! the weight: the burn of the chosen move (F-18)
      end if
      w(i, j, k - 1) = best
      iop(i, j, k - 1) = pack_iop(oh, ov)
      ! 2e: ALT = 0 if climbing, VEL = 0 if accelerating; otherwise the successor's flags.
      alt = altf(oh, ov)
      vel = velf(oh, ov)
      if (pb%h(oh, k) > h1) alt = 0
      if (pb%v(ov, k) > v1) vel = 0
      iflag(i, j, k - 1) = pack_iflag(alt, vel)
    end subroutine solve_state

    !> The burn of the move (i,j,k-1) -> (m,n,k), B_FORBIDDEN when 2a forbids it.
    real(dp) function move_value(i, j, m, n, t) result(b)
      integer, intent(in) :: i, j, m, n
      real(dp), intent(out) :: t
      real(dp) :: h1, v1, v2, vbar, vt, vt3, inv_vt, gs, dke, wmn
      logical :: counted, over
      h1 = pb%h(i, k - 1)
      v1 = pb%v(j, k - 1)
      v2 = pb%v(n, k)
      call speeds(v1, v2, vbar, vt, vt3, inv_vt, dke)
      wmn = w(m, n, k)
      call lane(m, i, wmn, h1, v1, v2, vbar, vt, vt3, inv_vt, dke, b, t, gs, over)
      counted = gs > 0.0_dp .and. wmn <= pb%w_unreachable .and. m <= mtops(i) &
        .and. .not. (h1 > pb%h(m, k) .and. altf(m, n) == 0) .and. .not. (v1 > v2 .and. velf(m, n) == 0) &
        .and. pb%env(i, j, k - 1) .and. pb%env(m, n, k)
      if (.not. counted .or. b > ffmax(m, i) * t .or. over) b = pb%b_forbidden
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

    !> One move's time t and burn b (F-14 floor included), gs its ground speed; over is true
    !> when the polar jet's thrust is above its maximum (2a(1), F-76).
    subroutine lane(m, i, wmn, h1, v1, v2, vbar, vt, vt3, inv_vt, dke, b, t, gs, over)
      integer, intent(in) :: m, i
      real(dp), intent(in) :: wmn, h1, v1, v2, vbar, vt, vt3, inv_vt, dke
      real(dp), intent(out) :: b, t, gs
      logical, intent(out) :: over
      real(dp) :: fn, tm, c
      gs = lane_ground_speed(vbar, hwbar(m, i), xw2(m, i))
      t = slant(m, i) / (max(gs, tiny(1.0_dp)) * FPS_PER_KT)
      over = .false.
      if (polar) then
        call polar_jet_thrust(h1, pb%h(m, k), v1, v2, t, wmn, rhobar(m, i), tbar(m, i), pb%ac, FPS_PER_KT, &
          pb%ke_fps_per_kt, pb%ke_g, fn, tm, c)
        b = burn_from_thrust(pb%engine, pb%ac, t, vt, fn, h1, pb%h(m, k), 0.0_dp, c)
        over = fn > tm
      else if (turboprop) then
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
      logical :: over
      h1 = pb%h(i, k - 1)
      v1 = pb%v(j, k - 1)
      mt = mtops(i)
      md = min(mdesc(i), mt)
      nev = 0
      best = huge(1.0_dp)
      bbest = pb%b_forbidden
      mb = 1
      nb = 1
      do n = 1, nn
        v2 = pb%v(n, k)
        call speeds(v1, v2, vbar, vt, vt3, inv_vt, dke)
        t = merge(2, 0, v1 > v2)
        bestn = huge(1.0_dp)
        bbn = pb%b_forbidden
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
            if (.not. (pb%env(i, j, k - 1) .and. pb%env(m, n, k))) cycle         ! F-74
            call lane(m, i, w(m, n, k), h1, v1, v2, vbar, vt, vt3, inv_vt, dke, b, tm, gs, over)
            if (.not. (gs > 0.0_dp)) cycle
            nev = nev + 1
            if (b > ffmax(m, i) * tm .or. over) cycle                          ! 2a(1)
            c = b + cref(m, n)                                                 ! 2d
            if (timed) c = b + tc * tm + cref(m, n)                            ! OBJECTIVE (move_objective)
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
      found = best < forb + wmin
    end subroutine sparse_best

    !> Every move of (i,j,k-1) at once, vectorised over m; with diagnose, the cuts by reason.
    subroutine full_best(i, j, cand, burn, tmax, cmin, nevacc, tim, nev, cutl, best, mb, nb)
      integer, intent(in) :: i, j
      real(dp), intent(out) :: cand(:), burn(:, :), tmax(:), cmin(:), nevacc(:), tim(:, :)
      integer(i8), intent(out) :: nev
      integer, intent(inout) :: cutl(NCUT)
      real(dp), intent(out) :: best
      integer, intent(out) :: mb, nb
      integer :: m, n, c, mtop, m8
      real(dp) :: okd, decd, h1, v1, v2, vbar, vt, vt3, inv_vt, dke, gs, t, b, wmn, fn, acc(8), gsm(nm)
      real(dp) :: envd(nm), overd(nm)
      logical :: decel, over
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
          call lane(m, i, w(m, n, k), h1, v1, v2, vbar, vt, vt3, inv_vt, dke, burn(m, n), t, gs, over)
          tmax(m) = ffmax(m, i) * t
          gsm(m) = gs
          overd(m) = merge(1.0_dp, 0.0_dp, over)
          envd(m) = merge(1.0_dp, 0.0_dp, pb%env(i, j, k - 1) .and. pb%env(m, n, k))
        end do
        ! 2a(2), (3), (5) and the ground speed as 0/1 factors (double lanes vectorise).
        do m = 1, mtop
          okd = merge(1.0_dp, 0.0_dp, gsm(m) > 0.0_dp) * wok(m, n) &             ! 2a(5)
            * (1.0_dp - desc(m, i) * (1.0_dp - altd(m, n))) &                     ! 2a(2), F-16
            * (1.0_dp - decd * (1.0_dp - veld(m, n))) * envd(m)                   ! 2a(3), F-16, F-74
          nevacc(m) = nevacc(m) + okd
          okd = okd * merge(0.0_dp, 1.0_dp, burn(m, n) > tmax(m)) * (1.0_dp - overd(m))  ! 2a(1)
          burn(m, n) = merge(burn(m, n), pb%b_forbidden, okd > 0.5_dp)            ! 2b, 2c
          cand(m) = burn(m, n) + cref(m, n)                                       ! 2d
        end do
        if (timed) then  ! OBJECTIVE (move_objective): b + CI t, a forbidden move at forb
          do m = 1, mtop
            tim(m, n) = slant(m, i) / (max(gsm(m), tiny(1.0_dp)) * FPS_PER_KT)   ! lane's t
            cand(m) = merge(burn(m, n) + tc * tim(m, n), forb, burn(m, n) < pb%b_forbidden) + cref(m, n)
          end do
        end if
        do m = mtop + 1, nm
          burn(m, n) = pb%b_forbidden
          if (timed) tim(m, n) = 0.0_dp
          cand(m) = forb + cref(m, n)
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
            if (w(m, n, k) > pb%w_unreachable) then
              c = CUT_UNREACHABLE
            else if (h1 > pb%h(m, k) .and. altf(m, n) == 0) then
              c = CUT_DESCENT
            else if (decel .and. velf(m, n) == 0) then
              c = CUT_DECELERATION
            else if (m > mtop) then
              c = CUT_GRADIENT
            else if (envd(m) < 0.5_dp) then
              c = CUT_ENVELOPE
            else if (.not. (gsm(m) > 0.0_dp)) then
              c = CUT_GROUND_SPEED
            else if (burn(m, n) >= pb%b_forbidden) then
              c = merge(CUT_MAX_THRUST, CUT_MAX_FLOW, polar)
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
          if (timed) then
            m = findloc(merge(burn(:, n) + tc * tim(:, n), forb, burn(:, n) < pb%b_forbidden) + cref(:, n), best, &
              dim=1)
          else
            m = findloc(burn(:, n) + cref(:, n), best, dim=1)
          end if
          if (m < mb) then
            mb = m
            nb = n
          end if
        end if
      end do
    end subroutine full_best
  end subroutine step_2_stage


  !> Step 3: decrement the distance by one index and repeat step 2, from stage P-1 down to
  !> stage 2 (whose predecessor, stage 1, is the departure point (1,1,1) only).
  subroutine step_3_backward(pb, w, iop, iflag, evals, n2pct, diagnose, cuts, cost, control)
    type(problem), intent(in) :: pb
    real(dp), intent(inout) :: w(:, :, :)
    integer, intent(inout) :: iop(:, :, :), iflag(:, :, :)
    integer(i8), intent(inout) :: evals
    integer, intent(inout) :: n2pct
    logical, intent(in) :: diagnose
    integer, intent(inout) :: cuts(:, :)
    real(dp), intent(inout), optional :: cost(:, :, :)
    integer(i8), intent(inout), volatile, optional :: control(:)
    integer :: k
    if (present(control)) then
      control(CTL_STAGES) = pb%p - 1
      control(CTL_STAGE) = 1  ! step 1, the last segment
    end if
    do k = pb%p - 1, 2, -1
      if (present(control)) then
        if (control(CTL_CANCEL) /= 0) return
        control(CTL_STATE) = 0
        control(CTL_STATES) = merge(1, pb%m * pb%n, k == 2)
      end if
      if (present(cost)) then
        call step_2_stage(pb, k, w, iop, iflag, evals, n2pct, diagnose, cuts(:, k - 1), cost=cost, control=control)
      else
        call step_2_stage(pb, k, w, iop, iflag, evals, n2pct, diagnose, cuts(:, k - 1), control=control)
      end if
      if (present(control)) then
        if (control(CTL_CANCEL) /= 0) return
        control(CTL_STAGE) = control(CTL_STAGE) + 1
      end if
    end do
  end subroutine step_3_backward

  !> Steps 1 to 3: backward from the arrival weight W(1,1,P) to W(1,1,1). With diagnose,
  !> cuts(:,k) counts the moves forbidden from stage k, by reason. With a cost index
  !> (pb%time_cost > 0) the cost to go is carried in an array of its own, apart from W.
  !> control (optional): a long solve's control array (CTL_*), to follow and stop it.
  subroutine run_dynamic_program(pb, landing_weight, w, iop, iflag, evals, n2pct, diagnose, cuts, control)
    type(problem), intent(in) :: pb
    real(dp), intent(in) :: landing_weight
    real(dp), intent(inout) :: w(:, :, :)
    integer, intent(inout) :: iop(:, :, :), iflag(:, :, :)
    integer(i8), intent(out) :: evals
    integer, intent(out) :: n2pct
    logical, intent(in) :: diagnose
    integer, intent(out) :: cuts(:, :)
    real(dp), allocatable :: cost(:, :, :)
    integer(i8), intent(inout), volatile, optional :: control(:)
    evals = 0
    n2pct = 0
    cuts = 0
    w = pb%b_forbidden
    iop = 0
    iflag = 0
    w(1, 1, pb%p) = landing_weight
    iflag(1, 1, pb%p) = pack_iflag(1, 1)
    if (pb%time_cost > 0.0_dp) then
      allocate (cost(size(w, 1), size(w, 2), size(w, 3)))
      cost = OBJECTIVE_FORBIDDEN
      cost(1, 1, pb%p) = 0.0_dp
      call step_1_last_segment(pb, w, iop, iflag, evals, cuts(:, pb%p - 1), cost)
      call step_3_backward(pb, w, iop, iflag, evals, n2pct, diagnose, cuts, cost, control=control)
    else
      call step_1_last_segment(pb, w, iop, iflag, evals, cuts(:, pb%p - 1))
      call step_3_backward(pb, w, iop, iflag, evals, n2pct, diagnose, cuts, control=control)
    end if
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
      'climb gradient', 'no ground speed (headwind)', 'maximum fuel flow', 'maximum thrust', &
      'speed or altitude envelope']
    character(len=64) :: part
    integer :: k, c, ios
    do k = pb%p - 1, 1, -1
      if (k == 1) exit
      if (all(w(:, :, k) > pb%w_unreachable)) exit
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
end module fp_dynamic_program
