"""PySPH's own 2D dam break (pysph.examples.dam_break_2d) with its particles' h and m
following --dx, run with PySPH's Python by bench.py.

The example sets its particles' h = hdx * 0.03 and m = 0.03^2 rho0 from its module
defaults whatever --dx says (only the spacing and the scheme's h0 follow --dx), so at
dx = 0.0085 each particle would have about 12 times the neighbours it should (h/dx 4.6,
not 1.3).  This subclass sets the two module values from --dx before the example builds
its particles; nothing else of PySPH is changed.
"""
from pysph.examples import dam_break_2d as example


class DamBreakAtDx(example.DamBreak2D):
    def create_particles(self):
        example.h = self.hdx * self.dx
        example.m = self.dx ** 2 * example.ro
        return super().create_particles()


if __name__ == "__main__":
    DamBreakAtDx().run()
