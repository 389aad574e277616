!> Cell-linked list rebuilt by a counting sort (stable, so particles inside a
!> cell stay in index order and every gather loop visits neighbours in the same
!> order whatever the thread count).
!>
!> The cell size is at least the largest interaction radius, so all
!> neighbours of a particle lie in its own cell and the eight around it.
module sph_neighbours
  use sph_kinds, only: dp, msg_len
  implicit none
  private
  public :: cell_grid_t, grid_build, grid_cell_range

  !> A uniform grid of square cells over a fixed box.
  type :: cell_grid_t
    real(dp) :: x0 = 0.0_dp, y0 = 0.0_dp   !< lower-left corner of the box (m)
    real(dp) :: cell = 1.0_dp              !< cell side (m)
    integer :: nx = 0, ny = 0              !< cells per direction
    integer :: reach = 1                   !< neighbours lie within this many cells in x and y
    integer, allocatable :: start(:)       !< start(c) .. start(c+1)-1 index order(:)
    integer, allocatable :: order(:)       !< particle indices sorted by cell
    integer, allocatable :: cell_of(:)     !< cell index of each particle
  end type cell_grid_t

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
    integer :: i, c, ix, iy, ncell, nx, ny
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
    if (allocated(grid%start)) then
      if (size(grid%start) /= ncell + 1) deallocate(grid%start)
    end if
    if (.not. allocated(grid%start)) allocate(grid%start(ncell + 1))
    if (allocated(grid%order)) then
      if (size(grid%order) /= n) deallocate(grid%order, grid%cell_of)
    end if
    if (.not. allocated(grid%order)) allocate(grid%order(n), grid%cell_of(n))

    grid%start = 0
    do i = 1, n
      if (.not. (x(i) >= x0 .and. x(i) <= x1 .and. y(i) >= y0 .and. y(i) <= y1)) then
        stat = 1
        write(msg, '(a,i0,a,es12.4,a,es12.4,a)') 'particle ', i, ' at (', x(i), ', ', y(i), &
          ') m is outside the tank or not finite'
        return
      end if
      ix = min(grid%nx - 1, int((x(i) - x0) / grid%cell))
      iy = min(grid%ny - 1, int((y(i) - y0) / grid%cell))
      c = iy * grid%nx + ix + 1
      grid%cell_of(i) = c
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

  !> The cell indices (ix, iy, zero-based) of a point, clamped to the grid.
  pure subroutine grid_cell_range(grid, x, y, ix, iy)
    type(cell_grid_t), intent(in) :: grid
    real(dp), intent(in) :: x, y
    integer, intent(out) :: ix, iy
    ix = max(0, min(grid%nx - 1, int((x - grid%x0) / grid%cell)))
    iy = max(0, min(grid%ny - 1, int((y - grid%y0) / grid%cell)))
  end subroutine grid_cell_range

end module sph_neighbours
