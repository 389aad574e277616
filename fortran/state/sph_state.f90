!> The one solver-state type: structure-of-arrays particle storage for the
!> fluid, the boundary particles, the work arrays of the integrator and the
!> neighbour grids.  All mutable state of a run lives here.
module sph_state
  use sph_kinds, only: dp, i8
  use sph_neighbours, only: cell_grid_t, neighbour_list_t, wall_list_t
  use sph_pair_options, only: pair_work_t
  implicit none
  private
  public :: sph_state_t, state_allocate, state_reorder, boundary_kind_wall, boundary_kind_gate, boundary_kind_dummy
  public :: boundary_kind_gate_left, boundary_kind_gate_right, is_dummy, is_gate, dummy_serves
  public :: field_t, real_fields, int_fields, nreal_fields, nint_fields, real_field, int_field
  public :: snapshot_reals, snapshot_ints, state_bytes_per_particle

  !> A per-particle array: its name (in snapshots, run.h5 and the Python
  !> reader), its unit, whether snapshots (and the last good state) hold it,
  !> and whether it carries state from one step to the next (the checkpoint).
  type :: field_t
    character(len=8) :: name
    character(len=24) :: unit
    logical :: snapshot
    logical :: carried
  end type field_t

  !> The per-particle arrays, declared once.  Every consumer loops over
  !> these lists: allocation and reordering (all), the checkpoint (carried),
  !> snapshots and the last good state (snapshot), the memory estimate, and,
  !> through the names and units in each snapshot's header, the Python reader.
  !> Adding an array: its row here, its component in sph_state_t, its case in
  !> real_field or int_field.
  integer, parameter :: nreal_fields = 17, nint_fields = 2
  type(field_t), parameter :: real_fields(nreal_fields) = [ &
    field_t('x', 'm', .true., .true.), field_t('y', 'm', .true., .true.), &
    field_t('u', 'm/s', .true., .true.), field_t('v', 'm/s', .true., .true.), &
    field_t('rho', 'kg/m^3', .true., .true.), field_t('p', 'Pa', .true., .true.), &
    field_t('h', 'm', .true., .true.), field_t('mass', 'kg/m', .true., .true.), &
    field_t('c', 'm/s', .false., .true.), field_t('drho', 'kg/m^3/s', .false., .true.), &
    field_t('ax', 'm/s^2', .false., .true.), field_t('ay', 'm/s^2', .false., .true.), &
    field_t('xsx', 'm/s', .false., .true.), field_t('xsy', 'm/s', .false., .true.), &
    field_t('rho0stp', 'kg/m^3', .false., .false.), field_t('work', '', .false., .false.), &
    field_t('dweight', '1', .false., .true.)]
  type(field_t), parameter :: int_fields(nint_fields) = [ &
    field_t('phase', '1', .true., .true.), field_t('id', '1', .true., .true.)]
  integer, parameter :: snapshot_reals = count(real_fields%snapshot)
  integer, parameter :: snapshot_ints = count(int_fields%snapshot)
  !> bytes per fluid particle held by the state's arrays and a last-good copy
  !> of the snapshot arrays (the memory estimate adds the work outside the state)
  integer, parameter :: state_bytes_per_particle = 8 * (nreal_fields + snapshot_reals) + &
    4 * (nint_fields + snapshot_ints)

  integer, parameter :: boundary_kind_wall = 1
  integer, parameter :: boundary_kind_gate = 2
  !> a fixed wall particle of wall_model = 'adami' (Adami et al. 2012): its
  !> pressure extrapolated from the fluid each pass (pbnd), not a force
  integer, parameter :: boundary_kind_dummy = 3
  !> a dummy particle of the gate (gate_model = 'dummy'): the fluid lattice
  !> continued through the gate for the fluid on one side only, while settling:
  !> _left ones stand right of gate_x and act on the fluid left of it, _right
  !> ones the mirror image, so each side sees a full wall at dp/2 from its first
  !> column, and the two fluids meet at t = 0 one dp apart (no gap to collapse)
  integer, parameter :: boundary_kind_gate_left = 4
  integer, parameter :: boundary_kind_gate_right = 5

  type :: sph_state_t
    integer :: n = 0                      !< fluid particles
    integer :: nb = 0                     !< active boundary particles
    real(dp), allocatable :: x(:), y(:)   !< m
    real(dp), allocatable :: u(:), v(:)   !< m/s
    real(dp), allocatable :: rho(:)       !< kg/m^3
    real(dp), allocatable :: p(:)         !< Pa
    real(dp), allocatable :: h(:)         !< m
    real(dp), allocatable :: m(:)         !< kg (per metre of span)
    real(dp), allocatable :: c(:)         !< m/s, local sound speed
    integer, allocatable :: phase(:)
    integer, allocatable :: id(:)         !< particle identity (1..n at set-up), kept through reordering
    ! rates and integrator work arrays
    real(dp), allocatable :: drho(:), ax(:), ay(:), xsx(:), xsy(:)
    real(dp), allocatable :: rho0_step(:), work(:)   !< rho at the step's start of eq. 26; scratch
    !> the density diffusion's weight of each particle (sph_forces' diffusion_weight), from its
    !> kernel sum at the last density pass, used at the next (1 until the first pass)
    real(dp), allocatable :: dweight(:)
    ! boundary particles
    real(dp), allocatable :: xb(:), yb(:)
    integer, allocatable :: bkind(:)
    !> the dummy particles' pressure and (no-slip) ghost velocity, formed
    !> from the fluid at each force pass (work, not carried between steps)
    real(dp), allocatable :: pbnd(:), ubnd(:), vbnd(:)
    real(dp) :: mb = 0.0_dp               !< boundary particle mass
    ! clock
    real(dp) :: t = 0.0_dp                !< s, physical time since the gate was removed
    real(dp) :: dt = 0.0_dp               !< s, next step
    integer(i8) :: step = 0_i8            !< steps since t = 0
    integer(i8) :: settle_step = 0_i8     !< settling steps done
    integer(i8) :: wall_crossings = 0_i8  !< particles put back by the wall guard (wall_guard), settling included
    logical :: settling = .true.
    ! grids and the box they cover, the fluid neighbour list and the wall list
    type(cell_grid_t) :: grid_f, grid_b
    type(neighbour_list_t) :: nlist
    type(wall_list_t) :: wlist            !< valid with nlist
    type(pair_work_t) :: pair_work        !< the fluid passes' per-particle factors (work, not carried)
    ! wall seconds spent per phase of the step (profile, reported in meta.json)
    real(dp) :: t_grid = 0.0_dp, t_force = 0.0_dp, t_density = 0.0_dp, t_boundary = 0.0_dp
    real(dp) :: t_filter = 0.0_dp, t_update = 0.0_dp
    real(dp) :: box(4) = 0.0_dp           !< x0, y0, x1, y1 (m)
  end type sph_state_t

contains

  !> A boundary particle whose pressure is extrapolated from the fluid (Adami et al. 2012).
  pure elemental logical function is_dummy(kind)
    integer, intent(in) :: kind
    is_dummy = kind == boundary_kind_dummy .or. kind == boundary_kind_gate_left .or. kind == boundary_kind_gate_right
  end function is_dummy

  !> A boundary particle of the gate (removed at t = 0).
  pure elemental logical function is_gate(kind)
    integer, intent(in) :: kind
    is_gate = kind == boundary_kind_gate .or. kind == boundary_kind_gate_left .or. kind == boundary_kind_gate_right
  end function is_gate

  !> Dummy particle of this kind acts on (and takes its state from) a fluid
  !> particle at x: a wall's dummies on all, a gate's on their side of gate_x.
  pure elemental logical function dummy_serves(kind, x, gate_x)
    integer, intent(in) :: kind
    real(dp), intent(in) :: x, gate_x
    select case (kind)
    case (boundary_kind_dummy)
      dummy_serves = .true.
    case (boundary_kind_gate_left)
      dummy_serves = x < gate_x
    case (boundary_kind_gate_right)
      dummy_serves = x > gate_x
    case default
      dummy_serves = .false.
    end select
  end function dummy_serves

  !> Per-particle array k of real_fields.
  function real_field(st, k) result(a)
    type(sph_state_t), intent(in), target :: st
    integer, intent(in) :: k
    real(dp), pointer :: a(:)
    select case (k)
    case (1); a => st%x
    case (2); a => st%y
    case (3); a => st%u
    case (4); a => st%v
    case (5); a => st%rho
    case (6); a => st%p
    case (7); a => st%h
    case (8); a => st%m
    case (9); a => st%c
    case (10); a => st%drho
    case (11); a => st%ax
    case (12); a => st%ay
    case (13); a => st%xsx
    case (14); a => st%xsy
    case (15); a => st%rho0_step
    case (16); a => st%work
    case (17); a => st%dweight
    case default; error stop 'sph_state: no real field of that number'
    end select
  end function real_field

  !> Per-particle array k of int_fields.
  function int_field(st, k) result(a)
    type(sph_state_t), intent(in), target :: st
    integer, intent(in) :: k
    integer, pointer :: a(:)
    select case (k)
    case (1); a => st%phase
    case (2); a => st%id
    case default; error stop 'sph_state: no integer field of that number'
    end select
  end function int_field

  !> Allocate the fluid arrays for n particles (every field; all = .false.:
  !> the snapshot fields only, for a last-good copy) and the boundary arrays for nb.
  subroutine state_allocate(st, n, nb, all)
    type(sph_state_t), intent(inout), target :: st
    integer, intent(in) :: n, nb
    logical, intent(in), optional :: all
    integer :: k
    logical :: every
    real(dp), pointer :: a(:)
    every = .true.
    if (present(all)) every = all
    st%n = n
    st%nb = nb
    do k = 1, nreal_fields
      if (every .or. real_fields(k)%snapshot) call alloc_real(k)
    end do
    do k = 1, nint_fields
      if (every .or. int_fields(k)%snapshot) call alloc_int(k)
    end do
    allocate(st%xb(nb), st%yb(nb), st%bkind(nb))
    if (every) then
      allocate(st%pbnd(nb), st%ubnd(nb), st%vbnd(nb))
      st%pbnd = 0.0_dp; st%ubnd = 0.0_dp; st%vbnd = 0.0_dp
    end if
  contains
    subroutine alloc_real(k)
      integer, intent(in) :: k
      select case (k)   ! (allocate needs the component itself)
      case (1); allocate(st%x(n))
      case (2); allocate(st%y(n))
      case (3); allocate(st%u(n))
      case (4); allocate(st%v(n))
      case (5); allocate(st%rho(n))
      case (6); allocate(st%p(n))
      case (7); allocate(st%h(n))
      case (8); allocate(st%m(n))
      case (9); allocate(st%c(n))
      case (10); allocate(st%drho(n))
      case (11); allocate(st%ax(n))
      case (12); allocate(st%ay(n))
      case (13); allocate(st%xsx(n))
      case (14); allocate(st%xsy(n))
      case (15); allocate(st%rho0_step(n))
      case (16); allocate(st%work(n))
      case (17); allocate(st%dweight(n)); st%dweight = 1.0_dp   ! (no weights yet: all 1)
      end select
      ! velocities and rates start at zero
      if (k >= 3 .and. k <= 4 .or. k >= 10 .and. k <= 14) then
        a => real_field(st, k)
        a = 0.0_dp
      end if
    end subroutine alloc_real
    subroutine alloc_int(k)
      integer, intent(in) :: k
      select case (k)
      case (1); allocate(st%phase(n))
      case (2); allocate(st%id(n))
      end select
    end subroutine alloc_int
  end subroutine state_allocate

  !> Renumber the fluid particles so that new particle k is old particle perm(k)
  !> (perm: the cell order of a neighbour build), so that neighbours lie
  !> near each other in memory.  Every per-particle array is permuted, the
  !> integrator's within-step ones too (a sort may come mid-step); id keeps
  !> each particle's identity.
  subroutine state_reorder(st, perm)
    type(sph_state_t), intent(inout), target :: st
    integer, intent(in) :: perm(:)
    integer :: k
    real(dp), pointer :: a(:)
    integer, pointer :: ia(:)
    ! (work is the permutation's scratch; its contents are not kept)
    do k = 1, nreal_fields
      if (trim(real_fields(k)%name) == 'work') cycle
      a => real_field(st, k)
      call permute_real(a)
    end do
    do k = 1, nint_fields
      ia => int_field(st, k)
      call permute_int(ia)
    end do
  contains
    ! (threaded: on 2 threads the serial parts of a rebuild are a fifth of the bench's time)
    subroutine permute_real(a)
      real(dp), intent(inout) :: a(:)
      integer :: k
      !$omp parallel do default(none) schedule(static) shared(a, perm, st) private(k)
      do k = 1, size(perm)
        st%work(k) = a(perm(k))
      end do
      !$omp end parallel do
      !$omp parallel do default(none) schedule(static) shared(a, st) private(k)
      do k = 1, size(a)
        a(k) = st%work(k)
      end do
      !$omp end parallel do
    end subroutine permute_real
    subroutine permute_int(a)
      integer, intent(inout) :: a(:)
      integer, allocatable :: b(:)
      b = a(perm)
      a = b
    end subroutine permute_int
  end subroutine state_reorder

end module sph_state
