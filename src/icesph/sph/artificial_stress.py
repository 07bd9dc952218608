r"""Monaghan (2000) / Gray, Monaghan & Swift (2001) artificial stress against the tensile instability.

In the principal frame of :math:`\sigma_i` (tension positive), :math:`R'_{aa} = -\varepsilon\,\sigma'_{aa}/\rho_i^2`
where :math:`\sigma'_{aa} > 0`, else 0; then :math:`R_i = Q R' Q^T`. In the momentum equation (paper Eq. 6)
the pair term is :math:`f_{ij}^n (R_i + R_j)` with :math:`f_{ij} = W_{ij}/W(\Delta d, h)`.

In 2D (plane strain) z is a principal direction, and the xy block is decomposed in closed form with the
spectral projectors :math:`P_1 = (S - \sigma_2 I)/(\sigma_1 - \sigma_2)`, :math:`P_2 = I - P_1`; in 3D
Warp's symmetric eigensolver ``eig3`` is used.
"""

import functools

import warp as wp

from ..types import mat_type

__all__ = ["artificial_stress_func"]


@functools.cache
def artificial_stress_func(dim: int, F):
    M = mat_type(F)

    @wp.func
    def part(s: F, scale: F) -> F:
        if s > F(0.0):
            return scale * s
        return F(0.0)

    @wp.func
    def artificial_stress(sigma: M, rho: F, eps: F) -> M:
        scale = -eps / (rho * rho)
        r = M()
        if wp.static(dim == 2):
            sxx = sigma[0, 0]
            syy = sigma[1, 1]
            sxy = F(0.5) * (sigma[0, 1] + sigma[1, 0])
            centre = F(0.5) * (sxx + syy)
            half = F(0.5) * (sxx - syy)
            rad = wp.sqrt(half * half + sxy * sxy)
            r1 = part(centre + rad, scale)
            r2 = part(centre - rad, scale)
            if rad > F(1.0e-12) * (wp.abs(centre) + rad):
                # P1 = (S - s2 I) / (2 rad); R = r2 I + (r1 - r2) P1 on the xy block
                c = (r1 - r2) / (F(2.0) * rad)
                r[0, 0] = r2 + c * (half + rad)
                r[1, 1] = r2 + c * (-half + rad)
                r[0, 1] = c * sxy
                r[1, 0] = c * sxy
            else:
                r[0, 0] = r1
                r[1, 1] = r1
            r[2, 2] = part(sigma[2, 2], scale)
        else:
            q, d = wp.eig3(sigma)
            for k in range(3):
                rk = part(d[k], scale)
                if rk != F(0.0):
                    col = wp.vector(q[0, k], q[1, k], q[2, k])
                    r += rk * wp.outer(col, col)
        return r

    return artificial_stress
