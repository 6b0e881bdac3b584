/* pid.c: hstsim's built-in pid baseline as a plugin in the continuous form, one state (the
 * integral of the error). The arithmetic is the built-in's, in its order
 * (engine/core/closed_loop.cpp, pid_law): with the same gains it gives the same bits.
 *
 *   u = -(kp z1 + kd (v - xm')) + ki I,   I' = -z1,   z1 = x - xm,
 *
 * u the total force, which hstsim divides among the motors. config: {"kp", "ki", "kd"}, the
 * defaults of the built-in (controller.pid). The three are also declared parameters: a scenario
 * sets them with controller.plugin.params, and hstsim serve tunes them live like its gains. */
#include <stdlib.h>

#include "config_numbers.h"
#include "hstsim_controller.h"

struct pid {
  double kp, ki, kd;
};

static void* pid_create(const char* config, int motors, double dt, double period, char* err, size_t err_size) {
  struct pid g = {4.0e5, 4.0e4, 8.0e5};
  struct config_number table[] = {{"kp", &g.kp}, {"ki", &g.ki}, {"kd", &g.kd}};
  struct pid* self;
  (void)motors;
  (void)dt;
  (void)period;
  if (config_numbers(config, table, 3, err, err_size)) return NULL;
  if (!(g.kp >= 0 && g.ki >= 0 && g.kd >= 0)) {
    snprintf(err, err_size, "kp, ki and kd must be >= 0");
    return NULL;
  }
  self = malloc(sizeof *self);
  if (self) *self = g;
  return self;
}

static void pid_destroy(void* self) { free(self); }

static void pid_initial(void* self, double* state) {
  (void)self;
  state[0] = 0.0;
}

static double pid_derivatives(void* self, const struct hstsim_controller_input* in, const double* state, double* dstate) {
  const struct pid* g = self;
  const double z1 = in->x - in->xm;
  const double ev = in->v - in->vm;
  dstate[0] = -z1;
  return -(g->kp * z1 + g->kd * ev) + g->ki * state[0];
}

/* The built-in's defaults and the range a scenario may give them (controller.pid: >= 0). */
static const struct hstsim_controller_param kParams[] = {
    {"kp", 4.0e5, 0.0, 1.0e9}, {"ki", 4.0e4, 0.0, 1.0e9}, {"kd", 8.0e5, 0.0, 1.0e9}};

static int pid_set_param(void* self, int index, double value) {
  struct pid* g = self;
  double* field[] = {&g->kp, &g->ki, &g->kd};
  *field[index] = value;
  return 0;
}

static const struct hstsim_controller kPid = {
    HSTSIM_CONTROLLER_ABI_VERSION, "pid", HSTSIM_FORM_CONTINUOUS, HSTSIM_COMMAND_TOTAL_FORCE, 1,
    pid_create, pid_destroy, pid_initial, pid_derivatives, NULL, 3, kParams, pid_set_param, 0, NULL, NULL};

const struct hstsim_controller* hstsim_controller_v1(void) { return &kPid; }
