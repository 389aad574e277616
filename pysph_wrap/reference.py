"""Reference values for the lock exchange, each with its source.

Sources are summarised in docs/validation.md (after ../shared/paper/REFERENCES.md,
which records how each was verified).  t* = t sqrt(g'/H) throughout: the
paper prints sqrt(g/H), but its distances are only consistent with g'
(METHOD.md sec. 5 [check]).
"""
import math

#: Haertel, Meiburg & Necker (2000) DNS, full depth, as used by Fluidity's lock-exchange test
FR_H_HAERTEL_FREE_SLIP = 0.477
FR_H_HAERTEL_NO_SLIP = 0.406
#: Benjamin (1968): energy-conserving current, h = H/2
FR_H_BENJAMIN = 0.5
H_OVER_H_BENJAMIN = 0.5
#: Benjamin's flow-force curve: its maximum at phi = 2 cos(4 pi/9) (the paper's "0.37")
PHI_MAX_LOSS = 2.0 * math.cos(4.0 * math.pi / 9.0)  # 0.3473

#: Shin, Dalziel & Linden (2004) experiment, D/H = 0.5, as quoted by the paper (fig. 5)
SHIN_D05_FRONT = [(2.55, 0.220), (4.95, 0.400)]  # (t*, distance from gate in m)
#: the paper's own SPH at 300x30, s = 0.91
PAPER_D05_FRONT = [(2.55, 0.211), (4.95, 0.388)]
PAPER_FRONT_SPEED = {1.0: 0.164, 0.5: 0.146}      # m/s
PAPER_CURRENT_DEPTH = {1.0: 0.092, 0.5: 0.058}    # m


def benjamin_froude_h(phi: float) -> float:
    """Benjamin's flow-force front condition: Fr_H^2 = phi(1-phi)(2-phi)/(1+phi), phi = h/H."""
    return math.sqrt(phi * (1.0 - phi) * (2.0 - phi) / (1.0 + phi))


def shin_froude_d(d_over_h: float) -> float:
    """Shin et al. (2004) energy-conserving theory: U/sqrt(g'D) = sqrt(2 - D/H)/2."""
    return 0.5 * math.sqrt(2.0 - d_over_h)


def reference_froude_h(d_over_h: float = 1.0, free_slip: bool = True) -> tuple[float, str]:
    """The Fr_H a lock exchange is compared with, and where it comes from."""
    if abs(d_over_h - 1.0) < 1e-9:
        if free_slip:
            return FR_H_HAERTEL_FREE_SLIP, "Haertel et al. 2000 DNS, free-slip"
        return FR_H_HAERTEL_NO_SLIP, "Haertel et al. 2000 DNS, no-slip"
    return shin_froude_d(d_over_h) * math.sqrt(d_over_h), "Shin et al. 2004 theory"
