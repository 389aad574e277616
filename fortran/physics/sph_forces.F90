!> The force procedures (sph_forces_body.inc), in the build the CPU can run:
!> on x86-64 the fluid pair loops are compiled twice, for the baseline
!> instruction set (SSE2: 2 doubles per SIMD operation) and for x86-64-v3
!> (AVX2 and FMA: 4), and fluid_rates calls the second where the CPU has
!> AVX2 and FMA (sph_cpu.c; SPH2D_SIMD=baseline forces the first).  Why: the
!> pair loops are bound by SIMD arithmetic (divisions, square roots,
!> products); measured on the development machine, 1 thread, 520x52 bench
!> case: force pass -22 %, density pass -14 %.  The two builds round
!> differently (FMA), so results differ between them at round-off, but each
!> is deterministic and independent of the thread count.  Portable, unlike
!> -march=native (the opt-in build option), which compiles everything for the
!> build machine only.
module sph_forces
  use, intrinsic :: iso_c_binding, only: c_int
  use sph_kinds, only: dp
  use sph_neighbours, only: neighbour_list_t
  use sph_pair_options, only: pair_options_t, pair_work_t
  use sph_forces_base, only: fluid_rates_base => fluid_rates, boundary_rates, shepard_density, dummy_wall_state, &
    dummy_rates
#ifdef SPH_HAVE_V3
  use sph_forces_v3, only: fluid_rates_v3 => fluid_rates
#endif
  implicit none
  private
  public :: fluid_rates, boundary_rates, shepard_density, forces_simd, dummy_wall_state, dummy_rates

  interface
    integer(c_int) function sph_cpu_simd_level() bind(c, name='sph_cpu_simd_level')
      import :: c_int
    end function sph_cpu_simd_level
  end interface

contains

  !> The build of the pair loops in use: 'x86-64-v3' or 'baseline'.
  function forces_simd() result(name)
    character(len=:), allocatable :: name
    if (use_v3()) then
      name = 'x86-64-v3'
    else
      name = 'baseline'
    end if
  end function forces_simd

  logical function use_v3()
#ifdef SPH_HAVE_V3
    use_v3 = sph_cpu_simd_level() == 1
#else
    use_v3 = .false.
#endif
  end function use_v3

  !> Fluid-fluid rates: see sph_forces_body.inc.
  subroutine fluid_rates(n, x, y, u, v, rho, p, h, m, c, phase, sf, nl, opt, wk, drho, ax, ay, xsx, xsy)
    integer, intent(in) :: n
    real(dp), intent(in) :: x(n), y(n), u(n), v(n), rho(n), p(n), h(n), m(n), c(n)
    integer, intent(in) :: phase(n)
    real(dp), intent(inout) :: sf(n)
    type(neighbour_list_t), intent(in) :: nl
    type(pair_options_t), intent(in) :: opt
    type(pair_work_t), intent(inout) :: wk
    real(dp), intent(out) :: drho(n), ax(n), ay(n), xsx(n), xsy(n)
#ifdef SPH_HAVE_V3
    if (use_v3()) then
      call fluid_rates_v3(n, x, y, u, v, rho, p, h, m, c, phase, sf, nl, opt, wk, drho, ax, ay, xsx, xsy)
      return
    end if
#endif
    call fluid_rates_base(n, x, y, u, v, rho, p, h, m, c, phase, sf, nl, opt, wk, drho, ax, ay, xsx, xsy)
  end subroutine fluid_rates

end module sph_forces
