// Data several pages share.
import { api } from '../api.js';

// OD runs proper (the planner's flyby predictions are runs too: method "flyby").
export const isOrbitRun = (r) => r.method !== 'flyby';

// The newest schedule (highest id), or null.
export async function latestSchedule() {
  const list = await api('/v1/schedules?limit=1000');
  if (!list.items.length) return null;
  const newest = list.items.reduce((a, b) => (b.id > a.id ? b : a));
  return api(`/v1/schedules/${newest.id}`);
}

// Flybys of a schedule detail: the reasons of its windows, each with its window index.
export function scheduleFlybys(detail) {
  const out = [];
  detail.windows.forEach((w, i) => w.reasons.forEach((r) => out.push({ ...r, window: i })));
  return out.sort((a, b) => a.rise.localeCompare(b.rise));
}

// ?id= of the hash route (#/schedule?id=3).
export function routeParam(name) {
  const q = location.hash.split('?')[1] || '';
  return new URLSearchParams(q).get(name);
}
