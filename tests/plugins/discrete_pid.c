/* A PID in the discrete form, per-motor command, one state (the sum of the error): the law the
 * Python tests write as a callable, arithmetic in the same order, so that both give the same
 * bits (tests/python/test_python_law.py).
 *
 *   z1 = x - xm,  u = -(kp z1 + kd (v - xm')) + ki I,  I <- I - period z1,  nu0 = u / n */
#include <stdlib.h>

#include "hstsim_controller.h"

struct dpid {
  double period;
};

static const double kKp = 4.0e5, kKi = 4.0e4, kKd = 8.0e5;

static void* create(const char* config, int motors, double dt, double period, char* err, size_t n) {
  struct dpid* self = malloc(sizeof *self);
  (void)config;
  (void)motors;
  (void)dt;
  (void)err;
  (void)n;
  if (self) self->period = period;
  return self;
}
static void destroy(void* self) { free(self); }
static void initial(void* self, double* state) {
  (void)self;
  state[0] = 0.0;
}
static void step(void* self, const struct hstsim_controller_input* in, double* state, double* command) {
  const double period = ((const struct dpid*)self)->period;
  const double z1 = in->x - in->xm;
  const double ev = in->v - in->vm;
  const double u = -(kKp * z1 + kKd * ev) + kKi * state[0];
  state[0] = state[0] - period * z1;
  *command = u / in->motors;
}
static const struct hstsim_controller kLaw = {HSTSIM_CONTROLLER_ABI_VERSION, "discrete_pid", HSTSIM_FORM_DISCRETE,
                                              HSTSIM_COMMAND_PER_MOTOR, 1, create, destroy, initial, NULL, step, 0, NULL, NULL,
                                              0, NULL, NULL};
const struct hstsim_controller* hstsim_controller_v1(void) { return &kLaw; }
