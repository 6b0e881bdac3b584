/* A discrete test law with one declared parameter, "force" (N, 0 .. 1000, default 10): its
 * per-motor command is that force, so that the trace's and the state's nu0 show the value in
 * use. Its set_param refuses 666, inside the declared range, to test a refusal by the law. */
#include <stdlib.h>

#include "hstsim_controller.h"

static void* create(const char* config, int motors, double dt, double period, char* err, size_t n) {
  double* force = malloc(sizeof *force);
  (void)config;
  (void)motors;
  (void)dt;
  (void)period;
  (void)err;
  (void)n;
  if (force) *force = 10.0;
  return force;
}
static void destroy(void* self) { free(self); }
static void step(void* self, const struct hstsim_controller_input* in, double* state, double* command) {
  (void)in;
  (void)state;
  *command = *(const double*)self;
}
static int set_param(void* self, int index, double value) {
  (void)index;
  if (value == 666.0) return 1;
  *(double*)self = value;
  return 0;
}
static const struct hstsim_controller_param kParams[] = {{"force", 10.0, 0.0, 1000.0}};
static const struct hstsim_controller kLaw = {HSTSIM_CONTROLLER_ABI_VERSION, "tunable", HSTSIM_FORM_DISCRETE,
                                              HSTSIM_COMMAND_PER_MOTOR, 0, create, destroy, NULL, NULL, step,
                                              1, kParams, set_param, 0, NULL, NULL};
const struct hstsim_controller* hstsim_controller_v1(void) { return &kLaw; }
