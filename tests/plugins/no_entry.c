/* A shared library that is not an hstsim plugin: it exports no hstsim_controller_v1. */
int not_a_controller(void);
int not_a_controller(void) { return 42; }
