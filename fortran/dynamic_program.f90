!> Section 4.3: the restricted-search dynamic program, with the Apple II program's storage
!> (Appendix E.1.1): node weights W(i,j,k), the packed path array IOP = OH*100 + OV and the
!> packed flag array IFLAG = ALT*10 + VEL. One routine a step of Section 4.3.
module fp_dynamic_program
  use fp_kinds, only: dp, FT_PER_NMI, FPS_PER_KT, G_FTS2, B_FORBIDDEN, W_UNREACHABLE, &
    KE_FPS_PER_KT_1982, KE_G_1982
  use fp_status, only: MSG_LEN, FP_OK, FP_ERR_VALUE, FP_ERR_INFEASIBLE, FP_ERR_WEATHER, set_error, real_text
  use fp_aircraft, only: NAC, PHASE_CLIMB, PHASE_CRUISE
  use fp_atmosphere, only: density_a14, pressure_altitude_step5
  use fp_fuel_burn, only: segment_burn, max_fuel_flow, idle_fuel_flow
  use fp_weather, only: NCOEF, headwind, temperature_at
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
    real(dp), allocatable :: hw_out(:, :)  !< headwind (kt) at node (i,k) on the segment leaving it
    real(dp), allocatable :: hw_in(:, :)   !< headwind (kt) at node (i,k) on the segment arriving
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
    real(dp), intent(out) :: temp, hp, rho, hw_out, hw_in
    temp = temperature_at(pb%coef(:, k), h)
    hp = pressure_altitude_step5(temp)
    rho = density_a14(temp, hp)
    hw_out = headwind(pb%coef(:, k), pb%course_out(k), h)
    hw_in = headwind(pb%coef(:, k), pb%course_in(k), h)
  end subroutine node_conditions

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
  !> node k at weight w, given the two nodes' densities and headwinds. Ground speed is the mean
  !> TAS less the mean headwind (FIDELITY F-12); T is the slant distance over it (F-13);
  !> the burn is floored at idle flow (F-14). ok is false when the ground speed is not positive.
  pure subroutine move_burn(pb, k, h1, v1, rho1, hw1, h2, v2, rho2, hw2, w, b, t, ok)
    type(problem), intent(in) :: pb
    integer, intent(in) :: k
    real(dp), intent(in) :: h1, v1, rho1, hw1, h2, v2, rho2, hw2, w
    real(dp), intent(out) :: b, t
    logical, intent(out) :: ok
    real(dp) :: gs, dist
    gs = 0.5_dp * (v1 + v2) - 0.5_dp * (hw1 + hw2)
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
  !> (1,1,1) (step 3). n2pct counts the states where the 2% rule kept the constant move.
  pure subroutine generic_segment(pb, k, w, iop, iflag, evals, n2pct, cuts)
    type(problem), intent(in) :: pb
    integer, intent(in) :: k
    real(dp), intent(inout) :: w(:, :, :)
    integer, intent(inout) :: iop(:, :, :), iflag(:, :, :)
    integer(i8), intent(inout) :: evals
    integer, intent(inout) :: n2pct
    integer, intent(inout) :: cuts(NCUT)
    integer :: i, j, m, n, mlast, nlast, mb, nb, alt, vel, fl
    real(dp) :: b, t, best, bbest, bconst, cand, h1, v1
    logical :: ok, const_ok

    mlast = pb%m
    nlast = pb%n
    if (k - 1 == 1) then
      mlast = 1
      nlast = 1
    end if
    do j = 1, nlast
      do i = 1, mlast
        h1 = pb%h(i, k - 1)
        v1 = pb%v(j, k - 1)
        best = huge(1.0_dp)
        bbest = B_FORBIDDEN
        mb = 1
        nb = 1
        bconst = B_FORBIDDEN
        const_ok = .false.
        do m = 1, pb%m
          do n = 1, pb%n
            b = B_FORBIDDEN
            fl = iflag(m, n, k)
            if (w(m, n, k) > W_UNREACHABLE) then                        ! 2a(5)
              cuts(CUT_UNREACHABLE) = cuts(CUT_UNREACHABLE) + 1
            else if (h1 > pb%h(m, k) .and. fl / 10 == 0) then           ! 2a(2), F-16
              cuts(CUT_DESCENT) = cuts(CUT_DESCENT) + 1
            else if (v1 > pb%v(n, k) .and. mod(fl, 10) == 0) then       ! 2a(3), F-16
              cuts(CUT_DECELERATION) = cuts(CUT_DECELERATION) + 1
            else if (.not. climb_allowed(pb, k, h1, pb%h(m, k))) then   ! 2a(4)
              cuts(CUT_GRADIENT) = cuts(CUT_GRADIENT) + 1
            else
              call move_burn(pb, k, h1, v1, pb%rho(i, k - 1), pb%hw_out(i, k - 1), &
                pb%h(m, k), pb%v(n, k), pb%rho(m, k), pb%hw_in(m, k), w(m, n, k), b, t, ok)
              if (ok) then
                evals = evals + 1
                if (over_max_flow(pb, h1, pb%h(m, k), b, t)) then       ! 2a(1)
                  b = B_FORBIDDEN
                  cuts(CUT_MAX_FLOW) = cuts(CUT_MAX_FLOW) + 1
                end if
              else
                cuts(CUT_GROUND_SPEED) = cuts(CUT_GROUND_SPEED) + 1
              end if
            end if
            cand = b + w(m, n, k)                                       ! 2d
            if (cand < best) then
              best = cand
              bbest = b
              mb = m
              nb = n
            end if
            if (m == i .and. n == j) then
              bconst = b
              const_ok = b < B_FORBIDDEN
            end if
          end do
        end do
        ! 2d: keep the constant altitude/velocity move when the best burn differs from its
        ! burn by less than 2% (FIDELITY F-17).
        if (const_ok .and. (mb /= i .or. nb /= j) .and. bbest < B_FORBIDDEN) then
          if (abs(bbest - bconst) < pb%two_percent * bconst) then
            mb = i
            nb = j
            best = bconst + w(i, j, k)
            n2pct = n2pct + 1
          end if
        end if
        w(i, j, k - 1) = best
        iop(i, j, k - 1) = pack_iop(mb, nb)
        ! 2e: ALT = 0 if climbing, VEL = 0 if accelerating; otherwise the successor's flags.
        alt = iflag(mb, nb, k) / 10
        vel = mod(iflag(mb, nb, k), 10)
        if (pb%h(mb, k) > h1) alt = 0
        if (pb%v(nb, k) > v1) vel = 0
        iflag(i, j, k - 1) = pack_iflag(alt, vel)
      end do
    end do
  end subroutine generic_segment

  !> Steps 1 to 3: backward from the arrival weight W(1,1,P) to W(1,1,1).
  !> cuts(:,k) counts the moves forbidden from stage k, by reason.
  pure subroutine run_dynamic_program(pb, landing_weight, w, iop, iflag, evals, n2pct, cuts)
    type(problem), intent(in) :: pb
    real(dp), intent(in) :: landing_weight
    real(dp), intent(inout) :: w(:, :, :)
    integer, intent(inout) :: iop(:, :, :), iflag(:, :, :)
    integer(i8), intent(out) :: evals
    integer, intent(out) :: n2pct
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
      call generic_segment(pb, k, w, iop, iflag, evals, n2pct, cuts(:, k - 1))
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
    real(dp) :: temp, hp, rho1, rho2, hwo1, hwi1, hwo2, hwi2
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
