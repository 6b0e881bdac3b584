/* The pid example's law (assets/controllers/pid.c, the same arithmetic) with three diagnostic
 * channels: its integral state, the instant and the stage it was asked at. The trajectory must
 * be the built-in pid's, and the channels show what the diagnostics function was given. */
#include <stdlib.h>

#include "hstsim_controller.h"

static void* create(const char* config, int motors, double dt, double period, char* err, size_t n) {
  (void)config;
  (void)motors;
  (void)dt;
  (void)period;
  (void)err;
  (void)n;
  return malloc(1);
}
static void destroy(void* self) { free(self); }
static void initial(void* self, double* state) {
  (void)self;
  state[0] = 0.0;
}
static double derivatives(void* self, const struct hstsim_controller_input* in, const double* state, double* dstate) {
  const double z1 = in->x - in->xm;
  const double ev = in->v - in->vm;
  (void)self;
  dstate[0] = -z1;
  return -(4.0e5 * z1 + 8.0e5 * ev) + 4.0e4 * state[0];
}
static void diagnostics(void* self, const struct hstsim_controller_input* in, const double* state, double* out) {
  (void)self;
  out[0] = state[0];
  out[1] = in->t;
  out[2] = in->stage;
}
static const char* const kNames[] = {"integral", "t_seen", "stage"};
static const struct hstsim_controller kLaw = {
    HSTSIM_CONTROLLER_ABI_VERSION, "pid_diagnostics", HSTSIM_FORM_CONTINUOUS, HSTSIM_COMMAND_TOTAL_FORCE, 1, create, destroy,
    initial, derivatives, NULL, 0, NULL, NULL, 3, kNames, diagnostics};
const struct hstsim_controller* hstsim_controller_v1(void) { return &kLaw; }
