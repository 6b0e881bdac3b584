#!/usr/bin/env node
// web/js/session.js without a browser: which session an address names, where its token comes
// from and is kept, what the page may do, the watch-only link, and creating a session against a
// fetch that answers as the server does.
//
//   node tests/web/session.test.mjs [WEB_DIR]

import assert from 'node:assert/strict';
import path from 'node:path';
import { test } from 'node:test';
import { fileURLToPath, pathToFileURL } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const webDir = process.argv[2] || process.env.HSTSIM_WEB_DIR || path.resolve(here, '../../web');
const s = await import(pathToFileURL(path.join(webDir, 'js/session.js')).href);

const ID = '0123456789abcdef0123456789abcdef';

/** A Storage of the Web Storage API, in memory. */
function memoryStorage() {
  const m = new Map();
  return { getItem: (k) => (m.has(k) ? m.get(k) : null), setItem: (k, v) => m.set(k, String(v)), map: m };
}

test('an address names its session under any mount point, or the root', () => {
  assert.deepEqual(s.sessionOf(`/s/${ID}/`), { mount: '/', id: ID });
  assert.deepEqual(s.sessionOf(`/hstsim/s/${ID}/`), { mount: '/hstsim/', id: ID });
  assert.deepEqual(s.sessionOf('/'), { mount: '/', id: '' });
  assert.deepEqual(s.sessionOf('/hstsim/index.html'), { mount: '/hstsim/', id: '' });
  assert.deepEqual(s.sessionOf('/s/short/'), { mount: '/s/short/', id: '' }, 'not an id: not a session');
  assert.deepEqual(s.sessionOf(`/s/hstsim-2-${ID}/`), { mount: '/', id: `hstsim-2-${ID}` }, "an instance's id");
  assert.deepEqual(s.sessionOf(`/s/-x-${ID}/`), { mount: `/s/-x-${ID}/`, id: '' }, 'not an instance name');
});

test('a token given in the address is kept for the session; a reload without it still steers', () => {
  const st = memoryStorage();
  assert.equal(s.pageToken('?token=abc', `/s/${ID}/`, st), 'abc');
  assert.equal(st.map.get(s.tokenKey(ID)), 'abc');
  assert.equal(s.pageToken('', `/s/${ID}/`, st), 'abc');
  assert.equal(s.pageToken('', `/s/${'f'.repeat(32)}/`, st), '', 'another session: no token');
  assert.equal(s.pageToken('?token=op', '/', st), 'op', "the root's token is the operator's, not kept");
  assert.equal(st.map.size, 1);
  const refusing = { getItem() { throw new Error('denied'); }, setItem() { throw new Error('denied'); } };
  assert.equal(s.pageToken('?token=abc', `/s/${ID}/`, refusing), 'abc');
  assert.equal(s.pageToken('', `/s/${ID}/`, refusing), '');
});

test('the page steers with a token, watches without one; the root keeps its own rules', () => {
  assert.equal(s.rightOf(`/s/${ID}/`, 'abc'), 'steer');
  assert.equal(s.rightOf(`/s/${ID}/`, ''), 'watch');
  assert.equal(s.rightOf('/', ''), 'root');
  assert.equal(s.watchLink(`http://h:1/s/${ID}/?token=abc&x=1#top`), `http://h:1/s/${ID}/?x=1`);
  assert.equal(s.sessionLabel(ID), '01234567');
  assert.equal(s.sessionLabel(''), 'root');
  assert.equal(s.sessionLabel(`b-2-${ID}`), 'b-2-01234567');
});

test('creating a session keeps its token and goes to its dashboard; a refusal says why', async () => {
  const st = memoryStorage();
  const asked = [];
  const ok = async (url, init) => {
    asked.push([url, init.method]);
    return { status: 201, statusText: 'Created', json: async () => ({ id: ID, token: 't0k', links: { dashboard: `/hstsim/s/${ID}/` } }) };
  };
  const where = await s.createSession(ok, 'http://h:1', '/hstsim/', st);
  assert.deepEqual(asked, [['http://h:1/hstsim/api/sessions', 'POST']]);
  assert.equal(where, `http://h:1/hstsim/s/${ID}/`);
  assert.equal(st.map.get(s.tokenKey(ID)), 't0k');
  const full = async () => ({ status: 429, statusText: 'Too Many Requests', json: async () => ({ error: { message: 'this server holds as many sessions as it may (2)' } }) });
  await assert.rejects(s.createSession(full, 'http://h:1', '/', st), /as many sessions/);
  assert.equal(st.map.size, 1, 'nothing kept for a refusal');
});
