!> Compiled for the baseline instruction set of the build: the force procedures of sph_forces_body.inc
!> (see there and sph_forces.F90).
module sph_forces_base
  use sph_kinds, only: dp
  use sph_kernels, only: wendland_c2, wendland_c2_dwdr, wendland_c2_pair_hinv, wendland_c4_boundary
  use sph_neighbours, only: neighbour_list_t, wall_list_t
  use sph_config, only: wall_form_paper, sph_form_multiphase
  implicit none
  private
  public :: fluid_rates, boundary_rates, shepard_density


contains

  include 'sph_forces_body.inc'

end module sph_forces_base
