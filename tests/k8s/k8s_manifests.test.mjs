// The Kubernetes manifests of docker/k8s, checked as far as this machine can without a cluster:
//  1. each object validates against the Kubernetes 1.27 OpenAPI schemas (npm kubernetes-models,
//     from web/node_modules), and a broken copy is refused, so the validation is not a no-op;
//  2. what the campaign relies on is there: an Indexed Job whose SHARDS equals its completions,
//     the shard index from JOB_COMPLETION_INDEX, one results claim shared with the merge Job;
//  3. the containers' own shell commands, run here with the real hstsim (the volume and the
//     ConfigMap replaced by directories, one run per completion index, then the merge), give
//     the files of the unsharded campaign byte for byte;
//  4. the sessions server (serve-sessions.yaml): the StatefulSet, its Services and Ingresses fit
//     together, its container's command line runs here as pod hstsim-1 would (its probes pass,
//     its ids carry the pod's name), and the Ingress's paths, read as ingress-nginx reads them,
//     send those ids to that pod's Service and the rest to the shared one.
// Not run: a cluster (scheduling, the volume's access mode, image pulls, pod retries, an
// ingress controller).
//   node k8s_manifests.test.mjs HSTSIM_BINARY SOURCE_DIR
import assert from 'node:assert/strict';
import { spawn, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import http from 'node:http';
import { createRequire } from 'node:module';
import os from 'node:os';
import path from 'node:path';
import { test } from 'node:test';

const [hstsim, source] = process.argv.slice(2).map((p) => path.resolve(p));
const require = createRequire(path.join(source, 'web', 'package.json'));
const { Job } = require('kubernetes-models/batch/v1/Job');
const { PersistentVolumeClaim } = require('kubernetes-models/v1/PersistentVolumeClaim');
const { StatefulSet } = require('kubernetes-models/apps/v1/StatefulSet');
const { Service } = require('kubernetes-models/v1/Service');
const { Ingress } = require('kubernetes-models/networking.k8s.io/v1/Ingress');
const YAML = require('yaml');

const dir = path.join(source, 'docker', 'k8s');
const load = (file) => YAML.parseAllDocuments(fs.readFileSync(path.join(dir, file), 'utf8')).map((d) => d.toJS());
const models = { Job, PersistentVolumeClaim, StatefulSet, Service, Ingress };

function validate(object) {
  const Model = models[object.kind];
  assert.ok(Model, `no model for kind ${object.kind}`);
  assert.equal(object.apiVersion, Model.apiVersion, `${object.kind} ${object.metadata?.name}: apiVersion`);
  new Model(object).validate();  // throws, naming the path, on a schema violation
}

const shards = load('campaign-shards.yaml');
const merge = load('campaign-merge.yaml');
const volume = load('results-volume.yaml');
const serve = load('serve-sessions.yaml');

test('every manifest validates against the Kubernetes schemas', () => {
  const all = [...shards, ...merge, ...volume, ...serve];
  assert.equal(all.length, 3 + 8);
  for (const o of all) validate(o);
});

test('a broken manifest is refused by the same validation', () => {
  const broken = structuredClone(shards[0]);
  broken.spec.completions = 'four';
  assert.throws(() => validate(broken), /completions must be integer/);
  const noImage = structuredClone(merge[0]);
  delete noImage.spec.template.spec.containers[0].name;
  assert.throws(() => validate(noImage), /name/);
  const replicas = structuredClone(serve.find((o) => o.kind === 'StatefulSet'));
  replicas.spec.replicas = 'three';
  assert.throws(() => validate(replicas), /replicas must be integer/);
  const noPathType = structuredClone(serve.find((o) => o.kind === 'Ingress'));
  delete noPathType.spec.rules[0].http.paths[0].pathType;
  assert.throws(() => validate(noPathType), /pathType/);
});

const env = (container, name) => container.env?.find((e) => e.name === name)?.value;

test('the shards are an Indexed Job over one results volume the merge reads', () => {
  const job = shards[0];
  assert.equal(job.spec.completionMode, 'Indexed');
  const c = job.spec.template.spec.containers[0];
  assert.equal(Number(env(c, 'SHARDS')), job.spec.completions, 'SHARDS must equal completions');
  assert.ok(job.spec.parallelism <= job.spec.completions);
  assert.match(c.args.join('\n'), /JOB_COMPLETION_INDEX/);
  assert.match(c.args.join('\n'), /--shard "\$JOB_COMPLETION_INDEX\/\$SHARDS"/);
  assert.match(c.args.join('\n'), /--resume/);
  const m = merge[0].spec.template.spec.containers[0];
  assert.equal(m.image, c.image, 'the same image');
  assert.match(m.args.join('\n'), /batch-merge \/results\/shard-\* --out \/results\/merged/);
  const claim = (j) => j.spec.template.spec.volumes.find((v) => v.persistentVolumeClaim).persistentVolumeClaim.claimName;
  assert.equal(claim(job), volume[0].metadata.name);
  assert.equal(claim(merge[0]), volume[0].metadata.name);
  for (const j of [job, merge[0]]) {
    assert.ok(['Never', 'OnFailure'].includes(j.spec.template.spec.restartPolicy));
    const mounts = j.spec.template.spec.containers[0].volumeMounts;
    assert.ok(mounts.some((v) => v.mountPath === '/results'));
  }
  assert.ok(c.volumeMounts.some((v) => v.mountPath === '/campaign' && v.readOnly));
});

test("the containers' commands, run here, give the unsharded campaign's files", () => {
  const work = fs.mkdtempSync(path.join(os.tmpdir(), 'hstsim-k8s-'));
  try {
    const results = path.join(work, 'results');
    const campaign = path.join(work, 'campaign');
    fs.mkdirSync(results);
    fs.mkdirSync(campaign);
    fs.writeFileSync(path.join(campaign, 'campaign.json'), JSON.stringify({
      scenario: 'paper-case2', duration: 10, samples: 10, seed: 8, rank_by: 'max_abs_e', worst: 2,
      vary: [{ path: 'faults[0].from', dist: 'uniform(1, 9)' }, { path: 'initial.x', dist: 'uniform(-1, 0)' }],
    }));
    // The pods' paths, mapped to this machine; hstsim found on PATH as in the image.
    const bin = path.join(work, 'bin');
    fs.mkdirSync(bin);
    fs.symlinkSync(hstsim, path.join(bin, 'hstsim'));
    const local = (script) =>
      script.replace(/(?<![\w.-])\/results(?=\/|\s|"|$)/gm, results).replace(/(?<![\w.-])\/campaign\//g, `${campaign}/`);
    const run = (container, extra) => {
      const vars = Object.fromEntries((container.env ?? []).map((e) => [e.name, e.value]));
      const r = spawnSync(container.command[0], [...container.command.slice(1), local(container.args.join('\n'))], {
        env: { ...process.env, PATH: `${bin}:${process.env.PATH}`, ...vars, ...extra }, encoding: 'utf8',
      });
      assert.equal(r.status, 0, `${container.name} ${JSON.stringify(extra)}: ${r.stderr}`);
      return r;
    };
    const c = shards[0].spec.template.spec.containers[0];
    for (let k = 0; k < shards[0].spec.completions; ++k) run(c, { JOB_COMPLETION_INDEX: String(k) });
    // A retried pod (its shard directory already there) resumes and changes nothing.
    const before = fs.readFileSync(path.join(results, 'shard-1', 'results.csv'));
    run(c, { JOB_COMPLETION_INDEX: '1' });
    assert.deepEqual(fs.readFileSync(path.join(results, 'shard-1', 'results.csv')), before);
    run(merge[0].spec.template.spec.containers[0], {});

    const whole = path.join(work, 'whole');
    const r = spawnSync(hstsim, ['batch', '--quiet', '--spec', path.join(campaign, 'campaign.json'), '--out', whole], { encoding: 'utf8' });
    assert.equal(r.status, 0, r.stderr);
    for (const f of ['results.csv', 'summary.json', 'campaign.json'])
      assert.deepEqual(fs.readFileSync(path.join(results, 'merged', f)), fs.readFileSync(path.join(whole, f)), f);
  } finally {
    fs.rmSync(work, { recursive: true, force: true });
  }
});

// The sessions server: pods named by the StatefulSet, each session id led by its pod's name.
const kinds = (k) => serve.filter((o) => o.kind === k);
const sts = kinds('StatefulSet')[0];
const services = Object.fromEntries(kinds('Service').map((s) => [s.metadata.name, s]));
const ingresses = kinds('Ingress');
const serveContainer = sts.spec.template.spec.containers[0];
const podName = (k) => `${sts.metadata.name}-${k}`;
// The labels pod k has: the template's, and the one the StatefulSet controller adds.
const podLabels = (k) => ({ ...sts.spec.template.metadata.labels, 'statefulset.kubernetes.io/pod-name': podName(k) });
const selects = (service, k) => Object.entries(service.spec.selector).every(([l, v]) => podLabels(k)[l] === v);
const pods = [...Array(sts.spec.replicas).keys()];
const ingressHost = ingresses[0].spec.rules[0].host;
const argAfter = (args, flag) => args[args.indexOf(flag) + 1];
const sessionLess = (ing) => ing.spec.rules.every((r) => r.http.paths.every((p) => !p.path.includes('/s/') && !p.path.includes('sessions/')));

test("the sessions server's StatefulSet, Services and Ingresses fit together", () => {
  assert.ok(Object.entries(sts.spec.selector.matchLabels).every(([l, v]) => sts.spec.template.metadata.labels[l] === v));
  const headless = services[sts.spec.serviceName];
  assert.ok(headless, 'the governing Service exists');
  assert.equal(headless.spec.clusterIP, 'None');
  const instance = serveContainer.env.find((e) => e.name === 'HSTSIM_INSTANCE');
  assert.equal(instance.valueFrom.fieldRef.fieldPath, 'metadata.name', "each pod's own name");
  const args = serveContainer.args;
  assert.equal(args[0], 'serve');
  assert.ok(args.includes('--no-root-session'));
  assert.equal(argAfter(args, '--bind'), '0.0.0.0', "the pod's interfaces, for the Ingress controller");
  assert.equal(argAfter(args, '--allow-host'), ingressHost, "the Ingress's host passes the Host check");
  const portNames = serveContainer.ports.map((p) => p.name);
  assert.equal(Number(argAfter(args, '--port')), serveContainer.ports[0].containerPort);
  for (const s of Object.values(services)) {
    for (const p of s.spec.ports) assert.ok(portNames.includes(p.targetPort), `${s.metadata.name}: ${p.targetPort}`);
  }
  // One Service per pod, selecting that pod only; the shared one selecting every pod.
  for (const k of pods) {
    const own = services[podName(k)];
    assert.ok(own, `a Service for pod ${podName(k)}`);
    assert.deepEqual(pods.filter((j) => selects(own, j)), [k], `${own.metadata.name} selects pod ${k} only`);
  }
  for (const ing of ingresses) {
    assert.equal(ing.spec.rules[0].host, ingressHost);
    for (const p of ing.spec.rules[0].http.paths) {
      const svc = services[p.backend.service.name];
      assert.ok(svc, `${ing.metadata.name}: no Service ${p.backend.service.name}`);
      assert.ok(svc.spec.ports.some((q) => q.name === p.backend.service.port.name), `${p.path}: its Service's port`);
    }
    // Retrying a request on another pod after it was sent (non_idempotent) is for the requests
    // without a session only: a session's command must not run twice.
    const retries = ing.metadata.annotations?.['nginx.ingress.kubernetes.io/proxy-next-upstream'] ?? '';
    assert.ok(!retries.includes('non_idempotent') || sessionLess(ing), `${ing.metadata.name} retries a session's commands`);
  }
  const shared = ingresses.find(sessionLess);
  assert.ok(shared, 'an Ingress for the requests without a session');
  const sharedService = services[shared.spec.rules[0].http.paths[0].backend.service.name];
  assert.deepEqual(pods.filter((k) => selects(sharedService, k)), pods, 'the shared Service selects every pod');
  assert.match(shared.metadata.annotations['nginx.ingress.kubernetes.io/proxy-next-upstream'], /\bhttp_429\b/);
  // The probes ask the container's port (run below).
  for (const probe of [serveContainer.readinessProbe, serveContainer.livenessProbe])
    assert.ok(probe.httpGet && portNames.includes(probe.httpGet.port));
});

// Which Service ingress-nginx sends `path` to: with use-regex on the host, every path of every
// Ingress for it becomes `location ~* "^PATH"`, the longer ones first (ingress-nginx sorts its
// locations by length, then by path, descending), and nginx takes the first regex that matches.
// These paths use only what PCRE and JavaScript read alike (classes, {n}, groups, $).
function ingressService(path) {
  assert.ok(ingresses.some((i) => i.metadata.annotations?.['nginx.ingress.kubernetes.io/use-regex'] === 'true'));
  const locations = ingresses.flatMap((ing) => ing.spec.rules.filter((r) => r.host === ingressHost)
    .flatMap((r) => r.http.paths.map((p) => ({ path: p.path, service: p.backend.service.name }))));
  locations.sort((a, b) => b.path.length - a.path.length || (a.path < b.path ? 1 : a.path > b.path ? -1 : 0));
  return locations.find((l) => new RegExp(`^${l.path}`, 'i').test(path))?.service;
}

/** The serve container's command line, run here as pod `pod` would: its environment as the
 * manifest gives it (the downward API's metadata.name is the pod's name) over the image's, hstsim
 * on PATH. Two changes, for this machine: any free port, and loopback only. */
async function runServe(pod, work) {
  const bin = path.join(work, 'bin');
  fs.mkdirSync(bin);
  fs.symlinkSync(hstsim, path.join(bin, 'hstsim'));
  const vars = Object.fromEntries(serveContainer.env.map((e) => {
    if (e.value !== undefined) return [e.name, e.value];
    assert.equal(e.valueFrom?.fieldRef?.fieldPath, 'metadata.name', `${e.name}: a source this test does not know`);
    return [e.name, pod];
  }));
  const args = [...serveContainer.args];
  args[args.indexOf('--port') + 1] = '0';
  args[args.indexOf('--bind') + 1] = '127.0.0.1';
  // The image's environment (docker/Dockerfile): its web root is the dashboard's files.
  const image = { HSTSIM_WEB_ROOT: path.join(source, 'web'), HSTSIM_LINES_DIR: path.join(source, 'assets', 'lines') };
  const proc = spawn(serveContainer.command[0], [...serveContainer.command.slice(1), ...args], {
    env: { ...process.env, PATH: `${bin}:${process.env.PATH}`, ...image, ...vars }, stdio: ['ignore', 'pipe', 'pipe'],
  });
  let out = '', err = '';
  proc.stderr.on('data', (d) => { err += d; });
  const port = await new Promise((resolve, reject) => {
    const timer = setTimeout(() => {
      proc.kill('SIGKILL');
      reject(new Error(`hstsim serve printed no address in 20 s: ${err}`));
    }, 20000);
    proc.stdout.on('data', (d) => {
      out += d;
      const m = /http:\/\/127\.0\.0\.1:(\d+)\//.exec(out);
      if (m) { clearTimeout(timer); resolve(Number(m[1])); }
    });
    proc.on('exit', (code) => { clearTimeout(timer); reject(new Error(`hstsim serve exited ${code}: ${err}`)); });
  });
  const stop = () => new Promise((resolve) => {
    if (proc.exitCode !== null) return resolve(proc.exitCode);
    const timer = setTimeout(() => proc.kill('SIGKILL'), 20000);
    proc.once('exit', (code) => { clearTimeout(timer); resolve(code); });
    proc.kill('SIGTERM');
  });
  return { port, stop, stderr: () => err };
}

/** One HTTP/1.1 request to 127.0.0.1:port with the headers given (Host included, which fetch
 * would not send): {status, body}. */
function request(port, method, target, { headers = {}, body } = {}) {
  return new Promise((resolve, reject) => {
    const req = http.request({ host: '127.0.0.1', port, method, path: target, headers, timeout: 10000 }, (res) => {
      let data = '';
      res.setEncoding('utf8');
      res.on('data', (d) => { data += d; });
      res.on('end', () => resolve({ status: res.statusCode, body: data }));
    });
    req.on('timeout', () => req.destroy(new Error(`${method} ${target}: no answer in 10 s`)));
    req.on('error', reject);
    req.end(body);
  });
}

test("the serve container, run here as pod hstsim-1, makes ids the Ingress sends to that pod", async () => {
  const work = fs.mkdtempSync(path.join(os.tmpdir(), 'hstsim-k8s-serve-'));
  const pod = podName(1);
  let server = null;
  try {
    server = await runServe(pod, work);
    const ask = (method, target, options) => request(server.port, method, target, options);
    // The probes, as the kubelet sends them (Host: the address it connects to), on a server
    // without a root session: 200..399 passes.
    for (const probe of [serveContainer.readinessProbe, serveContainer.livenessProbe]) {
      const r = await ask('GET', probe.httpGet.path, { headers: { Host: `127.0.0.1:${server.port}` } });
      assert.ok(r.status >= 200 && r.status < 400, `probe ${probe.httpGet.path}: ${r.status} ${r.body}`);
    }
    // A session created as the Ingress passes the request on (Host: its host name, any port).
    const created = await ask('POST', '/api/sessions', { headers: { Host: `${ingressHost}:443` } });
    assert.equal(created.status, 201, created.body);
    const { id, token } = JSON.parse(created.body);
    assert.match(id, new RegExp(`^${pod}-[0-9a-f]{32}$`), 'the id leads with the pod name');
    const elsewhere = await ask('POST', '/api/sessions', { headers: { Host: 'rebind.example' } });
    assert.equal(elsewhere.status, 403, 'a name not given with --allow-host');
    const step = await ask('POST', `/s/${id}/api/control`, {
      body: JSON.stringify({ action: 'step', steps: 42 }),
      headers: { Host: ingressHost, 'Content-Type': 'application/json', Authorization: `Bearer ${token}` },
    });
    assert.equal(step.status, 200, step.body);
    assert.equal(JSON.parse((await ask('GET', `/s/${id}/api/state`)).body).steps, 42);

    // Every path of this session goes to this pod's Service, and each is one the server answers.
    const paths = [`/s/${id}/`, `/s/${id}`, `/s/${id}/api/state`, `/s/${id}/api/control`, `/s/${id}/ws`,
      `/s/${id}/foxglove`, `/s/${id}/js/app.js`, `/api/sessions/${id}`];
    for (const p of paths) assert.equal(ingressService(p), pod, p);
    for (const [p, status] of [[`/s/${id}`, 308], [`/s/${id}/`, 200], [`/s/${id}/api/state`, 200]])
      assert.equal((await ask('GET', p)).status, status, p);
    // The same random part under the other pods' names goes to their Services; another pod's
    // name that merely starts the same (hstsim-10) does not go to hstsim-1.
    const random = id.slice(-32);
    for (const k of pods) assert.equal(ingressService(`/s/${podName(k)}-${random}/ws`), podName(k));
    assert.equal(ingressService(`/s/${pod}0-${random}/api/state`), 'hstsim');
    // The requests without a session, to the shared Service.
    for (const p of ['/', '/index.html', '/js/app.js', '/api/sessions', '/api/openapi.json', '/s/', `/s/${pod}-abc/`])
      assert.equal(ingressService(p), 'hstsim', p);

    const del = await ask('DELETE', `/api/sessions/${id}`, { headers: { Authorization: `Bearer ${token}` } });
    assert.equal(del.status, 200, del.body);
    assert.equal((await ask('GET', `/s/${id}/api/state`)).status, 404);
  } finally {
    const code = server ? await server.stop() : 0;
    fs.rmSync(work, { recursive: true, force: true });
    assert.equal(code, 0, `hstsim serve exited ${code} on SIGTERM: ${server?.stderr()}`);
  }
});
