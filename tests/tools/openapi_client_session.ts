// A user's client, typed from the OpenAPI document alone: openapi-typescript generates
// ./hstsim-api.d.ts from GET /api/openapi.json (the test does it first), openapi-fetch makes
// the calls. tsc type-checks this file against the generated types (strict), then the test runs
// the compiled module against a live server. No hand-written request or answer types here: a
// field the document does not describe does not compile.
import createClient from "openapi-fetch";
import type { paths } from "./hstsim-api.js";

export interface Observed {
  refusedWithoutToken: number;
  presetLoaded: string;
  tAfterSteps: number;
  faultId: number;
  faultMotor: number | undefined;
  runningAfterStart: boolean;
  tAfterPause: number;
  r2Before: number;
  r2After: number;
  gainsRead: number;
  tracePoints: number;
  repairStatus: number;
  badFieldStatus: number;
  badField: string | undefined;
}

function must<T>(what: string, r: { data?: T; error?: unknown; response: Response }): T {
  if (r.data === undefined) throw new Error(`${what}: HTTP ${r.response.status} ${JSON.stringify(r.error)}`);
  return r.data;
}

export async function drive(baseUrl: string, token: string): Promise<Observed> {
  const client = createClient<paths>({ baseUrl, headers: { Authorization: `Bearer ${token}` } });
  const anonymous = createClient<paths>({ baseUrl });

  const refused = await anonymous.POST("/api/control", { body: { action: "start" } });

  must("load a preset", await client.POST("/api/scenario", { body: { preset: "paper-case3" } }));
  const loaded = must("GET /api/state", await client.GET("/api/state"));

  const stepped = must("step", await client.POST("/api/control", { body: { action: "step", steps: 2000 } }));
  // The answer's t is when the command was applied; its state is the run after it.
  const tAfterSteps = stepped.state?.t ?? Number.NaN;
  const fault = must(
    "inject a fault",
    await client.POST("/api/faults", { body: { motor: 2, effectiveness: 0.4 } }),
  );
  if (fault.id === undefined) throw new Error("the fault's answer has no id");

  must("start", await client.POST("/api/control", { body: { action: "start" } }));
  must("speed", await client.POST("/api/speed", { body: { factor: 50 } }));
  const running = must("GET /api/state", await client.GET("/api/state"));
  // Let the run advance, then pause: the state's time must have moved past the steps.
  let t = running.t;
  for (let i = 0; i < 200 && t <= tAfterSteps; i++) {
    await new Promise((r) => setTimeout(r, 20));
    t = must("GET /api/state", await client.GET("/api/state")).t;
  }
  const paused = must("pause", await client.POST("/api/control", { body: { action: "pause" } }));

  const gains = must("GET /api/gains", await client.GET("/api/gains"));
  const updated = must("set a gain", await client.POST("/api/gains", { body: { r2: (gains.r2 ?? 1) * 2 } }));
  const gainsAfter = must("GET /api/gains", await client.GET("/api/gains"));
  const state = must("GET /api/state", await client.GET("/api/state"));

  const trace = must(
    "GET /api/trace",
    await client.GET("/api/trace", { params: { query: { max_points: 200, format: "json" } } }),
  );
  // The document offers JSON or CSV for the trace; format=json asks for the first.
  if (typeof trace === "string") throw new Error("GET /api/trace?format=json answered text");
  // Without runs=all the answer is one run's trace, not every run's.
  if (!("t" in trace) || "runs" in trace) throw new Error("GET /api/trace answered every run");
  const repair = await client.DELETE("/api/faults/{id}", { params: { path: { id: fault.id } } });
  const bad = await client.POST("/api/gains", { body: { r2: -1 } });

  return {
    refusedWithoutToken: refused.response.status,
    presetLoaded: loaded.scenario,
    tAfterSteps,
    faultId: fault.id,
    faultMotor: state.faults.find((f) => f.id === fault.id)?.motor,
    runningAfterStart: running.running,
    tAfterPause: paused.t,
    r2Before: gains.r2 ?? Number.NaN,
    r2After: gainsAfter.r2 ?? Number.NaN,
    gainsRead: Object.keys(updated.gains ?? {}).length,
    tracePoints: trace.t.length,
    repairStatus: repair.response.status,
    badFieldStatus: bad.response.status,
    badField: bad.error?.error.field,
  };
}
