/* discrete_counter.c's law as a library built against ABI version 1 would hand it over: its
 * descriptor ends after set_param (version 1 had no diagnostic channels), so hstsim must read no
 * further. The layout below is version 1's, field for field. */
#include <stdlib.h>

#include "hstsim_controller.h"

struct descriptor_v1 {
  int abi_version;
  const char* name;
  int form;
  int command;
  int n_states;
  void* (*create)(const char* config_json, int motors, double dt, double period, char* error, size_t error_size);
  void (*destroy)(void* instance);
  void (*initial_state)(void* instance, double* state);
  double (*derivatives)(void* instance, const struct hstsim_controller_input* in, const double* state, double* dstate);
  void (*step)(void* instance, const struct hstsim_controller_input* in, double* state, double* command);
  int n_params;
  const struct hstsim_controller_param* params;
  int (*set_param)(void* instance, int index, double value);
};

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
static const struct descriptor_v1 kLaw = {1, "discrete_counter", HSTSIM_FORM_DISCRETE, HSTSIM_COMMAND_PER_MOTOR, 1,
                                          create, destroy, initial, NULL, step, 0, NULL, NULL};
const struct hstsim_controller* hstsim_controller_v1(void) { return (const struct hstsim_controller*)(const void*)&kLaw; }
