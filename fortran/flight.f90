!> Sections 3.2, 3.3 and 4.2: a flight's inputs checked and turned into the problem the
!> dynamic program solves (nodes, weather at every node, courses).
module fp_flight
  use, intrinsic :: ieee_arithmetic, only: ieee_is_finite, ieee_is_nan
  use fp_kinds, only: dp, ABSOLUTE_ZERO_F
  use fp_status, only: MSG_LEN, FP_OK, FP_ERR_SIZE, FP_ERR_VALUE, FP_ERR_ORDER, FP_ERR_COUNT, &
    FP_ERR_WEATHER, set_error, real_text
  use fp_aircraft, only: NAC, IX_VNE, IX_VS, IX_OEW
  use fp_weather, only: NCOEF, fit_waypoints, coefficients_at
  use fp_matrix, only: spread_nodes, insert_distance_nodes, strictly_increasing
  use fp_dynamic_program, only: IOP_BASE
  use fp_problem, only: problem, MODE_1982, MODE_REPORT, MODE_PHYSICAL, prepare_nodes, apply_mode, set_aircraft
  use fp_physical, only: check_profiles
  implicit none
  private

  !> IOP = OH*100 + OV holds velocity indices up to 99 (Appendix E.1.1).
  integer, parameter, public :: MAX_VELOCITY_NODES = IOP_BASE - 1
  integer, parameter, public :: MAX_ALTITUDE_NODES = 999
  integer, parameter, public :: MAX_DISTANCE_NODES = 9999

  !> The flight's scalars cross the facade as one array, opt(NOPT), indexed by these names;
  !> Python asks the core for them (option_name), as it does for the aircraft constants. A
  !> later input (a cost index, a fixed arrival time, ...) is a new index here, appended
  !> before NOPT, and a new name in option_name: the facade's signature does not change.
  integer, parameter, public :: OPT_MODE = 1                !< 1 the 1982 program, 2 the report, 3 physical
  integer, parameter, public :: OPT_CEILING = 2             !< service ceiling, ft
  integer, parameter, public :: OPT_DEP_ALT = 3             !< departure density altitude, ft
  integer, parameter, public :: OPT_DEP_VEL = 4             !< departure TAS, kt
  integer, parameter, public :: OPT_ARR_ALT = 5             !< arrival density altitude, ft
  integer, parameter, public :: OPT_ARR_VEL = 6             !< arrival TAS, kt
  integer, parameter, public :: OPT_LANDING_WEIGHT = 7      !< lb
  integer, parameter, public :: OPT_CLIMB_GRADIENT = 8      !< step 2a(4), ft/ft
  integer, parameter, public :: OPT_TWO_PERCENT = 9         !< step 2d, fraction
  integer, parameter, public :: OPT_ALT_GIVEN = 10          !< 1: altitude nodes given, 0: spread (4.2)
  integer, parameter, public :: OPT_VEL_GIVEN = 11          !< 1: velocity nodes given, 0: spread (4.2)
  integer, parameter, public :: OPT_DIAGNOSE = 12           !< 1: name the cuts of an infeasible flight
  integer, parameter, public :: OPT_CONSTRAINED = 13        !< Section 7: 1 applies step 2a
  integer, parameter, public :: OPT_COST_INDEX = 14         !< issue 10: lb of fuel per hour, >= 0
  integer, parameter, public :: NOPT = 14

  !> A flight's tables cross the facade as named-column arrays, as the options do (issue 16):
  !> a later per-waypoint, per-level or per-node input is a new column here, appended before
  !> the count, with its name in table_column_name; no signature changes. Rows are the
  !> waypoints, the weather levels (each waypoint's wx_count(k) rows in order) and the
  !> distance nodes.
  integer, parameter, public :: TABLE_WAYPOINTS = 1, TABLE_WEATHER = 2, TABLE_UPDATES = 3, TABLE_COUNTS = 4
  !> Waypoints (nwp x NWP): distance nmi, heading deg, variation deg, and for the physical
  !> mode the band of the leg that leaves it (pressure altitude ft; -1e300 / 1e300: none) and
  !> the hemispheric rule's remainder of a cruise altitude modulo 2,000 ft (negative: none).
  integer, parameter, public :: WPT_DISTANCE = 1, WPT_HEADING = 2, WPT_VARIATION = 3, WPT_MIN_ALTITUDE = 4, &
    WPT_MAX_ALTITUDE = 5, WPT_LEVEL_OFFSET = 6
  integer, parameter, public :: NWP = 6
  !> Weather levels (sum(wx_count) x NWX): altitude ft, wind from deg, wind speed kt,
  !> temperature (deg F; deg C and pressure altitude in the physical mode).
  integer, parameter, public :: WX_ALTITUDE = 1, WX_WIND_DIRECTION = 2, WX_WIND_SPEED = 3, WX_TEMPERATURE = 4
  integer, parameter, public :: NWX = 4
  !> Section 5's updates (P x NUPD): density altitude ft, TAS kt, weight lb at a node, NaN
  !> where none is given (row 1's weight: a new departure weight).
  integer, parameter, public :: UPDATE_ALTITUDE = 1, UPDATE_VELOCITY = 2, UPDATE_WEIGHT = 3
  integer, parameter, public :: NUPD = 3
  !> A plan's counts (int64, NCNT): burn evaluations, states kept by the 2% rule, 1 when
  !> W(1,1,1) is above MTOW (E.1.3 item 9).
  integer, parameter, public :: CNT_EVALUATIONS = 1, CNT_TWO_PERCENT = 2, CNT_MTOW_EXCEEDED = 3
  integer, parameter, public :: NCNT = 3
  !> The hemispheric rule's step of cruise altitudes (ft): level_offset is a remainder modulo it.
  real(dp), parameter :: LEVEL_RULE_STEP = 2000.0_dp

  public :: build_problem, option_name, flag_option, table_column_count, table_column_name

contains

  !> The name of option idx (1..NOPT), as Python's Flight and the messages name it; blank outside.
  pure function option_name(idx) result(name)
    integer, intent(in) :: idx
    character(len=32) :: name
    character(len=32), parameter :: names(NOPT) = [character(len=32) :: 'mode', 'service_ceiling', &
      'departure.altitude', 'departure.velocity', 'arrival.altitude', 'arrival.velocity', &
      'landing_weight', 'climb_gradient', 'two_percent', 'altitude_given', 'velocity_given', &
      'diagnose', 'constrained', 'cost_index']
    name = ''
    if (idx >= 1 .and. idx <= NOPT) name = names(idx)
  end function option_name

  !> The number of columns of flight table `table` (TABLE_*), 0 for another.
  pure integer function table_column_count(table)
    integer, intent(in) :: table
    select case (table)
    case (TABLE_WAYPOINTS)
      table_column_count = NWP
    case (TABLE_WEATHER)
      table_column_count = NWX
    case (TABLE_UPDATES)
      table_column_count = NUPD
    case (TABLE_COUNTS)
      table_column_count = NCNT
    case default
      table_column_count = 0
    end select
  end function table_column_count

  !> The name of column idx of flight table `table`, as Python names the field; blank outside.
  pure function table_column_name(table, idx) result(name)
    integer, intent(in) :: table, idx
    character(len=32) :: name
    character(len=32), parameter :: wp(NWP) = [character(len=32) :: 'distance', 'heading', 'variation', &
      'min_altitude', 'max_altitude', 'level_offset']
    character(len=32), parameter :: wx(NWX) = [character(len=32) :: 'altitude', 'wind_direction', &
      'wind_speed', 'temperature']
    character(len=32), parameter :: upd(NUPD) = [character(len=32) :: 'altitude', 'velocity', 'weight']
    character(len=32), parameter :: cnt(NCNT) = [character(len=32) :: 'evaluations', 'two_percent_kept', &
      'mtow_exceeded']
    name = ''
    if (idx < 1 .or. idx > table_column_count(table)) return
    select case (table)
    case (TABLE_WAYPOINTS)
      name = wp(idx)
    case (TABLE_WEATHER)
      name = wx(idx)
    case (TABLE_UPDATES)
      name = upd(idx)
    case (TABLE_COUNTS)
      name = cnt(idx)
    end select
  end function table_column_name

  !> An integer-valued option (mode, the 0/1 flags): its value, or -1 when not integral.
  pure integer function flag_option(opt, idx)
    real(dp), intent(in) :: opt(:)
    integer, intent(in) :: idx
    flag_option = -1
    if (ieee_is_finite(opt(idx))) then
      if (abs(opt(idx)) < 1.0e6_dp) then
        if (opt(idx) == real(nint(opt(idx)), dp)) flag_option = nint(opt(idx))
      end if
    end if
  end function flag_option

  !> Check the flight and build the problem. alt_nodes and vel_nodes are filled by Section
  !> 4.2's spread when alt_given / vel_given is 0; dist_nodes always by 4.2's insertion.
  subroutine build_problem(engine, ac, opt, alt_nodes, vel_nodes, wp_dist, wp_heading, &
      wp_variation, wx_count, wx_alt, wx_dir, wx_speed, wx_temp, dist_nodes, pb, status, message, &
      wp_min_alt, wp_max_alt, wp_level_offset)
    integer, intent(in) :: engine
    real(dp), intent(in) :: ac(NAC)
    real(dp), intent(in) :: opt(NOPT)
    real(dp), intent(inout) :: alt_nodes(:), vel_nodes(:)
    real(dp), intent(in) :: wp_dist(:), wp_heading(:), wp_variation(:)
    integer, intent(in) :: wx_count(:)
    real(dp), intent(in) :: wx_alt(:), wx_dir(:), wx_speed(:), wx_temp(:)
    real(dp), intent(inout) :: dist_nodes(:)
    type(problem), intent(out) :: pb
    integer, intent(out) :: status
    character(len=MSG_LEN), intent(out) :: message
    !> The physical mode (issue 17): each waypoint's band for the leg that leaves it (ft) and
    !> the hemispheric rule's remainder modulo 2,000 ft (negative: none). Not used otherwise.
    real(dp), intent(in), optional :: wp_min_alt(:), wp_max_alt(:), wp_level_offset(:)
    integer :: m, n, p, nwp, nwx, k, mode, alt_given, vel_given
    real(dp) :: ceiling, dep_alt, dep_vel, arr_alt, arr_vel, landing_weight, climb_gradient, two_percent
    real(dp), allocatable :: wpcoef(:, :)
    integer, allocatable :: wp_before(:)
    logical, allocatable :: is_wp(:)

    status = FP_OK
    message = ''
    m = size(alt_nodes)
    n = size(vel_nodes)
    p = size(dist_nodes)
    nwp = size(wp_dist)
    nwx = size(wx_alt)
    mode = flag_option(opt, OPT_MODE)
    ceiling = opt(OPT_CEILING)
    dep_alt = opt(OPT_DEP_ALT)
    dep_vel = opt(OPT_DEP_VEL)
    arr_alt = opt(OPT_ARR_ALT)
    arr_vel = opt(OPT_ARR_VEL)
    landing_weight = opt(OPT_LANDING_WEIGHT)
    climb_gradient = opt(OPT_CLIMB_GRADIENT)
    two_percent = opt(OPT_TWO_PERCENT)
    alt_given = flag_option(opt, OPT_ALT_GIVEN)
    vel_given = flag_option(opt, OPT_VEL_GIVEN)
    do k = OPT_ALT_GIVEN, NOPT
      if (k == OPT_ALT_GIVEN .or. k == OPT_VEL_GIVEN .or. k == OPT_DIAGNOSE .or. k == OPT_CONSTRAINED) then
        if (flag_option(opt, k) /= 0 .and. flag_option(opt, k) /= 1) then
          call set_error(status, message, FP_ERR_VALUE, trim(option_name(k))//': must be 0 or 1'); return
        end if
      end if
    end do

    if (mode /= MODE_1982 .and. mode /= MODE_REPORT .and. mode /= MODE_PHYSICAL) then
      call set_error(status, message, FP_ERR_VALUE, 'mode: must be "1982", "report" or "physical"'); return
    end if
    if (m < 2 .or. m > MAX_ALTITUDE_NODES) then
      write (message, '(a,i0,a,i0)') 'nodes.altitude: ', m, ' altitude nodes; must be 2 to ', MAX_ALTITUDE_NODES
      status = FP_ERR_COUNT; return
    end if
    if (n < 2 .or. n > MAX_VELOCITY_NODES) then
      write (message, '(a,i0,a,i0,a)') 'nodes.velocity: ', n, ' velocity nodes; must be 2 to ', &
        MAX_VELOCITY_NODES, ' (IOP = OH*100 + OV)'
      status = FP_ERR_COUNT; return
    end if
    if (p < 2 .or. p > MAX_DISTANCE_NODES) then
      write (message, '(a,i0,a,i0)') 'nodes.distance: ', p, ' distance nodes; must be 2 to ', MAX_DISTANCE_NODES
      status = FP_ERR_COUNT; return
    end if
    if (nwp < 2) then
      call set_error(status, message, FP_ERR_COUNT, 'waypoints: at least two (departure and arrival)'); return
    end if
    if (nwp > p) then
      write (message, '(a,i0,a,i0,a)') 'waypoints: ', nwp, ' waypoints, more than the ', p, ' distance nodes'
      status = FP_ERR_COUNT; return
    end if
    if (size(wp_heading) /= nwp .or. size(wp_variation) /= nwp .or. size(wx_count) /= nwp) then
      call set_error(status, message, FP_ERR_SIZE, 'waypoints: arrays of different sizes'); return
    end if
    if (size(wx_dir) /= nwx .or. size(wx_speed) /= nwx .or. size(wx_temp) /= nwx) then
      call set_error(status, message, FP_ERR_SIZE, 'weather: arrays of different sizes'); return
    end if
    if (any(wx_count < 1)) then
      k = findloc(wx_count < 1, .true., dim=1)
      write (message, '(a,i0,a)') 'waypoints[', k - 1, '].weather: a waypoint has no weather'
      status = FP_ERR_WEATHER; return
    end if
    if (sum(wx_count) /= nwx) then
      call set_error(status, message, FP_ERR_SIZE, 'weather: counts do not add up to the rows'); return
    end if

    call finite('service_ceiling', ceiling); if (status /= FP_OK) return
    call finite('departure.altitude', dep_alt); if (status /= FP_OK) return
    call finite('departure.velocity', dep_vel); if (status /= FP_OK) return
    call finite('arrival.altitude', arr_alt); if (status /= FP_OK) return
    call finite('arrival.velocity', arr_vel); if (status /= FP_OK) return
    call finite('landing_weight', landing_weight); if (status /= FP_OK) return
    call finite('climb_gradient', climb_gradient); if (status /= FP_OK) return
    call finite('two_percent', two_percent); if (status /= FP_OK) return
    call finite('cost_index', opt(OPT_COST_INDEX)); if (status /= FP_OK) return
    do k = 1, nwp
      call finite_at('waypoints', k, 'distance', wp_dist(k)); if (status /= FP_OK) return
      call finite_at('waypoints', k, 'heading', wp_heading(k)); if (status /= FP_OK) return
      call finite_at('waypoints', k, 'variation', wp_variation(k)); if (status /= FP_OK) return
    end do
    if (present(wp_min_alt) .and. present(wp_max_alt) .and. present(wp_level_offset)) then
      if (size(wp_min_alt) /= nwp .or. size(wp_max_alt) /= nwp .or. size(wp_level_offset) /= nwp) then
        call set_error(status, message, FP_ERR_SIZE, 'waypoints: limit arrays of different sizes'); return
      end if
      do k = 1, nwp
        call limits_ok(k); if (status /= FP_OK) return
      end do
    end if
    do k = 1, nwx
      call finite_at('weather', k, 'altitude', wx_alt(k)); if (status /= FP_OK) return
      call finite_at('weather', k, 'wind_direction', wx_dir(k)); if (status /= FP_OK) return
      call finite_at('weather', k, 'wind_speed', wx_speed(k)); if (status /= FP_OK) return
      call finite_at('weather', k, 'temperature', wx_temp(k)); if (status /= FP_OK) return
      if (wx_speed(k) < 0.0_dp) then
        write (message, '(a,i0,a)') 'weather[', k - 1, '].wind_speed: negative'
        status = FP_ERR_VALUE; return
      end if
      if (wx_temp(k) <= ABSOLUTE_ZERO_F) then
        write (message, '(a,i0,a)') 'weather[', k - 1, '].temperature: below absolute zero'
        status = FP_ERR_VALUE; return
      end if
    end do

    if (ceiling <= 0.0_dp) then
      call set_error(status, message, FP_ERR_VALUE, 'service_ceiling: must be positive'); return
    end if
    if (dep_alt > ceiling) then
      call set_error(status, message, FP_ERR_VALUE, 'departure.altitude: '//real_text(dep_alt)// &
        ' ft above the service ceiling '//real_text(ceiling)//' ft'); return
    end if
    if (arr_alt > ceiling) then
      call set_error(status, message, FP_ERR_VALUE, 'arrival.altitude: '//real_text(arr_alt)// &
        ' ft above the service ceiling '//real_text(ceiling)//' ft'); return
    end if
    call speed_ok('departure.velocity', dep_vel); if (status /= FP_OK) return
    call speed_ok('arrival.velocity', arr_vel); if (status /= FP_OK) return
    if (.not. (landing_weight > ac(IX_OEW))) then
      call set_error(status, message, FP_ERR_VALUE, 'landing_weight: '//real_text(landing_weight)// &
        ' lb must be above the operating empty weight OEW = '//real_text(ac(IX_OEW))//' lb'); return
    end if
    if (.not. (climb_gradient > 0.0_dp)) then
      call set_error(status, message, FP_ERR_VALUE, 'climb_gradient: must be positive'); return
    end if
    if (two_percent < 0.0_dp) then
      call set_error(status, message, FP_ERR_VALUE, 'two_percent: must not be negative'); return
    end if
    if (opt(OPT_COST_INDEX) < 0.0_dp) then
      call set_error(status, message, FP_ERR_VALUE, 'cost_index: '//real_text(opt(OPT_COST_INDEX))// &
        ' lb/h must not be negative'); return
    end if
    if (wp_dist(1) /= 0.0_dp) then
      call set_error(status, message, FP_ERR_VALUE, 'waypoints[0].distance: the first waypoint is the departure, at 0 nmi')
      return
    end if
    if (.not. strictly_increasing(wp_dist)) then
      call not_increasing('waypoints.distance', wp_dist); return
    end if

    ! Section 4.2: altitude and velocity nodes, given or spread.
    if (alt_given /= 0) then
      do k = 1, m
        call finite_at('nodes.altitude', k, '', alt_nodes(k)); if (status /= FP_OK) return
      end do
      if (.not. strictly_increasing(alt_nodes)) then
        call not_increasing('nodes.altitude', alt_nodes); return
      end if
      if (alt_nodes(m) > ceiling) then
        call set_error(status, message, FP_ERR_VALUE, 'nodes.altitude: '//real_text(alt_nodes(m))// &
          ' ft above the service ceiling '//real_text(ceiling)//' ft'); return
      end if
    else
      if (.not. (ceiling > min(dep_alt, arr_alt))) then
        call set_error(status, message, FP_ERR_VALUE, 'service_ceiling: must be above the lower of departure and arrival'); return
      end if
      call spread_nodes(min(dep_alt, arr_alt), ceiling, alt_nodes)
    end if
    if (vel_given /= 0) then
      do k = 1, n
        call finite_at('nodes.velocity', k, '', vel_nodes(k)); if (status /= FP_OK) return
      end do
      if (.not. strictly_increasing(vel_nodes)) then
        call not_increasing('nodes.velocity', vel_nodes); return
      end if
      do k = 1, n
        call speed_ok('nodes.velocity', vel_nodes(k)); if (status /= FP_OK) return
      end do
    else
      if (.not. (ac(IX_VNE) > min(dep_vel, arr_vel))) then
        call set_error(status, message, FP_ERR_VALUE, 'departure.velocity: '//real_text(min(dep_vel, arr_vel))// &
          ' kt not below VNE = '//real_text(ac(IX_VNE))//' kt'); return
      end if
      call spread_nodes(min(dep_vel, arr_vel), ac(IX_VNE), vel_nodes)
    end if

    ! Section 4.2: distance nodes, and Section 3.3: the weather at each.
    allocate (wp_before(p), is_wp(p), wpcoef(NCOEF, nwp))
    call insert_distance_nodes(wp_dist, dist_nodes, wp_before, is_wp)
    call fit_waypoints(wp_variation, wx_count, wx_alt, wx_dir, wx_speed, wx_temp, wpcoef, status, message)
    if (status /= FP_OK) return

    call set_aircraft(pb, engine, ac)
    pb%mode = mode
    pb%m = m
    pb%n = n
    pb%p = p
    pb%climb_gradient = climb_gradient
    pb%two_percent = two_percent
    pb%time_cost = opt(OPT_COST_INDEX) / 3600.0_dp   ! issue 10: lb/h to lb/s
    allocate (pb%h(m, p), pb%v(n, p), pb%d(p), pb%coef(NCOEF, p), pb%course_out(p), pb%course_in(p))
    pb%d = dist_nodes
    do k = 1, p
      pb%h(:, k) = alt_nodes
      pb%v(:, k) = vel_nodes
      pb%coef(:, k) = coefficients_at(wpcoef, wp_dist, wp_before(k), dist_nodes(k))
    end do
    ! The departure and arrival nodes (1,1,1) and (1,1,P) are the given points (Figure 4-2).
    pb%h(1, 1) = dep_alt
    pb%v(1, 1) = dep_vel
    pb%h(1, p) = arr_alt
    pb%v(1, p) = arr_vel

    if (mode == MODE_PHYSICAL) then
      call check_profiles(wx_count, wx_alt, wx_temp, status, message)
      if (status /= FP_OK) return
      allocate (pb%seg_lo(p), pb%seg_hi(p), pb%seg_offset(p))
      pb%wp_dist = wp_dist
      pb%wx_count = wx_count
      pb%wx_alt = wx_alt
      pb%wx_dir = wx_dir
      pb%wx_speed = wx_speed
      pb%wx_temp = wx_temp
      pb%seg_lo = -huge(1.0_dp)
      pb%seg_hi = huge(1.0_dp)
      pb%seg_offset = -1.0_dp
      if (present(wp_min_alt) .and. present(wp_max_alt) .and. present(wp_level_offset)) then
        ! The stage ending at node k flies the leg of the waypoint at or before node k-1.
        do k = 2, p
          pb%seg_lo(k) = wp_min_alt(wp_before(k - 1))
          pb%seg_hi(k) = wp_max_alt(wp_before(k - 1))
          pb%seg_offset(k) = wp_level_offset(wp_before(k - 1))
        end do
      end if
    end if
    call apply_mode(pb, wp_heading, wp_before)
    call prepare_nodes(pb, status, message)

  contains

    !> The first element not above the one before it, named with its value.
    subroutine not_increasing(field, x)
      character(len=*), intent(in) :: field
      real(dp), intent(in) :: x(:)
      integer :: i, ios
      do i = 2, size(x)
        if (.not. (x(i) > x(i - 1))) exit
      end do
      i = min(i, size(x))
      write (message, '(a,a,i0,a,a,a,a,a)', iostat=ios) field, '[', i - 1, '] = ', real_text(x(i)), &
        ' is not above the one before it (', real_text(x(i - 1)), '): must be strictly increasing'
      status = FP_ERR_ORDER
    end subroutine not_increasing

    !> Waypoint k's leg band and hemispheric remainder: min_altitude <= max_altitude (either
    !> may be -/+1e300, no limit), level_offset below LEVEL_RULE_STEP (negative: no rule).
    subroutine limits_ok(k)
      integer, intent(in) :: k
      integer :: ios
      if (ieee_is_nan(wp_min_alt(k))) then
        write (message, '(a,i0,a)', iostat=ios) 'waypoints[', k - 1, '].min_altitude: not a number'
      else if (.not. (wp_max_alt(k) >= wp_min_alt(k))) then
        write (message, '(a,i0,a)', iostat=ios) 'waypoints[', k - 1, &
          '].max_altitude: below min_altitude or not a number'
      else if (.not. (wp_level_offset(k) < LEVEL_RULE_STEP)) then
        write (message, '(a,i0,a,i0,a)', iostat=ios) 'waypoints[', k - 1, '].level_offset: must be below ', &
          nint(LEVEL_RULE_STEP), ' ft (negative: no rule)'
      else
        return
      end if
      status = FP_ERR_VALUE
    end subroutine limits_ok

    subroutine finite(field, x)
      character(len=*), intent(in) :: field
      real(dp), intent(in) :: x
      if (.not. ieee_is_finite(x)) call set_error(status, message, FP_ERR_VALUE, field//': not a finite number')
    end subroutine finite

    subroutine finite_at(list, idx, field, x)
      character(len=*), intent(in) :: list, field
      integer, intent(in) :: idx
      real(dp), intent(in) :: x
      integer :: ios
      if (.not. ieee_is_finite(x)) then
        if (len(field) > 0) then
          write (message, '(a,a,i0,a,a,a)', iostat=ios) list, '[', idx - 1, '].', field, ': not a finite number'
        else
          write (message, '(a,a,i0,a)', iostat=ios) list, '[', idx - 1, ']: not a finite number'
        end if
        status = FP_ERR_VALUE
      end if
    end subroutine finite_at

    subroutine speed_ok(field, x)
      character(len=*), intent(in) :: field
      real(dp), intent(in) :: x
      if (x > ac(IX_VNE)) then
        call set_error(status, message, FP_ERR_VALUE, field//': '//real_text(x)//' kt above VNE = '// &
          real_text(ac(IX_VNE))//' kt')
      else if (x < ac(IX_VS)) then
        call set_error(status, message, FP_ERR_VALUE, field//': '//real_text(x)//' kt below the stall speed VS = '// &
          real_text(ac(IX_VS))//' kt')
      end if
    end subroutine speed_ok
  end subroutine build_problem
end module fp_flight
