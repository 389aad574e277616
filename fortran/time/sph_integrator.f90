!> Kajtar & Monaghan (2008) two-stage Verlet (midpoint) step with variable h,
!> METHOD.md eqs. 21-27:
!>   r^1/2 = r^0 + dt/2 (v^0 + eps dv^0)                         (21, XSPH velocity)
!>   rho^1/2 = rho^0 + dt/2 D^0,  h^1/2 = h^0 (1 - dt D^0/(4 rho^0))   (22, 23)
!>   F^1/2, dv^1/2 at (r^1/2, v^0, rho^1/2, h^1/2)
!>   v^1 = v^0 + dt F^1/2                                         (24)
!>   r^1 = r^1/2 + dt/2 (v^1 + eps dv^1/2)                        (25)
!>   D^1, dv^1 at (r^1, v^1, h^1/2)   -- an explicit density-rate pass
!>   rho^1 = rho^1/2 + dt/2 D^1,  h^1 = h^1/2 / (1 + dt D^1/(4 rho^1))  (26, 27)
!> D^1 and dv^1 are the next step's D^0 and dv^0, so a step costs one full
!> force pass and one density-rate pass.  Velocity-dependent terms at the half
!> step use v^0 (position Verlet).  The full-step density from the rate at the
!> new positions and velocities (eq. 26) is what keeps the scheme stable at the
!> paper's small alpha (a predictor-midpoint update amplified acoustic noise).
!> Time step: dt = cfl min_i h_i/(2 c_i), and dt <= force_cfl min_i sqrt(h_i/|a_i|).
module sph_integrator
  use sph_kinds, only: dp, i8, msg_len
  use sph_config, only: sph_config_t, wall_model_adami, gate_model_dummy
  use sph_state, only: sph_state_t, state_reorder
  use sph_neighbours, only: grid_build, neighbours_build, list_build, list_valid, grid_renumbered, wall_list_build
  use sph_forces, only: fluid_rates, boundary_rates, shepard_density, dummy_wall_state, dummy_rates
  use sph_pair_options, only: pair_options, wall_options
  use sph_eos, only: eos_pressure, tait_sound_speed, split_background, split_gradient
  use sph_sys, only: wall_clock
  implicit none
  private
  public :: verlet_step, update_eos, first_density_pass, choose_dt, check_state, restore_neighbours, gate_splits

  !> Verlet-list radius over the interaction radius 2 max h: the skin lets
  !> the list serve about (list_radius_factor - 1) h / (v dt) steps
  !> (10-20 in the lock exchange) while the passes visit only
  !> list_radius_factor^2 x the true neighbours
  real(dp), parameter :: list_radius_factor = 1.1_dp
  !> cells per list radius (see grid_build)
  integer, parameter :: cells_per_support = 2

contains

  !> The fluid on the two sides of the gate do not interact while a dummy gate
  !> stands (gate_model = 'dummy', settling): each sees the gate's layers on
  !> the other side instead (sph_setup).  The force gate needs no split: its
  !> line keeps the two fluids beyond each other's kernel.
  pure logical function gate_splits(cfg, st)
    type(sph_config_t), intent(in) :: cfg
    type(sph_state_t), intent(in) :: st
    gate_splits = cfg%gate .and. cfg%gate_model == gate_model_dummy .and. st%settling
  end function gate_splits

  !> Pressure and sound speed from density, eq. 12 (with the hydrostatic EOS
  !> plus the background p_bg(y) the density leaves out: sph_eos).
  subroutine update_eos(cfg, st)
    type(sph_config_t), intent(in) :: cfg
    type(sph_state_t), intent(inout) :: st
    integer :: i, k
    !$omp parallel do default(none) schedule(static) shared(cfg, st) private(i, k)
    do i = 1, st%n
      k = st%phase(i)
      st%p(i) = eos_pressure(st%rho(i), cfg%rho0(k), cfg%b, st%y(i), cfg%bg_rho_g, cfg%bg_top) - &
                split_background(st%y(i), cfg%split)
      st%c(i) = tait_sound_speed(st%rho(i), cfg%rho0(k), cfg%c0(k))
    end do
    !$omp end parallel do
  end subroutine update_eos

  !> Make the neighbour list valid at the current positions.  When it is not,
  !> the particles are first sorted by cell (so the passes read neighbours
  !> from nearby memory), then the list and the boundary grid are rebuilt.
  !> Every per-particle array is permuted, so this may happen mid-step.
  subroutine refresh_neighbours(cfg, st, stat, msg)
    type(sph_config_t), intent(in) :: cfg
    type(sph_state_t), intent(inout) :: st
    integer, intent(out) :: stat
    character(len=msg_len), intent(out) :: msg
    real(dp) :: radius
    stat = 0
    msg = ''
    if (list_valid(st%nlist, st%n, st%x, st%y, maxval(st%h))) return
    radius = list_radius_factor * 2.0_dp * maxval(st%h)
    call grid_build(st%grid_f, st%n, st%x, st%y, st%box(1), st%box(2), st%box(3), st%box(4), &
                    radius, stat, msg, cells_per_support)
    if (stat /= 0) then
      call describe_escape(cfg, st, msg)
      return
    end if
    call state_reorder(st, st%grid_f%order)
    call grid_renumbered(st%grid_f)
    call build_lists(cfg, st, radius, .true., stat, msg)
  end subroutine refresh_neighbours

  !> The list and the boundary grid at the current positions, and the fluid
  !> grid unless grid_ready (already built there).
  subroutine build_lists(cfg, st, radius, grid_ready, stat, msg)
    type(sph_config_t), intent(in) :: cfg
    type(sph_state_t), intent(inout) :: st
    real(dp), intent(in) :: radius
    logical, intent(in) :: grid_ready
    integer, intent(out) :: stat
    character(len=msg_len), intent(out) :: msg
    if (grid_ready) then
      stat = 0
      msg = ''
      if (gate_splits(cfg, st)) then
        call list_build(st%nlist, st%grid_f, st%n, st%x, st%y, radius, cfg%gate_x)
      else
        call list_build(st%nlist, st%grid_f, st%n, st%x, st%y, radius)
      end if
    else
      if (gate_splits(cfg, st)) then
        call neighbours_build(st%grid_f, st%nlist, st%n, st%x, st%y, st%box, radius, stat, msg, cfg%gate_x)
      else
        call neighbours_build(st%grid_f, st%nlist, st%n, st%x, st%y, st%box, radius, stat, msg)
      end if
      if (stat /= 0) return
    end if
    ! boundary kernel reach: 2 max(wall_h_factor, 1) h <= max(wall_h_factor, 1) radius while the list is valid
    call grid_build(st%grid_b, st%nb, st%xb(1:st%nb), st%yb(1:st%nb), st%box(1), st%box(2), st%box(3), &
                    st%box(4), radius * max(1.0_dp, cfg%wall_h_factor), stat, msg, cells_per_support)
    if (stat /= 0) return
    call wall_list_build(st%wlist, st%grid_b, st%n, st%x, st%y, st%nb, st%xb(1:st%nb), st%yb(1:st%nb), &
                         radius * max(1.0_dp, cfg%wall_h_factor))
  end subroutine build_lists

  !> After a resume: the list as it was built (from the saved build positions),
  !> so the resumed run continues bit for bit.
  subroutine restore_neighbours(cfg, st, stat, msg)
    type(sph_config_t), intent(in) :: cfg
    type(sph_state_t), intent(inout) :: st
    integer, intent(out) :: stat
    character(len=msg_len), intent(out) :: msg
    real(dp), allocatable :: x(:), y(:)
    stat = 0
    msg = ''
    if (.not. st%nlist%built) return
    ! build from the saved positions, then put the current ones back
    x = st%x
    y = st%y
    st%x = st%nlist%xref
    st%y = st%nlist%yref
    call build_lists(cfg, st, st%nlist%radius, .false., stat, msg)
    st%x = x
    st%y = y
  end subroutine restore_neighbours

  !> The message for a particle that left the tank, or whose position is not finite: a step
  !> that diverged (e.g. a sound speed far too low, whose Tait densities have no real value),
  !> said as such, with its density, not as a particle at (NaN, NaN) that left the tank.
  subroutine describe_escape(cfg, st, msg)
    type(sph_config_t), intent(in) :: cfg
    type(sph_state_t), intent(in) :: st
    character(len=msg_len), intent(inout) :: msg
    integer :: i
    do i = 1, st%n
      if (.not. (abs(st%x(i)) < huge(1.0_dp) .and. abs(st%y(i)) < huge(1.0_dp))) then
        write(msg, '(a,i0,a,i0,a,es12.4,a,es12.4,a,es11.3,a,es11.3,a,es11.3)') 'particle ', st%id(i), ' (phase ', &
          st%phase(i), ') diverged, its state not finite: at (', st%x(i), ', ', st%y(i), ') m, u = ', st%u(i), &
          ', v = ', st%v(i), ' m/s, rho/rho0 = ', st%rho(i) / cfg%rho0(st%phase(i))
        return
      end if
    end do
    do i = 1, st%n
      if (.not. (st%x(i) >= st%box(1) .and. st%x(i) <= st%box(3) .and. st%y(i) >= st%box(2) .and. &
                 st%y(i) <= st%box(4))) then
        write(msg, '(a,i0,a,i0,a,es12.4,a,es12.4,a,es11.3,a,es11.3,a)') 'particle ', st%id(i), ' (phase ', &
          st%phase(i), ') left the tank: at (', st%x(i), ', ', st%y(i), ') m, u = ', st%u(i), ', v = ', st%v(i), ' m/s'
        return
      end if
    end do
  end subroutine describe_escape

  !> Density rate and XSPH correction at the current positions and velocities.
  subroutine density_pass(cfg, st, stat, msg)
    type(sph_config_t), intent(in) :: cfg
    type(sph_state_t), intent(inout) :: st
    integer, intent(out) :: stat
    character(len=msg_len), intent(out) :: msg
    real(dp) :: t0, t1
    t0 = wall_clock()
    call refresh_neighbours(cfg, st, stat, msg)
    if (stat /= 0) return
    t1 = wall_clock()
    st%t_grid = st%t_grid + (t1 - t0)
    call fluid_rates(st%n, st%x, st%y, st%u, st%v, st%rho, st%p, st%h, st%m, st%c, st%phase, st%dweight, st%nlist, &
                     pair_options(cfg, continuity=.true., momentum=.false.), st%pair_work, st%drho, st%ax, st%ay, st%xsx, st%xsy)
    if (cfg%wall_model == wall_model_adami) &
      call dummy_rates(st%n, st%x, st%y, st%u, st%v, st%rho, st%p, st%h, st%c, st%phase, st%nb, st%xb(1:st%nb), &
                       st%yb(1:st%nb), st%bkind(1:st%nb), st%pbnd(1:st%nb), st%ubnd(1:st%nb), st%vbnd(1:st%nb), &
                       st%wlist, wall_options(cfg), .true., .false., st%drho, st%ax, st%ay)
    st%t_density = st%t_density + (wall_clock() - t1)
  end subroutine density_pass

  !> The density rates of a state whose positions the step did not move there: the set-up's
  !> and the gate's release.  Twice with the interior density diffusion, whose weights come
  !> from the pass before (fluid_rates): the first pass forms those of these positions, the
  !> second uses them (at the release the carried weights were the settling's, gate columns
  !> cut: until 2026-12-21 the first step's diffusion used those).
  subroutine first_density_pass(cfg, st, stat, msg)
    type(sph_config_t), intent(in) :: cfg
    type(sph_state_t), intent(inout) :: st
    integer, intent(out) :: stat
    character(len=msg_len), intent(out) :: msg
    call density_pass(cfg, st, stat, msg)
    if (stat == 0 .and. cfg%diffusion_interior .and. cfg%density_diffusion > 0.0_dp) &
      call density_pass(cfg, st, stat, msg)
  end subroutine first_density_pass

  !> All accelerations (fluid, boundary, gravity) at the current state.
  subroutine force_pass(cfg, st, stat, msg)
    type(sph_config_t), intent(in) :: cfg
    type(sph_state_t), intent(inout) :: st
    integer, intent(out) :: stat
    character(len=msg_len), intent(out) :: msg
    real(dp) :: t0, t1, t2
    t0 = wall_clock()
    call refresh_neighbours(cfg, st, stat, msg)
    if (stat /= 0) return
    t1 = wall_clock()
    call fluid_rates(st%n, st%x, st%y, st%u, st%v, st%rho, st%p, st%h, st%m, st%c, st%phase, st%dweight, st%nlist, &
                     pair_options(cfg, continuity=.false., momentum=.true.), st%pair_work, st%work, st%ax, st%ay, st%xsx, st%xsy)
    t2 = wall_clock()
    call boundary_rates(st%n, st%x, st%y, st%u, st%v, st%rho, st%h, st%m, st%c, st%nb, st%xb(1:st%nb), &
                        st%yb(1:st%nb), st%bkind(1:st%nb), st%mb, st%wlist, wall_options(cfg), st%ax, st%ay)
    if (cfg%wall_model == wall_model_adami) then
      ! the dummy walls: their pressure from the fluid at this state, then their push
      call dummy_wall_state(st%n, st%x, st%y, st%u, st%v, st%rho, st%p, st%h, st%nb, st%xb(1:st%nb), &
                            st%yb(1:st%nb), st%bkind(1:st%nb), st%wlist, wall_options(cfg), &
                            st%pbnd(1:st%nb), st%ubnd(1:st%nb), st%vbnd(1:st%nb))
      call dummy_rates(st%n, st%x, st%y, st%u, st%v, st%rho, st%p, st%h, st%c, st%phase, st%nb, st%xb(1:st%nb), &
                       st%yb(1:st%nb), st%bkind(1:st%nb), st%pbnd(1:st%nb), st%ubnd(1:st%nb), st%vbnd(1:st%nb), &
                       st%wlist, wall_options(cfg), .false., .true., st%work, st%ax, st%ay)
    end if
    ! gravity: g (sin, -cos)(bed_slope) in tank axes (g_along = 0 on a level bed)
    if (cfg%mirror_bed) then
      ! towards the symmetry plane y = 0 from both sides
      st%ay = st%ay - sign(cfg%g_normal, st%y)
    else
      st%ay = st%ay - cfg%g_normal
    end if
    ! pressure_split: the background p_s left out of the pair terms' pressure acts through its
    ! exact gradient, -grad p_s / rho_i (sph_eos split_gradient)
    if (cfg%split%rho_g /= 0.0_dp) st%ay = st%ay + split_gradient(st%y(1:st%n), cfg%split) / st%rho(1:st%n)
    if (cfg%g_along /= 0.0_dp) st%ax = st%ax + cfg%g_along
    st%t_grid = st%t_grid + (t1 - t0)
    st%t_force = st%t_force + (t2 - t1)
    st%t_boundary = st%t_boundary + (wall_clock() - t2)
  end subroutine force_pass

  !> One step of size st%dt.  damping (0 <= damping < 1) removes that fraction
  !> of the velocity (settling).  shepard: re-initialise the density at the end.
  subroutine verlet_step(cfg, st, damping, shepard, stat, msg)
    type(sph_config_t), intent(in) :: cfg
    type(sph_state_t), intent(inout) :: st
    real(dp), intent(in) :: damping
    logical, intent(in) :: shepard
    integer, intent(out) :: stat
    character(len=msg_len), intent(out) :: msg
    real(dp) :: dt, eps, t0
    integer :: i

    t0 = wall_clock()
    dt = st%dt
    eps = merge(cfg%xsph_eps, 0.0_dp, cfg%xsph)
    ! eqs. 21-23 (element by element: the threads share the particles)
    !$omp parallel do default(none) schedule(static) shared(st, dt, eps) private(i)
    do i = 1, st%n
      ! drho holds D^0 until the density pass (the force pass writes its own into work)
      st%x(i) = st%x(i) + 0.5_dp * dt * (st%u(i) + eps * st%xsx(i))
      st%y(i) = st%y(i) + 0.5_dp * dt * (st%v(i) + eps * st%xsy(i))
      st%h(i) = st%h(i) * (1.0_dp - dt * st%drho(i) / (4.0_dp * st%rho(i)))
      st%rho(i) = st%rho(i) + 0.5_dp * dt * st%drho(i)
    end do
    !$omp end parallel do
    call update_eos(cfg, st)
    st%t_update = st%t_update + (wall_clock() - t0)
    call force_pass(cfg, st, stat, msg)
    if (stat /= 0) return
    t0 = wall_clock()
    !$omp parallel do default(none) schedule(static) shared(st, dt, eps, damping) private(i)
    do i = 1, st%n
      ! eq. 24 (and the settling damping)
      st%u(i) = (st%u(i) + dt * st%ax(i)) * (1.0_dp - damping)
      st%v(i) = (st%v(i) + dt * st%ay(i)) * (1.0_dp - damping)
      ! eq. 25
      st%x(i) = st%x(i) + 0.5_dp * dt * (st%u(i) + eps * st%xsx(i))
      st%y(i) = st%y(i) + 0.5_dp * dt * (st%v(i) + eps * st%xsy(i))
      st%rho0_step(i) = st%rho(i)
    end do
    !$omp end parallel do
    ! the namelist refuses wall_guard without dummy walls
    if (cfg%wall_guard) call put_back_crossings(cfg, st)
    ! D^1 at the new positions and velocities, then eqs. 26-27
    st%t_update = st%t_update + (wall_clock() - t0)
    call density_pass(cfg, st, stat, msg)
    if (stat /= 0) return
    t0 = wall_clock()
    !$omp parallel do default(none) schedule(static) shared(st, dt) private(i)
    do i = 1, st%n
      st%rho(i) = st%rho0_step(i) + 0.5_dp * dt * st%drho(i)
      st%h(i) = st%h(i) / (1.0_dp + dt * st%drho(i) / (4.0_dp * st%rho(i)))
    end do
    !$omp end parallel do
    if (shepard) then
      call shepard_density(st%n, st%x, st%y, st%rho, st%h, st%m, st%phase, st%nlist, st%work, cfg%filter_order)
      st%rho = st%work
      st%t_filter = st%t_filter + (wall_clock() - t0)
      t0 = wall_clock()
    end if
    call update_eos(cfg, st)
    st%t_update = st%t_update + (wall_clock() - t0)
  end subroutine verlet_step

  !> The wall guard (wall_guard, dummy walls only): a fluid particle found past
  !> the bed (y < 0), the lid (y > H) or, below the walls' top, past a side wall is mirrored
  !> back in that wall's plane with its normal velocity turned inwards, and
  !> counted.  Dummy layers push only through their extrapolated pressure, so a
  !> particle driven into them (measured: the gap the gate leaves collapsing at
  !> three times the bed's hydrostatic pressure, h = 2 dp) has nothing to stop it
  !> (docs/formulation.md).  Each particle on its own: thread-count independent.
  subroutine put_back_crossings(cfg, st)
    type(sph_config_t), intent(in) :: cfg
    type(sph_state_t), intent(inout) :: st
    integer :: i
    integer(i8) :: crossed
    crossed = 0_i8
    !$omp parallel do default(none) schedule(static) shared(st, cfg) private(i) reduction(+:crossed)
    do i = 1, st%n
      if (st%y(i) < 0.0_dp) then
        st%y(i) = -st%y(i)
        st%v(i) = abs(st%v(i))
        crossed = crossed + 1_i8
      end if
      if (cfg%lid .and. st%y(i) > cfg%tank_height) then
        st%y(i) = 2.0_dp * cfg%tank_height - st%y(i)
        st%v(i) = -abs(st%v(i))
        crossed = crossed + 1_i8
      end if
      if (st%y(i) < cfg%tank_height) then
        if (st%x(i) < 0.0_dp) then
          st%x(i) = -st%x(i)
          st%u(i) = abs(st%u(i))
          crossed = crossed + 1_i8
        else if (st%x(i) > cfg%tank_length) then
          st%x(i) = 2.0_dp * cfg%tank_length - st%x(i)
          st%u(i) = -abs(st%u(i))
          crossed = crossed + 1_i8
        end if
      end if
    end do
    !$omp end parallel do
    st%wall_crossings = st%wall_crossings + crossed
  end subroutine put_back_crossings

  !> Next time step: Courant dt = cfl min h/(2c), limited by the force criterion.
  subroutine choose_dt(cfg, st)
    type(sph_config_t), intent(in) :: cfg
    type(sph_state_t), intent(inout) :: st
    real(dp) :: dt_c, amax2
    integer :: i
    dt_c = huge(1.0_dp)
    amax2 = 0.0_dp
    do i = 1, st%n
      dt_c = min(dt_c, st%h(i) / (2.0_dp * st%c(i)))
      amax2 = max(amax2, st%ax(i)**2 + st%ay(i)**2)
    end do
    st%dt = cfg%cfl * dt_c
    if (amax2 > 0.0_dp) st%dt = min(st%dt, cfg%force_cfl * sqrt(minval(st%h) / sqrt(amax2)))
  end subroutine choose_dt

  !> A state is sane when every field is finite and each density lies within
  !> half and twice its phase's rho0.  stat /= 0 names the first bad particle.
  subroutine check_state(cfg, st, stat, msg)
    type(sph_config_t), intent(in) :: cfg
    type(sph_state_t), intent(in) :: st
    integer, intent(out) :: stat
    character(len=msg_len), intent(out) :: msg
    integer :: i
    real(dp) :: r
    stat = 0
    msg = ''
    do i = 1, st%n
      r = st%rho(i) / cfg%rho0(st%phase(i))
      if (.not. (abs(st%x(i)) < huge(1.0_dp) .and. abs(st%y(i)) < huge(1.0_dp) .and. &
                 abs(st%u(i)) < huge(1.0_dp) .and. abs(st%v(i)) < huge(1.0_dp) .and. &
                 r > 0.5_dp .and. r < 2.0_dp)) then
        stat = 2
        write(msg, '(a,i0,a,i0,a,es12.4,a,es12.4,a,es11.3,a,es11.3,a,es11.3)') 'particle ', i, &
          ' (phase ', st%phase(i), ') at (', st%x(i), ', ', st%y(i), ') m: u = ', st%u(i), &
          ', v = ', st%v(i), ' m/s, rho/rho0 = ', r
        return
      end if
    end do
    if (.not. (st%dt > 1.0e-12_dp)) then
      stat = 2
      write(msg, '(a,es11.3,a)') 'time step collapsed to ', st%dt, ' s'
    end if
  end subroutine check_state

end module sph_integrator
