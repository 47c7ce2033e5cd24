"""The C library and its types, declared with ctypes to match include/dem2d.h."""

import ctypes
import ctypes.util
import os
from ctypes import POINTER, Structure, c_char_p, c_double, c_int32, c_size_t, c_uint32, c_void_p

c_double_p = POINTER(c_double)
c_uint32_p = POINTER(c_uint32)
c_int32_p = POINTER(c_int32)


# The C API version these declarations describe.
REQUIRED = (0, 3, 0)


# Functions newer than 0.2 that the package calls.
FUNCTIONS = ("dem2d_contact_fabric", "dem2d_scene_compute_forces")


def _candidates():
    env = os.environ.get("DEM2D_LIBRARY")
    if env:
        yield env
    here = os.path.dirname(os.path.abspath(__file__))
    yield os.path.join(here, "libdem2d.so")
    found = ctypes.util.find_library("dem2d")
    if found:
        yield found
    # A source checkout: python/dem2d/ beside target/.
    root = os.path.dirname(os.path.dirname(here))
    for sub in ("target/capi/libdem2d.so", "target/capi/capi/libdem2d.so"):
        yield os.path.join(root, sub)


def _load():
    tried = []
    for path in _candidates():
        if os.path.sep in path and not os.path.exists(path):
            tried.append(path)
            continue
        try:
            cand = ctypes.CDLL(path)
        except OSError as e:
            tried.append("%s (%s)" % (path, e))
            continue
        v = [c_uint32() for _ in range(3)]
        cand.dem2d_version(*[ctypes.byref(x) for x in v])
        got = tuple(x.value for x in v)
        # The same series as the package (0.y: the same minor), not older.
        if got[0] != REQUIRED[0] or got[:2] < REQUIRED[:2] or (got[0] == 0 and got[1] != REQUIRED[1]):
            tried.append("%s (version %d.%d.%d)" % ((path,) + got))
            continue
        missing = [f for f in FUNCTIONS if not hasattr(cand, f)]
        if missing:
            tried.append("%s (lacks %s: an older build?)" % (path, ", ".join(missing)))
            continue
        return cand
    raise ImportError(
        "libdem2d.so not found: set DEM2D_LIBRARY, or `make install` the C "
        "library and put its lib directory on LD_LIBRARY_PATH; tried "
        + ", ".join(tried)
    )


lib = _load()


class Dem2dError(RuntimeError):
    """A dem2d function returned a status other than DEM2D_STATUS_OK."""

    def __init__(self, status, call):
        self.status = status
        text = lib.dem2d_status_str(status).decode()
        super().__init__("%s: %s (dem2d_status %d)" % (call, text, status))


# The named constants of the header.
STATUS_OK = 0
STATUS_BUFFER_TOO_SMALL = 8
CELL_OPEN = 0
CELL_PERIODIC = 1
INTEGRATOR_VELOCITY_VERLET = 0
INTEGRATOR_SYMPLECTIC_EULER = 1
INTEGRATOR_FORWARD_EULER = 2
CONTACT_POINT_RADIUS_SPLIT = 0
CONTACT_POINT_MIDPOINT = 1
SLIP_PLUS = 1
SLIP_MINUS = -1


class slice_f64(Structure):
    _fields_ = [("data", c_double_p), ("len", c_size_t)]


class slice_u32(Structure):
    _fields_ = [("data", c_uint32_p), ("len", c_size_t)]


class slice_i32(Structure):
    _fields_ = [("data", c_int32_p), ("len", c_size_t)]


class slice_mut_f64(Structure):
    _fields_ = [("data", c_double_p), ("len", c_size_t)]


class slice_mut_u32(Structure):
    _fields_ = [("data", c_uint32_p), ("len", c_size_t)]


class pair_list(Structure):
    _fields_ = [("pairs", slice_u32), ("shifts", slice_i32)]


class fabric(Structure):
    _fields_ = [
        ("contacts", c_size_t),
        ("moment", c_double * 4),
        ("anisotropy", c_double * 4),
        ("magnitude", c_double),
        ("direction", c_double),
    ]


class voidcell_options(Structure):
    _fields_ = [
        ("force_threshold", c_double),
        ("contact_point", c_int32),
        ("contact_form_spins", c_int32),
        ("rigid_fraction", c_double),
        ("extreme_fraction", c_double),
        ("fastest_fraction", c_double),
        ("d50", c_double),
        ("slip_beta", c_double),
        ("slip_sense", c_int32),
    ]


class voidcell_input(Structure):
    _fields_ = [
        ("positions", slice_f64),
        ("radii", slice_f64),
        ("pairs", slice_u32),
        ("shifts", slice_i32),
        ("normal_forces", slice_f64),
        ("periodic", c_int32),
        ("h", c_double * 4),
        ("cell_gradient", c_double * 4),
        ("motion", slice_f64),
        ("spins", slice_f64),
    ]


class voidcell_cells(Structure):
    _fields_ = [
        ("area", slice_mut_f64),
        ("valence", slice_mut_u32),
        ("centroid", slice_mut_f64),
        ("gradient", slice_mut_f64),
        ("d_norm", slice_mut_f64),
        ("material_spin", slice_mut_f64),
        ("slip", slice_mut_f64),
    ]


class voidcell_summary(Structure):
    _fields_ = [
        ("contacts_in", c_uint32),
        ("bearing_contacts", c_uint32),
        ("rattlers", c_uint32),
        ("floating_clusters", c_uint32),
        ("floating_particles", c_uint32),
        ("nodes", c_uint32),
        ("edges", c_uint32),
        ("cells", c_uint32),
        ("area", c_double),
        ("gradient", c_double * 4),
        ("d_norm", c_double),
        ("material_spin", c_double),
        ("particle_spin", c_double),
        ("d50", c_double),
        ("rigid_cells", c_uint32),
        ("clusters", c_uint32),
        ("uniform_clusters", c_uint32),
        ("corner_particles", c_uint32),
        ("spin_match_fraction", c_double),
        ("low_valence", c_double),
        ("high_valence", c_double),
    ]


class scene_config(Structure):
    _fields_ = [
        ("max_particles", c_size_t),
        ("max_pairs", c_size_t),
        ("cell", c_double * 4),
        ("origin", c_double * 2),
        ("periodic", c_int32),
        ("kn", c_double),
        ("kt", c_double),
        ("mu", c_double),
        ("damping_ratio", c_double),
        ("integrator", c_int32),
        ("local_damping", c_double),
        ("viscous_damping", c_double),
        ("gravity", c_double * 2),
        ("skin", c_double),
        ("thickness", c_double),
    ]


class step_stats(Structure):
    _fields_ = [
        ("contacts", c_size_t),
        ("wall_contacts", c_size_t),
        ("mean_contact_force", c_double),
        ("mean_unbalanced_force", c_double),
        ("unbalanced_ratio", c_double),
        ("kinetic_translational", c_double),
        ("kinetic_rotational", c_double),
        ("max_overlap_ratio", c_double),
        ("rebuilt", c_int32),
    ]


def _declare(name, *args):
    f = getattr(lib, name)
    f.argtypes = list(args)
    f.restype = c_int32
    return f


lib.dem2d_status_str.argtypes = [c_int32]
lib.dem2d_status_str.restype = c_char_p
_declare("dem2d_version", c_uint32_p, c_uint32_p, c_uint32_p)
_declare("dem2d_contact_fabric", slice_f64, POINTER(pair_list), slice_f64, c_double_p, POINTER(fabric))
_declare("dem2d_voidcell_options_default", POINTER(voidcell_options))
_declare("dem2d_voidcell_workspace_size", c_size_t, c_size_t, POINTER(c_size_t))
_declare("dem2d_voidcell_max_cells", c_size_t, POINTER(c_size_t))
_declare(
    "dem2d_voidcell_analyse",
    POINTER(voidcell_input),
    POINTER(voidcell_options),
    c_void_p,
    c_size_t,
    POINTER(voidcell_cells),
    POINTER(c_size_t),
    POINTER(voidcell_summary),
)
_declare("dem2d_scene_config_default", POINTER(scene_config))
_declare("dem2d_scene_new", POINTER(scene_config), POINTER(c_void_p))
_declare("dem2d_scene_free", c_void_p)
_declare("dem2d_scene_add_disk", c_void_p, c_double, c_double, c_double, c_double, c_uint32_p)
_declare("dem2d_scene_len", c_void_p, POINTER(c_size_t))
_declare("dem2d_scene_set_motion", c_void_p, c_uint32, c_double, c_double, c_double)
_declare("dem2d_scene_step", c_void_p, c_double, POINTER(step_stats))
_declare("dem2d_scene_run", c_void_p, c_double, c_size_t, POINTER(c_size_t), POINTER(step_stats))
_declare("dem2d_scene_compute_forces", c_void_p, POINTER(step_stats))
_declare("dem2d_scene_critical_time_step", c_void_p, c_double_p)
_declare("dem2d_scene_get_positions", c_void_p, c_double_p, c_size_t)
_declare("dem2d_scene_get_velocities", c_void_p, c_double_p, c_size_t)
_declare("dem2d_scene_get_spins", c_void_p, c_double_p, c_size_t)
_declare("dem2d_scene_get_cell", c_void_p, c_double_p)
_declare("dem2d_scene_stress", c_void_p, c_int32, c_double_p)
_declare("dem2d_scene_set_velocity_gradient", c_void_p, c_double_p)
_declare("dem2d_scene_get_contacts", c_void_p, c_uint32_p, c_int32_p, c_double_p, c_size_t, POINTER(c_size_t))


def check(status, call):
    if status != STATUS_OK:
        raise Dem2dError(status, call)
