"""dem2d on numpy arrays, through the C library (ctypes).

- :func:`voidcell_analyse`: the void cells of particles and contacts (the
  load-bearing graph, each cell's area, valence, centroid and gradient, the
  slip filter, the assembly means and the structure statistics).
- :func:`contact_fabric`: the contact-normal fabric of contacts.
- :class:`Scene`: a DEM scene of disks for small scripts.

Arrays go in as anything ``numpy.asarray`` takes and come out as new
float64 / uint32 arrays. Units are the caller's; stress and strain are
tension positive; a gradient ``L[p, q] = dv_p / dx_q``.
"""

import ctypes
from collections import namedtuple

import numpy as np

from . import _lib
from ._lib import (
    CELL_OPEN,
    CELL_PERIODIC,
    CONTACT_POINT_MIDPOINT,
    CONTACT_POINT_RADIUS_SPLIT,
    INTEGRATOR_FORWARD_EULER,
    INTEGRATOR_SYMPLECTIC_EULER,
    INTEGRATOR_VELOCITY_VERLET,
    SLIP_MINUS,
    SLIP_PLUS,
    Dem2dError,
    check,
    lib,
)

__all__ = [
    "CELL_OPEN",
    "CELL_PERIODIC",
    "CONTACT_POINT_MIDPOINT",
    "CONTACT_POINT_RADIUS_SPLIT",
    "INTEGRATOR_FORWARD_EULER",
    "INTEGRATOR_SYMPLECTIC_EULER",
    "INTEGRATOR_VELOCITY_VERLET",
    "SLIP_MINUS",
    "SLIP_PLUS",
    "Dem2dError",
    "Fabric",
    "Scene",
    "VoidCells",
    "contact_fabric",
    "version",
    "voidcell_analyse",
]

__version__ = "0.3.0"


def version():
    """The C library's version as ``(major, minor, patch)``."""
    v = [ctypes.c_uint32() for _ in range(3)]
    check(lib.dem2d_version(*[ctypes.byref(x) for x in v]), "dem2d_version")
    return tuple(x.value for x in v)


def _f64(a, shape=None, name="array"):
    a = np.ascontiguousarray(a, dtype=np.float64)
    if shape is not None:
        a = a.reshape(shape)
    return a


def _slice(a, ctype, cls):
    """A C slice over the contiguous array ``a`` (kept alive by the caller)."""
    if a is None or a.size == 0:
        return cls(None, 0)
    return cls(a.ctypes.data_as(ctypes.POINTER(ctype)), a.size)


def _sf(a):
    return _slice(a, ctypes.c_double, _lib.slice_f64)


def _mat(m):
    m = np.asarray(m, dtype=np.float64).reshape(4)
    return (ctypes.c_double * 4)(*m)


def _pairs_shifts(pairs, shifts):
    p = np.ascontiguousarray(pairs, dtype=np.uint32).reshape(-1, 2)
    if shifts is None:
        s = np.zeros((0, 2), dtype=np.int32)
    else:
        s = np.ascontiguousarray(shifts, dtype=np.int32).reshape(-1, 2)
    return p, s


Fabric = namedtuple("Fabric", "contacts moment anisotropy magnitude direction")
Fabric.__doc__ = """The contact-normal fabric: ``contacts`` counted, the moment
tensor ``N = <n n>`` (2x2, trace 1), the anisotropy ``D = 4 (N - I/2)``
(2x2, traceless), its magnitude ``d`` and major direction (radians)."""


def contact_fabric(positions, pairs, shifts=None, forces=None, h=None):
    """The contact-normal fabric of contacts ``pairs`` (``(nc, 2)`` indices)
    between particles at ``positions`` (``(n, 2)``), with image shifts
    ``(nc, 2)`` in the periodic cell ``h`` (2x2, columns the cell vectors;
    None for an open plane). With ``forces`` (``(nc,)`` normal forces or
    ``(nc, 2)`` normal and tangential), pairs whose force is zero are skipped.
    """
    x = _f64(positions).reshape(-1, 2)
    p, s = _pairs_shifts(pairs, shifts)
    if forces is None:
        f = np.zeros(0)
    else:
        f = np.asarray(forces, dtype=np.float64)
        if f.ndim == 1:
            f = np.stack([f, np.zeros_like(f)], axis=1)
        f = np.ascontiguousarray(f).reshape(-1)
    pl = _lib.pair_list(
        _slice(p, ctypes.c_uint32, _lib.slice_u32), _slice(s, ctypes.c_int32, _lib.slice_i32)
    )
    cell = None if h is None else _mat(h)
    out = _lib.fabric()
    check(
        lib.dem2d_contact_fabric(_sf(x), ctypes.byref(pl), _sf(f), cell, ctypes.byref(out)),
        "dem2d_contact_fabric",
    )
    return Fabric(
        out.contacts,
        np.array(out.moment[:]).reshape(2, 2),
        np.array(out.anisotropy[:]).reshape(2, 2),
        out.magnitude,
        out.direction,
    )


VoidCells = namedtuple(
    "VoidCells", "area valence centroid gradient d_norm material_spin slip summary"
)
VoidCells.__doc__ = """Per-cell arrays of a void-cell analysis, one row per
cell: ``area`` (nf,), ``valence`` (nf,) uint32, ``centroid`` (nf, 2),
``gradient`` (nf, 2, 2) with ``L[p, q] = dv_p / dx_q``, ``d_norm`` (nf,),
``material_spin`` (nf,), ``slip`` (nf,) or None when not asked for; and
``summary``, a dict of the means, graph counts and structure statistics
(the fields of ``dem2d_voidcell_summary``)."""


def voidcell_analyse(
    positions,
    radii,
    pairs,
    normal_forces,
    shifts=None,
    h=None,
    motion=None,
    spins=None,
    cell_gradient=None,
    slip=True,
    **options
):
    """Void-cell analysis of particles (``positions`` (n, 2), ``radii`` (n,))
    and contacts (``pairs`` (nc, 2), ``normal_forces`` (nc,), compression
    positive; ``shifts`` (nc, 2) in the periodic cell ``h``, None for an open
    plane). ``motion`` (n, 2) and ``spins`` (n,) are velocities or
    displacements (zero when None), ``cell_gradient`` the cell's 2x2 ``L``.
    ``options`` are the fields of ``dem2d_voidcell_options``
    (``force_threshold``, ``contact_point``, ``contact_form_spins``,
    ``rigid_fraction``, ``extreme_fraction``, ``fastest_fraction``, ``d50``,
    ``slip_beta``, ``slip_sense``). ``slip=False`` skips the slip filter,
    which needs a non-zero mean gradient.
    """
    x = _f64(positions).reshape(-1, 2)
    n = x.shape[0]
    r = _f64(radii).reshape(n)
    p, s = _pairs_shifts(pairs, shifts)
    nc = p.shape[0]
    fn = _f64(normal_forces).reshape(nc)
    u = np.zeros((n, 2)) if motion is None else _f64(motion).reshape(n, 2)
    w = np.zeros(n) if spins is None else _f64(spins).reshape(n)
    inp = _lib.voidcell_input(
        positions=_sf(x),
        radii=_sf(r),
        pairs=_slice(p, ctypes.c_uint32, _lib.slice_u32),
        shifts=_slice(s, ctypes.c_int32, _lib.slice_i32),
        normal_forces=_sf(fn),
        periodic=CELL_OPEN if h is None else CELL_PERIODIC,
        h=_mat(np.eye(2) if h is None else h),
        cell_gradient=_mat(np.zeros((2, 2)) if cell_gradient is None else cell_gradient),
        motion=_sf(u),
        spins=_sf(w),
    )
    opt = _lib.voidcell_options()
    check(lib.dem2d_voidcell_options_default(ctypes.byref(opt)), "dem2d_voidcell_options_default")
    for k, v in options.items():
        if k not in dict(_lib.voidcell_options._fields_):
            raise TypeError("unknown void-cell option %r" % k)
        setattr(opt, k, v)
    size = ctypes.c_size_t()
    check(lib.dem2d_voidcell_workspace_size(n, nc, ctypes.byref(size)), "dem2d_voidcell_workspace_size")
    ws = np.zeros(size.value // 8 + 1, dtype=np.uint64)  # 8-byte aligned
    cap = ctypes.c_size_t()
    check(lib.dem2d_voidcell_max_cells(nc, ctypes.byref(cap)), "dem2d_voidcell_max_cells")
    m = cap.value
    area = np.zeros(m)
    valence = np.zeros(m, dtype=np.uint32)
    centroid = np.zeros((m, 2))
    gradient = np.zeros((m, 2, 2))
    d_norm = np.zeros(m)
    spin = np.zeros(m)
    slip_a = np.zeros(m)

    def mf(a):
        return _slice(a, ctypes.c_double, _lib.slice_mut_f64)

    cells = _lib.voidcell_cells(
        mf(area),
        _slice(valence, ctypes.c_uint32, _lib.slice_mut_u32),
        mf(centroid),
        mf(gradient),
        mf(d_norm),
        mf(spin),
        mf(slip_a) if slip else _lib.slice_mut_f64(None, 0),
    )
    nf = ctypes.c_size_t()
    summary = _lib.voidcell_summary()
    check(
        lib.dem2d_voidcell_analyse(
            ctypes.byref(inp),
            ctypes.byref(opt),
            ws.ctypes.data_as(ctypes.c_void_p),
            ws.nbytes,
            ctypes.byref(cells),
            ctypes.byref(nf),
            ctypes.byref(summary),
        ),
        "dem2d_voidcell_analyse",
    )
    k = nf.value
    summ = {}
    for name, _ in _lib.voidcell_summary._fields_:
        v = getattr(summary, name)
        summ[name] = np.array(v[:]).reshape(2, 2) if name == "gradient" else v
    return VoidCells(
        area[:k].copy(),
        valence[:k].copy(),
        centroid[:k].copy(),
        gradient[:k].copy(),
        d_norm[:k].copy(),
        spin[:k].copy(),
        slip_a[:k].copy() if slip else None,
        summ,
    )


class Scene:
    """A DEM scene of disks through the ``dem2d_scene`` handle.

    ``Scene(max_particles, cell=..., periodic=True, kn=..., ...)``: the
    keywords are the fields of ``dem2d_scene_config`` (``cell`` a 2x2 matrix
    whose columns are the cell vectors, ``origin``, ``kn``, ``kt``, ``mu``,
    ``damping_ratio``, ``integrator``, ``local_damping``,
    ``viscous_damping``, ``gravity``, ``skin``, ``thickness``, ``max_pairs``);
    the rest keep ``dem2d_scene_config_default``'s values. Disks are
    returned in id order (the order they were added).
    """

    def __init__(self, max_particles, periodic=True, **config):
        cfg = _lib.scene_config()
        check(lib.dem2d_scene_config_default(ctypes.byref(cfg)), "dem2d_scene_config_default")
        cfg.max_particles = max_particles
        cfg.periodic = CELL_PERIODIC if periodic else CELL_OPEN
        for k, v in config.items():
            if k not in dict(_lib.scene_config._fields_):
                raise TypeError("unknown scene option %r" % k)
            if k == "cell":
                v = _mat(v)
            elif k in ("origin", "gravity"):
                v = (ctypes.c_double * 2)(*np.asarray(v, dtype=np.float64).reshape(2))
            setattr(cfg, k, v)
        self._h = ctypes.c_void_p()
        check(lib.dem2d_scene_new(ctypes.byref(cfg), ctypes.byref(self._h)), "dem2d_scene_new")

    def close(self):
        """Releases the scene (also done when it is garbage collected)."""
        if getattr(self, "_h", None) and self._h.value:
            lib.dem2d_scene_free(self._h)
            self._h = ctypes.c_void_p()

    def __del__(self):
        self.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __len__(self):
        n = ctypes.c_size_t()
        check(lib.dem2d_scene_len(self._h, ctypes.byref(n)), "dem2d_scene_len")
        return n.value

    def add_disk(self, x, y, radius, density):
        """Adds a disk at rest; returns its id. Its mass is
        ``density * pi * radius**2 * thickness``, its inertia ``m r**2 / 2``."""
        i = ctypes.c_uint32()
        check(
            lib.dem2d_scene_add_disk(self._h, x, y, radius, density, ctypes.byref(i)),
            "dem2d_scene_add_disk",
        )
        return i.value

    def set_motion(self, disk, v, omega=0.0):
        """Sets a disk's velocity ``v`` (2,) and spin."""
        check(lib.dem2d_scene_set_motion(self._h, disk, v[0], v[1], omega), "dem2d_scene_set_motion")

    def set_velocity_gradient(self, l):
        """The cell deforms as ``dh/dt = L h`` with ``L`` 2x2."""
        check(lib.dem2d_scene_set_velocity_gradient(self._h, _mat(l)), "dem2d_scene_set_velocity_gradient")

    @staticmethod
    def _stats(st):
        return {name: getattr(st, name) for name, _ in _lib.step_stats._fields_}

    def step(self, dt):
        """One step of ``dt``; returns its statistics (a dict)."""
        st = _lib.step_stats()
        check(lib.dem2d_scene_step(self._h, dt, ctypes.byref(st)), "dem2d_scene_step")
        return self._stats(st)

    def run(self, dt, steps):
        """``steps`` steps of ``dt`` in one call; the last step's statistics."""
        st = _lib.step_stats()
        done = ctypes.c_size_t()
        check(
            lib.dem2d_scene_run(self._h, dt, steps, ctypes.byref(done), ctypes.byref(st)),
            "dem2d_scene_run",
        )
        return self._stats(st)

    def compute_forces(self):
        """Evaluates the forces (and so the stress) without advancing."""
        st = _lib.step_stats()
        check(lib.dem2d_scene_compute_forces(self._h, ctypes.byref(st)), "dem2d_scene_compute_forces")
        return self._stats(st)

    def critical_time_step(self):
        dt = ctypes.c_double()
        check(lib.dem2d_scene_critical_time_step(self._h, ctypes.byref(dt)), "dem2d_scene_critical_time_step")
        return dt.value

    def _get(self, fn, width):
        n = len(self)
        a = np.zeros(n * width)
        check(getattr(lib, fn)(self._h, a.ctypes.data_as(_lib.c_double_p), a.size), fn)
        return a.reshape(n, width) if width > 1 else a

    def positions(self):
        """Positions, (n, 2)."""
        return self._get("dem2d_scene_get_positions", 2)

    def velocities(self):
        """Velocities, (n, 2) (fluctuating, in a deforming periodic cell)."""
        return self._get("dem2d_scene_get_velocities", 2)

    def spins(self):
        """Spins, (n,), counter-clockwise positive."""
        return self._get("dem2d_scene_get_spins", 1)

    def cell(self):
        """The cell matrix h, 2x2."""
        h = np.zeros(4)
        check(lib.dem2d_scene_get_cell(self._h, h.ctypes.data_as(_lib.c_double_p)), "dem2d_scene_get_cell")
        return h.reshape(2, 2)

    def stress(self, kinetic=False):
        """The average stress, 2x2, tension positive, of the forces last
        evaluated (see :meth:`compute_forces`)."""
        s = np.zeros(4)
        check(
            lib.dem2d_scene_stress(self._h, 1 if kinetic else 0, s.ctypes.data_as(_lib.c_double_p)),
            "dem2d_scene_stress",
        )
        return s.reshape(2, 2)

    def contacts(self):
        """The touching contacts: ``(pairs (nc, 2) uint32, shifts (nc, 2)
        int32, forces (nc, 2) as (f_n, f_t))``, ready for
        :func:`voidcell_analyse` and :func:`contact_fabric`."""
        n = ctypes.c_size_t()
        st = lib.dem2d_scene_get_contacts(self._h, None, None, None, 0, ctypes.byref(n))
        if st not in (_lib.STATUS_OK, _lib.STATUS_BUFFER_TOO_SMALL):
            check(st, "dem2d_scene_get_contacts")
        m = n.value
        p = np.zeros((m, 2), dtype=np.uint32)
        s = np.zeros((m, 2), dtype=np.int32)
        f = np.zeros((m, 2))
        check(
            lib.dem2d_scene_get_contacts(
                self._h,
                p.ctypes.data_as(_lib.c_uint32_p),
                s.ctypes.data_as(_lib.c_int32_p),
                f.ctypes.data_as(_lib.c_double_p),
                m,
                ctypes.byref(n),
            ),
            "dem2d_scene_get_contacts",
        )
        return p, s, f
