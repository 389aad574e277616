!> Smoothing kernels.
!>
!> * 2D Wendland C2 (quartic), support 2h, METHOD.md eq. 5:
!>     W(q,h) = 7/(64 pi h^2) (2-q)^4 (1+2q),  q = r/h
!>   The constant makes the 2D integral one: int_0^2 (2-q)^4 (1+2q) q dq = 32/7
!>   (REFERENCES.md 1.1, check_constants.py).  dW/dr = -35/(32 pi h^3) q (2-q)^3.
!> * 1D Wendland C4 used by the Monaghan-Kajtar boundary force, eq. 10:
!>     Phi(q) = (phi0/32) (1 + 5q/2 + 2q^2) (2-q)^5
!>   Monaghan & Kajtar (2009, sec. 4) scale it so Phi(0) = 1.77 (dimensionless,
!>   no 1/h); phi0 is that scale (REFERENCES.md 1.2).  The unit-integral 1D
!>   normalisation would be 3/(128 h) instead; it is not used.
module sph_kernels
  use sph_kinds, only: dp, pi
  implicit none
  private
  public :: wendland_c2, wendland_c2_dwdr, wendland_c2_pair, wendland_c2_pair_hinv, wendland_c2_pair_grad, wendland_c4_boundary
  public :: kernel_support
  public :: wendland_c2_norm

  real(dp), parameter :: kernel_support = 2.0_dp  !< support radius in units of h
  real(dp), parameter :: wendland_c2_norm = 7.0_dp / (64.0_dp * pi)  !< alpha_D h^2

contains

  !> 2D Wendland C2 kernel value W(q, h), eq. 5.
  pure elemental function wendland_c2(q, h) result(w)
    real(dp), intent(in) :: q  !< r/h
    real(dp), intent(in) :: h  !< smoothing length (m)
    real(dp) :: w, dw
    call wendland_c2_pair(q, h, w, dw)
  end function wendland_c2

  !> Radial derivative dW/dr of the 2D Wendland C2 kernel (negative inside the support).
  pure elemental function wendland_c2_dwdr(q, h) result(dw)
    real(dp), intent(in) :: q, h
    real(dp) :: w, dw
    call wendland_c2_pair(q, h, w, dw)
  end function wendland_c2_dwdr

  !> W and dW/dr together, the one place of the formula (the pair loops need
  !> both; they share (2-q)^3): d/dq[(2-q)^4 (1+2q)] = -10 q (2-q)^3.
  pure elemental subroutine wendland_c2_pair(q, h, w, dw)
    real(dp), intent(in) :: q, h
    real(dp), intent(out) :: w, dw
    call wendland_c2_pair_hinv(q, 1.0_dp / h, w, dw)
  end subroutine wendland_c2_pair

  !> The same from 1/h (for the wall terms; the fluid pair loops take
  !> wendland_c2_pair_grad).
  pure elemental subroutine wendland_c2_pair_hinv(q, hinv, w, dw)
    real(dp), intent(in) :: q     !< r/h
    real(dp), intent(in) :: hinv  !< 1/h (1/m)
    !$omp declare simd notinbranch
    real(dp), intent(out) :: w, dw
    real(dp) :: t3a
    call wendland_c2_core(q, hinv, w, t3a)
    dw = -10.0_dp * t3a * hinv * q
  end subroutine wendland_c2_pair_hinv

  !> W and (1/r) dW/dr from q = r/h and 1/h, for the fluid pair loops:
  !> (1/r) dW/dr = -10 (alpha_D/h^2) (1/h^2) (2-q)^3 (dW/dr above with q/r = 1/h), so
  !> grad_i W = r_ij (1/r) dW/dr takes no 1/r: one division per pair fewer
  !> (the loops are bound by their divisions and square roots, issue 15).
  pure elemental subroutine wendland_c2_pair_grad(q, hinv, w, dwdr_r)
    real(dp), intent(in) :: q     !< r/h
    real(dp), intent(in) :: hinv  !< 1/h (1/m)
    !$omp declare simd notinbranch
    real(dp), intent(out) :: w, dwdr_r   !< W (1/m^2) and (1/r) dW/dr (1/m^4)
    real(dp) :: t3a
    call wendland_c2_core(q, hinv, w, t3a)
    dwdr_r = -10.0_dp * t3a * hinv * hinv
  end subroutine wendland_c2_pair_grad

  !> The polynomial of eq. 5, once: W and (alpha_D/h^2) (2-q)^3, which both
  !> derivative forms above take.
  pure elemental subroutine wendland_c2_core(q, hinv, w, t3a)
    real(dp), intent(in) :: q, hinv
    !$omp declare simd notinbranch
    real(dp), intent(out) :: w, t3a
    real(dp) :: t, a
    t = max(2.0_dp - q, 0.0_dp)
    a = wendland_c2_norm * hinv * hinv
    t3a = a * (t * t * t)
    w = t3a * t * (1.0_dp + 2.0_dp * q)
  end subroutine wendland_c2_core

  !> Monaghan-Kajtar 1D Wendland C4 boundary kernel Phi(q), eq. 10, with Phi(0) = phi0.
  pure elemental function wendland_c4_boundary(q, phi0) result(w)
    real(dp), intent(in) :: q     !< r/h
    real(dp), intent(in) :: phi0  !< value at q = 0 (MK2009: 1.77)
    real(dp) :: w
    real(dp) :: t
    if (q >= 2.0_dp) then
      w = 0.0_dp
    else
      t = 2.0_dp - q
      w = phi0 / 32.0_dp * (1.0_dp + 2.5_dp * q + 2.0_dp * q * q) * t * t * t * t * t
    end if
  end function wendland_c4_boundary

end module sph_kernels
