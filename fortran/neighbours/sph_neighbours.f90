!> Cell-linked list rebuilt by a counting sort (stable, so particles inside a
!> cell stay in index order and every gather loop visits neighbours in the same
!> order whatever the thread count).
!>
!> The cell size is at least the largest interaction radius divided by the
!> reach, so all neighbours of a particle lie within reach cells of its own.
!>
!> On top of the grid, a Verlet list (neighbour_list_t): for each particle the
!> others within a radius R a little larger than the interaction radius, found
!> once and reused by every pass until a particle may have moved into range
!> from outside it (2 max displacement + 2 max h > R).  The passes then visit
!> about (R/2h)^2 x the true neighbours instead of the 5x5-cell stencil's
!> ~2x, and the list is in cell order, so sums stay deterministic.
module sph_neighbours
  use sph_kinds, only: dp, msg_len
  implicit none
  private
  public :: cell_grid_t, grid_build, grid_cell_of, grid_line_range
  public :: neighbour_list_t, list_build, list_valid, neighbours_build, grid_renumbered
  public :: wall_list_t, wall_list_build, list_misses

  !> A uniform grid of square cells over a fixed box.
  type :: cell_grid_t
    real(dp) :: x0 = 0.0_dp, y0 = 0.0_dp   !< lower-left corner of the box (m)
    real(dp) :: cell = 1.0_dp              !< cell side (m)
    integer :: nx = 0, ny = 0              !< cells per direction
    !> Cells are numbered along lines of the box's shorter side (c = js nf + jf + 1,
    !> jf the cell along the short side, js along the long one), so that the
    !> cells near a particle, and after the sort by cell its neighbours, lie close
    !> in memory: in the 10:1 lock-exchange tank a particle's neighbours span 5
    !> columns of ~30-240 cells instead of 5 rows of ~300-3000.
    logical :: fast_y = .false.            !< lines run along y (a box wider than tall)
    integer :: nf = 0, ns = 0              !< cells along a line, lines
    integer :: reach = 1                   !< neighbours lie within this many cells in x and y
    integer, allocatable :: start(:)       !< start(c) .. start(c+1)-1 index order(:)
    integer, allocatable :: order(:)       !< particle indices sorted by cell
    integer, allocatable :: cell_of(:)     !< cell index of each particle
  end type cell_grid_t

  !> Verlet neighbour list of n particles (self excluded): the neighbours of i
  !> are nbr(1:count(i), i), found within radius of the positions (xref, yref)
  !> of the build.
  type :: neighbour_list_t
    logical :: built = .false.
    real(dp) :: radius = 0.0_dp            !< m
    integer :: stride = 0                  !< slots per particle
    integer, allocatable :: count(:)
    integer, allocatable :: nbr(:, :)      !< (stride, n)
    real(dp), allocatable :: xref(:), yref(:)
  end type neighbour_list_t

  !> The boundary (wall) particles near each fluid particle, kept with the
  !> fluid list: only the fluid particles that have any (those within the
  !> radius of a wall, a few per cent in a tank) are listed, so the boundary
  !> pass does not visit the interior.  The boundary particles of near(k) are
  !> bnd(start(k) : start(k+1)-1), in the boundary grid's cell order.
  type :: wall_list_t
    integer :: nnear = 0
    integer, allocatable :: near(:)        !< fluid particle indices
    integer, allocatable :: start(:)       !< (nnear + 1)
    integer, allocatable :: bnd(:)         !< boundary particle indices
  end type wall_list_t

contains

  !> Bin n points into cells of side >= support/reach over [x0,x1] x [y0,y1]:
  !> every pair closer than support lies within reach cells in x and in y.
  !> (reach = 2 visits 5x5 cells of side support/2: about 30 % fewer candidate
  !> pairs than 3x3 cells of side support.)  stat /= 0 (with a message naming
  !> the particle) if a point is outside the box or not finite.
  subroutine grid_build(grid, n, x, y, x0, y0, x1, y1, support, stat, msg, reach)
    type(cell_grid_t), intent(inout) :: grid
    integer, intent(in) :: n
    real(dp), intent(in) :: x(n), y(n)
    real(dp), intent(in) :: x0, y0, x1, y1, support
    integer, intent(out) :: stat
    character(len=msg_len), intent(out) :: msg
    integer, intent(in), optional :: reach
    integer :: i, c, jf, js, ncell, nx, ny
    integer, allocatable :: fill(:)

    real(dp) :: cell, ncell_max, min_cell
    stat = 0
    msg = ''
    grid%reach = 1
    if (present(reach)) grid%reach = max(1, reach)
    min_cell = support / grid%reach
    ! no more cells than a few per particle, whatever the box (a huge tank must not
    ! overflow the cell count): grow the cells instead
    ncell_max = max(4.0_dp * n, 1.0e6_dp)
    cell = max(min_cell, sqrt((x1 - x0) * (y1 - y0) / ncell_max))
    if (cell > min_cell) grid%reach = 1   ! grown cells: one ring is enough
    nx = max(1, int(min((x1 - x0) / cell, 1.0e8_dp)))
    ny = max(1, int(min((y1 - y0) / cell, 1.0e8_dp)))
    grid%x0 = x0
    grid%y0 = y0
    grid%cell = max((x1 - x0) / nx, (y1 - y0) / ny)
    grid%nx = max(1, ceiling((x1 - x0) / grid%cell))
    grid%ny = max(1, ceiling((y1 - y0) / grid%cell))
    ncell = grid%nx * grid%ny
    grid%fast_y = grid%nx > grid%ny
    grid%nf = merge(grid%ny, grid%nx, grid%fast_y)
    grid%ns = merge(grid%nx, grid%ny, grid%fast_y)
    if (allocated(grid%start)) then
      if (size(grid%start) /= ncell + 1) deallocate(grid%start)
    end if
    if (.not. allocated(grid%start)) allocate(grid%start(ncell + 1))
    if (allocated(grid%order)) then
      if (size(grid%order) /= n) deallocate(grid%order, grid%cell_of)
    end if
    if (.not. allocated(grid%order)) allocate(grid%order(n), grid%cell_of(n))

    grid%start = 0
    ! the cells (threaded), 0 for a point outside the box or not finite
    !$omp parallel do default(none) schedule(static) shared(grid, n, x, y, x0, y0, x1, y1) private(i, jf, js)
    do i = 1, n
      if (x(i) >= x0 .and. x(i) <= x1 .and. y(i) >= y0 .and. y(i) <= y1) then
        call grid_cell_of(grid, x(i), y(i), jf, js)
        grid%cell_of(i) = js * grid%nf + jf + 1   ! the numbering grid_line_range reads
      else
        grid%cell_of(i) = 0
      end if
    end do
    !$omp end parallel do
    do i = 1, n
      c = grid%cell_of(i)
      if (c == 0) then
        stat = 1
        write(msg, '(a,i0,a,es12.4,a,es12.4,a)') 'particle ', i, ' at (', x(i), ', ', y(i), &
          ') m is outside the tank or not finite'
        return
      end if
      grid%start(c + 1) = grid%start(c + 1) + 1
    end do
    grid%start(1) = 1
    do c = 1, ncell
      grid%start(c + 1) = grid%start(c + 1) + grid%start(c)
    end do
    allocate(fill(ncell))
    fill = grid%start(1:ncell)
    do i = 1, n
      c = grid%cell_of(i)
      grid%order(fill(c)) = i
      fill(c) = fill(c) + 1
    end do
  end subroutine grid_build

  !> The stencil's part of line js around cell jf of its line: positions
  !> k0..k1 of grid%order (the cells of a line are consecutive, so their
  !> particles are one range).
  pure subroutine grid_line_range(grid, jf, js, k0, k1)
    type(cell_grid_t), intent(in) :: grid
    integer, intent(in) :: jf, js
    integer, intent(out) :: k0, k1
    integer :: cidx
    cidx = js * grid%nf + 1
    k0 = grid%start(cidx + max(0, jf - grid%reach))
    k1 = grid%start(cidx + min(grid%nf - 1, jf + grid%reach) + 1) - 1
  end subroutine grid_line_range

  !> The grid after the particles were renumbered into its own cell order
  !> (new particle k = old particle order(k)): the same cells, the order now
  !> the identity, exactly what grid_build would give on the new numbering.
  subroutine grid_renumbered(grid)
    type(cell_grid_t), intent(inout) :: grid
    integer :: k
    grid%cell_of = grid%cell_of(grid%order)
    do k = 1, size(grid%order)
      grid%order(k) = k
    end do
  end subroutine grid_renumbered

  !> The cell of a point, clamped to the grid: jf along its line, js the line
  !> (zero-based); its stencil is lines js - reach .. js + reach.
  pure subroutine grid_cell_of(grid, x, y, jf, js)
    type(cell_grid_t), intent(in) :: grid
    real(dp), intent(in) :: x, y
    integer, intent(out) :: jf, js
    integer :: ix, iy
    ix = max(0, min(grid%nx - 1, int((x - grid%x0) / grid%cell)))
    iy = max(0, min(grid%ny - 1, int((y - grid%y0) / grid%cell)))
    jf = merge(iy, ix, grid%fast_y)
    js = merge(ix, iy, grid%fast_y)
  end subroutine grid_cell_of

  !> Build the list at positions (x, y) from a grid built at the same
  !> positions whose stencil covers radius (grid_build with support >= radius).
  !> Neighbours are stored in the grid's cell order.  With split_x, pairs on
  !> the two sides of x = split_x are left out (a gate standing there).
  subroutine list_build(nl, grid, n, x, y, radius, split_x)
    type(neighbour_list_t), intent(inout) :: nl
    type(cell_grid_t), intent(in) :: grid
    integer, intent(in) :: n
    real(dp), intent(in) :: x(n), y(n), radius
    real(dp), intent(in), optional :: split_x
    integer :: i, j, k, k0, k1, jf, js, jl, cnt, stride, si
    real(dp) :: xi, yi, dx, dy, r2max
    integer, allocatable :: cand(:), side(:)

    r2max = radius * radius
    ! the side of the split of each particle (all 0 without one: every pair kept)
    allocate(side(n))
    side = 0
    if (present(split_x)) side = merge(1, -1, x > split_x)
    if (allocated(nl%count)) then
      if (size(nl%count) /= n) deallocate(nl%count)
    end if
    if (.not. allocated(nl%count)) allocate(nl%count(n))
    ! first guess of the slots: a little more than the lattice count in the circle
    if (nl%stride == 0) nl%stride = 16
    do
      stride = nl%stride
      if (allocated(nl%nbr)) then
        if (size(nl%nbr, 1) /= stride .or. size(nl%nbr, 2) /= n) deallocate(nl%nbr)
      end if
      if (.not. allocated(nl%nbr)) allocate(nl%nbr(stride, n))
      !$omp parallel default(none) &
      !$omp shared(nl, grid, n, x, y, r2max, stride, side) &
      !$omp private(i, j, k, k0, k1, jf, js, jl, cnt, xi, yi, dx, dy, cand, si)
      ! candidates go to a per-thread array first: stores into the list's
      ! component made the compiler reload its descriptor for every candidate
      allocate(cand(stride))
      !$omp do schedule(static)
      do i = 1, n
        xi = x(i); yi = y(i)
        si = side(i)
        cnt = 0
        call grid_cell_of(grid, xi, yi, jf, js)
        do jl = max(0, js - grid%reach), min(grid%ns - 1, js + grid%reach)
          call grid_line_range(grid, jf, jl, k0, k1)
          do k = k0, k1
            j = grid%order(k)
            dx = xi - x(j)
            dy = yi - y(j)
            ! written always, kept only if inside: no branch on the distance
            ! (half the candidates fail it, unpredictably)
            if (cnt < stride) cand(cnt + 1) = j
            cnt = cnt + merge(1, 0, dx * dx + dy * dy < r2max .and. j /= i .and. side(j) == si)
          end do
        end do
        nl%count(i) = cnt
        nl%nbr(1:min(cnt, stride), i) = cand(1:min(cnt, stride))
      end do
      !$omp end do
      deallocate(cand)
      !$omp end parallel
      if (maxval(nl%count) <= stride) exit
      ! too few slots: grow (with room for compression) and redo
      nl%stride = maxval(nl%count) + 4
    end do
    nl%xref = x   ! (re)allocated on assignment
    nl%yref = y
    nl%radius = radius
    nl%built = .true.
  end subroutine list_build

  !> The wall list at fluid positions (x, y): for each fluid particle, the
  !> boundary particles (xb, yb) closer than radius, found from grid, built
  !> over the boundary particles with support >= radius.  While the fluid
  !> list of radius R is valid (2 dmax + 2 hmax <= R) and radius = f R with
  !> f >= 1, it holds every boundary particle within 2 f hmax (the boundary
  !> particles do not move: dmax + 2 f hmax <= f R).
  subroutine wall_list_build(wl, grid, n, x, y, nb, xb, yb, radius)
    type(wall_list_t), intent(inout) :: wl
    type(cell_grid_t), intent(in) :: grid
    integer, intent(in) :: n, nb
    real(dp), intent(in) :: x(n), y(n), xb(nb), yb(nb), radius
    integer :: i, kk, cnt, pos
    integer, allocatable :: nbnd(:)

    allocate(nbnd(n))
    !$omp parallel do default(none) schedule(static) shared(grid, n, x, y, nb, xb, yb, radius, nbnd) &
    !$omp private(i)
    do i = 1, n
      call visit(i, nbnd(i), .false., 0)
    end do
    !$omp end parallel do
    wl%nnear = count(nbnd > 0)
    if (allocated(wl%near)) deallocate(wl%near, wl%start, wl%bnd)
    allocate(wl%near(wl%nnear), wl%start(wl%nnear + 1))
    kk = 0
    pos = 1
    do i = 1, n
      if (nbnd(i) == 0) cycle
      kk = kk + 1
      wl%near(kk) = i
      wl%start(kk) = pos
      pos = pos + nbnd(i)
    end do
    wl%start(wl%nnear + 1) = pos
    allocate(wl%bnd(pos - 1))
    !$omp parallel do default(none) schedule(static) shared(wl, grid, n, x, y, nb, xb, yb, radius) &
    !$omp private(kk, cnt)
    do kk = 1, wl%nnear
      call visit(wl%near(kk), cnt, .true., wl%start(kk))
    end do
    !$omp end parallel do
  contains
    !> count (and if store, write from bnd(first) on) the boundary particles within radius of i
    subroutine visit(i, cnt, store, first)
      integer, intent(in) :: i, first
      integer, intent(out) :: cnt
      logical, intent(in) :: store
      integer :: b, k, k0, k1, jf, js, jl
      real(dp) :: dx, dy
      cnt = 0
      call grid_cell_of(grid, x(i), y(i), jf, js)
      do jl = max(0, js - grid%reach), min(grid%ns - 1, js + grid%reach)
        call grid_line_range(grid, jf, jl, k0, k1)
        do k = k0, k1
          b = grid%order(k)
          dx = x(i) - xb(b)
          dy = y(i) - yb(b)
          if (dx * dx + dy * dy >= radius * radius) cycle
          if (store) wl%bnd(first + cnt) = b
          cnt = cnt + 1
        end do
      end do
    end subroutine visit
  end subroutine wall_list_build

  !> Grid and list at (x, y) in one call: the grid at cells of radius/2 over
  !> box (x0, y0, x1, y1), then the list of radius.  stat /= 0 (nothing built)
  !> for a point outside the box or not finite.
  subroutine neighbours_build(grid, nl, n, x, y, box, radius, stat, msg, split_x)
    type(cell_grid_t), intent(inout) :: grid
    type(neighbour_list_t), intent(inout) :: nl
    integer, intent(in) :: n
    real(dp), intent(in) :: x(n), y(n), box(4), radius
    integer, intent(out) :: stat
    character(len=msg_len), intent(out) :: msg
    real(dp), intent(in), optional :: split_x
    call grid_build(grid, n, x, y, box(1), box(2), box(3), box(4), radius, stat, msg, 2)
    if (stat /= 0) return
    call list_build(nl, grid, n, x, y, radius, split_x)
  end subroutine neighbours_build

  !> True while the list holds every pair closer than 2 hmax: no particle
  !> outside radius at the build can have come within 2 hmax, as each of the
  !> two moved at most dmax.
  logical function list_valid(nl, n, x, y, hmax)
    type(neighbour_list_t), intent(in) :: nl
    integer, intent(in) :: n
    real(dp), intent(in) :: x(n), y(n), hmax
    real(dp) :: d2max
    integer :: i
    list_valid = nl%built
    if (.not. list_valid) return
    if (size(nl%xref) /= n) then
      list_valid = .false.
      return
    end if
    d2max = 0.0_dp
    !$omp parallel do default(none) schedule(static) shared(n, x, y, nl) private(i) reduction(max:d2max)
    do i = 1, n
      d2max = max(d2max, (x(i) - nl%xref(i))**2 + (y(i) - nl%yref(i))**2)
    end do
    !$omp end parallel do
    list_valid = 2.0_dp * sqrt(d2max) + 2.0_dp * hmax <= nl%radius
  end function list_valid

  !> Brute-force check of the live lists at (x, y) (tests: &run check_list_every):
  !> the fluid pairs within the pair kernel's support h_i + h_j (= 2 h_ij)
  !> that nl does not hold, and the fluid-boundary pairs within the boundary
  !> term's reach max(2 h_w, 2 h_i), h_w = wall_h_factor h_i, that wl does not
  !> hold.  O(n^2): for small scenes only.  With split_x, the fluid pairs on
  !> the two sides of it are not asked for (list_build leaves them out).
  subroutine list_misses(nl, wl, n, x, y, h, nb, xb, yb, wall_h_factor, fluid_missing, wall_missing, split_x)
    type(neighbour_list_t), intent(in) :: nl
    type(wall_list_t), intent(in) :: wl
    integer, intent(in) :: n, nb
    real(dp), intent(in) :: x(n), y(n), h(n), xb(nb), yb(nb), wall_h_factor
    integer, intent(out) :: fluid_missing, wall_missing
    real(dp), intent(in), optional :: split_x
    integer :: i, j, b, kk
    integer, allocatable :: slot(:)
    real(dp) :: r2, rc
    logical :: found
    fluid_missing = 0
    wall_missing = 0
    do i = 1, n
      do j = 1, n
        if (j == i) cycle
        r2 = (x(i) - x(j))**2 + (y(i) - y(j))**2
        if (r2 >= (h(i) + h(j))**2) cycle
        if (present(split_x)) then
          if ((x(i) > split_x) .neqv. (x(j) > split_x)) cycle
        end if
        if (.not. any(nl%nbr(1:nl%count(i), i) == j)) fluid_missing = fluid_missing + 1
      end do
    end do
    allocate(slot(n))
    slot = 0
    do kk = 1, wl%nnear
      slot(wl%near(kk)) = kk
    end do
    do i = 1, n
      rc = max(2.0_dp * wall_h_factor * h(i), 2.0_dp * h(i))
      do b = 1, nb
        r2 = (x(i) - xb(b))**2 + (y(i) - yb(b))**2
        if (r2 >= rc * rc .or. r2 <= 0.0_dp) cycle
        found = .false.
        if (slot(i) > 0) found = any(wl%bnd(wl%start(slot(i)):wl%start(slot(i) + 1) - 1) == b)
        if (.not. found) wall_missing = wall_missing + 1
      end do
    end do
  end subroutine list_misses

end module sph_neighbours
