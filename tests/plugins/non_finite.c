/* A continuous test law that commands zero until t = 1 s and NaN from then on. */
#include <math.h>
#include <stddef.h>

#include "hstsim_controller.h"

static int instance;
static void* create(const char* config, int motors, double dt, double period, char* err, size_t n) {
  (void)config;
  (void)motors;
  (void)dt;
  (void)period;
  (void)err;
  (void)n;
  return &instance;
}
static void destroy(void* self) { (void)self; }
static double derivatives(void* self, const struct hstsim_controller_input* in, const double* state, double* dstate) {
  (void)self;
  (void)state;
  (void)dstate;
  return in->t < 1.0 ? 0.0 : NAN;
}
static const struct hstsim_controller kLaw = {HSTSIM_CONTROLLER_ABI_VERSION, "non_finite", HSTSIM_FORM_CONTINUOUS,
                                              HSTSIM_COMMAND_TOTAL_FORCE, 0, create, destroy, NULL, derivatives, NULL, 0, NULL, NULL, 0, NULL, NULL};
const struct hstsim_controller* hstsim_controller_v1(void) { return &kLaw; }
