// The Kubernetes manifests of docker/k8s, checked as far as this machine can without a cluster:
//  1. each object validates against the Kubernetes 1.27 OpenAPI schemas (npm kubernetes-models,
//     from web/node_modules), and a broken copy is refused, so the validation is not a no-op;
//  2. what the campaign relies on is there: an Indexed Job whose SHARDS equals its completions,
//     the shard index from JOB_COMPLETION_INDEX, one results claim shared with the merge Job;
//  3. the containers' own shell commands, run here with the real hstsim (the volume and the
//     ConfigMap replaced by directories, one run per completion index, then the merge), give
//     the files of the unsharded campaign byte for byte.
// Not run: a cluster (scheduling, the volume's access mode, image pulls, pod retries).
//   node k8s_manifests.test.mjs HSTSIM_BINARY SOURCE_DIR
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import fs from 'node:fs';
import { createRequire } from 'node:module';
import os from 'node:os';
import path from 'node:path';
import { test } from 'node:test';

const [hstsim, source] = process.argv.slice(2).map((p) => path.resolve(p));
const require = createRequire(path.join(source, 'web', 'package.json'));
const { Job } = require('kubernetes-models/batch/v1/Job');
const { PersistentVolumeClaim } = require('kubernetes-models/v1/PersistentVolumeClaim');
const YAML = require('yaml');

const dir = path.join(source, 'docker', 'k8s');
const load = (file) => YAML.parseAllDocuments(fs.readFileSync(path.join(dir, file), 'utf8')).map((d) => d.toJS());
const models = { Job, PersistentVolumeClaim };

function validate(object) {
  const Model = models[object.kind];
  assert.ok(Model, `no model for kind ${object.kind}`);
  assert.equal(object.apiVersion, Model.apiVersion, `${object.kind} ${object.metadata?.name}: apiVersion`);
  new Model(object).validate();  // throws, naming the path, on a schema violation
}

const shards = load('campaign-shards.yaml');
const merge = load('campaign-merge.yaml');
const volume = load('results-volume.yaml');

test('every manifest validates against the Kubernetes schemas', () => {
  const all = [...shards, ...merge, ...volume];
  assert.equal(all.length, 3);
  for (const o of all) validate(o);
});

test('a broken manifest is refused by the same validation', () => {
  const broken = structuredClone(shards[0]);
  broken.spec.completions = 'four';
  assert.throws(() => validate(broken), /completions must be integer/);
  const noImage = structuredClone(merge[0]);
  delete noImage.spec.template.spec.containers[0].name;
  assert.throws(() => validate(noImage), /name/);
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
