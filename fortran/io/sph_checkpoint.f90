!> Checkpoints: the whole state a run needs to continue bit for bit, written
!> atomically (temporary file, flush, rename), so a kill at any moment leaves
!> either the old or the new checkpoint whole.  Format (stream, native
!> little-endian): magic 'SPH2DCKP', version, sizes, clock, output counters,
!> the case text (a resume must use the same case), every per-particle array
!> that carries state from one step to the next, the boundary, the neighbour
!> list's flag and radius and (when built) its build positions, so the
!> resumed run rebuilds the same list (version 2), the wall guard's count (version 3), trailer 'CKPTEND1'.
module sph_checkpoint
  use, intrinsic :: iso_fortran_env, only: int32, int64
  use sph_kinds, only: dp, i8, msg_len
  use sph_state, only: sph_state_t, state_allocate, nreal_fields, nint_fields, real_fields, int_fields, &
    real_field, int_field
  use sph_output, only: run_info_t, check_file_size
  use sph_sys, only: rename_file
  implicit none
  private
  public :: write_checkpoint, read_checkpoint, checkpoint_name, extend_name

  integer(int32), parameter :: ckpt_version = 4   ! 4: the density diffusion's weights (dweight) carried
  character(len=*), parameter :: checkpoint_name = 'checkpoint.bin'
  !> the state just before a run's last step (the one t_end clips), kept after
  !> the run so that it can be extended to a later t_end (sph2d --extend)
  character(len=*), parameter :: extend_name = 'extend.bin'

contains

  subroutine write_checkpoint(outdir, st, info, snap_idx, next_snap, series_bytes, case_text, stat, msg, name)
    character(len=*), intent(in) :: outdir, case_text
    character(len=*), intent(in), optional :: name   !< file name (default checkpoint.bin)
    type(sph_state_t), intent(in), target :: st
    type(run_info_t), intent(in) :: info
    integer, intent(in) :: snap_idx
    real(dp), intent(in) :: next_snap
    integer(i8), intent(in) :: series_bytes
    integer, intent(out) :: stat
    character(len=msg_len), intent(out) :: msg
    character(len=:), allocatable :: final, tmp
    character(len=256) :: iom
    integer :: u, k
    integer(i8) :: pos
    msg = ''
    final = trim(outdir) // '/' // checkpoint_name
    if (present(name)) final = trim(outdir) // '/' // name
    tmp = final // '.tmp'
    open(newunit=u, file=tmp, access='stream', form='unformatted', status='replace', action='write', &
         iostat=stat, iomsg=iom)
    if (stat == 0) write(u, iostat=stat, iomsg=iom) 'SPH2DCKP', ckpt_version, int(st%n, int32), &
      int(st%nb, int32), int(size(st%xb), int32), int(len(case_text), int64), case_text, &
      st%step, st%settle_step, merge(1_int32, 0_int32, st%settling), st%t, st%dt, &
      int(snap_idx, int32), next_snap, series_bytes, &
      info%settle_steps_done, info%settle_ke, info%wall_settle, info%wall_run, info%wall_output, &
      st%t_grid, st%t_force, st%t_density, st%t_boundary, st%t_filter, st%t_update, st%wall_crossings
    ! the per-particle arrays that carry state from step to step, in the order of the field lists
    do k = 1, nreal_fields
      if (stat == 0 .and. real_fields(k)%carried) write(u, iostat=stat, iomsg=iom) real_field(st, k)
    end do
    do k = 1, nint_fields
      if (stat == 0 .and. int_fields(k)%carried) write(u, iostat=stat, iomsg=iom) int(int_field(st, k), int32)
    end do
    if (stat == 0) write(u, iostat=stat, iomsg=iom) st%mb, st%xb, st%yb, int(st%bkind, int32), st%box, &
      merge(1_int32, 0_int32, st%nlist%built), st%nlist%radius
    ! the neighbour list's build positions, so a resumed run rebuilds the same list
    if (stat == 0 .and. st%nlist%built) write(u, iostat=stat, iomsg=iom) st%nlist%xref, st%nlist%yref
    if (stat == 0) write(u, iostat=stat, iomsg=iom) 'CKPTEND1'
    if (stat == 0) flush(u, iostat=stat, iomsg=iom)
    if (stat == 0) inquire(unit=u, pos=pos)
    if (stat == 0) close(u, iostat=stat, iomsg=iom)
    if (stat /= 0) then
      msg = tmp // ': cannot write the checkpoint: ' // trim(iom) // ' (the previous checkpoint is intact)'
      return
    end if
    call check_file_size(tmp, pos - 1_i8, stat, msg)
    if (stat /= 0) then
      msg = trim(msg) // ' (the previous checkpoint is intact)'
      return
    end if
    call rename_file(tmp, final, stat)
    if (stat /= 0) msg = final // ': cannot rename the checkpoint into place'
  end subroutine write_checkpoint

  !> Read outdir/checkpoint.bin into st (allocated here) and the counters.
  !> The case text stored must equal case_text.
  subroutine read_checkpoint(outdir, case_text, st, info, snap_idx, next_snap, series_bytes, stat, msg, name, &
                             stored_text)
    character(len=*), intent(in) :: outdir, case_text
    character(len=*), intent(in), optional :: name   !< file name (default checkpoint.bin)
    !> when present: the case text the checkpoint holds, not compared with case_text
    character(len=:), allocatable, intent(out), optional :: stored_text
    type(sph_state_t), intent(inout), target :: st
    type(run_info_t), intent(inout) :: info
    integer, intent(out) :: snap_idx
    real(dp), intent(out) :: next_snap
    integer(i8), intent(out) :: series_bytes
    integer, intent(out) :: stat
    character(len=msg_len), intent(out) :: msg
    character(len=8) :: magic, trailer
    character(len=:), allocatable :: path, text
    character(len=256) :: iom
    integer(int32) :: version, n, nb, nball, settling, sidx, built
    integer(int32), allocatable :: ivals(:), bkind(:)
    integer(int64) :: tlen
    integer :: u, k
    real(dp), pointer :: a(:)
    integer, pointer :: ia(:)
    msg = ''
    path = trim(outdir) // '/' // checkpoint_name
    if (present(name)) path = trim(outdir) // '/' // name
    open(newunit=u, file=path, access='stream', form='unformatted', status='old', action='read', &
         iostat=stat, iomsg=iom)
    if (stat /= 0) then
      msg = path // ': no checkpoint to resume from: ' // trim(iom)
      return
    end if
    read(u, iostat=stat, iomsg=iom) magic, version, n, nb, nball, tlen
    if (stat == 0 .and. (magic /= 'SPH2DCKP' .or. version /= ckpt_version .or. n < 1 .or. nb < 0 &
        .or. nball < nb .or. tlen < 0 .or. tlen > 100000000_int64)) then
      stat = 1
      write(iom, '(a,i0,a)') 'not an sph2d checkpoint of version ', ckpt_version, &
        ' (written by another version of sph2d?)'
    end if
    if (stat == 0) then
      allocate(character(len=tlen) :: text)
      read(u, iostat=stat, iomsg=iom) text
    end if
    if (stat == 0 .and. present(stored_text)) stored_text = text
    if (stat == 0 .and. text /= case_text .and. .not. present(stored_text)) then
      close(u)
      stat = 1
      msg = path // ': the checkpoint was written for another case file (the case text differs)'
      return
    end if
    if (stat == 0) then
      call state_allocate(st, int(n), int(nball))
      allocate(ivals(n), bkind(nball))
      read(u, iostat=stat, iomsg=iom) st%step, st%settle_step, settling, st%t, st%dt, sidx, next_snap, &
        series_bytes, info%settle_steps_done, info%settle_ke, info%wall_settle, info%wall_run, &
        info%wall_output, st%t_grid, st%t_force, st%t_density, st%t_boundary, st%t_filter, st%t_update, &
        st%wall_crossings
      do k = 1, nreal_fields
        if (.not. real_fields(k)%carried) cycle
        a => real_field(st, k)
        if (stat == 0) read(u, iostat=stat, iomsg=iom) a
      end do
      do k = 1, nint_fields
        if (.not. int_fields(k)%carried) cycle
        ia => int_field(st, k)
        if (stat == 0) read(u, iostat=stat, iomsg=iom) ivals
        if (stat == 0) ia = int(ivals)
      end do
      if (stat == 0) read(u, iostat=stat, iomsg=iom) st%mb, st%xb, st%yb, bkind, st%box, built, st%nlist%radius
      st%nlist%built = built == 1
      if (stat == 0 .and. st%nlist%built) then
        allocate(st%nlist%xref(n), st%nlist%yref(n))
        read(u, iostat=stat, iomsg=iom) st%nlist%xref, st%nlist%yref
      end if
      if (stat == 0) read(u, iostat=stat, iomsg=iom) trailer
    end if
    if (stat == 0 .and. trailer /= 'CKPTEND1') then
      stat = 1
      iom = 'truncated or corrupt (no trailer)'
    end if
    close(u)
    if (stat /= 0) then
      msg = path // ': cannot read the checkpoint: ' // trim(iom)
      return
    end if
    st%nb = int(nb)
    st%bkind = int(bkind)
    st%settling = settling /= 0
    snap_idx = int(sidx)
  end subroutine read_checkpoint

end module sph_checkpoint
