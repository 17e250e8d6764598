/*
 * vfix plugin ABI, version 2.0.
 *
 * The contract between the vfix engine and every plugin. A shared library
 * exports one C function, `vfix_get_entry`, returning a static entry struct
 * that begins with the ABI version it was built against, as CLAP's
 * clap_plugin_entry does. The entry's init() is called once after the
 * library is opened, deinit() once before it is closed, and get_factory()
 * hands out the plugin factory ("vfix.plugin-factory/1"): how many plugins
 * the library carries, each one's descriptor, and create/destroy. Everything
 * else (the per-kind function tables) is reached from the factory by a
 * versioned string id ("vfix.fixture/1", "vfix.device/2", ...).
 *
 * ABI 1.x libraries (one descriptor from `vfix_plugin_entry`) still load:
 * the engine adapts them (see docs/plugin-guide.md, "Plugins built for ABI
 * 1"). This header describes only ABI 2.
 *
 * Conventions (all of them, everywhere in this file and in <vfix/sdk.hpp>):
 *  - Units are SI: m, s, kg, N, N/m, N*s/m, rad. Millimetres exist only in
 *    files and scripts, converted once by the engine before a plugin sees them.
 *  - Rotations are 3x3 matrices stored row-major in 9 doubles.
 *  - Names carry frames (Drake's monogram notation): `p_WT` is the position of
 *    the tool frame T in the world/base frame W, `R_WT` its orientation,
 *    `v_WT_W` the tool's linear velocity expressed in W, `f_T_W` a force acting
 *    on the tool expressed in W. For a device, W is the device's base frame.
 *  - Every function is tagged, as in CLAP, with the thread it may be called
 *    on and, after `&`, the lifecycle state it may be called in:
 *      [main-thread]    the thread that loaded the library and created the
 *                       instance; may allocate, block and take locks.
 *      [haptic-thread]  the real-time loop: no allocation, no locks, no
 *                       blocking I/O, no exceptions, bounded time.
 *      [thread-safe]    any thread, concurrently with the others, the haptic
 *                       thread included: so it never allocates, locks or
 *                       blocks either.
 *    e.g. `[haptic-thread & active]`. No other tags are used.
 *  - Structs that may grow begin with `struct_size`; a reader uses only the
 *    fields that fit in the size the writer declared.
 */
#ifndef VFIX_ABI_H
#define VFIX_ABI_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* A major version changes the layout or the meaning of what is there; a
 * minor one only appends fields to struct_size-guarded structs. */
#define VFIX_ABI_VERSION_MAJOR 2u
#define VFIX_ABI_VERSION_MINOR 1u
#define VFIX_ABI_VERSION_REVISION 0u
/* The major version under its ABI 1 names. */
#define VFIX_ABI_VERSION VFIX_ABI_VERSION_MAJOR
#define VFIX_ABI_MINOR VFIX_ABI_VERSION_MINOR

#define VFIX_ENTRY_SYMBOL "vfix_get_entry"
/* What an ABI 1.x library exports instead (returning one descriptor). */
#define VFIX_ENTRY_SYMBOL_ABI1 "vfix_plugin_entry"

#if defined(_WIN32)
#define VFIX_EXPORT __declspec(dllexport)
#else
#define VFIX_EXPORT __attribute__((visibility("default")))
#endif

/* ------------------------------------------------------------------------ */
/* Parameter schemas                                                         */
/* ------------------------------------------------------------------------ */

typedef enum vfix_kind {
  VFIX_KIND_FIXTURE = 1,
  VFIX_KIND_BEHAVIOR = 2, /* ABI 1.2 */
  VFIX_KIND_DEVICE = 3
} vfix_kind;

typedef enum vfix_param_type {
  VFIX_PARAM_REAL = 1,   /* double, with a unit */
  VFIX_PARAM_INT = 2,    /* integer carried in `number` */
  VFIX_PARAM_BOOL = 3,   /* 0 or 1 carried in `number` */
  VFIX_PARAM_STRING = 4, /* text in `string`; no range */
  VFIX_PARAM_VEC3 = 5,   /* three doubles in `vec`, one unit, range per component */
  VFIX_PARAM_MODEL = 6,  /* ABI 1.1: the name of a surface model of the scene */
  VFIX_PARAM_CURVE = 7   /* ABI 1.1: the name of a curve model of the scene */
} vfix_param_type;

/* The parameter may be changed with set_param while the instance runs. */
#define VFIX_PARAM_FLAG_RUNTIME 1u
/* MODEL and CURVE parameters (ABI 1.1) carry the name of a scene model in
 * `string`, defaulting to `default_string`; they are never runtime. The
 * engine refuses to create a plugin whose non-empty name matches no model of
 * that kind; "" binds none (for a model the plugin can do without). */

typedef struct vfix_param_desc {
  const char *name;           /* snake_case, unique within the plugin */
  uint32_t type;              /* vfix_param_type */
  uint32_t flags;             /* VFIX_PARAM_FLAG_* */
  const char *unit;           /* SI unit expression ("N/m", "N*s/m", "m"); "" = none */
  double default_value;       /* REAL, INT, BOOL */
  double default_vec[3];      /* VEC3 */
  double min;                 /* inclusive; REAL, INT, VEC3 (per component) */
  double max;                 /* inclusive */
  const char *default_string; /* STRING */
  const char *doc;            /* one sentence */
} vfix_param_desc;

/* One parameter's value. Which field is meaningful follows the type. */
typedef struct vfix_param_value {
  double number;
  double vec[3];
  const char *string; /* valid for the duration of the call only */
} vfix_param_value;

/* ------------------------------------------------------------------------ */
/* Host services                                                             */
/* ------------------------------------------------------------------------ */

typedef enum vfix_log_level {
  VFIX_LOG_DEBUG = 0,
  VFIX_LOG_INFO = 1,
  VFIX_LOG_WARN = 2,
  VFIX_LOG_ERROR = 3
} vfix_log_level;

struct vfix_model;
struct vfix_model_api;
struct vfix_guard_api;

typedef struct vfix_host {
  uint32_t struct_size;
  uint32_t abi_version;
  void *host_data;
  /* [thread-safe] Queue one line for the engine's log; the
   * text is copied (truncated at 255 bytes), and dropped, counted, when the
   * queue is full. Never blocks. */
  void (*log)(const struct vfix_host *host, int32_t level, const char *text);
  /* [thread-safe] Monotonic engine clock in seconds. */
  double (*now)(const struct vfix_host *host);
  /* [main-thread] The scene's model bound to a MODEL or CURVE parameter,
   * by the name the parameter holds, or NULL when there is none. The
   * handle lives as long as the host. */
  const struct vfix_model *(*find_model)(const struct vfix_host *host, const char *name);
  /* The model queries; static, never NULL when find_model is present. */
  const struct vfix_model_api *model_api;
  /* ABI 2.1 (present when struct_size covers it): the guardian, a process
   * apart from the engine that sends a device's zero command when the
   * engine dies or stops beating (docs/devices.md, "The guardian"). NULL
   * when this host runs none. Static. */
  const struct vfix_guard_api *guard;
} vfix_host;

/* The guardian's slots. A device whose hardware keeps its last command for
 * ever (the dVRK has no command timeout) opens a slot for the UDP socket it
 * commands through, and keeps in it the datagram that makes the hardware
 * safe (zero force, hold) and where it goes. When the engine's haptic loop
 * stops beating for the slot's timeout (a stall, SIGSTOP) or the engine's
 * process ends without saying goodbye (kill -9, a segfault in a plugin),
 * the guardian sends that datagram on its copy of the socket, from the
 * engine's own address and port, within a few milliseconds. */
typedef struct vfix_guard_api {
  uint32_t struct_size;
  uint32_t reserved;
  /* [main-thread] A slot for `socket_fd` (the guardian takes a copy; close
   * the slot before the socket). `name` names the device in the guardian's
   * log; timeout_s (0 < t <= 60): heartbeat silence after which it sends.
   * Returns the slot (>= 0), or -1 with a NUL-terminated reason in
   * `error`. */
  int32_t (*open)(const vfix_host *host, int32_t socket_fd, const char *name, double timeout_s,
                  char *error, size_t error_size);
  /* [thread-safe, real-time safe] The datagram (at most 1024 bytes) to send
   * to ipv4:port (host byte order) if the engine stops, replacing the last;
   * the slot is armed. 0 on success; -1 when another thread is writing the
   * slot at this moment (call again; nothing waits), -2 for a bad argument. */
  int32_t (*arm)(const vfix_host *host, int32_t slot, uint32_t ipv4, uint16_t port,
                 const void *datagram, size_t length);
  /* [thread-safe, real-time safe] Nothing to send: the device is safe
   * already (deactivated, its final zero sent). */
  void (*disarm)(const vfix_host *host, int32_t slot);
  /* [main-thread] Give the slot back; the guardian closes its copy. */
  void (*close)(const vfix_host *host, int32_t slot);
} vfix_guard_api;

/* ------------------------------------------------------------------------ */
/* The entry and the plugin factory                                          */
/* ------------------------------------------------------------------------ */

typedef struct vfix_version {
  uint32_t major;    /* VFIX_ABI_VERSION_MAJOR */
  uint32_t minor;    /* VFIX_ABI_VERSION_MINOR */
  uint32_t revision; /* VFIX_ABI_VERSION_REVISION */
} vfix_version;

#define VFIX_VERSION_INIT \
  { VFIX_ABI_VERSION_MAJOR, VFIX_ABI_VERSION_MINOR, VFIX_ABI_VERSION_REVISION }

/* What one plugin is: static data, no functions. */
typedef struct vfix_plugin_descriptor {
  uint32_t struct_size;    /* sizeof(vfix_plugin_descriptor) as built */
  uint32_t kind;           /* vfix_kind */
  uint32_t param_count;
  uint32_t reserved;       /* 0 */
  const char *name;        /* snake_case; unique per kind, across every loaded library */
  const char *version;     /* semantic version "MAJOR.MINOR.PATCH" */
  const char *description; /* one sentence */
  const vfix_param_desc *params;
} vfix_plugin_descriptor;

#define VFIX_PLUGIN_FACTORY_ID "vfix.plugin-factory/1"

/* The plugins one library carries, by index 0 .. get_plugin_count()-1. The
 * count, the descriptors and the tables get_interface returns are static:
 * the same for the life of the library (between init and deinit). */
typedef struct vfix_plugin_factory {
  uint32_t struct_size; /* sizeof(vfix_plugin_factory) as built */
  uint32_t reserved;
  /* [main-thread] How many plugins the library carries (at least 1). */
  uint32_t (*get_plugin_count)(const struct vfix_plugin_factory *factory);
  /* [main-thread] Plugin `index`'s descriptor (static), or NULL when index
   * is not below the count. */
  const vfix_plugin_descriptor *(*get_plugin_descriptor)(const struct vfix_plugin_factory *factory,
                                                         uint32_t index);
  /* [main-thread] Create an instance of plugin `index`. `values` holds the
   * descriptor's `param_count` values in schema order, already checked
   * against the schema by the host. Returns NULL and writes a
   * NUL-terminated reason into `error` on failure. */
  void *(*create_plugin)(const struct vfix_plugin_factory *factory, uint32_t index,
                         const vfix_host *host, const vfix_param_value *values, char *error,
                         size_t error_size);
  /* [main-thread] Destroy an instance of plugin `index` (any lifecycle state). */
  void (*destroy_plugin)(const struct vfix_plugin_factory *factory, uint32_t index,
                         void *instance);
  /* [thread-safe] Plugin `index`'s function table for `id` (its kind's:
   * "vfix.fixture/1", "vfix.device/2", "vfix.behavior/1"; or an optional
   * one, such as a device's "vfix.device-check/1" of <vfix/device_check.h>),
   * or NULL for an id it does not provide. Static. */
  const void *(*get_interface)(const struct vfix_plugin_factory *factory, uint32_t index,
                               const char *id);
} vfix_plugin_factory;

/* The library's entry, a static struct. */
typedef struct vfix_entry {
  /* VFIX_VERSION_INIT: the ABI the library was built against. The engine
   * reads this first and nothing else of a major version it does not
   * speak. */
  vfix_version abi;
  /* [main-thread] Called once, right after the library is opened and before
   * any other call into it; `plugin_path` is the library's file. Keep it
   * quick: a scan of the plugin directories opens every library. false
   * refuses the library (nothing else is called, deinit neither). */
  bool (*init)(const char *plugin_path);
  /* [main-thread] Called once, after the last instance is destroyed and
   * right before the library is closed. No call into the library follows. */
  void (*deinit)(void);
  /* [thread-safe] The factory for `factory_id` (VFIX_PLUGIN_FACTORY_ID), or
   * NULL for an id the library does not provide. Static until deinit. */
  const void *(*get_factory)(const char *factory_id);
} vfix_entry;

/* [main-thread] The one exported symbol, VFIX_ENTRY_SYMBOL:
 *   VFIX_EXPORT const vfix_entry *vfix_get_entry(void);
 * Called before init; returns the same static struct every time. */
typedef const vfix_entry *(*vfix_get_entry_fn)(void);

/* ------------------------------------------------------------------------ */
/* Virtual-fixture elements (the paper's Algorithm 1)                        */
/* ------------------------------------------------------------------------ */

/* One virtual-fixture element: a compliance frame C = [R_WC, p_WC] and
 * per-axis gains. The renderer computes, per axis i of C,
 *   e = R_WC^T (p_WT - p_WC),  v = R_WC^T v_WT_W
 *   e_i > 0 : e_i <- max(e_i - deadband_pos_i, 0),  g_i = a_pos_i - k_pos_i e_i - b_pos_i v_i
 *   e_i <= 0: e_i <- min(e_i + deadband_neg_i, 0),  g_i = a_neg_i - k_neg_i e_i - b_neg_i v_i
 *   f_T_W = R_WC g
 * so vfix gains are positive to pull back (a spring k >= 0, a damper b >= 0).
 * The dVRK's prmCartesianImpedance uses P = -k, D = -b, Bias = a. */
typedef struct vfix_vf_element {
  double R_WC[9]; /* row-major; columns are C's axes in W */
  double p_WC[3]; /* m */
  double k_pos[3], k_neg[3]; /* N/m */
  double b_pos[3], b_neg[3]; /* N*s/m */
  double a_pos[3], a_neg[3]; /* N */
  double deadband_pos[3], deadband_neg[3]; /* m, >= 0 */
} vfix_vf_element;

/* ------------------------------------------------------------------------ */
/* Models: "vfix.model/1", what fixtures query at each tick                  */
/* ------------------------------------------------------------------------ */

/* A model is a surface (a triangle mesh) or a curve, owned by the engine and
 * registered to the world frame W. The engine may replace its geometry while
 * the loop runs (registration updates the model live): every query reads the
 * snapshot current at that call, and `generation` counts the replacements.
 * A fixture names its models with MODEL (surface) and CURVE parameters,
 * whose value is the model's name in the scene, and resolves them once with
 * vfix_host.find_model on the main thread. */
typedef struct vfix_model vfix_model;

typedef enum vfix_model_kind {
  VFIX_MODEL_SURFACE = 1,
  VFIX_MODEL_CURVE = 2
} vfix_model_kind;

/* What a coherent query remembers between calls (the previous answer),
 * owned by the caller: one per model and per thread that queries it. Opaque;
 * zero-initialise it, or zero it to forget. Any content is safe: the engine
 * checks it and starts afresh from a foreign, stale or corrupt cache. */
typedef struct vfix_query_cache {
  uint64_t words[32];
} vfix_query_cache;

typedef enum vfix_feature {
  VFIX_FEATURE_NONE = 0,
  VFIX_FEATURE_FACE = 1,
  VFIX_FEATURE_EDGE = 2,
  VFIX_FEATURE_VERTEX = 3
} vfix_feature;

typedef struct vfix_surface_point {
  uint32_t struct_size;
  uint32_t triangle;       /* index in the current snapshot */
  uint32_t feature;        /* vfix_feature the point lies on */
  uint32_t reserved;
  double p_W[3];           /* m, the closest point on the surface */
  double n_W[3];           /* unit, outward angle-weighted pseudonormal there */
  double signed_distance;  /* m, + outside, - inside (closed meshes) */
  double bary[3];          /* barycentric coordinates in `triangle` */
  double stiffness;        /* N/m, the triangle's annotation; NaN when the model has none */
} vfix_surface_point;

typedef struct vfix_curve_point {
  uint32_t struct_size;
  uint32_t segment;        /* polyline segment of the current snapshot */
  double p_W[3];           /* m, the closest point on the curve */
  double tangent_W[3];     /* unit, towards increasing s */
  double n_W[3];           /* unit normal of the surface the curve lies on,
                              or zero when the curve has no surface */
  double s;                /* m, arc length of p_W from the start */
  double length;           /* m, the curve's length */
  double distance;         /* m, from the query to p_W */
} vfix_curve_point;

typedef struct vfix_model_api {
  uint32_t struct_size;
  uint32_t reserved;
  /* [haptic-thread] The exact closest point on the surface model, coherent
   * from `cache` (which may be NULL: a search from scratch; one cache per
   * thread that queries). Returns 0 and fills `out`; non-zero, leaving `out` untouched,
   * for a non-finite query, an empty model or a curve model. No allocation,
   * lock or exception; time bounded by the model's size. */
  int32_t (*closest_surface)(const vfix_model *model, const double p_W[3],
                             vfix_query_cache *cache, vfix_surface_point *out);
  /* [haptic-thread] Likewise on a curve model (one cache per thread). */
  int32_t (*closest_curve)(const vfix_model *model, const double p_W[3],
                           vfix_query_cache *cache, vfix_curve_point *out);
  /* [thread-safe] vfix_model_kind */
  uint32_t (*kind)(const vfix_model *model);
  /* [thread-safe] How many times the geometry was replaced (0 at first). */
  uint64_t (*generation)(const vfix_model *model);
  /* ABI 1.3 (present when struct_size covers it). [haptic-thread] The point
   * of a curve model at arc length s (m, clamped to [0, length]): p_W,
   * tangent_W, n_W, s, length and segment as closest_curve fills them,
   * distance 0. What follows a path at a speed (autonomous_scan along a
   * planned raster) needs it; non-zero for a surface model or a non-finite
   * s. No allocation, lock or exception; O(log n). */
  int32_t (*curve_at)(const vfix_model *model, double s, vfix_curve_point *out);
} vfix_model_api;

/* ------------------------------------------------------------------------ */
/* Fixtures: "vfix.fixture/1"                                                */
/* ------------------------------------------------------------------------ */

#define VFIX_FIXTURE_INTERFACE "vfix.fixture/1"

/* What a fixture sees of the master's tool at one tick, in the scene's world
 * frame W (the master, slave and model frames are registered to W). */
typedef struct vfix_fixture_input {
  uint32_t struct_size;
  uint32_t reserved;
  double t;          /* s, loop time of this tick */
  double p_WT[3];    /* m */
  double R_WT[9];    /* row-major */
  double v_WT_W[3];  /* m/s */
  double w_WT_W[3];  /* rad/s */
} vfix_fixture_input;

/* vfix_fixture_info.flags */
/* The force may jump when the fixture engages or disengages (the number of
 * elements it returns changes): curve following's capture radius. The
 * conformance suite's continuity check allows a jump exactly there. */
#define VFIX_FIXTURE_FLAG_ENGAGES 1u

typedef struct vfix_fixture_info {
  uint32_t struct_size;
  uint32_t max_elements;  /* most elements one evaluate can return */
  double max_stiffness;   /* N/m, bound on every k of every element */
  double max_force;       /* N, bound on every |a| (bias) of every element:
                             the force of an element on a tool at rest at its
                             frame's origin. Springs add at most
                             max_stiffness * |e| on top. */
  /* ABI 1.1 (present when struct_size covers them) */
  uint32_t flags;         /* VFIX_FIXTURE_FLAG_* */
  uint32_t reserved;
  double max_damping;     /* N*s/m, bound on every b of every element */
} vfix_fixture_info;

typedef struct vfix_fixture_api {
  uint32_t struct_size;
  uint32_t reserved;
  /* [haptic-thread] Write at most `capacity` elements; return how many
   * (0 = inactive this tick). No allocation, lock, block or exception. */
  uint32_t (*evaluate)(void *instance, const vfix_fixture_input *in,
                       vfix_vf_element *out, uint32_t capacity);
  /* [main-thread] Change a VFIX_PARAM_FLAG_RUNTIME parameter; safe while
   * evaluate runs. Returns 0, or non-zero with a reason in `error`. */
  int32_t (*set_param)(void *instance, uint32_t index,
                       const vfix_param_value *value, char *error,
                       size_t error_size);
  /* [thread-safe] Static facts the host and the conformance suite use. */
  void (*get_info)(void *instance, vfix_fixture_info *out);
} vfix_fixture_api;

/* ------------------------------------------------------------------------ */
/* Devices: "vfix.device/1" (CRTK names, ros2_control lifecycle)             */
/* ------------------------------------------------------------------------ */

/* ABI 2: lifecycle calls return vfix_lifecycle_status, read and write may
 * return VFIX_RW_FAULT, and the table gains cleanup and on_error. (An ABI
 * 1.x library answers "vfix.device/1", the same table without them.) */
#define VFIX_DEVICE_INTERFACE "vfix.device/2"

typedef enum vfix_device_role {
  VFIX_ROLE_MASTER = 1, /* impedance device under the operator's hand */
  VFIX_ROLE_SLAVE = 2   /* admittance robot at the tissue */
} vfix_device_role;

/* CRTK operating_state */
typedef enum vfix_operating_state {
  VFIX_OPSTATE_DISABLED = 0,
  VFIX_OPSTATE_ENABLED = 1,
  VFIX_OPSTATE_PAUSED = 2,
  VFIX_OPSTATE_FAULT = 3
} vfix_operating_state;

typedef enum vfix_rw_status {
  VFIX_RW_OK = 0,
  VFIX_RW_ERROR = 1,      /* this call failed (a refused command, a dropped
                             datagram); the loop counts it, and an error on
                             every tick for longer than the device's watchdog
                             faults the device */
  VFIX_RW_DEACTIVATE = 2, /* the device asks to leave the active state */
  VFIX_RW_FAULT = 3       /* ABI 2: the device is faulted (the arm reports
                             FAULT, the link is gone): the host stops calling
                             read and write, zeroes the force and recovers it
                             through on_error (see the lifecycle below) */
} vfix_rw_status;

/* What a lifecycle call (configure, cleanup, activate, deactivate, on_error)
 * returns; ros2_control's CallbackReturn. */
typedef enum vfix_lifecycle_status {
  VFIX_LIFECYCLE_SUCCESS = 0, /* done: the device is in the call's target state */
  VFIX_LIFECYCLE_FAILURE = 1, /* refused (the peer is not there, the call is out of
                                 order): the state is unchanged, and the same
                                 call may be tried again */
  VFIX_LIFECYCLE_ERROR = 2    /* the device is faulted: the host calls on_error */
} vfix_lifecycle_status;

#define VFIX_MEASURED_CP 1u /* pose valid */
#define VFIX_MEASURED_CV 2u /* twist valid */
#define VFIX_MEASURED_CF 4u /* wrench valid */

typedef struct vfix_device_state {
  uint32_t struct_size;
  uint32_t valid;          /* VFIX_MEASURED_* bits */
  double t_sample;         /* s, engine clock when the sample was taken;
                              the engine's watchdog reads it */
  double p_WT[3];          /* measured_cp, m */
  double R_WT[9];          /* measured_cp, row-major */
  double v_WT_W[3];        /* measured_cv, m/s */
  double w_WT_W[3];        /* measured_cv, rad/s */
  double f_T_W[3];         /* measured_cf: force on the tool, N, spatial */
  double tau_T_W[3];       /* measured_cf: torque, N*m, spatial */
  uint32_t buttons;        /* one bit per button or pedal: VFIX_BUTTON_* */
  uint32_t operating_state;/* vfix_operating_state; FAULT faults the device as
                              VFIX_RW_FAULT does (the dVRK's arm in FAULT) */
  uint32_t is_homed;
  uint32_t is_busy;
} vfix_device_state;

/* Buttons and pedals (ABI 1.2, names only: the bits were device-defined
 * before). The dVRK's foot pedals and the MTM's own switches have fixed
 * bits, so that a script's pedal("coag") means the same on every master;
 * bits 8 to 31 are the device's own (its documentation names them). */
#define VFIX_BUTTON_CLUTCH (1u << 0)   /* dVRK pedal "clutch" */
#define VFIX_BUTTON_COAG (1u << 1)     /* dVRK pedal "coag" (the monopolar one) */
#define VFIX_BUTTON_CAMERA (1u << 2)   /* dVRK pedal "camera" */
#define VFIX_BUTTON_BICOAG (1u << 3)   /* dVRK pedal "bicoag" */
#define VFIX_BUTTON_OPERATOR (1u << 4) /* operator present (head sensor / dead man) */
#define VFIX_BUTTON_GRIPPER (1u << 5)  /* MTM gripper closed */
#define VFIX_BUTTON_DEVICE_FIRST 8u    /* first device-defined bit */

/* Command modes, a bit each in vfix_device_info.command_modes. */
#define VFIX_CMD_NONE 0u       /* hold: zero wrench for a master, stop for a slave */
#define VFIX_CMD_SERVO_CF 1u   /* spatial wrench f_T_W, tau_T_W */
#define VFIX_CMD_SERVO_CP 2u   /* pose p_des_WT, R_des_WT */
#define VFIX_CMD_SERVO_CI 4u   /* impedance elements rendered on the device */
#define VFIX_CMD_ADMITTANCE 8u /* the paper's slave MLC inputs (Fig. 3) */

#define VFIX_MAX_CI_ELEMENTS 4u

typedef struct vfix_device_command {
  uint32_t struct_size;
  uint32_t mode;            /* one VFIX_CMD_* */
  double f_T_W[3];          /* servo_cf, N, spatial */
  double tau_T_W[3];        /* servo_cf, N*m, spatial */
  double p_des_WT[3];       /* servo_cp / admittance x_des, m */
  double R_des_WT[9];       /* servo_cp, row-major */
  double v_des_WT_W[3];     /* feed-forward velocity, m/s */
  double f_des;             /* admittance: desired force along n_d, N */
  double n_d_W[3];          /* admittance: force-controlled direction (unit or 0) */
  double admittance_gain;   /* admittance: m/(N*s), velocity per newton of force error */
  uint32_t ci_count;        /* servo_ci */
  uint32_t ci_flags;        /* servo_ci: VFIX_CI_* (ABI 1.4; was reserved, 0) */
  vfix_vf_element ci[VFIX_MAX_CI_ELEMENTS];
} vfix_device_command;

/* servo_ci (ABI 1.4). A master that declares VFIX_CMD_SERVO_CI is sent
 * mode VFIX_CMD_SERVO_CI every tick with BOTH the elements the scene
 * rendered this tick (ci[0..ci_count), in W, vfix's sign convention) AND in
 * f_T_W the force the engine computed from them (saturated to max_force,
 * plus any behaviour force and mode-switch blend): a device renders the
 * elements itself when it can express them exactly, and otherwise streams
 * f_T_W. VFIX_CI_EXACT says the elements alone give f_T_W at the sampled
 * state (no behaviour force, no blend, no saturation, every element fits in
 * ci[]); without it only f_T_W is the command. A silent master gets
 * VFIX_CMD_NONE (zero force) as before. */
#define VFIX_CI_EXACT 1u

typedef struct vfix_device_info {
  uint32_t struct_size;
  uint32_t role;           /* vfix_device_role */
  uint32_t command_modes;  /* VFIX_CMD_* bits the device accepts */
  uint32_t reserved;
  double max_force;        /* N, the device's force limit; the renderer saturates to it */
  double watchdog;         /* s, silence after which the engine zeroes the output */
} vfix_device_info;

/* Why a networked device dropped an incoming datagram (ABI 1.4): a slot
 * each in vfix_device_link_stats.rejected. */
typedef enum vfix_link_reject {
  VFIX_REJECT_FOREIGN_SENDER = 0, /* not from the configured peer */
  VFIX_REJECT_OVERSIZE = 1,       /* longer than the protocol allows */
  VFIX_REJECT_LENGTH = 2,         /* not the protocol's fixed length */
  VFIX_REJECT_MALFORMED = 3,      /* the parser refused it (bad JSON, bad header) */
  VFIX_REJECT_CHECKSUM = 4,
  VFIX_REJECT_SEQUENCE = 5,       /* stale or repeated sequence number */
  VFIX_REJECT_VALUE = 6,          /* NaN or out-of-range field */
  VFIX_REJECT_SOCKET = 7,         /* the socket call failed */
  VFIX_REJECT_COUNT = 8
} vfix_link_reject;

typedef struct vfix_device_link_stats {
  uint32_t struct_size;
  uint32_t reserved;
  uint64_t received;      /* datagrams accepted */
  uint64_t sent;          /* datagrams sent */
  uint64_t send_dropped;  /* not sent: the socket's buffer was full */
  uint64_t rejected[VFIX_REJECT_COUNT];
  uint64_t silent_trips;  /* the device's own watchdog fired (peer silent, or no
                             write() within the watchdog: the host stalled) */
  uint64_t fallbacks;     /* commands sent in a fallback form (device-defined:
                             the dVRK's force stream instead of servo_ci) */
  double last_force;      /* N, the norm of the force the device last commanded
                             its hardware (for an impedance, at the last
                             measured pose): 0 after a zero command. What the
                             conformance suite holds to zero on stop and on
                             watchdog, and to max_force always. */
  /* ABI 2.1. Datagrams the kernel dropped before the device could read
   * them (its socket's receive buffer was full: a flood, or a reader too
   * slow), beside the device's own rejects; VFIX_LINK_NOT_COUNTED when the
   * device does not count them (a plugin built before 2.1 leaves the
   * host's preset). */
  uint64_t kernel_dropped;
} vfix_device_link_stats;
#define VFIX_LINK_NOT_COUNTED UINT64_MAX

/* Lifecycle (ros2_control's hardware component, with its error path):
 *
 *   create -> unconfigured -configure-> inactive -activate-> active
 *   active -deactivate-> inactive -cleanup-> unconfigured
 *   any of those -fault-> fault -on_error-> unconfigured (SUCCESS)
 *                                          or finalized  (FAILURE, ERROR)
 *   any state -destroy-> gone
 *
 * inactive: read allowed, no commands; active: read and write. A fault is
 * a lifecycle call returning VFIX_LIFECYCLE_ERROR, read or write returning
 * VFIX_RW_FAULT or a state with operating_state FAULT, or the host finding
 * the device lost (errors or silence on every tick for longer than it
 * allows). From then on the host calls neither read nor write; it sends the
 * other devices zero force (a slave holds), and on the main thread calls
 * on_error, then configure and activate again, with a backoff between
 * attempts; the force comes back through a ramp from zero. A finalized
 * device is destroyed and created anew from its parameters. deactivate,
 * on_error and destroy must leave the hardware with zero force, whatever
 * they return. */
typedef struct vfix_device_api {
  uint32_t struct_size;
  uint32_t reserved;
  /* [main-thread & unconfigured] Open links, check the peer. Returns
   * vfix_lifecycle_status; a reason in `error` when not SUCCESS. */
  int32_t (*configure)(void *instance, char *error, size_t error_size);
  /* [main-thread & inactive] Enable: commands follow. vfix_lifecycle_status. */
  int32_t (*activate)(void *instance, char *error, size_t error_size);
  /* [main-thread & active] Send zero force, stop accepting commands.
   * vfix_lifecycle_status; the host treats the device as inactive after it
   * whatever it returns (ERROR: faulted too). */
  int32_t (*deactivate)(void *instance);
  /* [haptic-thread & inactive|active] Fill the latest measured state.
   * Returns vfix_rw_status. */
  int32_t (*read)(void *instance, double t, vfix_device_state *state);
  /* [haptic-thread & active] Apply a command. Returns vfix_rw_status. */
  int32_t (*write)(void *instance, double t, const vfix_device_command *cmd);
  /* [thread-safe] Fill `out` as far as out->struct_size (set by the host)
   * goes. */
  void (*get_info)(void *instance, vfix_device_info *out);
  /* [main-thread] As for fixtures; may be NULL when nothing is runtime. */
  int32_t (*set_param)(void *instance, uint32_t index,
                       const vfix_param_value *value, char *error,
                       size_t error_size);
  /* [thread-safe] May be NULL. The link's counters since create: what a
   * networked device received, sent and rejected, by reason. Returns 0 and
   * fills `out` as far as out->struct_size goes; non-zero for a device
   * without a link. */
  int32_t (*get_link_stats)(void *instance, vfix_device_link_stats *out);
  /* ABI 2. [main-thread & inactive] Undo configure: close links, free what
   * configure took. vfix_lifecycle_status; SUCCESS -> unconfigured. */
  int32_t (*cleanup)(void *instance, char *error, size_t error_size);
  /* ABI 2. [main-thread & fault] The device faulted (in any state): zero
   * the force if the hardware still listens, close what configure opened,
   * forget the fault. SUCCESS -> unconfigured (configure may follow);
   * FAILURE or ERROR -> finalized (the host destroys the instance and may
   * create a new one). A reason in `error` when not SUCCESS. */
  int32_t (*on_error)(void *instance, char *error, size_t error_size);
} vfix_device_api;

/* ------------------------------------------------------------------------ */
/* Behaviours: "vfix.behavior/1" (ABI 1.2), the paper's TeleOp modes         */
/* ------------------------------------------------------------------------ */

/* A behaviour maps the master's and the slave's state (and, through MODEL
 * parameters, the scene's models) to what the master renders and what the
 * slave is commanded, once per tick (the paper's section 2: TeleOp "based on
 * the ... state information and the current behavior mode ... determines
 * appropriate admittance commands [for the slave] ... [and] impedance
 * commands [for the master]"). The engine evaluates the scene's fixtures at
 * the master's tool first and hands their elements to the behaviour, which
 * keeps them (the operator feels the model), replaces or extends them, and
 * fills the slave's command. One behaviour is active at a time; a switch,
 * requested from any thread, takes effect between two ticks, and the engine
 * ramps from the old behaviour's output to the new one's over a set time
 * (it evaluates both meanwhile), so no force is stepped. */

#define VFIX_BEHAVIOR_INTERFACE "vfix.behavior/1"

/* vfix_behavior_input.flags */
#define VFIX_BEHAVIOR_MASTER_SILENT 1u /* the master's watchdog tripped: its state is stale */
#define VFIX_BEHAVIOR_SLAVE_SILENT 2u  /* likewise for the slave */
#define VFIX_BEHAVIOR_NO_SLAVE 4u      /* the scene has no slave: `slave` is NULL */
#define VFIX_BEHAVIOR_RAMPING_OUT 8u   /* this behaviour was switched away from and is
                                          being faded out: evaluate as usual */

typedef struct vfix_behavior_input {
  uint32_t struct_size;
  uint32_t flags;                  /* VFIX_BEHAVIOR_* above */
  double t;                        /* s, loop time of this tick */
  double dt;                       /* s, the loop's period */
  double t_entered;                /* s, loop time at which enter() was called */
  const vfix_device_state *master; /* never NULL; W = the scene's world frame */
  const vfix_device_state *slave;  /* NULL with VFIX_BEHAVIOR_NO_SLAVE */
} vfix_behavior_input;

/* vfix_behavior_output.flags */
/* The behaviour has finished what it does (a scan's pattern is complete);
 * the engine reports it and a script may switch on it. It stays active. */
#define VFIX_BEHAVIOR_DONE 1u

typedef struct vfix_behavior_output {
  uint32_t struct_size;
  uint32_t flags;                     /* VFIX_BEHAVIOR_DONE */
  /* What the master renders with Algorithm 1 (render/): the host preloads
   * the scene's fixture elements at the master's tool this tick, count in
   * master_count. Keep them to let the operator feel the model, set
   * master_count to 0 to drop them, or overwrite/append up to
   * master_capacity. */
  vfix_vf_element *master_elements;   /* host-owned buffer */
  uint32_t master_capacity;           /* set by the host */
  uint32_t master_count;              /* preloaded by the host, final value by the behaviour */
  double master_f_W[3];               /* N, a force on the master's tool added to the
                                         rendered one (spatial, W); host zeroes it */
  /* The slave's command, preset by the host to VFIX_CMD_NONE (hold) with
   * struct_size filled; NULL with VFIX_BEHAVIOR_NO_SLAVE. Modes: SERVO_CP
   * (motion) or ADMITTANCE (hybrid motion/force along n_d, the paper's Fig. 3
   * MLC inputs x_des, f_des, n_d). */
  vfix_device_command *slave;
} vfix_behavior_output;

/* vfix_behavior_info.flags */
#define VFIX_BEHAVIOR_NEEDS_SLAVE 1u /* refuses to run without a slave */

typedef struct vfix_behavior_info {
  uint32_t struct_size;
  uint32_t flags;             /* VFIX_BEHAVIOR_NEEDS_SLAVE */
  double max_master_force;    /* N, bound on |master_f_W| */
  double max_slave_force;     /* N, bound on |f_des| of an admittance command */
  uint32_t max_master_elements; /* elements it writes beyond the preloaded ones */
  uint32_t reserved;
  double max_stiffness;       /* N/m, bound on every k of the elements it writes */
  double max_damping;         /* N*s/m, bound on every b of the elements it writes */
} vfix_behavior_info;

typedef struct vfix_behavior_api {
  uint32_t struct_size;
  uint32_t reserved;
  /* [haptic-thread] The behaviour becomes the active one at this tick; called
   * once, right before the first evaluate after the switch (and at the
   * start of a run for the first mode). Capture what the mode starts from
   * (a clutch offset, the scan's start point). Re-entering restarts it. */
  void (*enter)(void *instance, const vfix_behavior_input *in);
  /* [haptic-thread] One tick. No allocation, lock, block or exception;
   * bounded time. Non-finite values in the output are refused by the host
   * (the master gets no extra force, the slave holds). */
  void (*evaluate)(void *instance, const vfix_behavior_input *in, vfix_behavior_output *out);
  /* [main-thread] As for fixtures: a VFIX_PARAM_FLAG_RUNTIME parameter,
   * safe while evaluate runs. */
  int32_t (*set_param)(void *instance, uint32_t index, const vfix_param_value *value,
                       char *error, size_t error_size);
  /* [thread-safe] */
  void (*get_info)(void *instance, vfix_behavior_info *out);
} vfix_behavior_api;

#ifdef __cplusplus
}
#endif

#endif /* VFIX_ABI_H */
