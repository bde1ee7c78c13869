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
#define LADDER_ABI_MINOR 3u
#define LADDER_ENTRY_SYMBOL "ladder_plugin_entry"

/* Bits of ladder_plugin.build_flags (ABI 1.2). A plugin compiled without optimisation runs its
 * hot loop many times slower, which a user should be told before trusting a timing or waiting
 * for a sweep. */
#define LADDER_BUILD_KNOWN 1u     /* the other bits are filled; without it the build is unknown */
#define LADDER_BUILD_OPTIMISED 2u /* __OPTIMIZE__ was defined (-O1 or higher) */
#define LADDER_BUILD_NDEBUG 4u    /* NDEBUG was defined: assert() compiled out */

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

/* Status of a reference solution. */
typedef enum ladder_solution_status {
  LADDER_SOLUTION_UNSOLVED = 0,
  LADDER_SOLUTION_TRANSLATION = 1, /* alpha == beta: pure translation, time L/v */
  LADDER_SOLUTION_THEOREM1 = 2,    /* lower bound L/v attained (Theorem 1) */
  LADDER_SOLUTION_THEOREM2 = 3     /* elliptic-integral solution (Theorem 2) */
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
} ladder_solution;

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
  /* ABI 1.4+ fields go here, and only here. */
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

/* The entry point. `host_abi_major` lets a plugin that supports several majors pick a table;
 * returning NULL means "I cannot serve this host". */
typedef const ladder_plugin* (*ladder_plugin_entry_fn)(uint32_t host_abi_major);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* LADDER_PLUGIN_ABI_H_ */
