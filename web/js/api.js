// The /v1 API as the pages use it: the bearer token of this tab
// (sessionStorage), JSON in and out, the API's error message on failure.
const KEY = 'ogns.token';

export function token() { return sessionStorage.getItem(KEY) || ''; }
export function setToken(t) {
  if (t) sessionStorage.setItem(KEY, t); else { sessionStorage.removeItem(KEY); sessionStorage.removeItem(`${KEY}.me`); }
}
// The caller as GET /v1/whoami last said (shown at once on a reload, checked again in the background).
export function cachedMe() { try { return JSON.parse(sessionStorage.getItem(`${KEY}.me`) || 'null'); } catch { return null; } }
export function cacheMe(me) { sessionStorage.setItem(`${KEY}.me`, JSON.stringify(me)); }

export class ApiError extends Error {
  constructor(status, code, message) { super(message); this.status = status; this.code = code; }
}

export async function api(path, { method = 'GET', body } = {}) {
  const headers = { Accept: 'application/json' };
  if (token()) headers.Authorization = `Bearer ${token()}`;
  if (body !== undefined) headers['Content-Type'] = 'application/json';
  const res = await fetch(path, { method, headers, body: body === undefined ? undefined : JSON.stringify(body) });
  if (res.status === 204) return null;
  const text = await res.text();
  let json = null;
  try { json = text ? JSON.parse(text) : null; } catch { /* not JSON */ }
  if (!res.ok) {
    const e = json && json.error ? json.error : { code: String(res.status), message: text.slice(0, 200) };
    throw new ApiError(res.status, e.code, e.message);
  }
  return json;
}

// Every page of a paged list (?after= cursors), up to `max` items.
export async function all(path, max = 5000) {
  const items = [];
  let after = null;
  for (;;) {
    const sep = path.includes('?') ? '&' : '?';
    const page = await api(`${path}${sep}limit=1000${after ? `&after=${after}` : ''}`);
    items.push(...page.items);
    if (!page.next || items.length >= max) return items;
    after = page.next;
  }
}
