!> Thin C-interoperable wrappers for the few POSIX calls Fortran lacks:
!> mkdir, rename (atomic replace of output files) and unlink.
module sph_sys
  use, intrinsic :: iso_c_binding, only: c_int, c_char, c_null_char
  implicit none
  private
  public :: make_directory, rename_file, remove_file

  interface
    function c_mkdir(path, mode) bind(c, name='mkdir') result(r)
      import :: c_int, c_char
      character(kind=c_char), intent(in) :: path(*)
      integer(c_int), value :: mode
      integer(c_int) :: r
    end function c_mkdir
    function c_rename(old, new) bind(c, name='rename') result(r)
      import :: c_int, c_char
      character(kind=c_char), intent(in) :: old(*), new(*)
      integer(c_int) :: r
    end function c_rename
    function c_unlink(path) bind(c, name='unlink') result(r)
      import :: c_int, c_char
      character(kind=c_char), intent(in) :: path(*)
      integer(c_int) :: r
    end function c_unlink
  end interface

contains

  !> Create a directory (mode 0755); an existing directory is not an error.
  subroutine make_directory(path, stat)
    character(len=*), intent(in) :: path
    integer, intent(out) :: stat
    logical :: exists
    integer(c_int) :: r
    inquire(file=trim(path) // '/.', exist=exists)
    if (exists) then
      stat = 0
      return
    end if
    r = c_mkdir(trim(path) // c_null_char, int(o'755', c_int))
    stat = int(r)
  end subroutine make_directory

  !> Atomically replace new by old (POSIX rename).
  subroutine rename_file(old, new, stat)
    character(len=*), intent(in) :: old, new
    integer, intent(out) :: stat
    stat = int(c_rename(trim(old) // c_null_char, trim(new) // c_null_char))
  end subroutine rename_file

  !> Remove a file; a missing file is not an error.
  subroutine remove_file(path)
    character(len=*), intent(in) :: path
    integer(c_int) :: r
    r = c_unlink(trim(path) // c_null_char)
  end subroutine remove_file

end module sph_sys
