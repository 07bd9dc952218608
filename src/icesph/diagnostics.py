r"""Quantities recorded at output steps (never inside the step): energies and material-point probes.

Kinetic energy :math:`\sum_i \tfrac12 m_i |v_i|^2` and strain energy :math:`\sum_i V_i w(\sigma_i)` over the
solid, with :math:`V_i = m_i/\rho_i` (the strain energy includes the strained clamp particles) and the material's strain energy density :math:`w` [J] (per metre in
2D). A probe follows the material point that starts at its point: the displacement of the solid particles
within the kernel support of that point, interpolated by a linear moving-least-squares fit with the weights
:math:`W(|X_j - X_p|)` in the reference configuration (:func:`probe_weights`). The fit is exact for a linear
displacement field, so a probe on a free end is not biased towards the interior, as a kernel-weighted mean
(Shepard) would be: at the cantilever's tip that mean reads the deflection about one spacing in from the end,
1 to 2% short.
"""


import functools

import numpy as np
import warp as wp

from .measures import Probe
from .sph.kernel_function import kernel_value
from .state import Model, State
from .types import mat_type, numpy_dtype, vec_type

__all__ = ["Diagnostics", "probe_weights"]


def probe_weights(offsets: np.ndarray, kernel: np.ndarray) -> np.ndarray:
    """Weights c_j with sum_j c_j u_j = a, where u(X) ~ a + b . (X - X_p) is the least-squares fit with the
    weights ``kernel`` to the neighbours at ``offsets`` = X_j - X_p ((n, dim)). They sum to 1 and reproduce
    any linear field; with neighbours that do not span the space, the kernel-weighted mean instead."""
    offsets = np.asarray(offsets, float)
    kernel = np.asarray(kernel, float)
    basis = np.hstack([np.ones((len(offsets), 1)), offsets])
    moment = (basis * kernel[:, None]).T @ basis
    if np.linalg.cond(moment) > 1.0e10:
        return kernel / kernel.sum()
    first = np.linalg.solve(moment, np.eye(len(moment))[0])
    return kernel * (basis @ first)


@functools.cache
def _kernels(F, mat):
    V, M = vec_type(F), mat_type(F)

    @wp.kernel(module="unique", enable_backward=False)
    def energies(
        v: wp.array(dtype=V),
        rho: wp.array(dtype=F),
        sigma: wp.array(dtype=M),
        mass: wp.array(dtype=F),
        mp: mat.Params,
        solid_count: int,
        # outputs
        out: wp.array(dtype=wp.float64),
    ):
        i = wp.tid()
        vi = v[i]
        if i < solid_count:
            wp.atomic_add(out, 0, wp.float64(F(0.5) * mass[i] * wp.dot(vi, vi)))
        wp.atomic_add(out, 1, wp.float64(mass[i] / rho[i] * mat.energy_density(sigma[i], mp)))

    @wp.kernel(module="unique", enable_backward=False)
    def probes(
        x: wp.array(dtype=V),
        x0: wp.array(dtype=V),
        start: wp.array(dtype=wp.int32),
        index: wp.array(dtype=wp.int32),
        weight: wp.array(dtype=F),
        component: wp.array(dtype=wp.int32),
        # outputs
        out: wp.array(dtype=wp.float64),
    ):
        p = wp.tid()
        acc = F(0.0)
        c = component[p]
        for k in range(start[p], start[p + 1]):
            j = index[k]
            acc += weight[k] * (x[j][c] - x0[j][c])
        out[p] = wp.float64(acc)

    return energies, probes


class Diagnostics:
    r"""Energies, probes and body loads of ``model``; :meth:`sample` returns them as a dict of floats.

    With ``body_impulse`` (the solver's per-body-particle impulse, :mod:`icesph.bodies.forces`), each body
    ``b`` adds ``b_fx, b_fy`` (``b_fz`` in 3D): the mean ice force on it since the previous sample [N] (per
    metre in 2D; zero at the first sample), in 3D ``b_mx, b_my, b_mz``: the mean ice moment on it about its
    ``moment_reference`` [N m] (the bodies only translate, so each particle's lever arm is the same at every
    step: :math:`M = \sum_d (X_d - X_{ref}) \times I_d / \Delta t` exactly, with the impulses :math:`I_d`),
    and ``b_ux, b_uy`` (``b_uz``): its prescribed displacement [m]. Each of the case's ``force_zones``
    (:class:`icesph.measures.ForceZone`) adds ``z_fx, z_fy`` (``z_fz``): the same mean force on that
    part of its body only. :attr:`impulse_total` keeps each body particle's impulse since
    :attr:`impulse_since` (the snapshots' ``ice_impulse``), from which a time-averaged load map follows.
    A plastic material adds ``eps_p_max``, the largest accumulated plastic strain in the solid, and
    ``eps_p_max_x0, eps_p_max_y0`` (``_z0``): the reference position of the particle that holds it [m].
    Each of the case's ``monitors`` (:class:`icesph.measures.Monitor`) adds its own columns.
    """

    def __init__(self, model: Model, probes: list[Probe], body_impulse: wp.array | None = None, monitors=(),
                 force_zones=(), water: dict | None = None):
        self.model = model
        self.probes = probes
        self.monitors = list(monitors)
        self.body_impulse = body_impulse
        self.last_sample_time = 0.0
        nb = model.body_end
        self._body_of = model.host["body"][model.solid_count:nb]
        x_body = model.host["x0"][model.solid_count:nb]
        self._lever = np.zeros_like(x_body)
        for b, body in enumerate(model.bodies):
            mine = self._body_of == b
            ref = body.moment_reference
            ref = x_body[mine].mean(axis=0) if ref is None else np.asarray(ref, float)
            self._lever[mine] = x_body[mine] - ref
        # each zone as the indices of its particles among the body particles
        names = [b.name for b in model.bodies]
        normal = model.host.get("normal", np.zeros_like(model.host["x0"]))[model.solid_count:nb]
        self.force_zones, self._zone_index = list(force_zones), []
        taken = set(names)
        for zone in self.force_zones:
            if zone.body not in names:
                raise ValueError(f"force zone {zone.name!r}: no body {zone.body!r} (the bodies: {names})")
            if zone.name in taken:
                raise ValueError(f"force zone {zone.name!r}: the name is taken by a body or another zone")
            taken.add(zone.name)
            mine = np.nonzero(self._body_of == names.index(zone.body))[0]
            keep = np.asarray(zone.select(x_body[mine], normal[mine]), dtype=bool).reshape(-1)
            if keep.shape != mine.shape:
                raise ValueError(f"force zone {zone.name!r}: its selection has {keep.size} entries for the "
                                 f"{mine.size} particles of body {zone.body!r}")
            self._zone_index.append(mine[keep])
        #: the ice's impulse on each body particle since ``impulse_since`` [N s] (float64, summed at each sample):
        #: the mean force on a particle between two samples is the difference over the time between them
        self.impulse_total = np.zeros((len(self._body_of), 3))
        self.impulse_since = 0.0
        #: with water particles (the solver's ``water_impulse`` and ``water_speed``): the water's load, apart
        #: from the ice's, on each body (``<body>_water_f*``) and on the ice (``ice_water_f*``, and less the
        #: buoyancy of Eq. 11 on the ice where it is at the sample, ``ice_hydrodynamic_f*``), the water's
        #: kinetic energy and its largest speed since the last sample, and that over the sound speed
        self.water = water
        self.water_impulse_total = np.zeros((nb, 3)) if water is not None else None
        self.plastic = hasattr(model.material, "cohesion_at")
        F, dev = model.scalar, model.device
        self._energies = None
        if model.material is not None:
            self._energies, self._probe_kernel = _kernels(F, model.material.device(F))
            self._mat_params = model.material.device_params(F)
        self._energy_out = wp.zeros(2, dtype=wp.float64, device=dev)
        x0 = model.host["x0"][: model.solid_count]
        h = model.smoothing_length
        starts, idx, wts = [0], [], []
        for probe in probes:
            d = np.linalg.norm(x0 - np.asarray(probe.point, dtype=float), axis=1)
            near = np.nonzero(d < 2.0 * h)[0]
            if len(near) == 0:
                raise ValueError(f"probe {probe.name!r} at {probe.point} has no solid particle within 2h")
            w = np.array([kernel_value(model.dim, r, h) for r in d[near]])
            idx.extend(near.tolist())
            wts.extend(probe_weights(x0[near, : model.dim] - np.asarray(probe.point, float)[: model.dim], w).tolist())
            starts.append(len(idx))
        self._start = wp.array(np.array(starts, dtype=np.int32), dtype=wp.int32, device=dev)
        self._index = wp.array(np.array(idx, dtype=np.int32), dtype=wp.int32, device=dev)
        self._weight = wp.array(np.array(wts, dtype=numpy_dtype(F)), dtype=F, device=dev)
        self._component = wp.array(np.array([p.component for p in probes], dtype=np.int32), dtype=wp.int32, device=dev)
        self._probe_out = wp.zeros(max(1, len(probes)), dtype=wp.float64, device=dev)

    def carried(self) -> dict[str, np.ndarray]:
        """What a checkpoint keeps of the diagnostics: the bodies' (and the water's) impulse totals."""
        out = {"ice_impulse_total": self.impulse_total}
        if self.water_impulse_total is not None:
            out["water_impulse_total"] = self.water_impulse_total
        return out

    def restore(self, arrays: dict, meta: dict) -> None:
        """The totals of :meth:`carried` from a checkpoint; where a checkpoint lacks one (a version that did
        not keep it), that total counts from the checkpoint's last sample."""
        total = arrays.get("ice_impulse_total")
        if total is not None and total.shape == self.impulse_total.shape:
            self.impulse_total[...] = total
            self.impulse_since = float(meta["ice_impulse_since"])
        else:
            self.impulse_total[...] = 0.0
            self.impulse_since = self.last_sample_time
        if self.water_impulse_total is not None:
            total = arrays.get("water_impulse_total")
            ok = total is not None and total.shape == self.water_impulse_total.shape
            self.water_impulse_total[...] = total if ok else 0.0

    def columns(self) -> list[str]:
        axes = "xyz"[: self.model.dim]
        names = ["kinetic_energy", "strain_energy"] + [p.name for p in self.probes]
        if self.plastic:
            names += ["eps_p_max"] + [f"eps_p_max_{a}0" for a in axes]
        if self.body_impulse is not None:
            for b in self.model.bodies:
                names += [f"{b.name}_f{a}" for a in axes]
                if self.model.dim == 3:
                    names += [f"{b.name}_m{a}" for a in axes]
                names += [f"{b.name}_u{a}" for a in axes]
        for mon in self.monitors:
            names += list(mon.columns)
        if self.body_impulse is not None:
            # last, so that a run resumed by a version that added zones only gains columns at the end
            for zone in self.force_zones:
                names += [f"{zone.name}_f{a}" for a in axes]
        if self.water is not None:
            names += ["water_kinetic_energy", "water_speed_max", "water_mach", "water_leaks"]
            for b in self.model.bodies:
                names += [f"{b.name}_water_f{a}" for a in axes]
            if self.model.solid_count:
                names += [f"ice_water_f{a}" for a in axes] + [f"ice_hydrodynamic_f{a}" for a in axes]
        return names

    def sample(self, state: State, time: float = 0.0) -> dict[str, float]:
        m = self.model
        self._energy_out.zero_()
        if self._energies is not None:
            wp.launch(
                self._energies, m.strained_count,
                inputs=[state.particle_v, state.particle_rho, state.particle_stress, m.particle_mass, self._mat_params,
                        m.solid_count],
                outputs=[self._energy_out], device=m.device,
            )
        out = {}
        e = self._energy_out.numpy()
        out["kinetic_energy"] = float(e[0])
        out["strain_energy"] = float(e[1])
        elapsed = time - self.last_sample_time
        if self.probes:
            wp.launch(
                self._probe_kernel, len(self.probes),
                inputs=[state.particle_x, m.particle_x0, self._start, self._index, self._weight, self._component],
                outputs=[self._probe_out], device=m.device,
            )
            values = self._probe_out.numpy()
            for k, probe in enumerate(self.probes):
                out[probe.name] = float(values[k])
        eps = state.particle_eps_p.numpy()[: m.solid_count] if (self.plastic or self.monitors) else None
        if self.plastic:
            k = int(np.argmax(eps))
            out["eps_p_max"] = float(eps[k])
            for a in range(m.dim):
                out[f"eps_p_max_{'xyz'[a]}0"] = float(m.host["x0"][k, a])
        if self.body_impulse is not None and m.bodies:
            dim = m.dim
            per_body = np.zeros((len(m.bodies), 3))
            impulse = self.body_impulse.numpy()[: len(self._body_of)].astype(np.float64)
            self.impulse_total += impulse
            np.add.at(per_body, self._body_of, impulse)
            per_body_m = np.zeros((len(m.bodies), 3))
            if dim == 3:
                np.add.at(per_body_m, self._body_of, np.cross(self._lever, impulse))

            force = per_body / elapsed if elapsed > 0 else np.zeros_like(per_body)
            moment = per_body_m / elapsed if elapsed > 0 else np.zeros_like(per_body_m)
            self.body_impulse.zero_()
            for b, body in enumerate(m.bodies):
                u = body.displacement_at(time)
                for a in range(dim):
                    out[f"{body.name}_f{'xyz'[a]}"] = float(force[b, a])
                if dim == 3:
                    for a in range(3):
                        out[f"{body.name}_m{'xyz'[a]}"] = float(moment[b, a])
                for a in range(dim):
                    out[f"{body.name}_u{'xyz'[a]}"] = float(u[a])
            for zone, index in zip(self.force_zones, self._zone_index):
                f = impulse[index].sum(axis=0) / elapsed if elapsed > 0 else np.zeros(3)
                for a in range(dim):
                    out[f"{zone.name}_f{'xyz'[a]}"] = float(f[a])
        if self.water is not None:
            out.update(self._sample_water(state, elapsed))
        self.last_sample_time = time
        if self.monitors:
            ns = m.solid_count
            arrays = {"x": state.particle_x.numpy()[:ns], "v": state.particle_v.numpy()[:ns],
                      "eps_p": eps, "stress": state.particle_stress.numpy()[:ns], "time": time}
            if m.water is not None:
                nb = m.body_end
                rho = state.particle_rho.numpy()[nb:]
                arrays.update(water_x=state.particle_x.numpy()[nb:], water_v=state.particle_v.numpy()[nb:],
                              water_rho=rho, water_p=m.water.material.pressure(rho), water_mass=m.host["mass"][nb:],
                              body_x=state.particle_x.numpy()[ns:nb], body=self._body_of)
            for mon in self.monitors:
                values = mon.sample(arrays)
                out.update({c: float(values[c]) for c in mon.columns})
        return out


    def _sample_water(self, state: State, elapsed: float) -> dict[str, float]:
        m, w = self.model, self.water
        nb, ns, dim = m.body_end, m.solid_count, m.dim
        out = {}
        v = state.particle_v.numpy()[nb:].astype(np.float64)
        mass = m.host["mass"][nb:]
        out["water_kinetic_energy"] = float(0.5 * np.sum(mass * np.einsum("ij,ij->i", v, v)))
        speed = float(w["speed"].numpy()[0])
        w["speed"].zero_()
        out["water_speed_max"] = speed
        out["water_mach"] = speed / m.water.material.sound_speed
        out["water_leaks"] = float(self.water_leaks(state.particle_x.numpy()))
        impulse = w["impulse"].numpy()[:nb].astype(np.float64)
        w["impulse"].zero_()
        self.water_impulse_total += impulse
        per_body = np.zeros((len(m.bodies), 3))
        np.add.at(per_body, self._body_of, impulse[ns:])
        for b, body in enumerate(m.bodies):
            for a in range(dim):
                out[f"{body.name}_water_f{'xyz'[a]}"] = float(per_body[b, a] / elapsed) if elapsed > 0 else 0.0
        if ns:
            f_ice = impulse[:ns].sum(axis=0) / elapsed if elapsed > 0 else np.zeros(3)
            buoyancy = w["buoyancy"](state.particle_x.numpy()[:ns].astype(np.float64),
                                     state.particle_rho.numpy()[:ns].astype(np.float64))
            for a in range(dim):
                out[f"ice_water_f{'xyz'[a]}"] = float(f_ice[a])
                out[f"ice_hydrodynamic_f{'xyz'[a]}"] = float(f_ice[a] - buoyancy[a]) if elapsed > 0 else 0.0
        return out

    def water_leaks(self, x: np.ndarray) -> int:
        """The water particles that have passed through a wall, a body or the ice (x: every particle's
        position): outside the tank's inner box by more than half its walls' spacing; inside the shape of a
        body that has one (a hull, a structure: the shape carried with the body's translation since t = 0)
        deeper than its outermost particles' centres, half a spacing;
        behind the outermost particle of another body (against its normal; within half a spacing of one
        without a normal); or inside the ice (:func:`_inside_ice`). (The normal test of a shaped body called
        water under a structure's acute corner inside it, the corner particle's normal being the other
        face's.)"""
        from scipy.spatial import cKDTree

        m, tank = self.model, self.water.get("tank")
        nb, ns, dx = m.body_end, m.solid_count, m.spacing
        xw = x[nb:].astype(np.float64)
        leaked = np.zeros(len(xw), dtype=bool)
        if tank is not None:
            half = 0.5 * tank["spacing"]  # the walls' first half-cell: a particle beyond it is inside a wall
            for a, (lo, hi) in zip(tank["axes"], tank["spans"]):
                leaked |= (xw[:, a] < lo - half) | (xw[:, a] > hi + half)
            leaked |= xw[:, tank["up"]] < tank["bottom"] - half
        others = np.ones(nb - ns, dtype=bool)
        if tank is not None:
            others &= self._body_of != tank["index"]
        shapes = tank.get("shapes", {}) if tank is not None else {}
        x0 = m.host["x0"][ns:nb]
        for b, shape in shapes.items():
            mine = np.nonzero(self._body_of == b)[0]
            if not len(mine):
                continue
            others[mine] = False
            shift = x[ns + mine[0]].astype(np.float64) - x0[mine[0]]  # the body's translation since t = 0
            xb = x[ns:nb][mine].astype(np.float64)
            near = cKDTree(xb).query(xw, k=1, distance_upper_bound=2.0 * dx)[0] < np.inf
            if near.any():
                inside = np.zeros(len(xw), dtype=bool)
                # past the outermost layer's centres, half a spacing in: nearer the surface, a particle pressed
                # against the body from outside (as for the ice: _inside_ice)
                inside[near] = np.asarray(shape.depth(xw[near] - shift, m.dim)) > 0.5 * dx
                leaked |= inside
        if others.any():
            xb = x[ns:nb][others].astype(np.float64)
            nrm = m.host["normal"][ns:nb][others]
            d, k = cKDTree(xb).query(xw, k=1)
            near = d < 2.0 * dx
            behind = np.einsum("ij,ij->i", xw - xb[k], nrm[k]) < 0.0
            no_normal = np.einsum("ij,ij->i", nrm[k], nrm[k]) == 0.0
            leaked |= near & np.where(no_normal, d < 0.5 * dx, behind)
        if ns:
            leaked |= _inside_ice(x[:ns].astype(np.float64), xw, dx)
        return int(np.count_nonzero(leaked))


def _inside_ice(ice: np.ndarray, xw: np.ndarray, dx: float) -> np.ndarray:
    """Which water particles (k, 3) are inside the ice (n, 3) of spacing dx: behind the ice particle nearest to
    them, against that particle's outward direction (from the centroid of its ice neighbours within 1.5 dx to
    it: past the layer of the ice's surface particles, among the ice's own), or within half a spacing of one
    inside the ice (whose neighbours surround it: their centroid is within a tenth of a spacing of it). A water
    particle pressed against the surface particles from outside, however close, is not inside: the water's
    pressure keeps it about a spacing off, less where the pressure is small (at the waterline beside a floe it
    came to 0.48 dx)."""
    from scipy.spatial import cKDTree

    tree = cKDTree(ice)
    d, k = tree.query(xw, k=1)
    near = d < 2.0 * dx
    if not near.any():
        return np.zeros(len(xw), dtype=bool)
    used = np.unique(k[near])
    outward = np.zeros((len(ice), 3))
    for i, nbrs in zip(used, tree.query_ball_point(ice[used], 1.5 * dx)):
        outward[i] = ice[i] - ice[nbrs].mean(axis=0)
    n = outward[k]
    size = np.linalg.norm(n, axis=1)
    interior = size < 0.1 * dx
    behind = np.einsum("ij,ij->i", xw - ice[k], n) < 0.0
    return near & np.where(interior, d < 0.5 * dx, behind & (d < dx))
