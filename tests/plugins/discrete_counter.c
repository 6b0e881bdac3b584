/* A discrete test law whose state counts its calls and whose per-motor command is that count
 * times config "scale" (N): the trace's nu0 then shows when hstsim called it. */
#include <stdlib.h>

#include "hstsim_controller.h"

static void* create(const char* config, int motors, double dt, double period, char* err, size_t n) {
  double* scale = malloc(sizeof *scale);
  (void)motors;
  (void)dt;
  (void)period;
  (void)err;
  (void)n;
  *scale = 1.0;
  if (config[0] == '{' && config[1] == '"') *scale = atof(config + 9); /* {"scale":X} */
  return scale;
}
static void destroy(void* self) { free(self); }
static void initial(void* self, double* state) {
  (void)self;
  state[0] = 0.0;
}
static void step(void* self, const struct hstsim_controller_input* in, double* state, double* command) {
  (void)in;
  state[0] += 1.0;
  *command = *(const double*)self * state[0];
}
static const struct hstsim_controller kLaw = {HSTSIM_CONTROLLER_ABI_VERSION, "discrete_counter", HSTSIM_FORM_DISCRETE,
                                              HSTSIM_COMMAND_PER_MOTOR, 1, create, destroy, initial, NULL, step, 0, NULL, NULL, 0, NULL, NULL};
const struct hstsim_controller* hstsim_controller_v1(void) { return &kLaw; }
