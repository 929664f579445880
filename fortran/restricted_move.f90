!> Section 7.2-7.3: the restricted-move dynamic program of the programmable-calculator
!> technique (Figure 7-2). The plane is (I_k, I_p), nk x np; the distance index is the
!> anti-diagonal I_d = I_k + I_p - 1 = 1 .. nk + np - 1; node (1,1) is the departure, (nk,np)
!> the arrival. Every move adds 1 to I_k or to I_p, so each node is reached from one or two
!> nodes and left to one or two (Section 7.3) and a plane has nk (np - 1) + np (nk - 1) moves,
!> 180 for 10 x 10. Altitude and velocity at each node come from the ridge functions
!> (fp_ridge); the moves are fp_problem's move model (move_burn, the step 2a predicates,
!> move_objective), the weather taken at the diagonals' distances (fp_route_weather).
module fp_restricted_move
  use fp_kinds, only: dp
  use fp_status, only: MSG_LEN, FP_OK, FP_ERR_VALUE, set_error
  use fp_problem, only: problem, i8, node_conditions, move_burn, move_objective, over_max_flow, &
    climb_allowed, descent_forbidden, deceleration_forbidden, successor_unreachable, over_max_thrust, &
    outside_envelope
  use fp_aircraft, only: ENGINE_POLAR_JET
  use fp_ridge, only: NRIDGE, ridge_altitude, ridge_velocity
  implicit none
  private

  integer, parameter, public :: MOVE_K = 1   !< the move to (I_k + 1, I_p)
  integer, parameter, public :: MOVE_P = 2   !< the move to (I_k, I_p + 1)
  !> The most nodes along I_k or I_p (the flags of Figure 7-2 are two-digit indices).
  integer, parameter, public :: MAX_PLANE_NODES = 99

  public :: check_plane, plane_move_count, diagonal_distances, plane_nodes, run_restricted_move, restricted_path

contains

  !> A plane of nk x np nodes: each from 2 to MAX_PLANE_NODES.
  pure subroutine check_plane(nk, np, status, message)
    integer, intent(in) :: nk, np
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    integer :: ios
    status = FP_OK
    message = ''
    if (nk < 2 .or. np < 2 .or. nk > MAX_PLANE_NODES .or. np > MAX_PLANE_NODES) then
      write (message, '(a,i0,a)', iostat=ios) 'plane: I_k and I_p must each run over 2 to ', MAX_PLANE_NODES, ' nodes'
      status = FP_ERR_VALUE
    end if
  end subroutine check_plane

  !> Section 7.3: the moves of an nk x np plane, nk (np - 1) + np (nk - 1); 180 for 10 x 10.
  pure integer function plane_move_count(nk, np)
    integer, intent(in) :: nk, np
    plane_move_count = nk * (np - 1) + np * (nk - 1)
  end function plane_move_count

  !> S7-01: the distance (nmi) of each diagonal I_d = 1..q, evenly spaced from the departure
  !> (I_d = 1, 0 nmi) to the arrival (I_d = q, trip nmi).
  pure subroutine diagonal_distances(trip, d)
    real(dp), intent(in) :: trip
    real(dp), intent(out) :: d(:)
    integer :: k, q
    q = size(d)
    do k = 1, q
      d(k) = trip * real(k - 1, dp) / real(q - 1, dp)
    end do
    d(q) = trip
  end subroutine diagonal_distances

  !> Section 7.3, first step: the altitude h(I_k,I_p) and velocity v(I_k,I_p) of every node,
  !> from the ridge functions at x = K_t d (K_t = C4 / trip, S7-01); the departure and arrival
  !> corners take the flight's own altitude and velocity (S7-07).
  pure subroutine plane_nodes(rt, trip, d, dep_alt, dep_vel, arr_alt, arr_vel, h, v)
    real(dp), intent(in) :: rt(NRIDGE), trip, d(:), dep_alt, dep_vel, arr_alt, arr_vel
    real(dp), intent(out) :: h(:, :), v(:, :)
    integer :: a, b, nk, np
    real(dp) :: x
    nk = size(h, 1)
    np = size(h, 2)
    do b = 1, np
      do a = 1, nk
        x = rt(4) / trip * d(a + b - 1)
        h(a, b) = ridge_altitude(rt, real(b, dp), x)
        v(a, b) = ridge_velocity(rt, real(a, dp), x)
      end do
    end do
    h(1, 1) = dep_alt
    v(1, 1) = dep_vel
    h(nk, np) = arr_alt
    v(nk, np) = arr_vel
  end subroutine plane_nodes

  !> Section 7.3: backward from the arrival (I_d = q, weight landing_weight) to the departure
  !> (I_d = 1). At each node the burns of its one or two moves, each at the weight at the
  !> move's end (FIDELITY F-18); W(I_k,I_p) is the weight needed at the node, mv the flag of
  !> the partial optimal path (MOVE_K or MOVE_P; 0 at the arrival and where no move is
  !> possible). With `constrained` the constraints of Section 4.3 step 2a are applied as the
  !> report suggests ("simplification ... by recognition of the various performance
  !> constraints", S7-08): the smoothness flags (2a(2), 2a(3) with FIDELITY F-16 and the flags
  !> of 2e), the climb gradient (2a(4), F-15) before the burn, the maximum fuel flow (2a(1),
  !> F-23) after it. Without, only a ground speed that is not positive forbids a move. evals
  !> counts the fuel-burn calculations made.
  pure subroutine run_restricted_move(pb, h, v, landing_weight, constrained, w, mv, evals)
    type(problem), intent(in) :: pb
    real(dp), intent(in) :: h(:, :), v(:, :), landing_weight   ! the gradient limit: pb%climb_gradient
    logical, intent(in) :: constrained
    real(dp), intent(out) :: w(:, :)
    integer, intent(out) :: mv(:, :)
    integer(i8), intent(out) :: evals
    integer :: nk, np, q, id, a, b, s, a2, b2, alt(size(h, 1), size(h, 2)), vel(size(h, 1), size(h, 2))
    real(dp) :: rho(size(h, 1), size(h, 2))
    complex(dp) :: hwo(size(h, 1), size(h, 2)), hwi(size(h, 1), size(h, 2))
    real(dp) :: temp, hp, bn, t, cand
    logical :: ok

    nk = size(h, 1)
    np = size(h, 2)
    q = nk + np - 1
    do b = 1, np
      do a = 1, nk
        call node_conditions(pb, a + b - 1, h(a, b), temp, hp, rho(a, b), hwo(a, b), hwi(a, b))
      end do
    end do
    evals = 0
    w = pb%b_forbidden
    mv = 0
    alt = 1
    vel = 1
    w(nk, np) = landing_weight
    do id = q - 1, 1, -1
      do b = max(1, id - nk + 1), min(np, id)
        a = id + 1 - b
        do s = MOVE_K, MOVE_P
          a2 = a
          b2 = b
          if (s == MOVE_K) a2 = a + 1
          if (s == MOVE_P) b2 = b + 1
          if (a2 > nk .or. b2 > np) cycle
          if (successor_unreachable(pb, w(a2, b2))) cycle                                 ! 2a(5)
          if (constrained) then
            if (descent_forbidden(h(a, b), h(a2, b2), alt(a2, b2))) cycle            ! 2a(2), F-16
            if (deceleration_forbidden(v(a, b), v(a2, b2), vel(a2, b2))) cycle       ! 2a(3), F-16
            if (.not. climb_allowed(pb, id + 1, h(a, b), h(a2, b2))) cycle           ! 2a(4), F-15
          end if
          call move_burn(pb, id + 1, h(a, b), v(a, b), rho(a, b), hwo(a, b), &
            h(a2, b2), v(a2, b2), rho(a2, b2), hwi(a2, b2), w(a2, b2), bn, t, ok)
          if (.not. ok) cycle
          evals = evals + 1
          if (constrained) then                                                       ! 2a(1), F-23
            if (over_max_flow(pb, h(a, b), h(a2, b2), bn, t) .and. pb%engine /= ENGINE_POLAR_JET) cycle
            if (over_max_thrust(pb, id + 1, h(a, b), v(a, b), rho(a, b), h(a2, b2), v(a2, b2), rho(a2, b2), &
              w(a2, b2), t)) cycle                                                    ! 2a(1), F-76
            if (outside_envelope(pb, id, h(a, b), v(a, b), rho(a, b)) .or. &
              outside_envelope(pb, id + 1, h(a2, b2), v(a2, b2), rho(a2, b2))) cycle  ! F-74
          end if
          cand = move_objective(pb, bn, t) + w(a2, b2)
          if (cand < w(a, b)) then                      ! ties keep the I_k move
            w(a, b) = cand
            mv(a, b) = s
          end if
        end do
        if (mv(a, b) /= 0) then                         ! 2e: the flags of the chosen move
          a2 = a + merge(1, 0, mv(a, b) == MOVE_K)
          b2 = b + merge(1, 0, mv(a, b) == MOVE_P)
          alt(a, b) = merge(0, alt(a2, b2), h(a2, b2) > h(a, b))
          vel(a, b) = merge(0, vel(a2, b2), v(a2, b2) > v(a, b))
        end if
      end do
    end do
  end subroutine run_restricted_move

  !> Section 7.3: "the optimal path is retrievable from the flags", (I_k, I_p) at each I_d.
  pure subroutine restricted_path(mv, kpath, ppath)
    integer, intent(in) :: mv(:, :)
    integer, intent(out) :: kpath(:), ppath(:)
    integer :: id
    kpath(1) = 1
    ppath(1) = 1
    do id = 1, size(kpath) - 1
      kpath(id + 1) = kpath(id) + merge(1, 0, mv(kpath(id), ppath(id)) == MOVE_K)
      ppath(id + 1) = ppath(id) + merge(1, 0, mv(kpath(id), ppath(id)) == MOVE_P)
    end do
  end subroutine restricted_path
end module fp_restricted_move
