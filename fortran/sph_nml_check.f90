!> A pre-scan of a namelist file's text, before Fortran's namelist read, so
!> that every problem is reported by name: text that is not a namelist
!> (binary, empty, a group not closed), unknown groups and keys (with the
!> nearest valid key), a key given twice, a value of the wrong type, too many
!> values for an array, block arrays of different lengths.
!> The table of groups and keys below is the one list of valid input keys;
!> `sph2d --keys` prints it.
module sph_nml_check
  implicit none
  private
  public :: check_namelist_text, key_table_text

  integer, parameter :: nkeys = 52
  !> group, key, type (r real, i integer, l logical, s string), most values
  character(len=8), parameter :: kgroup(nkeys) = [character(len=8) :: &
    'scene', 'scene', 'scene', 'scene', 'scene', 'scene', &
    'scene', 'scene', 'scene', 'scene', 'scene', 'scene', &
    'scene', 'scene', 'phases', 'phases', 'phases', 'numerics', 'numerics', &
    'numerics', 'numerics', 'numerics', 'numerics', 'numerics', 'numerics', &
    'numerics', 'numerics', 'numerics', 'numerics', 'numerics', 'numerics', &
    'numerics', 'numerics', 'numerics', 'numerics', 'numerics', 'numerics', &
    'numerics', 'numerics', 'numerics', 'run', 'run', 'run', 'run', 'run', &
    'run', 'run', 'run', 'run', 'run', 'run', 'run']
  character(len=24), parameter :: kname(nkeys) = [character(len=24) :: &
    'title', 'tank_length', 'tank_height', 'lid', 'dp', &
    'gravity', 'block_x0', 'block_x1', 'block_y0', 'block_y1', &
    'block_phase', 'gate', 'gate_x', 'mirror_bed', 'rho0', 'nu', &
    'name', 'h_factor', 'sound_speed', 'c_factor', 'alpha', &
    'tensile', 'sph_form', 'xsph', 'xsph_eps', 'shepard_every', 'density_filter', &
    'wall_viscosity', 'wall_k', 'wall_beta', 'wall_phi0', 'wall_h_factor', &
    'wall_force', 'wall_offset', 'cfl', 'force_cfl', 'settle_steps', 'settle_damping', &
    'settle_damping_start', 'settle_ke_tol', 't_end', 't_end_star', 'snapshot_dt', &
    'series_every', 'stop_at_wall', 'stop_ke_below', 'max_steps', 'progress_seconds', &
    'checkpoint_every', 'checkpoint_seconds', 'inject_nan_step', 'inject_escape_step']
  character(len=1), parameter :: ktype(nkeys) = [character(len=1) :: &
    's', 'r', 'r', 'l', 'r', 'r', 'r', 'r', 'r', 'r', 'i', 'l', &
    'r', 'l', 'r', 'r', 's', 'r', 'r', 'r', 'r', 'l', 's', 'l', 'r', 'i', &
    's', 'l', 'r', 'r', 'r', 'r', 's', 'r', 'r', 'r', 'i', 'r', 'r', &
    'r', 'r', 'r', 'r', 'i', 'l', 'r', 'i', 'r', 'i', 'r', 'i', 'i']
  integer, parameter :: kmax(nkeys) = [ &
    1, 1, 1, 1, 1, 1, 32, 32, 32, 32, 32, 1, 1, 1, 4, 4, 4, &
    1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, &
    1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1]
  character(len=11), parameter :: block_keys(5) = [character(len=11) :: 'block_x0', 'block_x1', &
    'block_y0', 'block_y1', 'block_phase']
  character(len=8), parameter :: groups(4) = [character(len=8) :: 'scene', 'phases', 'numerics', 'run']

contains

  !> The key table as text, one "group key type most_values" line per key.
  function key_table_text() result(t)
    character(len=:), allocatable :: t
    integer :: k
    character(len=96) :: line
    t = ''
    do k = 1, nkeys
      write(line, '(a,1x,a,1x,a,1x,i0)') trim(kgroup(k)), trim(kname(k)), ktype(k), kmax(k)
      t = t // trim(line) // new_line('a')
    end do
  end function key_table_text

  !> Check the text of a namelist file; problems are appended to errs, one per line.
  subroutine check_namelist_text(path, text, errs)
    character(len=*), intent(in) :: path, text
    character(len=:), allocatable, intent(inout) :: errs
    character(len=:), allocatable :: clean, gname, body
    integer :: i, n, gstart, gend, ngroups, c
    logical :: seen(4)

    n = len(text)
    if (n == 0 .or. len_trim(text) == 0) then
      call add('the file is empty (expected namelist groups &scene, &phases, &numerics, &run)')
      return
    end if
    do i = 1, n
      c = iachar(text(i:i))
      if ((c < 32 .and. c /= 9 .and. c /= 10 .and. c /= 13) .or. c > 126) then
        call add('not a namelist text file (binary or non-ASCII data at byte ' // itoa(i) // ')')
        return
      end if
    end do
    clean = strip_comments(text)
    seen = .false.
    ngroups = 0
    i = 1
    do
      gstart = next_group(clean, i)
      if (gstart == 0) exit
      ! the group name: letters after '&'
      gend = gstart + 1
      do while (gend <= len(clean))
        if (.not. is_name_char(clean(gend:gend))) exit
        gend = gend + 1
      end do
      gname = lower(clean(gstart + 1:gend - 1))
      ! the body: up to the closing '/' outside quotes
      i = closing_slash(clean, gend)
      if (i == 0) then
        call add('namelist group &' // gname // ' is not closed with "/" (truncated file?)')
        return
      end if
      body = clean(gend:i - 1)
      i = i + 1
      ngroups = ngroups + 1
      c = findloc_group(gname)
      if (c == 0) then
        call add('unknown namelist group &' // gname // nearest(gname, groups))
        cycle
      end if
      if (seen(c)) call add('namelist group &' // gname // ' is given twice')
      seen(c) = .true.
      call check_body(gname, body)
    end do
    if (ngroups == 0) call add('no namelist group found (expected &scene ... /, &phases ... /)')

  contains

    subroutine add(line)
      character(len=*), intent(in) :: line
      if (len(errs) > 0) errs = errs // new_line('a')
      errs = errs // trim(path) // ': ' // line
    end subroutine add

    !> The key = value items of one group.
    subroutine check_body(g, b)
      character(len=*), intent(in) :: g, b
      integer :: p, ks, ke, vs, k, nval, nvs, cnt(nkeys), given(nkeys), nb(5), q
      character(len=:), allocatable :: key, vals
      logical :: indexed
      cnt = 0
      given = 0
      p = 1
      do
        call next_item(b, p, ks, ke, indexed, vs)
        if (ks == 0) exit
        key = lower(b(ks:ke))
        ! the values run to the start of the next item
        q = vs
        call next_item(b, q, k, nval, indexed, nvs)   ! only k (where the next item starts) is used
        if (k == 0) then
          vals = b(vs:)
        else
          vals = b(vs:k - 1)
        end if
        p = vs
        k = key_index(g, key)
        if (k == 0) then
          call add('&' // g // ': unknown key "' // key // '"' // nearest_key(g, key))
          cycle
        end if
        cnt(k) = cnt(k) + 1
        if (cnt(k) == 2) call add('&' // g // ' ' // key // ' is given twice')
        given(k) = given(k) + count_values(vals)
        call check_values(g, k, vals)
      end do
      if (g == 'scene') then
        do q = 1, 5
          nb(q) = given(key_index('scene', block_keys(q)))
        end do
        if (any(nb /= nb(1))) call add('&scene: block_x0, block_x1, block_y0, block_y1 and block_phase have ' // &
          itoa(nb(1)) // ', ' // itoa(nb(2)) // ', ' // itoa(nb(3)) // ', ' // itoa(nb(4)) // ' and ' // &
          itoa(nb(5)) // ' values: one per block in each')
      end if
    end subroutine check_body

    subroutine check_values(g, k, vals)
      character(len=*), intent(in) :: g, vals
      integer, intent(in) :: k
      integer :: nv, i0, i1, ios, iv
      double precision :: rv
      character(len=:), allocatable :: tok
      character(len=16) :: what
      nv = count_values(vals)
      if (nv == 0) then
        call add('&' // g // ' ' // trim(kname(k)) // ' has no value')
        return
      end if
      if (nv > kmax(k)) then
        if (kmax(k) == 1) then
          call add('&' // g // ' ' // trim(kname(k)) // ' takes one value, got ' // itoa(nv))
        else
          call add('&' // g // ' ' // trim(kname(k)) // ': array of the wrong length: ' // itoa(nv) // &
            ' values, at most ' // itoa(kmax(k)))
        end if
      end if
      i0 = 1
      do
        call next_token(vals, i0, i1)
        if (i1 == 0) exit
        tok = vals(i0:i1)
        i0 = i1 + 1
        if (index(tok, '*') > 0 .and. tok(1:1) /= '"' .and. tok(1:1) /= "'") tok = tok(index(tok, '*') + 1:)
        if (len(tok) == 0) cycle
        ios = 0
        select case (ktype(k))
        case ('r')
          what = 'a real number'
          if (verify(lower(tok), '0123456789+-.ed') /= 0) then
            ios = 1
          else
            read(tok, *, iostat=ios) rv
          end if
        case ('i')
          what = 'an integer'
          if (verify(tok, '0123456789+-') /= 0) then
            ios = 1
          else
            read(tok, *, iostat=ios) iv
          end if
        case ('l')
          what = 'a logical'
          select case (lower(tok))
          case ('.true.', '.false.', 't', 'f', '.t.', '.f.')
          case default
            ios = 1
          end select
        case ('s')
          what = 'a quoted string'
          if (.not. (tok(1:1) == '"' .or. tok(1:1) == "'")) ios = 1
        end select
        if (ios /= 0) then
          call add('&' // g // ' ' // trim(kname(k)) // ' = ' // tok // ': expected ' // trim(what))
          return
        end if
      end do
    end subroutine check_values

  end subroutine check_namelist_text

  !> Values in a value list (commas and blanks separate; r*v counts r).
  integer function count_values(vals)
    character(len=*), intent(in) :: vals
    integer :: i0, i1, r, ios, st
    count_values = 0
    i0 = 1
    do
      call next_token(vals, i0, i1)
      if (i1 == 0) exit
      st = index(vals(i0:i1), '*')
      r = 1
      if (st > 1 .and. vals(i0:i0) /= '"' .and. vals(i0:i0) /= "'") then
        read(vals(i0:i0 + st - 2), *, iostat=ios) r
        if (ios /= 0) r = 1
      end if
      count_values = count_values + max(r, 1)
      i0 = i1 + 1
    end do
  end function count_values

  !> The next token of a value list from position i0: [i0, i1]; i1 = 0 at the end.
  subroutine next_token(s, i0, i1)
    character(len=*), intent(in) :: s
    integer, intent(inout) :: i0
    integer, intent(out) :: i1
    character(len=1) :: q
    i1 = 0
    do while (i0 <= len(s))
      if (index(', ' // achar(9) // achar(10) // achar(13), s(i0:i0)) == 0) exit
      i0 = i0 + 1
    end do
    if (i0 > len(s)) return
    if (s(i0:i0) == '"' .or. s(i0:i0) == "'") then
      q = s(i0:i0)
      i1 = i0 + 1
      do while (i1 <= len(s))
        if (s(i1:i1) == q) exit
        i1 = i1 + 1
      end do
      i1 = min(i1, len(s))
      return
    end if
    i1 = i0
    do while (i1 < len(s))
      if (index(', ' // achar(9) // achar(10) // achar(13), s(i1 + 1:i1 + 1)) > 0) exit
      i1 = i1 + 1
    end do
  end subroutine next_token

  !> Find the next "name [ (index) ] =" item at or after p: the name is
  !> [ks, ke], the values start at vs.  ks = 0 when there is none.
  subroutine next_item(b, p, ks, ke, indexed, vs)
    character(len=*), intent(in) :: b
    integer, intent(in) :: p
    integer, intent(out) :: ks, ke, vs
    logical, intent(out) :: indexed
    integer :: i, j
    character(len=1) :: q
    ks = 0; ke = 0; vs = 0
    indexed = .false.
    i = p
    do while (i <= len(b))
      if (b(i:i) == '"' .or. b(i:i) == "'") then   ! skip strings
        q = b(i:i)
        i = i + 1
        do while (i <= len(b))
          if (b(i:i) == q) exit
          i = i + 1
        end do
        i = i + 1
        cycle
      end if
      if (is_name_start(b(i:i)) .and. (i == 1 .or. .not. is_name_char(b(max(i - 1, 1):max(i - 1, 1))))) then
        j = i
        do while (j < len(b))
          if (.not. is_name_char(b(j + 1:j + 1))) exit
          j = j + 1
        end do
        ke = j
        j = j + 1
        do while (j <= len(b))
          if (b(j:j) /= ' ' .and. b(j:j) /= achar(9)) exit
          j = j + 1
        end do
        if (j <= len(b)) then
          if (b(j:j) == '(') then
            indexed = .true.
            j = index(b(j:), ')') + j
            if (j == 0) j = len(b) + 1
            do while (j <= len(b))
              if (b(j:j) /= ' ') exit
              j = j + 1
            end do
          end if
        end if
        if (j <= len(b)) then
          if (b(j:j) == '=') then
            ks = i
            vs = j + 1
            return
          end if
        end if
        i = ke + 1
        cycle
      end if
      i = i + 1
    end do
  end subroutine next_item

  !> Remove "!" comments outside quotes.
  function strip_comments(t) result(c)
    character(len=*), intent(in) :: t
    character(len=:), allocatable :: c
    integer :: i
    logical :: in_q, skipping
    character(len=1) :: q
    c = t
    in_q = .false.
    skipping = .false.
    q = ' '
    do i = 1, len(c)
      if (skipping) then
        if (c(i:i) == achar(10)) then
          skipping = .false.
        else
          c(i:i) = ' '
        end if
        cycle
      end if
      if (in_q) then
        if (c(i:i) == q) in_q = .false.
      else if (c(i:i) == '"' .or. c(i:i) == "'") then
        in_q = .true.
        q = c(i:i)
      else if (c(i:i) == '!') then
        skipping = .true.
        c(i:i) = ' '
      end if
    end do
  end function strip_comments

  integer function next_group(c, from)
    character(len=*), intent(in) :: c
    integer, intent(in) :: from
    integer :: i
    next_group = 0
    do i = from, len(c) - 1
      if (c(i:i) == '&' .or. c(i:i) == '$') then
        if (is_name_start(c(i + 1:i + 1))) then
          next_group = i
          return
        end if
      end if
    end do
  end function next_group

  !> The position of the '/' (or '&end') closing a group, outside quotes; 0 if none.
  integer function closing_slash(c, from)
    character(len=*), intent(in) :: c
    integer, intent(in) :: from
    integer :: i
    logical :: in_q
    character(len=1) :: q
    closing_slash = 0
    in_q = .false.
    q = ' '
    do i = from, len(c)
      if (in_q) then
        if (c(i:i) == q) in_q = .false.
      else if (c(i:i) == '"' .or. c(i:i) == "'") then
        in_q = .true.
        q = c(i:i)
      else if (c(i:i) == '/') then
        closing_slash = i
        return
      else if (c(i:i) == '&' .or. c(i:i) == '$') then
        if (i + 3 <= len(c)) then
          if (lower(c(i + 1:i + 3)) == 'end') then
            closing_slash = i
            return
          end if
        end if
        return   ! a new group starts before this one is closed
      end if
    end do
  end function closing_slash

  integer function findloc_group(g)
    character(len=*), intent(in) :: g
    integer :: k
    findloc_group = 0
    do k = 1, size(groups)
      if (trim(groups(k)) == g) findloc_group = k
    end do
  end function findloc_group

  integer function key_index(g, key)
    character(len=*), intent(in) :: g, key
    integer :: k
    key_index = 0
    do k = 1, nkeys
      if (trim(kgroup(k)) == g .and. trim(kname(k)) == key) key_index = k
    end do
  end function key_index

  !> ", did you mean "x"?" for the nearest valid key of the group (edit distance <= 3).
  function nearest_key(g, key) result(s)
    character(len=*), intent(in) :: g, key
    character(len=:), allocatable :: s
    integer :: k, d, best, bestk
    best = huge(1)
    bestk = 0
    do k = 1, nkeys
      if (trim(kgroup(k)) /= g) cycle
      d = edit_distance(key, trim(kname(k)))
      if (d < best) then
        best = d
        bestk = k
      end if
    end do
    s = ''
    if (bestk > 0 .and. best <= 3) s = ' (did you mean "' // trim(kname(bestk)) // '"?)'
    if (bestk > 0 .and. best > 3) s = ' (see docs: sph2d --keys lists every key)'
  end function nearest_key

  function nearest(word, list) result(s)
    character(len=*), intent(in) :: word
    character(len=*), intent(in) :: list(:)
    character(len=:), allocatable :: s
    integer :: k, d, best, bestk
    best = huge(1)
    bestk = 1
    do k = 1, size(list)
      d = edit_distance(word, trim(list(k)))
      if (d < best) then
        best = d
        bestk = k
      end if
    end do
    s = ': allowed &scene, &phases, &numerics, &run'
    if (best <= 3) s = ' (did you mean &' // trim(list(bestk)) // '?)'
  end function nearest

  !> Levenshtein distance.
  pure integer function edit_distance(a, b)
    character(len=*), intent(in) :: a, b
    integer :: d(0:len(a), 0:len(b)), i, j
    do i = 0, len(a)
      d(i, 0) = i
    end do
    do j = 0, len(b)
      d(0, j) = j
    end do
    do j = 1, len(b)
      do i = 1, len(a)
        d(i, j) = min(d(i - 1, j) + 1, d(i, j - 1) + 1, d(i - 1, j - 1) + merge(0, 1, a(i:i) == b(j:j)))
      end do
    end do
    edit_distance = d(len(a), len(b))
  end function edit_distance

  pure logical function is_name_start(ch)
    character(len=1), intent(in) :: ch
    is_name_start = (ch >= 'a' .and. ch <= 'z') .or. (ch >= 'A' .and. ch <= 'Z')
  end function is_name_start

  pure logical function is_name_char(ch)
    character(len=1), intent(in) :: ch
    is_name_char = is_name_start(ch) .or. (ch >= '0' .and. ch <= '9') .or. ch == '_'
  end function is_name_char

  pure function lower(s) result(r)
    character(len=*), intent(in) :: s
    character(len=len(s)) :: r
    integer :: i
    r = s
    do i = 1, len(s)
      if (s(i:i) >= 'A' .and. s(i:i) <= 'Z') r(i:i) = achar(iachar(s(i:i)) + 32)
    end do
  end function lower

  function itoa(i) result(s)
    integer, intent(in) :: i
    character(len=:), allocatable :: s
    character(len=16) :: b
    write(b, '(i0)') i
    s = trim(b)
  end function itoa

end module sph_nml_check
