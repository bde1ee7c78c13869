/* ladder plugin ABI: the C boundary between the engine and a plugin shared library.
 *
 * A plugin library exports exactly one symbol, `ladder_plugin_entry`, which returns a pointer to a
 * static, immutable `ladder_plugin` table. The table starts with a fixed header (ABI version,
 * struct_size, kind, name, ...) and is append-only: a later minor ABI version may add fields at the
 * end, never move or remove one. The host reads `struct_size` and never touches a field beyond it,
 * so an older plugin keeps working with a newer host of the same major version, and a host refuses
 * a table too small to hold the fields it requires (see LADDER_PLUGIN_MIN_SIZE_V1_0).
 *
 * Rules at the boundary:
 *  - only plain C types cross it: doubles, fixed-size integers, C strings, structs of those;
 *  - errors cross as an int32 result code plus a message written into a caller-owned buffer,
 *    never as C++ exceptions;
 *  - every instance owns all its state: a plugin must not keep mutable statics, so the engine can
 *    run thousands of instances of it on several threads at once;
 *  - units are the world's: lengths in world units (the paper's ladder is 100 long), time in
 *    the units of `dt`, angles in radians.
 *
 * Plugin authors normally do not use this header directly: `ladder/plugin.h` turns an ordinary C++
 * class into this table with one macro.
 */
#ifndef LADDER_PLUGIN_ABI_H_
#define LADDER_PLUGIN_ABI_H_

/* This header is C as well as C++, so it includes the C headers. */
#include <stddef.h> /* NOLINT(modernize-deprecated-headers) */
#include <stdint.h> /* NOLINT(modernize-deprecated-headers) */

#ifdef __cplusplus
extern "C" {
#endif

/* A host accepts a plugin only if its abi_major equals the host's. Minor versions only append. */
#define LADDER_ABI_MAJOR 1u
#define LADDER_ABI_MINOR 7u
#define LADDER_ENTRY_SYMBOL "ladder_plugin_entry"

/* Bits of ladder_plugin.build_flags (ABI 1.2). A plugin compiled without optimisation runs its
 * hot loop many times slower, which a user should be told before trusting a timing or waiting
 * for a sweep. */
#define LADDER_BUILD_KNOWN 1u     /* the other bits are filled; without it the build is unknown */
#define LADDER_BUILD_OPTIMISED 2u /* __OPTIMIZE__ was defined (-O1 or higher) */
#define LADDER_BUILD_NDEBUG 4u    /* NDEBUG was defined: assert() compiled out */

/* Bits of ladder_plugin.scene_support (ABI 1.4): the scenes beyond the paper's that a plugin can
 * handle (docs/scenes.md). The paper's scene (two robots of equal capabilities carrying a segment
 * in the empty plane) needs none. A host refuses to run a plugin in a scene that needs a bit the
 * plugin does not declare, saying which, before anything runs. A bit counts only when the table
 * also has its kind's scene function (controller_compute_scene, world_reset_scene and
 * world_step_scene, solver_solve_scene): a plugin that sees only two robots cannot serve more. */
#define LADDER_SCENE_MANY_ROBOTS 1u /* more than two robots (n > 2 attachment points) */
#define LADDER_SCENE_UNEQUAL_ROBOTS \
  2u                              /* robots that differ in max speed, max acceleration or radius */
#define LADDER_SCENE_OBSTACLES 4u /* static obstacles or workspace bounds */

/* Bits of ladder_plugin.scene_requires (ABI 1.5): what a plugin cannot run without, which a scene
 * may leave out. A host refuses to run a plugin in a scene that lacks one, saying which robots lack
 * what, before anything runs; such a plugin never runs the paper's scene through its paper
 * functions (the paper's instance has none of these). A bit counts only when the table also has
 * its kind's scene functions. */
#define LADDER_REQUIRES_MAX_ACCEL 1u /* every robot's max acceleration (finite) */

/* Result codes of every fallible function of the table. */
#define LADDER_OK 0
#define LADDER_ERROR 1

typedef enum ladder_kind {
  LADDER_KIND_CONTROLLER = 1, /* observation of one robot -> target velocity of that robot */
  LADDER_KIND_WORLD = 2,      /* the physics: two commands -> new positions, ladder, springs */
  LADDER_KIND_SOLVER = 3      /* instance -> reference (optimal) time and motion */
} ladder_kind;

typedef enum ladder_param_type {
  LADDER_PARAM_DOUBLE = 1,
  LADDER_PARAM_INT = 2,  /* passed as a double holding an integer value */
  LADDER_PARAM_BOOL = 3, /* passed as a double, 0.0 or 1.0 */
  /* ABI 1.1: a text, e.g. a network endpoint. Its default is in the table's param_default_texts;
   * the spec's default, min and max are unused (0). A plugin with a string parameter needs a
   * table of at least LADDER_PLUGIN_MIN_SIZE_V1_1 and create_with_texts. */
  LADDER_PARAM_STRING = 4
} ladder_param_type;

/* One declared parameter. The engine checks type and range before create() is called, so a
 * plugin receives only values that satisfy its own schema. */
typedef struct ladder_param_spec {
  const char* name; /* identifier: [A-Za-z_][A-Za-z0-9_]* */
  int32_t type;     /* ladder_param_type */
  double default_value;
  double min_value; /* inclusive */
  double max_value; /* inclusive */
  const char* doc;  /* one line: meaning and unit */
} ladder_param_spec;

typedef struct ladder_vec2 {
  double x;
  double y;
} ladder_vec2;

/* One problem instance: start and goal of both robots, |a_start-b_start| = |a_goal-b_goal| =
 * ladder_length (checked by the engine). */
typedef struct ladder_instance {
  ladder_vec2 a_start;
  ladder_vec2 b_start;
  ladder_vec2 a_goal;
  ladder_vec2 b_goal;
  double ladder_length; /* l, paper: 100 */
  double robot_radius;  /* r, paper: 10 */
  double max_speed;     /* v, paper: 1 */
  double dt;            /* control period, paper: 1 */
} ladder_instance;

/* What one robot's controller sees at one step, in the robot's own terms ("self" is the robot the
 * controller drives, "other" is its partner). Controllers never learn whether they are A or B. */
typedef struct ladder_observation {
  ladder_vec2 self_position;
  ladder_vec2 other_position;
  ladder_vec2 self_goal;
  ladder_vec2 other_goal;
  ladder_vec2 spring; /* x_R: own ladder end minus own position */
  ladder_vec2 force;  /* h_R: force the ladder exerts on this robot, as the world reports it */
  double ladder_length;
  double robot_radius;
  double max_speed;
  double dt;
} ladder_observation;

/* What a world reports after reset() and after every step(). Index 0 is robot A, 1 is robot B. */
typedef struct ladder_world_state {
  ladder_vec2 position[2];   /* robot centres p_R */
  ladder_vec2 ladder_end[2]; /* e_R: where the ladder's end attached to R is */
  ladder_vec2 spring[2];     /* x_R = e_R - p_R */
  ladder_vec2 force[2];      /* h_R: force on R from the ladder (world's own units) */
} ladder_world_state;

/* ---- ABI 1.4: scenes of n robots ---------------------------------------------------------- */

/* A pose of the payload: its frame's origin and rotation (radians, counterclockwise). */
typedef struct ladder_pose {
  double x;
  double y;
  double theta;
} ladder_pose;

/* One robot's capabilities. */
typedef struct ladder_robot_spec {
  double max_speed; /* v_i > 0 */
  double max_accel; /* a_i > 0, for worlds that use it; +infinity when the scene gives none */
  double radius;    /* r_i >= 0: the robot is a disc of this radius */
} ladder_robot_spec;

/* A simple polygon (no two edges cross), vertices in order, either sense, not repeated at the end.
 */
typedef struct ladder_polygon {
  const ladder_vec2* vertices;
  uint32_t vertex_count; /* >= 3 */
} ladder_polygon;

/* One problem instance in general (docs/scenes.md): a rigid payload with n >= 2 attachment points,
 * robot i carrying point i from start[i] to goal[i], and static obstacles. All arrays have
 * robot_count entries and live as long as the run (the solve). The paper's instance is n = 2,
 * attachment (-l/2, 0) and (l/2, 0), robot 0 = A, robot 1 = B, equal robots, no obstacles. */
typedef struct ladder_scene {
  uint32_t struct_size;            /* sizeof(ladder_scene) as the host compiled it */
  uint32_t robot_count;            /* n >= 2 */
  const ladder_vec2* attachment;   /* q_i: attachment point i in the payload's frame */
  const ladder_robot_spec* robots; /* robot i's capabilities */
  const ladder_vec2* start;        /* robot i's start, P_i(start_pose) (as the config gives it) */
  const ladder_vec2* goal;         /* robot i's goal, P_i(goal_pose) */
  ladder_pose start_pose;          /* the payload's start pose (a rigid fit of start to q) */
  ladder_pose goal_pose;
  double reference_length; /* l_ref: the largest distance between two attachment points (l) */
  const ladder_polygon* obstacles; /* may be NULL when obstacle_count == 0 */
  uint32_t obstacle_count;
  int32_t has_bounds; /* 1: the workspace is the box [bounds_min, bounds_max]; 0: the plane */
  ladder_vec2 bounds_min;
  ladder_vec2 bounds_max;
  double dt; /* control period */
} ladder_scene;

/* Geometric queries about the scene's static obstacles, answered by the host. */
typedef struct ladder_scene_query {
  void* context; /* pass back unchanged */
  /* Signed distance from `point` to the nearest obstacle or bound: positive in free space,
   * negative inside an obstacle or outside the bounds; +infinity when the scene has none. */
  double (*distance)(void* context, ladder_vec2 point);
  /* How far from `origin` along `direction` (any non-zero vector; the distance is in world units)
   * the ray first meets an obstacle's edge or a bound, or `max_distance` if it meets none before.
   */
  double (*ray)(void* context, ladder_vec2 origin, ladder_vec2 direction, double max_distance);
} ladder_scene_query;

/* ABI 1.7: the host's collision geometry for whole poses of the payload, each robot centred on its
 * attachment point (a rigid carry, as a reference motion or a controller's guidance poses it). The
 * answers are the engine's own check (docs/scenes.md, "Collisions"), so a plugin plans with exactly
 * the geometry its runs are judged by. Every call is cheap (no allocation) and may be made from the
 * thread that received the query only, for as long as the call (the solve, the run) lasts. */
typedef struct ladder_pose_query {
  uint32_t struct_size; /* sizeof(ladder_pose_query) as the host compiled it */
  void* context;        /* pass back unchanged */
  /* The first part that collides with an obstacle or the bounds when the payload is at `pose`:
   * -1 when the state is free (contact within the scene's tolerance is free), i in
   * [0, robot_count) for robot i's disc, robot_count for the payload. */
  int32_t (*collision)(void* context, ladder_pose pose);
  /* That state's clearance: the smallest distance between any robot disc or the payload and any
   * obstacle or bound; 0 in contact or collision, +infinity in the empty plane. */
  double (*clearance)(void* context, ladder_pose pose);
} ladder_pose_query;

/* What robot `self`'s controller sees at one step of a scene. Every array has robot_count entries
 * and lives only for the call. */
typedef struct ladder_scene_observation {
  uint32_t struct_size; /* sizeof(ladder_scene_observation) as the host compiled it */
  uint32_t self;        /* the index of the robot this controller drives */
  uint32_t robot_count;
  int64_t step;                    /* t = 0, 1, ... */
  const ladder_vec2* position;     /* every robot's centre p_i */
  const ladder_vec2* attachment;   /* every attachment point's position P_i(current pose) */
  const ladder_vec2* goal;         /* every attachment point's goal P_i(goal pose) */
  const ladder_robot_spec* robots; /* every robot's capabilities */
  ladder_vec2 spring;              /* x_self = P_self - p_self */
  ladder_vec2 force;               /* h_self as the world reports it */
  ladder_pose payload;             /* the payload's current pose */
  const ladder_scene* scene;       /* the whole scene: attachment points, obstacles, bounds */
  const ladder_scene_query* query; /* distance and ray queries to the obstacles */
  /* ABI 1.7: whole-pose collision checks; read only when struct_size covers it (NULL: none). */
  const ladder_pose_query* pose_query;
} ladder_scene_observation;

/* What a world reports after reset and every step of a scene. The host owns the arrays (robot_count
 * entries each) and sets struct_size and robot_count; the world fills the rest. */
typedef struct ladder_scene_state {
  uint32_t struct_size;
  uint32_t robot_count;
  ladder_vec2* position;   /* robot centres p_i */
  ladder_vec2* attachment; /* P_i: where the payload's point i is */
  ladder_vec2* spring;     /* x_i = P_i - p_i */
  ladder_vec2* force;      /* h_i: force on robot i from the payload */
  ladder_pose payload;     /* the payload's pose */
  /* A contact the world itself detected (a bumper, a physical collision): -1 for none, i in
   * [0, robot_count) for robot i, robot_count for the payload. The host ends the run with status
   * "collision" on it, as it does when its own geometric check finds one. Reset sets it to -1. */
  int32_t contact;
} ladder_scene_state;

/* Receives the samples of a reference motion of n robots, in time order (ABI 1.4). */
typedef void (*ladder_scene_trajectory_sink)(void* context, double t, const ladder_vec2* positions,
                                             uint32_t robot_count);

/* Status of a reference solution. */
typedef enum ladder_solution_status {
  LADDER_SOLUTION_UNSOLVED = 0,
  LADDER_SOLUTION_TRANSLATION = 1, /* alpha == beta: pure translation, time L/v */
  LADDER_SOLUTION_THEOREM1 = 2,    /* lower bound L/v attained (Theorem 1) */
  LADDER_SOLUTION_THEOREM2 = 3,    /* elliptic-integral solution (Theorem 2) */
  /* ABI 1.6, for numerical solvers. Both give the time of a motion the solver found. */
  LADDER_SOLUTION_OPTIMAL = 4, /* within the solver's stated tolerance of the bound it found */
  LADDER_SOLUTION_LOCAL = 5    /* not shown optimal (a local optimum, or a gap left open) */
} ladder_solution_status;

/* Receives the samples of a reference trajectory, in time order. */
typedef void (*ladder_trajectory_sink)(void* context, double t, ladder_vec2 a, ladder_vec2 b);

/* Filled by a solver. The host sets struct_size to the size it allocated; a solver writes only the
 * fields that fit. */
typedef struct ladder_solution {
  uint32_t struct_size;
  int32_t status;      /* ladder_solution_status */
  double optimal_time; /* in the instance's time units; NaN when unsolved */
  double c;            /* Theorem 2 constants (NaN where they do not apply) */
  double delta;
  int32_t b_is_robot_b;     /* 1 if the instance's robot B is the paper's B (travels farther) */
  int32_t counterclockwise; /* sense of rotation of the optimal motion, 1 or 0 */
  char message[512];        /* human-readable detail, always NUL-terminated */
  /* Optional: where to send a sampled optimal trajectory (NULL: do not sample). */
  ladder_trajectory_sink sink;
  void* sink_context;
  double sample_dt; /* requested sampling period of the trajectory */
  /* ABI 1.4, for solver_solve_scene: where to send a sampled motion of n robots (NULL: do not
   * sample). Read only when struct_size covers it. */
  ladder_scene_trajectory_sink scene_sink;
  void* scene_sink_context;
  /* ABI 1.6: what a numerical solver reports beside the time. The host sets them to NaN, -1 and
   * -1 ("not given") before the call; a solver writes them only when struct_size covers them. */
  double lower_bound;     /* a time no motion can beat, as the solver proved it (NaN: none) */
  int32_t iterations;     /* the solver's iterations, summed over its solves (-1: not given) */
  int32_t mesh_intervals; /* intervals of the solver's final mesh (-1: not given) */
  /* ABI 1.7, for solver_solve_scene: whole-pose collision checks of the scene (NULL: none, or the
   * empty plane). Read only when struct_size covers it. */
  const ladder_pose_query* pose_query;
} ladder_solution;

/* The size of a ladder_solution before ABI 1.4 added scene_sink: what a host of 1.0 to 1.3 gives.
 */
#define LADDER_SOLUTION_SIZE_V1_0 ((uint32_t)offsetof(ladder_solution, scene_sink))

/* The size of a ladder_solution before ABI 1.6 added lower_bound: what a host of 1.4 or 1.5
 * gives. */
#define LADDER_SOLUTION_SIZE_V1_4 ((uint32_t)offsetof(ladder_solution, lower_bound))

/* The size of a ladder_solution before ABI 1.7 added pose_query: what a host of 1.6 gives. */
#define LADDER_SOLUTION_SIZE_V1_6 ((uint32_t)offsetof(ladder_solution, pose_query))

/* The size of a ladder_scene_observation before ABI 1.7 added pose_query. */
#define LADDER_SCENE_OBSERVATION_SIZE_V1_4 \
  ((uint32_t)offsetof(ladder_scene_observation, pose_query))

/* The table every plugin returns. Fields marked (required) must be non-NULL; the kind-specific
 * block of the plugin's own kind is required, the others must be NULL. */
typedef struct ladder_plugin {
  /* --- header: every ABI version has these, in this order --- */
  uint32_t abi_major;              /* LADDER_ABI_MAJOR the plugin was built with */
  uint32_t abi_minor;              /* LADDER_ABI_MINOR the plugin was built with */
  uint32_t struct_size;            /* sizeof(ladder_plugin) as compiled into the plugin */
  int32_t kind;                    /* ladder_kind */
  const char* name;                /* (required) identifier, unique per kind on the search path */
  const char* version;             /* (required) the plugin's own version, e.g. "1.0.0" */
  const char* description;         /* (required) one line */
  const ladder_param_spec* params; /* may be NULL when param_count == 0 */
  uint32_t param_count;

  /* --- lifecycle (required) --- */
  /* Creates one instance from validated parameter values, in schema order. Returns NULL and
   * writes a message on failure. */
  void* (*create)(const double* values, uint32_t count, char* error, size_t error_size);
  void (*destroy)(void* self);

  /* --- controller (required when kind == LADDER_KIND_CONTROLLER) --- */
  int32_t (*controller_compute)(void* self, const ladder_observation* observation,
                                ladder_vec2* velocity, char* error, size_t error_size);

  /* --- world (required when kind == LADDER_KIND_WORLD) --- */
  int32_t (*world_reset)(void* self, const ladder_instance* instance, ladder_world_state* state,
                         char* error, size_t error_size);
  /* commands[0] is robot A's target velocity, commands[1] robot B's. */
  int32_t (*world_step)(void* self, const ladder_vec2* commands, ladder_world_state* state,
                        char* error, size_t error_size);

  /* --- solver (required when kind == LADDER_KIND_SOLVER) --- */
  int32_t (*solver_solve)(void* self, const ladder_instance* instance, ladder_solution* solution,
                          char* error, size_t error_size);

  /* --- ABI 1.1: string parameters --- */
  /* param_count entries: the default text of each string parameter, NULL for the others. May be
   * NULL when no parameter is a string. */
  const char* const* param_default_texts;
  /* Like create, with the values of string parameters in texts[i] (NUL-terminated UTF-8, NULL for
   * the other parameters; values[i] is 0 for a string parameter). The texts live only for the
   * call: copy what you keep. A host of ABI >= 1.1 calls it instead of create when it is set. */
  void* (*create_with_texts)(const double* values, const char* const* texts, uint32_t count,
                             char* error, size_t error_size);

  /* --- ABI 1.2: how the library was built --- */
  /* LADDER_BUILD_* bits, filled by the SDK's export macro from the preprocessor state of the
   * plugin's own compilation. 0 (or a table too small to hold the field) means unknown. */
  uint32_t build_flags;

  /* --- ABI 1.3: exclusive resources --- */
  /* Optional (NULL: the instance holds nothing exclusively). Names the physical things this
   * instance uses that no other instance may use at the same time, such as the robots at two
   * network endpoints: writes the names into `names`, each ended by '\n', the whole NUL-terminated
   * ("" for none), and returns LADDER_OK, or LADDER_ERROR with a message (e.g. when the names do
   * not fit in names_size). A name is any text without '\n' or NUL. The engine asks once per run,
   * before reset, and never runs two instances that name a common resource at the same time: the
   * sweep runner schedules them, so a plugin needs no lock of its own. */
  int32_t (*exclusive_resources)(void* self, char* names, size_t names_size, char* error,
                                 size_t error_size);

  /* --- ABI 1.4: scenes (n robots, capabilities, obstacles) --- */
  /* LADDER_SCENE_* bits: the scenes beyond the paper's this plugin can handle. */
  uint32_t scene_support;
  /* A controller's step in a scene; optional. A controller with it runs in any scene its
   * scene_support allows; one without it runs only in the paper's scene, through
   * controller_compute (which may then be NULL only if this is set). */
  int32_t (*controller_compute_scene)(void* self, const ladder_scene_observation* observation,
                                      ladder_vec2* velocity, char* error, size_t error_size);
  /* A world's reset and step in a scene; optional, both or neither. commands[i] is robot i's
   * target velocity. A world without them runs only the paper's scene. */
  int32_t (*world_reset_scene)(void* self, const ladder_scene* scene, ladder_scene_state* state,
                               char* error, size_t error_size);
  int32_t (*world_step_scene)(void* self, const ladder_vec2* commands, ladder_scene_state* state,
                              char* error, size_t error_size);
  /* A solver's solve of a scene; optional. The motion, if sampled, goes to solution's scene_sink.
   */
  int32_t (*solver_solve_scene)(void* self, const ladder_scene* scene, ladder_solution* solution,
                                char* error, size_t error_size);

  /* --- ABI 1.5: what a plugin needs of a scene --- */
  /* LADDER_REQUIRES_* bits (0: nothing beyond what every scene has). */
  uint32_t scene_requires;
  /* ABI 1.7+ fields go here, and only here. */
} ladder_plugin;

/* The smallest table a host of ABI 1.0 accepts: everything up to and including solver_solve. */
#define LADDER_PLUGIN_MIN_SIZE_V1_0 \
  ((uint32_t)(offsetof(ladder_plugin, solver_solve) + sizeof(void*)))

/* The smallest table that may declare string parameters: everything up to create_with_texts. */
#define LADDER_PLUGIN_MIN_SIZE_V1_1 \
  ((uint32_t)(offsetof(ladder_plugin, create_with_texts) + sizeof(void*)))

/* The smallest table that says how it was built: everything up to build_flags. */
#define LADDER_PLUGIN_MIN_SIZE_V1_2 \
  ((uint32_t)(offsetof(ladder_plugin, build_flags) + sizeof(uint32_t)))

/* The smallest table that may name exclusive resources: everything up to exclusive_resources. */
#define LADDER_PLUGIN_MIN_SIZE_V1_3 \
  ((uint32_t)(offsetof(ladder_plugin, exclusive_resources) + sizeof(void*)))

/* The smallest table that may handle scenes: everything up to solver_solve_scene. */
#define LADDER_PLUGIN_MIN_SIZE_V1_4 \
  ((uint32_t)(offsetof(ladder_plugin, solver_solve_scene) + sizeof(void*)))

/* The smallest table that may state what it requires of a scene: everything up to scene_requires.
 */
#define LADDER_PLUGIN_MIN_SIZE_V1_5 \
  ((uint32_t)(offsetof(ladder_plugin, scene_requires) + sizeof(uint32_t)))

/* The entry point. `host_abi_major` lets a plugin that supports several majors pick a table;
 * returning NULL means "I cannot serve this host". */
typedef const ladder_plugin* (*ladder_plugin_entry_fn)(uint32_t host_abi_major);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* LADDER_PLUGIN_ABI_H_ */
