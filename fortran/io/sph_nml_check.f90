!> The namelist reader's first half: the text of a case file is scanned and
!> parsed here, key by key against the key table (sph_keys), so that every
!> problem is reported by name before any work: text that is not a namelist
!> (binary, empty, a group not closed), unknown groups and keys (with the
!> nearest valid key), a key given twice, a value of the wrong type, outside
!> its range or not one of its choices (NaN and +-Inf included), too many
!> values for an array, block arrays of different lengths, a required key or
!> group missing.  The values end in a key_store_t, from which the reader
!> (sph_namelist) takes each key, with the table's default where it was not
!> given.  Fortran's own namelist read is not used: its semantics for the
!> forms accepted here (scalars, arrays, r*v repeats, name(i) = ... from
!> index i, quoted strings, .true./.false./T/F) are reproduced, and a real
!> value is converted by the same list-directed read.
module sph_nml_check
  use sph_kinds, only: dp, i8
  use sph_keys, only: keys, nkeys, groups, group_required, key_index, key_range_text, max_values, value_len, &
    preset_value
  implicit none
  private
  public :: check_namelist_text, key_store_t
  public :: key_given, real_value, array_values, int_value, int8_value, logical_value
  public :: string_value, string_values, same_values

  !> The values given in a case file, per key of the table: n(k) is the
  !> highest position given (0: not given), v(i, k) the value's text ('' where
  !> position i was not given).
  type :: key_store_t
    integer :: n(nkeys) = 0
    logical :: mentioned(nkeys) = .false.   !< named in the file (even with a refused value)
    character(len=value_len), allocatable :: v(:, :)
  end type key_store_t

  character(len=11), parameter :: block_keys(5) = [character(len=11) :: 'block_x0', 'block_x1', &
    'block_y0', 'block_y1', 'block_phase']

contains

  !> Check and parse the text of a namelist file into store; problems are
  !> appended to errs, one per line, each naming the file, group and key.
  subroutine check_namelist_text(path, text, errs, store)
    character(len=*), intent(in) :: path, text
    character(len=:), allocatable, intent(inout) :: errs
    type(key_store_t), intent(out) :: store
    character(len=:), allocatable :: clean, gname, body
    integer :: i, n, gstart, gend, ngroups, c, k
    logical :: seen(size(groups))

    allocate(store%v(max_values, nkeys))
    store%v = ''
    store%n = 0
    store%mentioned = .false.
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
        call add('unknown namelist group &' // gname // nearest_group(gname, groups))
        cycle
      end if
      if (seen(c)) call add('namelist group &' // gname // ' is given twice')
      seen(c) = .true.
      call check_body(gname, body)
    end do
    if (ngroups == 0) then
      call add('no namelist group found (expected &scene ... /, &phases ... /)')
      return
    end if
    do c = 1, size(groups)
      if (group_required(c) .and. .not. seen(c)) call add('namelist group &' // trim(groups(c)) // ' is missing')
    end do
    ! required keys of the groups given (the block arrays are checked as blocks)
    do k = 1, nkeys
      if (.not. keys(k)%required .or. store%mentioned(k)) cycle
      if (.not. seen(findloc_group(trim(keys(k)%group)))) cycle
      if (any(block_keys == keys(k)%name)) cycle
      call add('&' // trim(keys(k)%group) // ' ' // trim(keys(k)%name) // ' must be given' // unit_note(k))
    end do
    call apply_preset(store)

  contains

    subroutine add(line)
      character(len=*), intent(in) :: line
      if (len(errs) > 0) errs = errs // new_line('a')
      errs = errs // trim(path) // ': ' // line
    end subroutine add

    !> The key = value items of one group.
    subroutine check_body(g, b)
      character(len=*), intent(in) :: g, b
      integer :: p, ks, ke, vs, k, nval, nvs, cnt(nkeys), nb(5), q, first
      character(len=:), allocatable :: key, vals
      logical :: indexed, has_index
      cnt = 0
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
        ! name(i) = ... or name(i:j) = ...: the values start at position i
        first = 1
        has_index = index(b(ke + 1:vs - 1), '(') > 0
        if (has_index) first = index_of(b(ke + 1:vs - 2))
        p = vs
        k = key_index(g, key)
        if (k == 0) then
          call add('&' // g // ': unknown key "' // key // '"' // nearest_key(g, key))
          cycle
        end if
        ! (name(i) = ... may complete a list: only the plain form counts as a repeat)
        if (.not. has_index) cnt(k) = cnt(k) + 1
        store%mentioned(k) = .true.
        if (cnt(k) == 2 .and. .not. has_index) call add('&' // g // ' ' // key // ' is given twice')
        if (first < 1 .or. first > keys(k)%count) then
          call add('&' // g // ' ' // key // ': index ' // itoa(first) // ' is outside 1 to ' // itoa(keys(k)%count))
          cycle
        end if
        call check_values(g, k, vals, first)
      end do
      if (g == 'scene') then
        do q = 1, 5
          nb(q) = store%n(key_index('scene', block_keys(q)))
        end do
        if (any(nb /= nb(1))) then
          call add('&scene: block_x0, block_x1, block_y0, block_y1 and block_phase have ' // &
            itoa(nb(1)) // ', ' // itoa(nb(2)) // ', ' // itoa(nb(3)) // ', ' // itoa(nb(4)) // ' and ' // &
            itoa(nb(5)) // ' values: one per block in each')
        else if (nb(1) == 0) then
          call add('&scene block_x0: the scene has no fluid block')
        end if
      end if
    end subroutine check_body

    !> The values of key k from position first: type, count, range, into the store.
    subroutine check_values(g, k, vals, first)
      character(len=*), intent(in) :: g, vals
      integer, intent(in) :: k, first
      integer :: nv, i0, i1, ios, pos, rep, st, r
      integer(i8) :: iv
      real(dp) :: rv
      character(len=:), allocatable :: tok, name
      character(len=16) :: what
      nv = count_values(vals)
      name = trim(keys(k)%name)
      if (nv == 0) then
        call add('&' // g // ' ' // name // ' has no value')
        return
      end if
      if (first - 1 + nv > keys(k)%count) then
        if (keys(k)%count == 1) then
          call add('&' // g // ' ' // name // ' takes one value, got ' // itoa(nv))
        else
          call add('&' // g // ' ' // name // ': array of the wrong length: ' // itoa(first - 1 + nv) // &
            ' values, at most ' // itoa(keys(k)%count))
        end if
      end if
      pos = first - 1
      i0 = 1
      do
        call next_token(vals, i0, i1)
        if (i1 == 0) exit
        tok = vals(i0:i1)
        i0 = i1 + 1
        ! r*v: r copies of v; r* alone: r positions left as they are
        rep = 1
        st = index(tok, '*')
        if (st > 0 .and. tok(1:1) /= '"' .and. tok(1:1) /= "'") then
          read(tok(1:st - 1), *, iostat=ios) r
          if (ios == 0 .and. r >= 1) rep = r
          tok = tok(st + 1:)
        end if
        if (len(tok) == 0) then
          pos = pos + rep
          cycle
        end if
        ios = 0
        select case (keys(k)%kind)
        case ('r')
          what = 'a real number'
          if (verify(lower(tok), '0123456789+-.ed') /= 0 .or. verify(lower(tok), '+-.ed') == 0) then
            ios = 1
          else
            read(tok, *, iostat=ios) rv
          end if
        case ('i')
          what = 'an integer'
          if (verify(tok, '0123456789+-') /= 0 .or. verify(tok, '+-') == 0) then
            ios = 1
          else
            read(tok, *, iostat=ios) iv
          end if
          rv = real(iv, dp)
        case ('l')
          what = 'a logical'
          select case (lower(tok))
          case ('.true.', '.false.', 't', 'f', '.t.', '.f.', '.t', '.f')
          case default
            ios = 1
          end select
        case ('s')
          what = 'a quoted string'
          if (.not. (tok(1:1) == '"' .or. tok(1:1) == "'")) ios = 1
        end select
        if (ios /= 0) then
          call add('&' // g // ' ' // key_at(name, pos + 1, keys(k)%count) // ' = ' // tok // ': expected ' // &
                   trim(what))
          return
        end if
        if (keys(k)%kind == 'r' .or. keys(k)%kind == 'i') then
          if (.not. in_range(k, rv)) then
            call add('&' // g // ' ' // key_at(name, pos + 1, keys(k)%count) // ' = ' // tok // ': allowed ' // &
                     key_range_text(k) // unit_note(k))
            return
          end if
        else if (keys(k)%kind == 's' .and. len_trim(keys(k)%choices) > 0) then
          if (.not. is_choice(k, unquote(tok))) then
            call add('&' // g // ' ' // key_at(name, pos + 1, keys(k)%count) // ' = "' // unquote(tok) // &
                     '": allowed ' // quoted_choices(k))
            return
          end if
        end if
        do r = 1, rep
          pos = pos + 1
          if (pos <= keys(k)%count) store%v(pos, k) = tok
        end do
      end do
      store%n(k) = max(store%n(k), min(pos, keys(k)%count))
    end subroutine check_values

  end subroutine check_namelist_text

  !> "name" for a scalar, "name(i)" for an array element.
  function key_at(name, i, count) result(s)
    character(len=*), intent(in) :: name
    integer, intent(in) :: i, count
    character(len=:), allocatable :: s
    if (count == 1) then
      s = name
    else
      s = name // '(' // itoa(i) // ')'
    end if
  end function key_at

  !> " (unit)" or ''.
  function unit_note(k) result(s)
    integer, intent(in) :: k
    character(len=:), allocatable :: s
    s = ''
    if (len_trim(keys(k)%unit) > 0) s = ' (' // trim(keys(k)%unit) // ')'
  end function unit_note

  !> x within key k's range (false for NaN and for an infinity outside it).
  pure logical function in_range(k, x)
    integer, intent(in) :: k
    real(dp), intent(in) :: x
    if (keys(k)%lo_end == '[') then
      in_range = x >= keys(k)%lo
    else
      in_range = x > keys(k)%lo
    end if
    if (keys(k)%hi_end == ']') then
      in_range = in_range .and. x <= keys(k)%hi
    else
      in_range = in_range .and. x < keys(k)%hi
    end if
  end function in_range

  logical function is_choice(k, s)
    integer, intent(in) :: k
    character(len=*), intent(in) :: s
    is_choice = index('|' // trim(keys(k)%choices) // '|', '|' // trim(adjustl(s)) // '|') > 0 &
      .and. len_trim(s) > 0
  end function is_choice

  !> '"a" or "b"' (or '"a", "b" or "c"') of key k's choices.
  function quoted_choices(k) result(s)
    integer, intent(in) :: k
    character(len=:), allocatable :: s, c
    integer :: i, j, nc
    c = trim(keys(k)%choices) // '|'
    nc = count([(c(i:i) == '|', i = 1, len(c))])
    s = ''
    j = 0
    do i = 1, nc
      if (i > 1 .and. i < nc) s = s // ', '
      if (i > 1 .and. i == nc) s = s // ' or '
      s = s // '"' // c(j + 1:j + index(c(j + 1:), '|') - 1) // '"'
      j = j + index(c(j + 1:), '|')
    end do
  end function quoted_choices

  !> The text of a quoted string token without its quotes (doubled quotes undone).
  function unquote(tok) result(s)
    character(len=*), intent(in) :: tok
    character(len=:), allocatable :: s
    character(len=1) :: q
    integer :: i
    s = ''
    if (len(tok) == 0) return
    q = tok(1:1)
    if (q /= '"' .and. q /= "'") then
      s = tok
      return
    end if
    i = 2
    do while (i <= len(tok))
      if (tok(i:i) == q) then
        if (i < len(tok)) then
          if (tok(i + 1:i + 1) == q) then
            s = s // q
            i = i + 2
            cycle
          end if
        end if
        exit
      end if
      s = s // tok(i:i)
      i = i + 1
    end do
  end function unquote

  !> The first index of "(i)" or "(i:j)"; 0 when it is not a number.
  integer function index_of(s)
    character(len=*), intent(in) :: s
    integer :: a, b, ios
    a = index(s, '(')
    b = scan(s, ':)')
    index_of = 0
    if (a == 0 .or. b <= a + 1) return
    read(s(a + 1:b - 1), *, iostat=ios) index_of
    if (ios /= 0) index_of = 0
  end function index_of

  !> The formulation preset (&numerics formulation): its values for the keys
  !> not given, so that text_of and every value reader see them as defaults.
  subroutine apply_preset(store)
    type(key_store_t), intent(inout) :: store
    character(len=:), allocatable :: f, v
    integer :: k
    k = key_index('numerics', 'formulation')
    f = unquote(text_of(store, k, 1))
    do k = 1, nkeys
      if (store%n(k) > 0) cycle
      v = preset_value(f, k)
      if (len(v) > 0) store%v(1, k) = v
    end do
  end subroutine apply_preset

  ! ---- the store's values, with the table's default where not given ----

  !> Does key k hold the same values in two stores (defaults filled in; reals and
  !> integers compared as numbers, logicals by meaning, strings without quotes)?
  logical function same_values(a, b, k)
    type(key_store_t), intent(in) :: a, b
    integer, intent(in) :: k
    integer :: i, ios1, ios2
    real(dp) :: ra, rb
    character(len=:), allocatable :: sa, sb
    same_values = a%n(k) == b%n(k)
    do i = 1, keys(k)%count
      if (.not. same_values) return
      sa = text_of(a, k, i)
      sb = text_of(b, k, i)
      select case (keys(k)%kind)
      case ('r', 'i')
        ios1 = 1; ios2 = 1
        if (len(sa) > 0) read(sa, *, iostat=ios1) ra
        if (len(sb) > 0) read(sb, *, iostat=ios2) rb
        if (ios1 == 0 .and. ios2 == 0) then
          same_values = ra == rb
        else
          same_values = len(sa) == 0 .and. len(sb) == 0
        end if
      case ('l')
        same_values = is_true(sa) .eqv. is_true(sb)
      case default
        same_values = unquote(sa) == unquote(sb)
      end select
    end do
  end function same_values

  logical function key_given(store, g, name)
    type(key_store_t), intent(in) :: store
    character(len=*), intent(in) :: g, name
    key_given = store%n(row(g, name)) > 0
  end function key_given

  !> The row of a key the code asks for (a missing row is a programming error).
  integer function row(g, name)
    character(len=*), intent(in) :: g, name
    row = key_index(g, name)
    if (row == 0) error stop 'sph_nml_check: no key ' // g // ' ' // name // ' in the key table'
  end function row

  !> The text of position i of a key: given, else the default ('' if none).
  function text_of(store, k, i) result(s)
    type(key_store_t), intent(in) :: store
    integer, intent(in) :: k, i
    character(len=:), allocatable :: s
    s = trim(store%v(i, k))
    if (len(s) == 0) s = trim(keys(k)%default)
  end function text_of

  real(dp) function real_value(store, g, name, fallback)
    type(key_store_t), intent(in) :: store
    character(len=*), intent(in) :: g, name
    real(dp), intent(in) :: fallback   !< when neither given nor defaulted
    real(dp) :: a(1)
    integer :: n
    a = fallback
    call array_values(store, g, name, a, n)
    real_value = a(1)
  end function real_value

  !> Positions given or defaulted are set (reals or integers); the others keep a's
  !> value.  n: positions given.
  subroutine array_values(store, g, name, a, n)
    type(key_store_t), intent(in) :: store
    character(len=*), intent(in) :: g, name
    class(*), intent(inout) :: a(:)
    integer, intent(out) :: n
    integer :: k, i, ios
    character(len=:), allocatable :: s
    k = row(g, name)
    n = store%n(k)
    do i = 1, size(a)
      s = text_of(store, k, i)
      if (len(s) == 0) cycle
      select type (a)
      type is (real(dp))
        read(s, *, iostat=ios) a(i)
      type is (integer)
        read(s, *, iostat=ios) a(i)
      end select
    end do
  end subroutine array_values

  integer function int_value(store, g, name, fallback)
    type(key_store_t), intent(in) :: store
    character(len=*), intent(in) :: g, name
    integer, intent(in) :: fallback
    int_value = int(int8_value(store, g, name, int(fallback, i8)))
  end function int_value

  integer(i8) function int8_value(store, g, name, fallback)
    type(key_store_t), intent(in) :: store
    character(len=*), intent(in) :: g, name
    integer(i8), intent(in) :: fallback
    character(len=:), allocatable :: s
    integer :: ios
    int8_value = fallback
    s = text_of(store, row(g, name), 1)
    if (len(s) > 0) read(s, *, iostat=ios) int8_value
  end function int8_value

  logical function logical_value(store, g, name)
    type(key_store_t), intent(in) :: store
    character(len=*), intent(in) :: g, name
    logical_value = is_true(text_of(store, row(g, name), 1))
  end function logical_value

  !> A namelist logical's text (accepted forms: see check_values) is true.
  pure logical function is_true(s)
    character(len=*), intent(in) :: s
    is_true = any(lower(s) == [character(len=6) :: '.true.', 't', '.t.', '.t'])
  end function is_true

  function string_value(store, g, name) result(s)
    type(key_store_t), intent(in) :: store
    character(len=*), intent(in) :: g, name
    character(len=:), allocatable :: s
    s = unquote(text_of(store, row(g, name), 1))
  end function string_value

  subroutine string_values(store, g, name, a, n)
    type(key_store_t), intent(in) :: store
    character(len=*), intent(in) :: g, name
    character(len=*), intent(inout) :: a(:)
    integer, intent(out) :: n
    integer :: k, i
    k = row(g, name)
    n = store%n(k)
    do i = 1, size(a)
      a(i) = unquote(text_of(store, k, i))
    end do
  end subroutine string_values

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
        if (s(i1:i1) == q) then
          if (i1 == len(s)) exit
          if (s(i1 + 1:i1 + 1) /= q) exit
          i1 = i1 + 1   ! a doubled quote stands for one
        end if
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

  !> ", did you mean "x"?" for the nearest valid key of the group (edit distance <= 3).
  function nearest_key(g, key) result(s)
    character(len=*), intent(in) :: g, key
    character(len=:), allocatable :: s
    integer :: k, d, best, bestk
    ! a key of another group: say where it belongs
    do k = 1, nkeys
      if (trim(keys(k)%name) == key .and. trim(keys(k)%group) /= g) then
        s = ' (it belongs in &' // trim(keys(k)%group) // ')'
        return
      end if
    end do
    best = huge(1)
    bestk = 0
    do k = 1, nkeys
      if (trim(keys(k)%group) /= g) cycle
      d = edit_distance(key, trim(keys(k)%name))
      if (d < best) then
        best = d
        bestk = k
      end if
    end do
    s = ''
    if (bestk > 0 .and. best <= 3) s = ' (did you mean "' // trim(keys(bestk)%name) // '"?)'
    if (bestk > 0 .and. best > 3) s = ' (see docs: sph2d --keys lists every key)'
  end function nearest_key

  function nearest_group(word, list) result(s)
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
  end function nearest_group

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
