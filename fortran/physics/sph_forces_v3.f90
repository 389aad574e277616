!> Compiled with -march=x86-64-v3 (AVX2, FMA; built on x86-64 only): the force procedures of sph_forces_body.inc
!> (see there and sph_forces.F90).
module sph_forces_v3
  ! the modules the body uses, named here because the build system does not read
  ! the included body and must build them first (an empty only list imports nothing)
  use sph_kinds, only:
  use sph_kernels, only:
  use sph_eos, only:
  use sph_neighbours, only:
  use sph_config, only:
  use sph_pair_options, only:
  use sph_state, only:
  include 'sph_forces_body.inc'
end module sph_forces_v3
