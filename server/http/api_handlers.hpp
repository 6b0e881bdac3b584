#pragma once
// The REST handlers, one function per route (the table in route_table.cpp says which answers
// what). Each file holds one group: run_handlers (health, state, control, speed),
// scenario_handlers, fault_handlers, gain_handlers, history_handlers (trace, events),
// snapshot_handler, meta_handlers (the API's enumerations and ranges, OpenAPI
// document, Prometheus metrics), session_handlers (the
// server's sessions).

#include "server/http/api_context.hpp"

namespace hstsim::http {

void get_health(const ServerContext& ctx, const ApiCall& call, const Respond& respond);
void get_state(const ApiContext& ctx, const ApiCall& call, const Respond& respond);
void post_control(const ApiContext& ctx, const ApiCall& call, const Respond& respond);
void post_speed(const ApiContext& ctx, const ApiCall& call, const Respond& respond);

void get_scenarios(const ServerContext& ctx, const ApiCall& call, const Respond& respond);
void get_lines(const ServerContext& ctx, const ApiCall& call, const Respond& respond);
void get_scenario(const ApiContext& ctx, const ApiCall& call, const Respond& respond);
void post_scenario(const ApiContext& ctx, const ApiCall& call, const Respond& respond);
void get_session_scenario(const ApiContext& ctx, const ApiCall& call, const Respond& respond);

void get_faults(const ApiContext& ctx, const ApiCall& call, const Respond& respond);
void post_fault(const ApiContext& ctx, const ApiCall& call, const Respond& respond);
void delete_fault(const ApiContext& ctx, const ApiCall& call, const Respond& respond);

void get_gains(const ApiContext& ctx, const ApiCall& call, const Respond& respond);
void post_gains(const ApiContext& ctx, const ApiCall& call, const Respond& respond);
void get_gain_schema(const ServerContext& ctx, const ApiCall& call, const Respond& respond);

void get_trace(const ApiContext& ctx, const ApiCall& call, const Respond& respond);
void get_events(const ApiContext& ctx, const ApiCall& call, const Respond& respond);

void get_snapshot(const ApiContext& ctx, const ApiCall& call, const Respond& respond);

// session_handlers: the server's sessions.
void get_sessions(const ServerContext& ctx, const ApiCall& call, const Respond& respond);
void post_sessions(const ServerContext& ctx, const ApiCall& call, const Respond& respond);
void delete_session(const ServerContext& ctx, const ApiCall& call, const Respond& respond);

void get_meta(const ServerContext& ctx, const ApiCall& call, const Respond& respond);
void get_controllers(const ServerContext& ctx, const ApiCall& call, const Respond& respond);
void get_openapi(const ServerContext& ctx, const ApiCall& call, const Respond& respond);
void get_metrics(const ServerContext& ctx, const ApiCall& call, const Respond& respond);

}  // namespace hstsim::http
