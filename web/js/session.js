// Which session the page shows and whether it may steer it. The address says the session: the
// dashboard of a created session is at MOUNT/s/ID/, the root session's at MOUNT/. The right to
// steer is the session's token: from ?token= in the address, or kept by this browser when it
// created the session or was given the token once (so a reload keeps steering, and the address
// without ?token= is a watch-only link to share). Plain functions, no DOM: Node tests them.

// An id is 32 hex digits, behind the server's instance name and '-' when it has one.
const SESSION_PATH = /^(.*\/)s\/((?:[a-z0-9](?:[a-z0-9-]{0,61}[a-z0-9])?-)?[0-9a-f]{32})\/$/;

/** {mount, id} of a page path: id '' for the root session; mount ends with '/'. */
export function sessionOf(pathname) {
  const m = SESSION_PATH.exec(pathname);
  if (m) return { mount: m[1], id: m[2] };
  return { mount: pathname.replace(/[^/]*$/, ''), id: '' };
}

/** Where this browser keeps a session's token. */
export const tokenKey = (id) => `hstsim.session.${id}`;

/**
 * The token the page sends: ?token= first (kept for a session, so that the address can drop it),
 * else the one this browser kept for the session. `storage`: a Storage (localStorage) or null.
 */
export function pageToken(search, pathname, storage) {
  const given = new URLSearchParams(search).get('token') || '';
  const { id } = sessionOf(pathname);
  if (!id || !storage) return given;
  try {
    if (given) storage.setItem(tokenKey(id), given);
    return given || storage.getItem(tokenKey(id)) || '';
  } catch {
    return given;  // storage refused (private mode, a policy): this page still steers with ?token=
  }
}

/** What the page may do: 'root' (the server's own rules), 'steer' or 'watch' (a created session). */
export function rightOf(pathname, token) {
  if (!sessionOf(pathname).id) return 'root';
  return token ? 'steer' : 'watch';
}

/** The session's address without its token: a link that lets anyone watch, not steer. */
export function watchLink(href) {
  const u = new URL(href);
  u.searchParams.delete('token');
  u.hash = '';
  return u.toString();
}

/** A short name for the session: its instance and the random part's first 8 characters, or "root". */
export function sessionLabel(id) {
  if (!id) return 'root';
  const instance = id.slice(0, -32);
  return `${instance}${id.slice(-32, -24)}`;
}

/**
 * Creates a session (POST MOUNT/api/sessions), keeps its token in `storage` and returns where its
 * dashboard is (an absolute URL). Rejects with the server's message on a refusal (429 at the cap).
 */
export async function createSession(fetchFn, origin, mount, storage) {
  const res = await fetchFn(new URL(`${mount}api/sessions`, origin).toString(), { method: 'POST' });
  let body = null;
  try { body = await res.json(); } catch { /* not JSON */ }
  if (res.status !== 201 || !body || !body.id) {
    throw new Error(body && body.error ? body.error.message : `${res.status} ${res.statusText}`);
  }
  if (storage) {
    try { storage.setItem(tokenKey(body.id), body.token); } catch { /* see pageToken */ }
  }
  return new URL(body.links.dashboard, origin).toString();
}
