/* hstsim_controller.h: the C ABI of a user control law loaded by hstsim (C99, no C++ types).
 *
 * A plugin is a shared library that exports one function,
 *
 *     const struct hstsim_controller* hstsim_controller_v1(void);
 *
 * returning a descriptor that lives as long as the library. hstsim refuses a descriptor whose
 * abi_version is not HSTSIM_CONTROLLER_ABI_VERSION. Every run of hstsim (each run of a
 * comparison, each sample of a campaign, run concurrently on several threads) makes an instance
 * of its own with create() and ends it with destroy(); the functions of one instance are called
 * from one thread at a time, those of different instances concurrently. The plugin runs inside
 * hstsim's process with the rights of whoever runs hstsim.
 *
 * What a law sees is what the paper gives its laws: the measured position and speed, the
 * reference and its two derivatives, the active mode and its switching instants, the number of
 * motors. Not the failure pattern, not the true parameters of the train.
 *
 * The law's state belongs to hstsim, not to the instance: hstsim stores it, integrates it
 * (continuous form) or replaces it by what the law returns (discrete form), so that a step can
 * be repeated (hstsim repeats a step to land on a position where a mode starts) and a run is
 * deterministic. An instance should hold only its configuration.
 *
 * Two forms (hstsim_controller.form):
 *   HSTSIM_FORM_CONTINUOUS: the law has n_states continuous states s with s(0) from
 *     initial_state(); derivatives() returns ds/dt and the command at (t, x, v, s). hstsim
 *     integrates s in its RK4 together with the plant and evaluates the law in every stage, as
 *     it does its own laws (the PID's integral is such a state).
 *   HSTSIM_FORM_DISCRETE: step() is called at t = 0, period, 2 period, ... (the scenario's
 *     controller.period, a whole multiple of dt); it reads the measurement, returns the command
 *     held until the next call (zero-order hold) and replaces its n_states discrete states
 *     s_k by s_{k+1}.
 *
 * The command (hstsim_controller.command):
 *   HSTSIM_COMMAND_PER_MOTOR: nu0, the command of each motor (N), as Theorems 2-5's laws.
 *   HSTSIM_COMMAND_TOTAL_FORCE: the total force (N), which hstsim divides among the n motors
 *     (nu0 = force / n), as for the built-in pid and Theorem 1.
 * A NaN or infinite command, or state derivative, stops the run as diverged.
 */
#ifndef HSTSIM_CONTROLLER_H
#define HSTSIM_CONTROLLER_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The version of this ABI; a descriptor carries the one it was built against. Version 2 appended
   the diagnostic channels to version 1's descriptor; hstsim still loads a version 1 library (it
   reads only the fields that version has, so the law has no channels). The entry point keeps its
   name across versions. */
#define HSTSIM_CONTROLLER_ABI_VERSION 2
/* The oldest version hstsim loads. */
#define HSTSIM_CONTROLLER_ABI_OLDEST 1
/* The most states a law may declare. */
#define HSTSIM_CONTROLLER_MAX_STATES 16
/* The size of the error buffer create() may write its refusal into (with the final NUL). */
#define HSTSIM_CONTROLLER_ERROR_SIZE 512
/* The most diagnostic channels a law may declare. */
#define HSTSIM_CONTROLLER_MAX_DIAGNOSTICS 4
/* The longest name of a diagnostic channel (without the final NUL). */
#define HSTSIM_CONTROLLER_DIAGNOSTIC_NAME_MAX 32
/* The name of the exported entry point, for dlsym. */
#define HSTSIM_CONTROLLER_ENTRY "hstsim_controller_v1"

enum hstsim_controller_form { HSTSIM_FORM_CONTINUOUS = 0, HSTSIM_FORM_DISCRETE = 1 };
enum hstsim_controller_command { HSTSIM_COMMAND_PER_MOTOR = 0, HSTSIM_COMMAND_TOTAL_FORCE = 1 };

/* What the law sees at one evaluation. SI units. */
struct hstsim_controller_input {
  double t;      /* s, the instant of this evaluation */
  double dt;     /* s, the scenario's integration step (a step may be shorter: it lands on every
                    switching instant) */
  int stage;     /* continuous form: 0 at a step point (the first RK4 stage of the next step, also
                    what the trace records), 1, 2, 3 the later stages of RK4 (t + h/2, t + h/2,
                    t + h); discrete form: always 0 */
  int motors;    /* n, the number of motors */
  double x;      /* m, measured position x1 */
  double v;      /* m/s, measured speed x2 */
  double xm;     /* m, reference position x_m(t) */
  double vm;     /* m/s, x_m'(t) */
  double am;     /* m/s^2, x_m''(t) */
  int mode;      /* the active operating mode, 0-based, in the scenario's order */
  double mode_from;      /* s, when the active mode began by time; NaN for a mode that begins at a
                            position (its instant is not known beforehand) */
  double next_mode_from; /* s, when the next mode begins by time; +inf when there is none or it
                            begins at a position */
};

/* A tunable parameter the law declares (name, default, range). default_value: its value after
   create(), as hstsim shows it until it is set (a config that changes it makes that display
   wrong: prefer controller.plugin.params for a declared parameter). */
struct hstsim_controller_param {
  const char* name; /* as a scenario's controller.plugin.params names it */
  double default_value, min, max;
};

struct hstsim_controller {
  int abi_version; /* HSTSIM_CONTROLLER_ABI_VERSION */
  const char* name; /* a short name for messages, e.g. "pid" */
  int form;         /* enum hstsim_controller_form */
  int command;      /* enum hstsim_controller_command */
  int n_states;     /* 0 .. HSTSIM_CONTROLLER_MAX_STATES */

  /* A new instance for a run, or NULL with the reason written (NUL-terminated, at most
     error_size bytes) into `error`. config_json: the scenario's controller.plugin.config as
     JSON text ("{}" when absent); motors: n; dt: the integration step (s); period: the
     discrete form's controller.period (s), dt for the continuous form. */
  void* (*create)(const char* config_json, int motors, double dt, double period, char* error, size_t error_size);
  void (*destroy)(void* instance);
  /* Writes the n_states initial values (may be NULL when n_states is 0). */
  void (*initial_state)(void* instance, double* state);
  /* Continuous form (NULL otherwise): ds/dt into dstate[0 .. n_states); returns the command
     (returned rather than stored: it is on the chain from one RK4 stage to the next). */
  double (*derivatives)(void* instance, const struct hstsim_controller_input* in, const double* state, double* dstate);
  /* Discrete form (NULL otherwise): the command held until the next call, and state[0 ..
     n_states) replaced by the state of the next call. */
  void (*step)(void* instance, const struct hstsim_controller_input* in, double* state, double* command);

  /* Declared tunable parameters and their setter (set_param: 0 when accepted, anything else
     refuses the value and must leave the instance as it was). hstsim checks the declarations
     when it loads the library and refuses a value outside [min, max] before calling set_param.
     It calls set_param right after create() for each value of controller.plugin.params, and,
     under hstsim serve, between two steps for a live change (POST /api/gains with
     "plugin.LAW.NAME", the dashboard's gain panel, Foxglove parameters): a refusal is reported
     to the client naming that parameter, and the run goes on with the values it had. */
  int n_params;
  const struct hstsim_controller_param* params;
  int (*set_param)(void* instance, int index, double value);

  /* Diagnostic channels: up to HSTSIM_CONTROLLER_MAX_DIAGNOSTICS quantities of the law's own (a
     sliding variable, an integral, a gain in use) that hstsim records with every trace row, as
     the columns diag_<name> after the trace's own in trace.csv, trace.mat and their exports.
     Since ABI version 2: a version 1 library, built before them, is read without them and
     declares none; a version 2 descriptor that leaves them out of its initialiser has them zero
     (GCC's -Wextra then asks for them: add 0, NULL, NULL). Checked at load. */
  int n_diagnostics; /* 0 .. HSTSIM_CONTROLLER_MAX_DIAGNOSTICS; 0: the fields below are unused */
  /* n_diagnostics names, each a C identifier ([A-Za-z_][A-Za-z0-9_]*) of at most
     HSTSIM_CONTROLLER_DIAGNOSTIC_NAME_MAX characters, all different and none the name of a
     trace column ("x", "e", "F", ...: the column would read as hstsim's own). */
  const char* const* diagnostic_names;
  /* Writes out[0 .. n_diagnostics) at a step point (never inside an RK4 step), at each row
     hstsim records: `in` as the law's stage-0 call there sees it; `state` the law's state there
     (continuous form: s(t); discrete form: the state its next step() call will receive). It
     must not change the instance: the run's trajectory is the same with and without it. A NaN
     is recorded as such (it does not stop the run). */
  void (*diagnostics)(void* instance, const struct hstsim_controller_input* in, const double* state, double* out);
};

/* The entry point every plugin exports. */
typedef const struct hstsim_controller* (*hstsim_controller_entry)(void);
#if defined(__GNUC__)
__attribute__((visibility("default")))
#endif
const struct hstsim_controller* hstsim_controller_v1(void);

#ifdef __cplusplus
}
#endif

#endif /* HSTSIM_CONTROLLER_H */
