!> Reads a scene namelist file into an sph_config_t, validates it and derives
!> the dependent constants.  Groups: &scene (required), &phases (required),
!> &numerics and &run (optional).  Every problem found is reported, one per
!> line, naming the group and key; nothing is stopped.
module sph_namelist
  use sph_kinds, only: wp => dp, i8, msg_len
  use sph_config, only: sph_config_t, max_blocks, max_phases, wall_form_mk2009, wall_form_paper, &
    sph_form_paper, sph_form_multiphase
  use sph_eos, only: tait_b_from_sound_speed, phase_sound_speed
  use sph_nml_check, only: check_namelist_text
  use sph_setup, only: count_particles
  implicit none
  private
  public :: read_config, finalise_config, read_text_file, bytes_per_particle

  !> memory per fluid particle (state, work and grid arrays), for the estimate
  integer, parameter :: bytes_per_particle = 8 * 34 + 4 * 6

  real(wp), parameter :: unset = -huge(1.0_wp)

contains

  !> Read the whole of a text file into a string (used to copy the case into the output).
  subroutine read_text_file(path, text, stat, msg)
    character(len=*), intent(in) :: path
    character(len=:), allocatable, intent(out) :: text
    integer, intent(out) :: stat
    character(len=msg_len), intent(out) :: msg
    integer :: u, nbytes
    character(len=256) :: iom
    msg = ''
    open(newunit=u, file=path, access='stream', form='unformatted', status='old', &
         action='read', iostat=stat, iomsg=iom)
    if (stat /= 0) then
      msg = trim(path) // ': cannot open: ' // trim(iom)
      return
    end if
    inquire(unit=u, size=nbytes)
    allocate(character(len=max(nbytes, 0)) :: text)
    if (nbytes > 0) read(u, iostat=stat, iomsg=iom) text
    close(u)
    if (stat /= 0) msg = trim(path) // ': cannot read: ' // trim(iom)
  end subroutine read_text_file

  !> Read and validate a namelist file.  stat = 0 on success; otherwise msg
  !> holds one line per problem.  warn: lines of advice that do not stop the run.
  subroutine read_config(path, cfg, stat, msg, warn)
    character(len=*), intent(in) :: path
    type(sph_config_t), intent(out) :: cfg
    integer, intent(out) :: stat
    character(len=msg_len), intent(out) :: msg
    character(len=msg_len), intent(out) :: warn

    ! &scene
    character(len=256) :: title
    real(wp) :: tank_length, tank_height, dp, gravity, gate_x
    logical :: lid, gate, mirror_bed
    real(wp) :: block_x0(max_blocks), block_x1(max_blocks), block_y0(max_blocks), block_y1(max_blocks)
    integer :: block_phase(max_blocks)
    ! &phases
    real(wp) :: rho0(max_phases), nu(max_phases)
    character(len=32) :: name(max_phases)
    ! &numerics
    real(wp) :: h_factor, sound_speed, c_factor, alpha, xsph_eps, wall_k, wall_beta, wall_phi0, wall_offset
    real(wp) :: wall_h_factor, cfl, force_cfl, settle_damping, settle_damping_start, settle_ke_tol
    logical :: tensile, xsph, wall_viscosity
    integer :: shepard_every, settle_steps
    character(len=32) :: wall_force, density_filter, sph_form
    ! &run
    real(wp) :: t_end, t_end_star, snapshot_dt, stop_ke_below, progress_seconds, checkpoint_seconds
    integer :: series_every, checkpoint_every, inject_nan_step, inject_escape_step
    integer(i8) :: max_steps
    logical :: stop_at_wall

    namelist /scene/ title, tank_length, tank_height, lid, dp, gravity, block_x0, block_x1, &
      block_y0, block_y1, block_phase, gate, gate_x, mirror_bed
    namelist /phases/ rho0, nu, name
    namelist /numerics/ h_factor, sound_speed, c_factor, alpha, tensile, xsph, xsph_eps, &
      sph_form, shepard_every, density_filter, wall_viscosity, wall_k, wall_beta, wall_phi0, wall_h_factor, wall_force, &
      wall_offset, cfl, force_cfl, settle_steps, settle_damping, settle_damping_start, settle_ke_tol
    namelist /run/ t_end, t_end_star, snapshot_dt, series_every, stop_at_wall, stop_ke_below, &
      max_steps, progress_seconds, checkpoint_every, checkpoint_seconds, inject_nan_step, &
      inject_escape_step

    integer :: u, ios, k
    character(len=512) :: iom
    character(len=:), allocatable :: errs, text, warns

    stat = 0
    msg = ''
    warn = ''
    errs = ''
    warns = ''

    ! the text first: a file that is not a namelist, unknown keys, wrong types
    call read_text_file(path, text, stat, msg)
    if (stat /= 0) return
    call check_namelist_text(path, text, errs)
    if (len(errs) > 0) then
      stat = 1
      msg = errs
      return
    end if

    ! defaults come from the type's initialisers
    title = cfg%title; tank_length = unset; tank_height = unset; lid = cfg%lid
    dp = unset; gravity = cfg%gravity; gate = cfg%gate; gate_x = unset; mirror_bed = cfg%mirror_bed
    block_x0 = unset; block_x1 = unset; block_y0 = unset; block_y1 = unset; block_phase = 0
    rho0 = unset; nu = unset; name = ''
    h_factor = cfg%h_factor; sound_speed = cfg%sound_speed; c_factor = cfg%c_factor
    alpha = cfg%alpha; tensile = cfg%tensile; xsph = cfg%xsph; xsph_eps = cfg%xsph_eps
    shepard_every = cfg%shepard_every; wall_viscosity = cfg%wall_viscosity; wall_k = cfg%wall_k
    wall_beta = cfg%wall_beta; wall_offset = cfg%wall_offset; wall_phi0 = cfg%wall_phi0; wall_h_factor = cfg%wall_h_factor
    wall_force = 'mk2009'; density_filter = 'shepard'; sph_form = 'paper'; cfl = cfg%cfl; force_cfl = cfg%force_cfl
    settle_steps = cfg%settle_steps; settle_damping = cfg%settle_damping
    settle_damping_start = cfg%settle_damping_start
    settle_ke_tol = cfg%settle_ke_tol
    t_end = cfg%t_end; t_end_star = cfg%t_end_star; snapshot_dt = cfg%snapshot_dt
    series_every = cfg%series_every; stop_at_wall = cfg%stop_at_wall
    stop_ke_below = cfg%stop_ke_below; max_steps = cfg%max_steps
    progress_seconds = cfg%progress_seconds
    checkpoint_every = cfg%checkpoint_every; checkpoint_seconds = cfg%checkpoint_seconds
    inject_nan_step = cfg%inject_nan_step; inject_escape_step = cfg%inject_escape_step

    open(newunit=u, file=path, status='old', action='read', iostat=ios, iomsg=iom)
    if (ios /= 0) then
      stat = 1
      msg = trim(path) // ': cannot open: ' // trim(iom)
      return
    end if

    read(u, nml=scene, iostat=ios, iomsg=iom)
    call group_status('scene', .true.)
    rewind(u)
    read(u, nml=phases, iostat=ios, iomsg=iom)
    call group_status('phases', .true.)
    rewind(u)
    read(u, nml=numerics, iostat=ios, iomsg=iom)
    call group_status('numerics', .false.)
    rewind(u)
    read(u, nml=run, iostat=ios, iomsg=iom)
    call group_status('run', .false.)
    close(u)
    if (len(errs) > 0) then
      stat = 1
      msg = errs
      return
    end if

    cfg%title = title
    cfg%tank_length = tank_length; cfg%tank_height = tank_height; cfg%lid = lid
    cfg%dp = dp; cfg%gravity = gravity; cfg%gate = gate; cfg%mirror_bed = mirror_bed
    cfg%gate_x = merge(gate_x, 0.0_wp, gate_x /= unset)
    cfg%nblocks = count(block_x0 /= unset)
    cfg%block_x0 = block_x0; cfg%block_x1 = block_x1
    cfg%block_y0 = block_y0; cfg%block_y1 = block_y1; cfg%block_phase = block_phase
    cfg%nphase = count(rho0 /= unset)
    cfg%rho0 = rho0
    do k = 1, max_phases
      if (nu(k) /= unset) cfg%nu(k) = nu(k)
      cfg%phase_name(k) = name(k)
    end do
    cfg%h_factor = h_factor; cfg%sound_speed = sound_speed; cfg%c_factor = c_factor
    cfg%alpha = alpha; cfg%tensile = tensile; cfg%xsph = xsph; cfg%xsph_eps = xsph_eps
    cfg%shepard_every = shepard_every; cfg%wall_viscosity = wall_viscosity; cfg%wall_k = wall_k
    cfg%wall_beta = wall_beta; cfg%wall_offset = wall_offset; cfg%wall_phi0 = wall_phi0; cfg%wall_h_factor = wall_h_factor
    cfg%cfl = cfl; cfg%force_cfl = force_cfl; cfg%settle_steps = settle_steps
    cfg%settle_damping = settle_damping; cfg%settle_ke_tol = settle_ke_tol
    cfg%settle_damping_start = settle_damping_start
    cfg%t_end = t_end; cfg%t_end_star = t_end_star; cfg%snapshot_dt = snapshot_dt
    cfg%series_every = series_every; cfg%stop_at_wall = stop_at_wall
    cfg%stop_ke_below = stop_ke_below; cfg%max_steps = max_steps
    cfg%progress_seconds = progress_seconds
    cfg%checkpoint_every = checkpoint_every; cfg%checkpoint_seconds = checkpoint_seconds
    cfg%inject_nan_step = inject_nan_step; cfg%inject_escape_step = inject_escape_step
    call choose('density_filter', density_filter, 'shepard', 'mls', 0, 1, cfg%filter_order)
    call choose('sph_form', sph_form, 'paper', 'multiphase', sph_form_paper, sph_form_multiphase, cfg%sph_form)
    call choose('wall_force', wall_force, 'mk2009', 'paper', wall_form_mk2009, wall_form_paper, cfg%wall_form)

    call validate(cfg)
    if (len(errs) > 0) then
      stat = 1
      msg = errs
      return
    end if
    call finalise_config(cfg)
    call check_resources(cfg)
    if (len(errs) > 0) then
      stat = 1
      msg = errs
      return
    end if
    warn = warns

  contains

    subroutine group_status(group, required)
      character(len=*), intent(in) :: group
      logical, intent(in) :: required
      if (ios < 0) then
        if (required) call add(trim(path) // ': namelist group &' // group // ' is missing')
      else if (ios > 0) then
        call add(trim(path) // ': error in namelist group &' // group // ': ' // trim(iom))
      end if
    end subroutine group_status

    subroutine add(line)
      character(len=*), intent(in) :: line
      if (len(errs) > 0) errs = errs // new_line('a')
      if (index(line, trim(path) // ':') == 1) then
        errs = errs // line
      else
        errs = errs // trim(path) // ': ' // line
      end if
    end subroutine add

    !> A two-way string choice of &numerics: the code of the name given, or an error.
    subroutine choose(key, value, name1, name2, code1, code2, code)
      character(len=*), intent(in) :: key, value, name1, name2
      integer, intent(in) :: code1, code2
      integer, intent(inout) :: code
      if (trim(adjustl(value)) == name1) then
        code = code1
      else if (trim(adjustl(value)) == name2) then
        code = code2
      else
        call add('&numerics ' // key // ' = "' // trim(value) // '": allowed "' // name1 // '" or "' // name2 // '"')
      end if
    end subroutine choose

    subroutine add_warning(line)
      character(len=*), intent(in) :: line
      if (len(warns) > 0) warns = warns // new_line('a')
      warns = warns // trim(path) // ': warning: ' // line
    end subroutine add_warning

    !> Memory: refuse a scene that would not fit, with the estimate.
    subroutine check_resources(c)
      type(sph_config_t), intent(in) :: c
      integer :: n, nb
      real(wp) :: need, avail
      character(len=200) :: line
      call count_particles(c, n, nb)
      need = real(n, wp) * bytes_per_particle + real(nb, wp) * 48.0_wp
      avail = available_memory()
      if (avail > 0.0_wp .and. need > 0.8_wp * avail) then
        write(line, '(a,i0,a,f0.2,a,f0.2,a)') 'the scene has ', n, ' fluid particles and needs about ', &
          need / 2.0_wp**30, ' GiB; this machine has ', avail / 2.0_wp**30, ' GiB available: raise dp'
        call add(trim(line))
      end if
      if (c%nphase >= 2) then
        if (c%rho0(c%light) == c%rho0(c%heavy)) call add_warning('the phases have the same density: ' // &
          'no gravity current will form')
        if (c%rho0(c%light) / c%rho0(c%heavy) < 0.9_wp) then
          write(line, '(a,f0.4,a)') 'density ratio ', c%rho0(c%light) / c%rho0(c%heavy), &
            ' is below 0.9: the paper''s formulation is untested there (Boussinesq range 0.9-1)'
          call add_warning(trim(line))
        end if
      end if
      do k = 1, c%nphase
        if (trim(c%phase_name(k)) == 'light' .and. k == c%heavy .and. c%nphase > 1) &
          call add('&phases: the phase named "light" is the heaviest (rho0 ' // 'order reversed)')
        if (trim(c%phase_name(k)) == 'heavy' .and. k == c%light .and. c%nphase > 1) &
          call add('&phases: the phase named "heavy" is the lightest (rho0 order reversed)')
      end do
    end subroutine check_resources

    subroutine validate(c)
      type(sph_config_t), intent(in) :: c
      integer :: b, b2
      character(len=160) :: line
      if (c%tank_length == unset) then
        call add('&scene tank_length must be given (m, > 0)')
      else if (.not. (c%tank_length > 0.0_wp)) then
        call add('&scene tank_length = ' // rv(c%tank_length) // ': must be > 0 (m)')
      end if
      if (c%tank_height == unset) then
        call add('&scene tank_height must be given (m, > 0)')
      else if (.not. (c%tank_height > 0.0_wp)) then
        call add('&scene tank_height = ' // rv(c%tank_height) // ': must be > 0 (m)')
      end if
      if (c%dp == unset) then
        call add('&scene dp must be given (m, > 0)')
      else if (.not. (c%dp > 0.0_wp)) then
        call add('&scene dp = ' // rv(c%dp) // ': must be > 0 (m)')
      end if
      if (.not. (c%gravity >= 0.0_wp)) call add('&scene gravity = ' // rv(c%gravity) // ': must be >= 0 (m/s^2)')
      if (c%nphase < 1) call add('&phases rho0 must give at least one phase density (kg/m^3)')
      do k = 1, c%nphase
        if (.not. (c%rho0(k) > 0.0_wp)) then
          write(line, '(a,i0,a,es10.3,a)') '&phases rho0(', k, ') = ', c%rho0(k), ' must be > 0 (kg/m^3)'
          call add(trim(line))
        end if
        if (.not. (c%nu(k) >= 0.0_wp)) then
          write(line, '(a,i0,a)') '&phases nu(', k, ') must be >= 0 (m^2/s)'
          call add(trim(line))
        end if
      end do
      if (c%nblocks < 1) call add('&scene block_x0: the scene has no fluid block')
      do b = 1, c%nblocks
        if (c%block_x1(b) == unset .or. c%block_y0(b) == unset .or. c%block_y1(b) == unset) then
          write(line, '(a,i0,a)') '&scene block ', b, ': block_x1, block_y0 and block_y1 must all be given'
          call add(trim(line))
          cycle
        end if
        if (c%block_phase(b) < 1 .or. c%block_phase(b) > max(c%nphase, 1)) then
          write(line, '(a,i0,a,i0,a,i0)') '&scene block_phase(', b, ') = ', c%block_phase(b), &
            ': allowed 1 to ', c%nphase
          call add(trim(line))
        end if
        if (c%tank_length /= unset .and. c%tank_height /= unset) then
          if (c%block_x0(b) < 0.0_wp .or. c%block_x1(b) > c%tank_length .or. c%block_y0(b) < 0.0_wp &
              .or. c%block_y1(b) > c%tank_height .or. c%block_x1(b) <= c%block_x0(b) &
              .or. c%block_y1(b) <= c%block_y0(b)) then
            write(line, '(a,i0,a)') '&scene block ', b, ' is empty or outside the tank'
            call add(trim(line))
          end if
        end if
        do b2 = 1, b - 1
          if (min(c%block_x1(b), c%block_x1(b2)) > max(c%block_x0(b), c%block_x0(b2)) .and. &
              min(c%block_y1(b), c%block_y1(b2)) > max(c%block_y0(b), c%block_y0(b2))) then
            write(line, '(a,i0,a,i0)') '&scene block ', b, ' overlaps block ', b2
            call add(trim(line))
          end if
        end do
      end do
      if (c%gate) then
        if (gate_x == unset) then
          call add('&scene gate = .true. needs gate_x (m)')
        else if (c%tank_length /= unset) then
          if (.not. (gate_x > 0.0_wp .and. gate_x < c%tank_length)) call add('&scene gate_x is outside the tank')
        end if
      end if
      if (.not. (c%h_factor >= 1.0_wp .and. c%h_factor <= 3.0_wp)) &
        call add('&numerics h_factor = ' // rv(c%h_factor) // ': allowed 1 to 3')
      if (.not. (c%cfl > 0.0_wp .and. c%cfl <= 2.0_wp)) call add('&numerics cfl = ' // rv(c%cfl) // ': allowed (0, 2]')
      if (.not. (c%force_cfl > 0.0_wp)) call add('&numerics force_cfl = ' // rv(c%force_cfl) // ': must be > 0')
      if (.not. (c%wall_beta >= 1.0_wp)) call add('&numerics wall_beta = ' // rv(c%wall_beta) // ': must be >= 1')
      if (.not. (c%wall_offset >= 0.0_wp .and. c%wall_offset <= 2.0_wp)) &
        call add('&numerics wall_offset = ' // rv(c%wall_offset) // ': must be in [0, 2] (units of dp)')
      if (.not. (c%wall_phi0 > 0.0_wp)) call add('&numerics wall_phi0 = ' // rv(c%wall_phi0) // ': must be > 0')
      if (.not. (c%wall_h_factor > 0.0_wp)) &
        call add('&numerics wall_h_factor = ' // rv(c%wall_h_factor) // ': must be > 0')
      if (c%shepard_every < 0) &
        call add('&numerics shepard_every = ' // iv(c%shepard_every) // ': must be >= 0 (0 = off)')
      if (c%settle_steps < 0) call add('&numerics settle_steps = ' // iv(c%settle_steps) // ': must be >= 0')
      if (.not. (c%settle_damping >= 0.0_wp .and. c%settle_damping < 1.0_wp)) &
        call add('&numerics settle_damping = ' // rv(c%settle_damping) // ': allowed [0, 1)')
      if (.not. (c%settle_damping_start >= 0.0_wp .and. c%settle_damping_start < 1.0_wp)) &
        call add('&numerics settle_damping_start = ' // rv(c%settle_damping_start) // ': allowed [0, 1)')
      if (.not. (c%xsph_eps >= 0.0_wp .and. c%xsph_eps <= 1.0_wp)) &
        call add('&numerics xsph_eps = ' // rv(c%xsph_eps) // ': allowed [0, 1]')
      if (c%t_end <= 0.0_wp .and. c%t_end_star <= 0.0_wp .and. c%stop_ke_below <= 0.0_wp &
          .and. .not. c%stop_at_wall) call add('&run: give t_end > 0 (s) or t_end_star > 0')
      if (c%t_end > 0.0_wp .and. c%t_end_star > 0.0_wp) call add('&run: give t_end or t_end_star, not both')
      if (c%t_end_star > 0.0_wp .and. c%nphase < 2) call add('&run t_end_star needs two phases (g'' = 0)')
      if (c%t_end_star > 0.0_wp .and. c%nphase >= 2) then
        if (minval(c%rho0(1:c%nphase)) == maxval(c%rho0(1:c%nphase))) &
          call add('&run t_end_star: the phases have the same density, so g'' = 0 and t* is undefined')
      end if
      if (c%snapshot_dt /= -1.0_wp .and. .not. (c%snapshot_dt > 0.0_wp)) &
        call add('&run snapshot_dt = ' // rv(c%snapshot_dt) // ': must be > 0 (s)')
      if (c%series_every < 1) call add('&run series_every = ' // iv(c%series_every) // ': must be >= 1')
      if (c%max_steps < 1) call add('&run max_steps = ' // iv(c%max_steps) // ': must be >= 1')
      if (c%checkpoint_every < 0) &
        call add('&run checkpoint_every = ' // iv(c%checkpoint_every) // ': must be >= 0 (0 = by wall clock only)')
      if (.not. (c%checkpoint_seconds >= 0.0_wp)) &
        call add('&run checkpoint_seconds = ' // rv(c%checkpoint_seconds) // ': must be >= 0 (0 = off)')
      if (c%dp /= unset .and. c%dp > 0.0_wp .and. c%nblocks >= 1 .and. len(errs) == 0) then
        if (sum((c%block_x1(1:c%nblocks) - c%block_x0(1:c%nblocks)) / c%dp * &
                ((c%block_y1(1:c%nblocks) - c%block_y0(1:c%nblocks)) / c%dp)) > 1.0e9_wp .or. &
            (c%tank_length + c%tank_height) / c%dp > 1.0e7_wp) then
          call add('&scene dp is too small for the tank: more than 1e9 particles, or a tank more than 1e7 dp across')
          return
        end if
        if (maxval(c%block_y1(1:c%nblocks) - c%block_y0(1:c%nblocks)) < 4.0_wp * c%dp) &
          call add('&scene dp is too large: fewer than 4 particles across the deepest block')
        if (min(c%tank_length, c%tank_height) < 2.0_wp * c%h_factor * c%dp) &
          call add('&scene: the tank is smaller than the kernel support 2h')
      end if
    end subroutine validate

  end subroutine read_config

  !> A real value as short text for messages.
  function rv(x) result(t)
    real(wp), intent(in) :: x
    character(len=:), allocatable :: t
    character(len=32) :: b
    write(b, '(es11.4)') x
    t = trim(adjustl(b))
  end function rv

  !> An integer value as text for messages.
  function iv(i) result(t)
    class(*), intent(in) :: i
    character(len=:), allocatable :: t
    character(len=32) :: b
    select type (i)
    type is (integer)
      write(b, '(i0)') i
    type is (integer(i8))
      write(b, '(i0)') i
    class default
      b = '?'
    end select
    t = trim(b)
  end function iv

  !> MemAvailable from /proc/meminfo in bytes (0 when unknown).
  function available_memory() result(bytes)
    real(wp) :: bytes
    integer :: u, ios
    character(len=256) :: line
    real(wp) :: kib
    bytes = 0.0_wp
    open(newunit=u, file='/proc/meminfo', status='old', action='read', iostat=ios)
    if (ios /= 0) return
    do
      read(u, '(a)', iostat=ios) line
      if (ios /= 0) exit
      if (line(1:13) == 'MemAvailable:') then
        read(line(14:), *, iostat=ios) kib
        if (ios == 0) bytes = kib * 1024.0_wp
        exit
      end if
    end do
    close(u)
  end function available_memory

  !> Derive the dependent constants (sound speeds, B, alpha, K, g', end time).
  subroutine finalise_config(cfg)
    type(sph_config_t), intent(inout) :: cfg
    integer :: k, b
    real(wp) :: nu_max, xc_heavy, w_heavy
    cfg%h0 = cfg%h_factor * cfg%dp
    cfg%fluid_depth = maxval(cfg%block_y1(1:cfg%nblocks))
    cfg%heavy = maxloc(cfg%rho0(1:cfg%nphase), dim=1)
    cfg%light = minloc(cfg%rho0(1:cfg%nphase), dim=1)
    ! sound speed of the heaviest phase: the paper's 10 x sqrt(2 g H) unless given
    if (cfg%sound_speed > 0.0_wp) then
      cfg%c_ref = cfg%sound_speed
    else
      cfg%c_ref = cfg%c_factor * sqrt(2.0_wp * cfg%gravity * cfg%fluid_depth)
    end if
    cfg%b = tait_b_from_sound_speed(cfg%c_ref, cfg%rho0(cfg%heavy))
    do k = 1, cfg%nphase
      cfg%c0(k) = phase_sound_speed(cfg%b, cfg%rho0(k))
    end do
    ! eq. 8: nu = alpha h v_sig / 8 with v_sig ~ c (the paper drops the second term)
    nu_max = maxval(cfg%nu(1:cfg%nphase))
    if (cfg%alpha >= 0.0_wp) then
      cfg%alpha_eff = cfg%alpha
    else
      cfg%alpha_eff = 8.0_wp * nu_max / (cfg%h0 * cfg%c_ref)
    end if
    ! K: the square of the largest expected speed, sqrt(2 g H) (paper, after MK2009)
    if (cfg%wall_k > 0.0_wp) then
      cfg%k_eff = cfg%wall_k
    else
      cfg%k_eff = 2.0_wp * cfg%gravity * cfg%fluid_depth
    end if
    cfg%g_prime = cfg%gravity * (1.0_wp - cfg%rho0(cfg%light) / cfg%rho0(cfg%heavy))
    if (cfg%g_prime > 0.0_wp) then
      cfg%time_scale = sqrt(cfg%fluid_depth / cfg%g_prime)
    else
      cfg%time_scale = 0.0_wp
    end if
    if (cfg%t_end > 0.0_wp) then
      cfg%t_end_s = cfg%t_end
    else if (cfg%t_end_star > 0.0_wp) then
      cfg%t_end_s = cfg%t_end_star * cfg%time_scale
    else
      cfg%t_end_s = huge(1.0_wp)
    end if
    if (cfg%snapshot_dt <= 0.0_wp) cfg%snapshot_dt = huge(1.0_wp)
    ! direction the heavy front travels: away from the heavy blocks' centroid
    xc_heavy = 0.0_wp
    w_heavy = 0.0_wp
    do b = 1, cfg%nblocks
      if (cfg%block_phase(b) == cfg%heavy) then
        xc_heavy = xc_heavy + 0.5_wp * (cfg%block_x0(b) + cfg%block_x1(b))
        w_heavy = w_heavy + 1.0_wp
      end if
    end do
    cfg%front_dir = 1
    if (cfg%gate .and. w_heavy > 0.0_wp) then
      if (xc_heavy / w_heavy > cfg%gate_x) cfg%front_dir = -1
    end if
    ! with light fluid above the heavy behind the gate (partial depth) the light
    ! phase has no single front: it is then not measured and cannot end the run
    cfg%light_front = .true.
    do b = 1, cfg%nblocks
      if (cfg%block_phase(b) == cfg%light .and. &
          cfg%front_dir * (0.5_wp * (cfg%block_x0(b) + cfg%block_x1(b)) - cfg%gate_x) < 0.0_wp) &
        cfg%light_front = .false.
    end do
  end subroutine finalise_config

end module sph_namelist
